// The limit surfaces of bundled cages, for tests that check a property on every cage whose
// surface builds (chunked_fill_test, limit_paint_test).

#pragma once

#include <string>
#include <utility>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "meshcolors/subdiv/scheme.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {

struct SurfaceCase {
    std::string name;
    Cage cage;
    subdiv::LimitSurface surface;
};

/// The cages of `paths` with their limit surfaces: the scheme their file names give
/// (Catmull-Clark for the cow), non-manifold edges and inconsistent orientation allowed.
/// The cages whose surface the library refuses are left out.
inline std::vector<SurfaceCase> surface_cases(const std::vector<std::string>& paths) {
    std::vector<SurfaceCase> out;
    for (const std::string& path : paths) {
        subdiv::SurfaceOptions o;
        o.scheme =
            path == spot_cow() ? subdiv::Scheme::catmark : subdiv::scheme_from_file_name(path);
        o.topology.allow_non_manifold_edges = true;
        o.topology.allow_inconsistent_orientation = true;
        Cage cage = io::read_cage(path);
        try {
            subdiv::LimitSurface s = subdiv::LimitSurface::build(cage, o);
            out.push_back({shape_name(path), std::move(cage), std::move(s)});
        } catch (const Error&) {
        }
    }
    return out;
}

}  // namespace meshcolors::testing
