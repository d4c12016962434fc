#pragma once
// Shared helpers of the atlas tests: the bundled cages whose strict topology builds, loaded
// once, and random mesh colors.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"

namespace meshcolors::testing {

struct AtlasCage {
    std::string name;
    std::shared_ptr<const Topology> topology;
    bool has_non_quads = false;
};

/// Every cage of all_cages() whose topology builds with the strict default options.
const std::vector<AtlasCage>& atlas_cages();
/// One cage by name ("catmark_cube", "cow"); fails the test when missing.
const AtlasCage& atlas_cage(const std::string& name);

/// A closed torus of n x m quads, "jittered" so that no packer can lean on the order of its
/// data: faces in random order, vertex numbers permuted, and each face's corner list rotated
/// by a random amount (orientation kept). Deterministic for a seed.
std::shared_ptr<const Topology> jittered_torus(uint32_t n, uint32_t m, uint32_t seed = 1);

/// Mesh colors with uniformly random colors in [lo, hi].
MeshColors random_mesh_colors(const ColorLayout& layout, uint32_t channels, ColorType type,
                              std::mt19937& rng, float lo = 0.0f, float hi = 1.0f);

/// Every block inside its page at every level, and no texel of a block's interior claimed
/// by any other block of the page (borders may be shared: strips and ribbons share them);
/// placed as fill_level places texels. Fails the test naming `name`, the level and blocks.
void expect_blocks_inside_their_pages(const atlas::MeshColorAtlas& a, const std::string& name);

}  // namespace meshcolors::testing
