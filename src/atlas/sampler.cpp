// Software emulation of a GPU's bilinear texture lookup on one atlas level: the normalised
// coordinate t_l / size_l (as a shader passes it to texture()), texel centres at integer +
// 0.5, clamp-to-edge. Reference precision: coordinates and weights in double (a GPU
// interpolates float coordinates, about 2^-24 of the texture width, and rounds the
// weights to about 8 bits; docs/atlas.md).

#include <cmath>
#include <string>

#include "block_geometry.hpp"
#include "meshcolors/core/error.hpp"

namespace meshcolors::atlas {

void sample_atlas(const MeshColorAtlas& atlas, const FacePoint& p, uint32_t level, float* out) {
    if (level >= atlas.levels.size())
        throw Error(ErrorCode::invalid_argument, "sample_atlas: level " + std::to_string(level) +
                                                     " out of range (the atlas has " +
                                                     std::to_string(atlas.levels.size()) +
                                                     " levels)");
    const AtlasLevel& L = atlas.levels[level];
    double tx, ty;
    detail::texel_position(atlas, p, level, tx, ty);
    const double W = L.width, H = L.height;
    const double s = tx / W, t = ty / H;  // what the shader hands to texture()
    const double x = s * W - 0.5, y = t * H - 0.5;
    const double fx0 = std::floor(x), fy0 = std::floor(y);
    const double fx = x - fx0, fy = y - fy0;
    auto clamp_index = [](double v, uint32_t n) {
        return v < 0.0 ? 0u : (v > double(n - 1) ? n - 1 : uint32_t(v));
    };
    const uint32_t x0 = clamp_index(fx0, L.width), x1 = clamp_index(fx0 + 1.0, L.width);
    const uint32_t y0 = clamp_index(fy0, L.height), y1 = clamp_index(fy0 + 1.0, L.height);
    const uint32_t C = atlas.channels;
    const float* t00 = L.texels.data() + (size_t(y0) * L.width + x0) * C;
    const float* t10 = L.texels.data() + (size_t(y0) * L.width + x1) * C;
    const float* t01 = L.texels.data() + (size_t(y1) * L.width + x0) * C;
    const float* t11 = L.texels.data() + (size_t(y1) * L.width + x1) * C;
    for (uint32_t c = 0; c < C; ++c) {
        const double bottom = t00[c] + fx * (double(t10[c]) - t00[c]);
        const double top = t01[c] + fx * (double(t11[c]) - t01[c]);
        out[c] = float(bottom + fy * (top - bottom));
    }
}

std::vector<float> level_top_down(const MeshColorAtlas& atlas, uint32_t level) {
    if (level >= atlas.levels.size())
        throw Error(ErrorCode::invalid_argument, "level_top_down: level " + std::to_string(level) +
                                                     " out of range (the atlas has " +
                                                     std::to_string(atlas.levels.size()) +
                                                     " levels)");
    const AtlasLevel& L = atlas.levels[level];
    const size_t row = size_t(L.width) * atlas.channels;
    std::vector<float> out(L.texels.size());
    for (uint32_t y = 0; y < L.height; ++y)
        std::copy(L.texels.begin() + std::ptrdiff_t(size_t(L.height - 1 - y) * row),
                  L.texels.begin() + std::ptrdiff_t(size_t(L.height - y) * row),
                  out.begin() + std::ptrdiff_t(size_t(y) * row));
    return out;
}

}  // namespace meshcolors::atlas
