#pragma once
// Test data shared by every test binary: the bundled cages under data/.

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace meshcolors {
struct Cage;
}

namespace meshcolors::testing {

/// Length of the diagonal of the cage's bounding box (its size, for relative tolerances).
double bounding_diagonal(const Cage& cage);

/// A closed cage with degenerate edges (topology.hpp): `segments` (>= 3) quads around each
/// of two poles, each repeating its pole vertex on two consecutive corners the way a
/// NURBS sphere's span faces do (core/nurbs_model.hpp: south pole 0, equator 1 ..
/// segments, north pole segments + 1), vertices on the unit sphere. Its topology needs
/// TopologyOptions::allow_degenerate_edges.
Cage spindle_cage(uint32_t segments);

/// Edge parameters for continuity tests: lattice points of several resolutions and their
/// midpoints, non-dyadic fractions k/3, k/5, k/7, k/12 (rounded to float once), random
/// floats in [0, 1] with their complements computed in float, points close to a vertex,
/// and random multiples of 2^-22.
std::vector<float> edge_test_parameters(std::mt19937& rng);

/// Absolute path of a file under data/.
std::string data_path(const std::string& relative);

/// Every OBJ cage in data/opensubdiv-shapes, sorted by name (full paths).
std::vector<std::string> opensubdiv_shapes();

/// The spot cow (data/spot/cow.obj).
std::string spot_cow();

/// All bundled test cages: the OpenSubdiv shapes and the spot cow.
std::vector<std::string> all_cages();

/// File name without directory and extension ("catmark_cube").
std::string shape_name(const std::string& path);

/// What a progress callback was told: its last report, the number of calls, and whether
/// `done` grew at every call. callback() records into this object (which must outlive it)
/// and returns true (keep going).
struct ProgressRecord {
    uint64_t last = 0, total = 0, calls = 0;
    bool increasing = true;
    std::function<bool(uint64_t, uint64_t)> callback();
};

/// A fresh empty directory under the build tree for one test's files (one per process,
/// so tests running in parallel never share it).
std::string scratch_dir(const std::string& test_name);

}  // namespace meshcolors::testing
