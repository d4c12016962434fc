// Filling one level of the atlas: every block texel is the level's mesh colors evaluated
// (Filter::linear) at the block's lattice point; a lone triangle's texels just beyond its
// diagonal are interpolated, c3 = c1 + c2 - c0, and kept in [0, 1] for 8-bit textures by
// shifting c0 (docs/atlas.md, "Interpolated texels").

#include <algorithm>

#include "block_geometry.hpp"
#include "meshcolors/core/evaluate.hpp"

namespace meshcolors::atlas::detail {

void fill_level(const MeshColors& colors, const std::vector<AtlasBlock>& blocks, uint32_t level,
                bool unit_range, AtlasLevel& out) {
    const ColorLayout& layout = colors.layout();
    const ColorBuffer& buf = colors.colors();
    const uint32_t C = colors.channels();
    const uint32_t W = out.width;
    out.texels.assign(size_t(out.width) * out.height * C, 0.0f);
    ColorWeights w;
    for (const AtlasBlock& b : blocks) {
        const uint32_t B = b.resolution >> level;
        const uint32_t ox = (b.origin_s.x >> level) + b.origin_d.x;
        const uint32_t oy = (b.origin_s.y >> level) + b.origin_d.y;
        const uint8_t t = transform_of(b);
        auto texel = [&](uint32_t i, uint32_t j) {
            const uint32_t a = (t & kTranspose) ? j : i, c = (t & kTranspose) ? i : j;
            const uint32_t x = (t & kMirrorX) ? B - a : a, y = (t & kMirrorY) ? B - c : c;
            return out.texels.data() + (size_t(oy + y) * W + ox + x) * C;
        };
        const bool tri = b.shape == FaceShape::triangle;
        for (uint32_t j = 0; j <= B; ++j) {
            for (uint32_t i = 0; i <= B; ++i) {
                if (tri && (b.half == 0 ? i + j > B : i + j <= B)) continue;
                color_weights(layout, lattice_point(b, i, j, B), Filter::linear, w);
                // Shared columns are written by both blocks, with the same value (core:
                // bit-identical on shared edges): assign, never accumulate across blocks.
                float* px = texel(i, j);
                for (uint32_t c = 0; c < C; ++c) px[c] = 0.0f;
                for (uint32_t k = 0; k < w.count; ++k) {
                    const float weight = w.weight[k];
                    for (uint32_t c = 0; c < C; ++c) px[c] += weight * buf.get(w.index[k], c);
                }
            }
        }
        if (!tri || b.partner != kInvalidIndex) continue;
        // Lone triangle: the cell (i-1, j-1) .. (i, j) straddles the diagonal (i + j = B + 1);
        // c1 = (i, j-1) and c2 = (i-1, j) lie on it, c0 = (i-1, j-1) inside, c3 = (i, j)
        // beyond. With c3 = c1 + c2 - c0 the bilinear filter is linear in the whole cell, so
        // on the diagonal it is the linear interpolation of c1 and c2.
        for (uint32_t i = 1; i <= B; ++i) {
            const uint32_t j = B + 1 - i;
            float* c3 = texel(i, j);
            float* c0 = texel(i - 1, j - 1);
            const float* c1 = texel(i, j - 1);
            const float* c2 = texel(i - 1, j);
            const bool c0_inside = i >= 2 && j >= 2;  // else c0 is on a shared block border
            for (uint32_t c = 0; c < C; ++c) {
                const float v = c1[c] + c2[c] - c0[c];
                if (!unit_range || (v >= 0.0f && v <= 1.0f)) {
                    c3[c] = v;
                    continue;
                }
                const float clamped = std::clamp(v, 0.0f, 1.0f);
                c3[c] = clamped;
                // c0 absorbs the whole excess: c0' = c1 + c2 - c3 keeps c0' + c3 = c1 + c2
                // and lies in [0, 1] whenever c1, c2 do.
                if (c0_inside) c0[c] = std::clamp(c1[c] + c2[c] - clamped, 0.0f, 1.0f);
            }
        }
    }
}

}  // namespace meshcolors::atlas::detail
