#pragma once
// Shared helpers of the rt tests: loading bundled cages with their limit surfaces, and
// mesh color / texture displacement maps on them.

#include <memory>
#include <string>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/rt/displacement.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::testing {

struct LoadedSurface {
    std::string name;
    Cage cage;
    std::unique_ptr<subdiv::LimitSurface> surface;
};

/// Reads a cage and builds its surface under the scheme its name implies (the spot cow:
/// Loop). Returns null when the strict topology or OpenSubdiv refuses it.
std::unique_ptr<LoadedSurface> load_surface(const std::string& path);

/// Whether the cage is closed: no boundary edges and no holes.
bool is_closed(const LoadedSurface& s);

/// 1-channel f32 mesh colors at resolution R filled with the core's "noise" on the limit
/// surface.
std::shared_ptr<const MeshColors> noise_colors(const LoadedSurface& s, uint32_t resolution);

/// A 1-channel size x size texture of smooth value noise over the UV square (the core's
/// "noise" fill at (u, v, 0)). Sampled through the cage's UVs it is continuous inside each
/// UV chart and jumps across UV seams, where the two sides read different texels.
std::shared_ptr<const rt::Texture> noise_texture(const LoadedSurface& s, uint32_t size);

/// A closed Catmull-Clark torus of n x m quads (ring radius 1, tube radius 0.35) whose UVs
/// cover the square once: vertex (i, j) at uv (i / n, j / m), so that its two seams lie on
/// the texture's border (u = 0 meets u = 1, v = 0 meets v = 1).
std::unique_ptr<LoadedSurface> seamed_torus(uint32_t n, uint32_t m);

/// A 1-channel size x size texture of a function periodic over the UV square (the same
/// values at u = 0 and u = 1, at v = 0 and v = 1): a sum of sines of whole periods.
std::shared_ptr<const rt::Texture> periodic_texture(uint32_t size, WrapMode wrap);

/// Bounding-box diagonal of the cage.
double diagonal(const Cage& cage);

/// +1 when the cage's faces wind counter-clockwise seen from outside (signed volume > 0),
/// -1 otherwise: multiply a displacement scale by it to displace outwards.
double outward_sign(const Cage& cage);

}  // namespace meshcolors::testing
