#pragma once
// Shared helpers of the core tests: every bundled cage loaded once, random layouts and
// colors, and an independent computation of where a canonical edge parameter lies on
// each face (so the continuity tests do not reuse the code they check).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"

namespace meshcolors::testing {

struct LoadedCage {
    std::string name;
    Cage cage;
    std::shared_ptr<const Topology> topology;  // built with non-manifold edges and
                                               // inconsistent orientation allowed
};

/// Every cage of all_cages(), loaded once per test binary.
const std::vector<LoadedCage>& loaded_cages();

/// Cages whose topology builds with default (strict) options.
std::vector<const LoadedCage*> strict_cages();

/// Random face resolutions in [1, max_res] (powers of two if pow2), optionally random edge
/// resolutions (else empty: default).
ColorLayout random_layout(std::shared_ptr<const Topology> t, std::mt19937& rng, uint32_t max_res,
                          bool pow2, bool random_edges, Positioning positioning,
                          FaceDivision division = FaceDivision::natural);

/// Mesh colors with uniformly random float colors in [0, 1].
MeshColors random_colors(const ColorLayout& layout, uint32_t channels, ColorType type,
                         std::mt19937& rng);

/// The point of face f, on its edge k, at canonical parameter t, computed directly from
/// the face conventions of layout.hpp, with plain float arithmetic (1 - t rounded as a
/// caller would round it).
FacePoint point_on_edge(const ColorLayout& l, uint32_t f, uint32_t k, float param);

/// Whether transparent huge pages may be given here (/sys/kernel/mm/transparent_hugepage/
/// enabled reads "always" or "madvise"; false where it reads "never" or cannot be read).
bool huge_pages_on();

/// Kilobytes of anonymous huge pages in the mappings that overlap [p, p + bytes)
/// (/proc/self/smaps: madvise splits a mapping where the advised range begins and ends), or
/// -1 where that cannot be read.
long huge_page_kb(const void* p, size_t bytes);

}  // namespace meshcolors::testing
