// Software emulation of a GPU's bilinear texture lookup on one atlas level: the normalised
// coordinate t_l / size_l (as a shader passes it to texture()), texel centres at integer +
// 0.5, clamp-to-edge. Reference precision: coordinates and weights in double (a GPU
// interpolates float coordinates, about 2^-24 of the texture width, and rounds the
// weights to about 8 bits; docs/atlas.md). The lookup reads the point's own page (as a
// texture array's layer), never another.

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
    const float* page =
        atlas.page_texels(level, atlas.blocks[atlas.face_block[p.face] + p.sub].page);
    const float* t00 = page + (size_t(y0) * L.width + x0) * C;
    const float* t10 = page + (size_t(y0) * L.width + x1) * C;
    const float* t01 = page + (size_t(y1) * L.width + x0) * C;
    const float* t11 = page + (size_t(y1) * L.width + x1) * C;
    for (uint32_t c = 0; c < C; ++c) {
        const double bottom = t00[c] + fx * (double(t10[c]) - t00[c]);
        const double top = t01[c] + fx * (double(t11[c]) - t01[c]);
        out[c] = float(bottom + fy * (top - bottom));
    }
}

std::vector<float> rows_top_down(const float* texels, uint32_t width, uint32_t height,
                                 uint32_t channels) {
    const size_t row = size_t(width) * channels;
    std::vector<float> out(row * height);
    for (uint32_t y = 0; y < height; ++y)
        std::copy(texels + size_t(height - 1 - y) * row, texels + size_t(height - y) * row,
                  out.begin() + std::ptrdiff_t(size_t(y) * row));
    return out;
}

std::vector<float> level_top_down(const MeshColorAtlas& atlas, uint32_t level, uint32_t page) {
    if (level >= atlas.levels.size() || page >= atlas.pages)
        throw Error(ErrorCode::invalid_argument,
                    "level_top_down: level " + std::to_string(level) + " page " +
                        std::to_string(page) + " out of range (the atlas has " +
                        std::to_string(atlas.levels.size()) + " levels of " +
                        std::to_string(atlas.pages) + " pages)");
    const AtlasLevel& L = atlas.levels[level];
    if (L.texels.size() != atlas.page_values(level) * atlas.pages)
        throw Error(ErrorCode::invalid_argument,
                    "level_top_down: level " + std::to_string(level) + " has no texels");
    return rows_top_down(atlas.page_texels(level, page), L.width, L.height, atlas.channels);
}

}  // namespace meshcolors::atlas
