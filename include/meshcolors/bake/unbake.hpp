#pragma once
/// \file unbake.hpp
/// Mesh colors to a 2D texture: every face's UV polygon is rasterized into an image and
/// each covered texel takes the mesh colors at the face point that maps to it: the
/// inverse of the UV map inside the face, exact where the map is affine (a triangle, or a
/// quad whose UVs are a parallelogram: UvMap::is_affine; drawn as that one triangle, or
/// two), elsewhere through a fine tessellation of the face in UV space. Uncovered texels
/// next to covered ones are filled by gutter dilation.

#include <cstdint>
#include <vector>

#include "meshcolors/bake/bake.hpp"
#include "meshcolors/bake/uv_map.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/io/image.hpp"

namespace meshcolors::bake {

struct UnbakeOptions {
    uint32_t width = 1024;
    uint32_t height = 1024;
    /// Texels of gutter dilation around every chart (0 = none).
    uint32_t gutter = 4;
    Filter filter = Filter::linear;
    /// Tessellation of each face (or sub-face) whose UV map is not affine, in UV space:
    /// this many segments per side at least; more where the face covers many texels.
    /// (Affine faces need none: their corners' triangles are the map.)
    uint32_t min_segments = 4;
    ProgressFunction progress;  ///< optional
};

struct UnbakeResult {
    io::Image image;              ///< width x height x channels, float
    std::vector<uint8_t> covered; ///< width x height: 1 where a face covers the texel centre
    uint64_t covered_texels = 0;
};

/// Rasterizes `colors` through `uvs` (the same cage and division). Thread-safe inputs.
UnbakeResult unbake(const MeshColors& colors, const UvMap& uvs, const UnbakeOptions& options = {});

/// PSNR in dB of `a` against `b` over the texels where mask != 0 (all when mask is
/// empty), the first `channels` channels (0: min(a, b); e.g. 3 for the RGB of RGBA
/// renders), values clamped to [0, 1].
double psnr(const io::Image& a, const io::Image& b, const std::vector<uint8_t>& mask = {},
            uint32_t channels = 0);

}  // namespace meshcolors::bake
