// Filling one level of the atlas: every block texel is the level's mesh colors evaluated
// (Filter::linear) at the block's lattice point; a lone triangle's texels just beyond its
// diagonal are interpolated, c3 = c1 + c2 - c0, and kept in [0, 1] for 8-bit textures by
// shifting c0 (docs/atlas.md, "Interpolated texels").
//
// One page at a time, or a band of its rows: only the blocks on that page that reach those
// rows write its texels (a block that crosses the band's edge is computed whole, and only
// its rows in the band are copied).
//
// Parallel and deterministic: blocks are taken in chunks; within a chunk every block is
// computed on TBB into its own (B+1)^2 texels, then the chunk is copied into the level in
// block order. Each texel's value depends only on its block, and where blocks share texels
// (shared edge columns, which both write with the same value) the later block's copy wins,
// exactly as a serial loop over the blocks would: the level is bit-identical for any
// thread count.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "block_geometry.hpp"
#include "meshcolors/core/evaluate.hpp"

namespace meshcolors::atlas::detail {

namespace {

/// Texels of one chunk's blocks at most (floats: texels x channels); bounds the scratch
/// memory independently of the atlas size.
constexpr size_t kChunkValues = size_t(1) << 22;

/// Whether block b (of resolution B at this level) writes its canonical texel (i, j): its
/// lattice (a triangle's half of it) and, for a lone triangle, the interpolated texels
/// just beyond its diagonal.
bool writes_texel(const AtlasBlock& b, uint32_t B, uint32_t i, uint32_t j) {
    if (b.shape != FaceShape::triangle) return true;
    if (b.half == 0 ? i + j <= B : i + j > B) return true;
    return b.partner == kInvalidIndex && i + j == B + 1;
}

/// Block b's texels at `level` into `local` ((B+1)^2 x C floats, canonical (i, j) at
/// (j (B+1) + i) C); only those writes_texel names are set.
void fill_block(const MeshColors& colors, const AtlasBlock& b, uint32_t level, bool unit_range,
                float* local) {
    const ColorLayout& layout = colors.layout();
    const ColorBuffer& buf = colors.colors();
    const uint32_t C = colors.channels();
    const uint32_t B = b.resolution >> level;
    const size_t side = size_t(B) + 1;
    auto texel = [&](uint32_t i, uint32_t j) { return local + (size_t(j) * side + i) * C; };
    const bool tri = b.shape == FaceShape::triangle;
    ColorWeights w;
    for (uint32_t j = 0; j <= B; ++j) {
        for (uint32_t i = 0; i <= B; ++i) {
            if (tri && (b.half == 0 ? i + j > B : i + j <= B)) continue;
            color_weights(layout, lattice_point(b, i, j, B), Filter::linear, w);
            float* px = texel(i, j);
            for (uint32_t c = 0; c < C; ++c) px[c] = 0.0f;
            for (uint32_t k = 0; k < w.count; ++k) {
                const float weight = w.weight[k];
                for (uint32_t c = 0; c < C; ++c) px[c] += weight * buf.get(w.index[k], c);
            }
        }
    }
    if (!tri || b.partner != kInvalidIndex) return;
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

}  // namespace

void fill_level(const MeshColors& colors, const std::vector<AtlasBlock>& blocks, uint32_t level,
                uint32_t page, bool unit_range, uint32_t width, uint32_t first_row, uint32_t rows,
                std::vector<float>& texels) {
    const uint32_t C = colors.channels();
    const uint32_t W = width;
    const uint64_t end_row = uint64_t(first_row) + rows;
    texels.assign(size_t(width) * rows * C, 0.0f);
    std::vector<uint32_t> on_page;  // the band's blocks, in block order
    for (uint32_t n = 0; n < blocks.size(); ++n) {
        const AtlasBlock& b = blocks[n];
        if (b.page != page) continue;
        const uint64_t oy = (b.origin_s.y >> level) + b.origin_d.y;
        if (oy < end_row && oy + (b.resolution >> level) >= first_row) on_page.push_back(n);
    }
    std::vector<size_t> offset;  // first texel of each block of the chunk in the scratch
    std::vector<float> values;
    for (size_t first = 0; first < on_page.size();) {
        // The chunk: the page's blocks [first, last), at least one, at most kChunkValues floats.
        offset.assign(1, 0);
        size_t last = first;
        while (last < on_page.size()) {
            const size_t side = size_t(blocks[on_page[last]].resolution >> level) + 1;
            if (last > first && (offset.back() + side * side) * C > kChunkValues) break;
            offset.push_back(offset.back() + side * side);
            ++last;
        }
        values.resize(offset.back() * C);
        tbb::parallel_for(
            tbb::blocked_range<size_t>(first, last, 16), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t n = r.begin(); n != r.end(); ++n) {
                    const size_t at = offset[n - first];
                    fill_block(colors, blocks[on_page[n]], level, unit_range,
                               values.data() + at * C);
                }
            });
        for (size_t n = first; n < last; ++n) {
            const AtlasBlock& b = blocks[on_page[n]];
            const uint32_t B = b.resolution >> level;
            const uint32_t ox = (b.origin_s.x >> level) + b.origin_d.x;
            const uint32_t oy = (b.origin_s.y >> level) + b.origin_d.y;
            const uint8_t t = transform_of(b);
            const size_t at = offset[n - first];
            for (uint32_t j = 0; j <= B; ++j) {
                for (uint32_t i = 0; i <= B; ++i) {
                    if (!writes_texel(b, B, i, j)) continue;
                    const uint32_t a = (t & kTranspose) ? j : i, c = (t & kTranspose) ? i : j;
                    const uint32_t x = (t & kMirrorX) ? B - a : a, y = (t & kMirrorY) ? B - c : c;
                    if (oy + y < first_row || oy + y >= end_row) continue;
                    const float* from = values.data() + (at + size_t(j) * (B + 1) + i) * C;
                    float* to = texels.data() + (size_t(oy + y - first_row) * W + ox + x) * C;
                    for (uint32_t k = 0; k < C; ++k) to[k] = from[k];
                }
            }
        }
        first = last;
    }
}

}  // namespace meshcolors::atlas::detail
