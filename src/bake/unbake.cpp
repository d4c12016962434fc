// unbake: mesh colors rasterized into a UV texture, every face (or sub-face) drawn as the
// triangles of a tessellation in UV space (one triangle, or two on a quad, where its UV map
// is affine: then they are the map, and the face points exact), then gutter dilation; and
// the PSNR of two images.
//
// Determinism: the image is cut into tiles, each tile lists the patches (faces or
// sub-faces) whose UV footprint touches it in increasing order, and one thread draws a
// whole tile. Where two patches cover the same texel centre (a shared chart edge, an
// overlapping atlas) the later patch wins, whatever the number of threads.

#include "meshcolors/bake/unbake.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "cage_uvs.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/memory.hpp"

namespace meshcolors::bake {

namespace {

constexpr uint32_t kMaxSegments = 256;   // tessellation of one patch, per side
constexpr uint32_t kCoarseSegments = 4;  // first pass, to measure each patch's footprint
constexpr uint32_t kTile = 32;           // texels per tile side
constexpr uint32_t kStripCells = 8;      // cells of one tessellation row per strip
constexpr int64_t kSubpixelBits = 8;
constexpr int64_t kSubpixel = int64_t(1) << kSubpixelBits;  // fixed-point steps per texel
// Vertices further out than this (in fixed point) are dropped: the edge functions below
// must not overflow int64.
constexpr int64_t kMaxCoordinate = int64_t(1) << 40;
constexpr int64_t kInvalid = std::numeric_limits<int64_t>::min();

/// One face, or one sub-face of a divided face, tessellated S x S in its (u, v) domain
/// (triangles: the triangular grid i + j <= S).
struct Patch {
    uint32_t face;
    uint32_t sub;
    uint32_t segments;
    bool triangle;              // a triangle face: a triangular grid, face points with u + v <= 1
    bool affine;                // UvMap::is_affine: one cell (segments = 1), no coarse pass
    uint64_t first_vertex = 0;  // into the vertex array
    uint64_t first_strip = 0;   // into the strip array

    uint64_t num_vertices() const {
        const uint64_t n = segments + 1;
        return triangle ? n * (n + 1) / 2 : n * n;
    }
    /// Index of grid vertex (i, j) within the patch.
    uint64_t vertex(uint32_t i, uint32_t j) const {
        const uint64_t n = segments + 1;
        if (!triangle) return uint64_t(j) * n + i;
        return uint64_t(j) * n - uint64_t(j) * (j - 1) / 2 + i;
    }
    /// Cells of tessellation row j (between grid rows j and j + 1).
    uint32_t row_cells(uint32_t j) const { return triangle ? segments - j : segments; }
    uint64_t num_strips() const {
        uint64_t n = 0;
        for (uint32_t j = 0; j < segments; ++j) n += (row_cells(j) + kStripCells - 1) / kStripCells;
        return n;
    }
};

/// Cells [first, first + kStripCells) (fewer at the row's end) of tessellation row `row`
/// of a patch: the unit the tiles list. Strips are numbered patch by patch, row by row, so
/// a tile that draws its strips in increasing order draws the triangles in the order of
/// the patches, their rows and cells.
struct Strip {
    uint32_t patch;
    uint16_t row;
    uint16_t first;
};

/// Tiles (inclusive) holding the texel centres within a strip's box; x0 > x1 when none.
struct TileBox {
    int32_t x0, y0, x1, y1;
};

struct FixedPoint {
    int64_t x, y;
};

/// Grid points (u, v) = (i/S, j/S) of a patch, in vertex order.
void grid_points(const Patch& p, uint32_t segments, std::vector<FacePoint>& out) {
    const float inv = 1.0f / float(segments);
    for (uint32_t j = 0; j <= segments; ++j) {
        const uint32_t row = p.triangle ? segments - j : segments;
        for (uint32_t i = 0; i <= row; ++i) {
            FacePoint q{p.face, p.sub, i == segments ? 1.0f : float(i) * inv,
                        j == segments ? 1.0f : float(j) * inv};
            out.push_back(q);
        }
    }
}

/// Texel-space position (x right, y down; texel (x, y) has its centre at x + 0.5, y + 0.5).
glm::dvec2 to_texels(const glm::dvec2& uv, uint32_t width, uint32_t height) {
    return {uv.x * double(width), (1.0 - uv.y) * double(height)};
}

/// std::round(x) (halves away from zero) as an integer, without the call into libm:
/// the truncation, stepped by one where the fraction it dropped is a half or more (that
/// fraction is exact below 2^41). kInvalid where the rounded value would not lie within
/// kMaxCoordinate (or x is not finite).
int64_t round_to_fixed(double x) {
    if (!(std::abs(x) < double(2 * kMaxCoordinate))) return kInvalid;
    int64_t r = int64_t(x);
    const double dropped = x - double(r);
    if (dropped >= 0.5)
        ++r;
    else if (dropped <= -0.5)
        --r;
    return r > -kMaxCoordinate && r < kMaxCoordinate ? r : kInvalid;
}

FixedPoint to_fixed(const glm::dvec2& texel) {
    const int64_t x = round_to_fixed(texel.x * double(kSubpixel));
    const int64_t y = round_to_fixed(texel.y * double(kSubpixel));
    if (x == kInvalid || y == kInvalid) return {kInvalid, kInvalid};
    return {x, y};
}

/// Edge function: twice the signed area of (a, b, p), exact.
int64_t edge(const FixedPoint& a, const FixedPoint& b, int64_t px, int64_t py) {
    return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

/// The first texel whose centre (x + 1/2) * kSubpixel is >= lo (fixed point, valid):
/// ceil((lo - kSubpixel / 2) / kSubpixel), the arithmetic shift rounding down.
int64_t first_centre(int64_t lo) { return -((kSubpixel / 2 - lo) >> kSubpixelBits); }
/// The last texel whose centre is <= hi (fixed point, valid).
int64_t last_centre(int64_t hi) { return (hi - kSubpixel / 2) >> kSubpixelBits; }

/// Top-left rule: a texel centre exactly on an edge belongs to one of its two triangles.
/// Both traverse the edge in opposite directions, and exactly one direction is accepted.
bool owns_edge(const FixedPoint& from, const FixedPoint& to) {
    const int64_t dx = to.x - from.x, dy = to.y - from.y;
    return dy < 0 || (dy == 0 && dx > 0);
}

/// n floats, with non-temporal stores where the CPU has them (x86's movnti for single
/// floats, movntps for the 16-byte aligned ones between; a plain loop elsewhere: std::copy
/// of a few floats of a count known only at run time becomes a call to memmove): the image
/// (50 MB at 2048^2 RGB) is far beyond the caches and its lines were written by the zeroing
/// already, so ordinary stores read every line back first and evict the colors and the
/// tile's buffers. The caller fences (_mm_sfence) before the image is read.
void stream_floats(const float* from, size_t n, float* to) {
#if defined(__SSE2__)
    auto one = [](const float* f, float* t) {
        int bits;
        std::memcpy(&bits, f, 4);
        _mm_stream_si32(reinterpret_cast<int*>(t), bits);
    };
    size_t k = 0;
    for (; k < n && reinterpret_cast<uintptr_t>(to + k) % 16 != 0; ++k) one(from + k, to + k);
    for (; k + 4 <= n; k += 4) _mm_stream_ps(to + k, _mm_loadu_ps(from + k));
    for (; k < n; ++k) one(from + k, to + k);
#else
    for (size_t k = 0; k < n; ++k) to[k] = from[k];
#endif
}

/// The 32 flags (0 or 1) from `set` as the bits of a word, the first flag bit 0.
uint32_t row_bits(const uint8_t* set) {
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(set));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(set + 16));
    return uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(lo, zero))) |
           (uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(hi, zero))) << 16);
#else
    uint32_t bits = 0;
    for (uint32_t b = 0; b < 32; ++b) bits |= uint32_t(set[b] != 0) << b;
    return bits;
#endif
}

/// Box of fixed-point points, grown by `q` (invalid points ignored).
struct FixedBox {
    int64_t lx = std::numeric_limits<int64_t>::max(), ly = lx;
    int64_t hx = std::numeric_limits<int64_t>::min(), hy = hx;
    void add(const FixedPoint& q) {
        if (q.x == kInvalid) return;
        lx = std::min(lx, q.x);
        hx = std::max(hx, q.x);
        ly = std::min(ly, q.y);
        hy = std::max(hy, q.y);
    }
    /// The tiles holding the texel centres within the box: every texel its triangles can
    /// cover, exactly (no tile visited for nothing).
    TileBox tiles(uint32_t width, uint32_t height) const {
        if (lx > hx) return {0, 0, -1, -1};
        const int64_t tx0 = std::max<int64_t>(0, first_centre(lx));
        const int64_t ty0 = std::max<int64_t>(0, first_centre(ly));
        const int64_t tx1 = std::min<int64_t>(int64_t(width) - 1, last_centre(hx));
        const int64_t ty1 = std::min<int64_t>(int64_t(height) - 1, last_centre(hy));
        if (tx0 > tx1 || ty0 > ty1) return {0, 0, -1, -1};
        return {int32_t(tx0 / kTile), int32_t(ty0 / kTile), int32_t(tx1 / kTile),
                int32_t(ty1 / kTile)};
    }
};

/// The face point each texel of one tile (kTile x kTile, from texel (x0, y0)) shows: the
/// last patch to cover a texel centre overwrites what earlier ones drew there.
struct TilePoints {
    int64_t x0 = 0, y0 = 0;
    FacePoint point[kTile * kTile];
    uint8_t set[kTile * kTile];  // 0 or 1
};

/// Coverage as bits, for the gutter: texel (x, y) is bit x % 32 of word y * words + x / 32,
/// one word per row of a tile (kTile = 32 texels wide), so each tile writes its own words.
/// 4.2M texels (2048^2) are 512 KB: within a core's cache, where the coverage bytes (4 MB)
/// are not.
struct CoverageBits {
    uint32_t words = 0;  // per row
    std::unique_ptr<uint32_t[]> bits;
    bool test(uint32_t x, uint32_t y) const {
        return (bits[size_t(y) * words + x / 32] >> (x % 32)) & 1u;
    }
};
static_assert(kTile == 32, "CoverageBits holds one 32-bit word per row of a tile");

/// A tile drawn before the image was ready: its rows' covered texels (as bits) and their
/// values.
struct StashedTile {
    int64_t x0, y0;
    std::array<uint32_t, kTile> rows;
    std::vector<float> values;
};

/// What one tile needs to draw.
struct Raster {
    const MeshColors& colors;
    Filter filter;
    uint32_t width, height;
    const std::vector<Patch>& patches;
    const FixedPoint* vertices;
    const Strip* strips;
    io::Image& image;
    std::vector<uint8_t>& covered;
    /// The coverage as bits where there is a gutter (else null): every tile writes its rows'
    /// words.
    CoverageBits* bits;
    /// Set once the image and the coverage above are allocated and zeroed; until then a tile
    /// keeps its texels' values in `stash` (written out after the tiles).
    const std::atomic<bool>& ready;

    /// Draws the triangle of the grid points ua, ub, uc ((i, j) / segments) at a, b, c into
    /// the texels [x0, x1) x [y0, y1) of `tile`. Coverage is exact (integer edge functions
    /// with the top-left rule); the face point is the barycentric blend of the grid points.
    void draw_triangle(const Patch& p, glm::dvec2 ua, glm::dvec2 ub, glm::dvec2 uc, FixedPoint a,
                       FixedPoint b, FixedPoint c, int64_t x0, int64_t y0, int64_t x1, int64_t y1,
                       TilePoints& tile) const {
        if (a.x == kInvalid || b.x == kInvalid || c.x == kInvalid) return;
        // Texel centres (x + 1/2, y + 1/2) inside the triangle's box and the tile.
        const int64_t bx0 = std::max(x0, first_centre(std::min({a.x, b.x, c.x})));
        const int64_t bx1 = std::min(x1 - 1, last_centre(std::max({a.x, b.x, c.x})));
        const int64_t by0 = std::max(y0, first_centre(std::min({a.y, b.y, c.y})));
        const int64_t by1 = std::min(y1 - 1, last_centre(std::max({a.y, b.y, c.y})));
        if (bx0 > bx1 || by0 > by1) return;
        int64_t area = edge(a, b, c.x, c.y);
        if (area == 0) return;
        if (area < 0) {
            std::swap(b, c);
            std::swap(ub, uc);
            area = -area;
        }
        // wa + wb + wc is the area at every point, so the blend of the grid points is
        // ua + (ub - ua) wb / area + (uc - ua) wc / area.
        const double inv = 1.0 / double(area);
        const glm::dvec2 gb = (ub - ua) * inv, gc = (uc - ua) * inv;
        // The edge functions step exactly (integers) from texel to texel: along a row and
        // from row to row. The top-left rule is a bias of -1 on the edges the triangle does
        // not own (a centre on such an edge, at 0, is then outside), so a texel is covered
        // exactly where the three biased functions are all >= 0: their OR's sign bit is 0.
        const int64_t bias_a = owns_edge(b, c) ? 0 : 1, bias_b = owns_edge(c, a) ? 0 : 1,
                      bias_c = owns_edge(a, b) ? 0 : 1;
        const int64_t step_a = (c.y - b.y) * kSubpixel, step_b = (a.y - c.y) * kSubpixel,
                      step_c = (b.y - a.y) * kSubpixel;
        const int64_t down_a = (c.x - b.x) * kSubpixel, down_b = (a.x - c.x) * kSubpixel,
                      down_c = (b.x - a.x) * kSubpixel;
        const int64_t px0 = bx0 * kSubpixel + kSubpixel / 2, py0 = by0 * kSubpixel + kSubpixel / 2;
        int64_t row_a = edge(b, c, px0, py0) - bias_a, row_b = edge(c, a, px0, py0) - bias_b,
                row_c = edge(a, b, px0, py0) - bias_c;
        for (int64_t y = by0; y <= by1; ++y, row_a += down_a, row_b += down_b, row_c += down_c) {
            int64_t ea = row_a, eb = row_b, ec = row_c;
            bool inside = false;  // the triangle is convex: one run of texels per row
            for (int64_t x = bx0; x <= bx1; ++x, ea -= step_a, eb -= step_b, ec -= step_c) {
                if ((ea | eb | ec) < 0) {
                    if (inside) break;
                    continue;
                }
                inside = true;
                const double wb = double(eb + bias_b), wc = double(ec + bias_c);
                const glm::dvec2 uv = ua + gb * wb + gc * wc;
                FacePoint q{p.face, p.sub, float(std::clamp(uv.x, 0.0, 1.0)),
                            float(std::clamp(uv.y, 0.0, 1.0))};
                if (p.triangle && q.u + q.v > 1.0f) {
                    const float s = q.u + q.v;
                    q.u /= s;
                    q.v /= s;
                }
                const size_t at = size_t(y - tile.y0) * kTile + size_t(x - tile.x0);
                tile.point[at] = q;
                tile.set[at] = 1;
            }
        }
    }

    /// Draws the two triangles of every cell of a strip (one, at a triangular grid's
    /// diagonal), in the cells' order. A cell whose corners all lie off the tile's texel
    /// centres to one side draws nothing there and is skipped on four comparisons.
    void draw_strip(const Strip& s, int64_t x0, int64_t y0, int64_t x1, int64_t y1,
                    TilePoints& tile) const {
        const Patch& p = patches[s.patch];
        const uint32_t j = s.row, row = p.row_cells(j);
        const uint32_t end = std::min(row, uint32_t(s.first) + kStripCells);
        const FixedPoint* r0 = &vertices[p.first_vertex + p.vertex(0, j)];
        const FixedPoint* r1 = &vertices[p.first_vertex + p.vertex(0, j + 1)];
        const int64_t cx0 = x0 * kSubpixel + kSubpixel / 2,
                      cx1 = (x1 - 1) * kSubpixel + kSubpixel / 2;
        const int64_t cy0 = y0 * kSubpixel + kSubpixel / 2,
                      cy1 = (y1 - 1) * kSubpixel + kSubpixel / 2;
        // The grid points' coordinates i / S and j / S, divided once per strip (they were
        // six divisions per triangle).
        const double S = double(p.segments);
        double grid_u[kStripCells + 1];
        for (uint32_t i = s.first; i <= end; ++i) grid_u[i - s.first] = i / S;
        const double v0 = j / S, v1 = (j + 1) / S;
        for (uint32_t i = s.first; i < end; ++i) {
            const double* u = &grid_u[i - s.first];
            // Invalid corners (kInvalid, the lowest int64) lower the minima, which keeps the
            // test on the safe side; their triangles are dropped in draw_triangle.
            const FixedPoint& d = p.triangle && i + 1 == row ? r1[i] : r1[i + 1];
            const int64_t lx = std::min({r0[i].x, r0[i + 1].x, r1[i].x, d.x});
            const int64_t hx = std::max({r0[i].x, r0[i + 1].x, r1[i].x, d.x});
            const int64_t ly = std::min({r0[i].y, r0[i + 1].y, r1[i].y, d.y});
            const int64_t hy = std::max({r0[i].y, r0[i + 1].y, r1[i].y, d.y});
            if (hx < cx0 || lx > cx1 || hy < cy0 || ly > cy1) continue;
            const glm::dvec2 g00(u[0], v0), g10(u[1], v0), g01(u[0], v1), g11(u[1], v1);
            if (p.triangle) {
                draw_triangle(p, g00, g10, g01, r0[i], r0[i + 1], r1[i], x0, y0, x1, y1, tile);
                if (i + 1 < row)
                    draw_triangle(p, g10, g11, g01, r0[i + 1], r1[i + 1], r1[i], x0, y0, x1, y1,
                                  tile);
            } else {
                draw_triangle(p, g00, g10, g11, r0[i], r0[i + 1], r1[i + 1], x0, y0, x1, y1, tile);
                draw_triangle(p, g00, g11, g01, r0[i], r1[i + 1], r1[i], x0, y0, x1, y1, tile);
            }
        }
    }

    /// Draws tile `tile_index` (tiles_x per row) from its strips in increasing order, then
    /// evaluates the colors at the face points its texels ended with, in one batch.
    /// Returns the texels covered.
    uint32_t draw_tile(size_t tile_index, uint32_t tiles_x, const uint32_t* tile_strips,
                       uint64_t count, TilePoints& tile, std::vector<float>& values,
                       std::vector<StashedTile>& stash) const {
        tile.x0 = int64_t(tile_index % tiles_x) * kTile;
        tile.y0 = int64_t(tile_index / tiles_x) * kTile;
        const int64_t x1 = std::min<int64_t>(width, tile.x0 + kTile);
        const int64_t y1 = std::min<int64_t>(height, tile.y0 + kTile);
        std::fill(tile.set, tile.set + kTile * kTile, uint8_t(0));
        for (uint64_t k = 0; k < count; ++k)
            draw_strip(strips[tile_strips[k]], tile.x0, tile.y0, x1, y1, tile);
        // The tile's rows as words of bits, then the covered texels' face points listed in
        // texel order, in place (the n-th covered texel is at n or later); the values into a
        // buffer of a whole tile, sized once per worker.
        std::array<uint32_t, kTile> rows;
        for (uint32_t r = 0; r < kTile; ++r) rows[r] = row_bits(&tile.set[r * kTile]);
        FacePoint* listed = tile.point;
        uint32_t n = 0;
        for (uint32_t r = 0; r < kTile; ++r)
            for (uint32_t m = rows[r]; m != 0; m &= m - 1)
                listed[n++] = tile.point[r * kTile + uint32_t(__builtin_ctz(m))];
        if (bits)  // (an empty tile writes its words too)
            for (int64_t y = tile.y0; y < y1; ++y)
                bits->bits[size_t(y) * bits->words + size_t(tile.x0 / kTile)] = rows[y - tile.y0];
        if (n == 0) return 0;
        const uint32_t channels = colors.channels();
        values.resize(size_t(kTile) * kTile * channels);
        evaluate(colors, Span<const FacePoint>(listed, n), filter, values.data());
        if (ready.load(std::memory_order_acquire)) {
            write(tile.x0, tile.y0, rows.data(), values.data());
        } else {
            stash.push_back({tile.x0, tile.y0, rows,
                             std::vector<float>(values.data(), values.data() + n * channels)});
        }
        return n;
    }

    /// A tile's values (its covered texels' in texel order) into the image, and its covered
    /// texels (`rows`: a word of bits per row of the tile) into the coverage. Where a row's
    /// covered texels are one run (nearly always: the triangles are convex, and a chart's
    /// insides are covered without gaps) its values are one stretch of the image, streamed
    /// 16 bytes at a time.
    void write(int64_t x0, int64_t y0, const uint32_t* rows, const float* values) const {
        const uint32_t channels = colors.channels();
        const uint32_t tile_rows = uint32_t(std::min<int64_t>(kTile, int64_t(height) - y0));
        for (uint32_t r = 0; r < tile_rows; ++r) {
            const uint32_t m = rows[r];
            if (m == 0) continue;
            const size_t y = size_t(y0) + r;
            const uint32_t first = uint32_t(__builtin_ctz(m));
            const uint32_t run = m >> first;
            const uint32_t count = uint32_t(__builtin_popcount(m));
            if ((run & (run + 1)) == 0) {  // bits first .. first + count - 1
                const size_t x = size_t(x0) + first;
                stream_floats(values, size_t(count) * channels,
                              &image.at(uint32_t(x), uint32_t(y), 0));
                std::memset(&covered[y * width + x], 1, count);
            } else {
                const float* from = values;
                for (uint32_t b = m; b != 0; b &= b - 1, from += channels) {
                    const size_t x = size_t(x0) + uint32_t(__builtin_ctz(b));
                    stream_floats(from, channels, &image.at(uint32_t(x), uint32_t(y), 0));
                    covered[y * width + x] = 1;
                }
            }
            values += size_t(count) * channels;
        }
#if defined(__SSE2__)
        _mm_sfence();  // the streamed stores are seen by whoever reads the image next
#endif
    }
};

/// Per-worker buffers of the patch passes: grid points and their UV samples.
struct SampleScratch {
    std::vector<FacePoint> points;
    std::vector<UvSample> samples;
};

/// Calls body(patch index, samples of its grid at `segments(patch)` segments) for every
/// patch (but those of 0 segments), on TBB: the patches are sampled a range at a time, one
/// UvMap::sample per range.
template <typename Segments, typename Body>
void for_each_patch_grid(const std::vector<Patch>& patches, const UvMap& uvs,
                         const Segments& segments, const Body& body) {
    tbb::enumerable_thread_specific<SampleScratch> scratch;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, patches.size(), 16),
                      [&](const tbb::blocked_range<size_t>& r) {
                          SampleScratch& own = scratch.local();
                          own.points.clear();
                          for (size_t i = r.begin(); i != r.end(); ++i)
                              if (segments(patches[i]) != 0)
                                  grid_points(patches[i], segments(patches[i]), own.points);
                          own.samples.resize(own.points.size());
                          uvs.sample(own.points, own.samples.data());
                          const UvSample* at = own.samples.data();
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                              const Patch& p = patches[i];
                              if (segments(p) == 0) continue;
                              body(i, at);
                              const uint64_t n = uint64_t(segments(p)) + 1;
                              at += p.triangle ? n * (n + 1) / 2 : n * n;
                          }
                      });
}

/// A texel the gutter fills.
struct GutterTexel {
    uint32_t x, y;
};
/// How many texels ahead dilate fetches the neighbours of the texel it fills.
constexpr size_t kGutterPrefetch = 16;

/// One pass of gutter dilation: every empty texel with a non-empty 8-neighbour takes the
/// mean of those neighbours, added in a fixed order. `filled`: the covered texels and those
/// of the passes before, as bits; `fresh` (as many words): scratch for this pass's. The
/// texels to fill are found by word (32 texels at a time: the filled bits dilated by one
/// texel, less the filled ones), then filled in parallel, their values written into the
/// image directly: a texel of this pass is empty until the pass ends, so no texel of the
/// pass reads it. `filled` takes them afterwards, so the pass reads only the previous
/// state whatever the thread count.
void dilate(io::Image& image, CoverageBits& filled, uint32_t* fresh) {
    const uint32_t W = image.width, H = image.height, C = image.channels, words = filled.words;
    // The bits at and beyond W in a row's last word: never set.
    const uint32_t last_word_bits = W % 32 == 0 ? ~0u : (1u << (W % 32)) - 1u;
    float* const pixels = image.pixels.data();
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, H, 16), [&](const tbb::blocked_range<uint32_t>& r) {
            std::vector<GutterTexel> todo;
            const std::vector<uint32_t> none(words, 0u);  // the rows beyond the image
            for (uint32_t y = r.begin(); y != r.end(); ++y) {
                const uint32_t* here = &filled.bits[size_t(y) * words];
                const uint32_t* above = y > 0 ? here - words : none.data();
                const uint32_t* below = y + 1 < H ? here + words : none.data();
                uint32_t* out = &fresh[size_t(y) * words];
                // The texels with a filled texel in the rows y - 1 .. y + 1 at x - 1, x or
                // x + 1: the three rows' bits ORed, spread by one texel to either side (from
                // the words before and after), less the filled ones.
                uint32_t before = 0, word = above[0] | here[0] | below[0];
                for (uint32_t w = 0; w < words; ++w) {
                    const uint32_t after =
                        w + 1 < words ? above[w + 1] | here[w + 1] | below[w + 1] : 0u;
                    const uint32_t near =
                        word | (word << 1) | (before >> 31) | (word >> 1) | (after << 31);
                    uint32_t bits = near & ~here[w];
                    if (w + 1 == words) bits &= last_word_bits;
                    out[w] = bits;
                    for (; bits != 0; bits &= bits - 1)
                        todo.push_back({w * 32 + uint32_t(__builtin_ctz(bits)), y});
                    before = word;
                    word = after;
                }
            }
            // The texels filled in order, the neighbours of the one kGutterPrefetch ahead
            // fetched meanwhile: the image is far beyond the caches (its covered texels were
            // streamed past them), and one texel's neighbours at a time left the misses one
            // after another.
            auto fetch = [&](const GutterTexel& t) {
                const uint32_t xa = t.x > 0 ? t.x - 1 : 0, xb = std::min(t.x + 1, W - 1);
                for (uint32_t ny = t.y > 0 ? t.y - 1 : 0; ny <= std::min(t.y + 1, H - 1); ++ny) {
                    __builtin_prefetch(pixels + (size_t(ny) * W + xa) * C);
                    __builtin_prefetch(pixels + (size_t(ny) * W + xb + 1) * C - 1);
                }
            };
            for (size_t k = 0; k < std::min(todo.size(), kGutterPrefetch); ++k) fetch(todo[k]);
            float sum[kMaxChannels];
            for (size_t k = 0; k < todo.size(); ++k) {
                if (k + kGutterPrefetch < todo.size()) fetch(todo[k + kGutterPrefetch]);
                const uint32_t x = todo[k].x, y = todo[k].y;
                std::fill(sum, sum + C, 0.0f);
                uint32_t n = 0;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int64_t nx = int64_t(x) + dx, ny = int64_t(y) + dy;
                        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= W || ny >= H)
                            continue;
                        if (!filled.test(uint32_t(nx), uint32_t(ny))) continue;
                        const float* from = pixels + (size_t(ny) * W + size_t(nx)) * C;
                        for (uint32_t c = 0; c < C; ++c) sum[c] += from[c];
                        ++n;
                    }
                }
                float* to = pixels + (size_t(y) * W + x) * C;
                for (uint32_t c = 0; c < C; ++c) to[c] = sum[c] / float(n);
            }
        });
    const size_t total = size_t(H) * words;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, total, 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) filled.bits[i] |= fresh[i];
                      });
}

/// Waits for a task group on every way out of a scope: an exception thrown before the
/// group is waited for must not leave its task running on the stack's objects (its own
/// exception, if any, has been or will be thrown by the explicit wait()).
struct WaitOnExit {
    tbb::task_group& group;
    ~WaitOnExit() {
        try {
            group.wait();
        } catch (...) {
        }
    }
};

}  // namespace

UnbakeResult unbake(const MeshColors& colors, const UvMap& uvs, const UnbakeOptions& options) {
    const ColorLayout& layout = colors.layout();
    detail::check_same_cage(layout, uvs);
    const uint32_t W = options.width, H = options.height;
    if (W == 0 || H == 0 || W > 65536 || H > 65536)
        throw Error(ErrorCode::invalid_argument, "image size " + std::to_string(W) + "x" +
                                                     std::to_string(H) +
                                                     " is outside 1x1 .. 65536x65536");
    const uint32_t min_segments = std::clamp<uint32_t>(options.min_segments, 1, kMaxSegments);
    const Topology& t = layout.topology();

    // The image and the coverage, zeroed (first touch of 4 * channels + 1 bytes per texel:
    // the page faults are most of it) in a task of their own while the patches' grids and
    // the tile lists are made and the tiles are drawn (below).
    UnbakeResult result;
    result.image.width = W;
    result.image.height = H;
    result.image.channels = colors.channels();
    tbb::task_group allocation;
    std::atomic<bool> claimed{false}, ready{false};
    // Whoever claims the zeroing first does it: the task, or the calling thread before the
    // tiles when no other thread has taken the task by then.
    auto allocate = [&] {
        if (claimed.exchange(true)) return;
        assign_in_huge_pages(result.image.pixels, size_t(W) * H * colors.channels());
        assign_in_huge_pages(result.covered, size_t(W) * H);
        ready.store(true, std::memory_order_release);
    };
    allocation.run(allocate);
    const WaitOnExit wait_on_exit{allocation};

    // Patches, and their tessellation from the footprint of a coarse one.
    std::vector<Patch> patches;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const bool triangle = layout.face_shape(f) == FaceShape::triangle;
        for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
            // An affine patch is its corners' triangle (two on a quad) exactly.
            const bool affine = uvs.is_affine(f, s);
            patches.push_back({f, s, affine ? 1u : kCoarseSegments, triangle, affine});
        }
    }
    for_each_patch_grid(
        patches, uvs, [](const Patch& p) { return p.affine ? 0u : kCoarseSegments; },
        [&](size_t i, const UvSample* samples) {
            const uint64_t n = patches[i].num_vertices();
            glm::dvec2 lo(INFINITY), hi(-INFINITY);
            for (uint64_t v = 0; v < n; ++v) {
                const glm::dvec2 texel = to_texels(samples[v].uv, W, H);
                lo = glm::min(lo, texel);
                hi = glm::max(hi, texel);
            }
            const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
            const double wanted = std::isfinite(extent) ? std::ceil(extent / 2.0) : 0.0;
            patches[i].segments =
                uint32_t(std::clamp(wanted, double(min_segments), double(kMaxSegments)));
        });
    uint64_t num_vertices = 0, num_strips = 0;
    for (Patch& p : patches) {
        p.first_vertex = num_vertices;
        num_vertices += p.num_vertices();
        p.first_strip = num_strips;
        num_strips += p.num_strips();
    }
    if (num_strips > std::numeric_limits<uint32_t>::max())
        throw Error(ErrorCode::invalid_argument,
                    "unbake: " + std::to_string(num_strips) +
                        " tessellation strips exceed 2^32 (the image is too large for the cage)");

    // Every grid vertex in fixed-point texel coordinates, the strips, and their tile boxes:
    // left uninitialised (every entry is written below, and first touched there, on TBB,
    // rather than zeroed on this thread first: 16 + 24 bytes per vertex and strip).
    const std::unique_ptr<FixedPoint[]> vertices(new FixedPoint[num_vertices]);
    const std::unique_ptr<Strip[]> strips(new Strip[num_strips]);
    std::unique_ptr<TileBox[]> boxes(new TileBox[num_strips]);
    for_each_patch_grid(
        patches, uvs, [](const Patch& p) { return p.segments; },
        [&](size_t i, const UvSample* samples) {
            const Patch& p = patches[i];
            FixedPoint* v = &vertices[p.first_vertex];
            for (uint64_t k = 0; k < p.num_vertices(); ++k)
                v[k] = to_fixed(to_texels(samples[k].uv, W, H));
            uint64_t s = p.first_strip;
            for (uint32_t j = 0; j < p.segments; ++j) {
                const FixedPoint* r0 = v + p.vertex(0, j);
                const FixedPoint* r1 = v + p.vertex(0, j + 1);
                const uint32_t row = p.row_cells(j);
                const uint32_t next_row_vertices = p.triangle ? row : row + 1;
                for (uint32_t first = 0; first < row; first += kStripCells, ++s) {
                    const uint32_t end = std::min(row, first + kStripCells);
                    FixedBox box;
                    for (uint32_t k = first; k <= end; ++k) box.add(r0[k]);
                    for (uint32_t k = first; k <= end && k < next_row_vertices; ++k) box.add(r1[k]);
                    strips[s] = {uint32_t(i), uint16_t(j), uint16_t(first)};
                    boxes[s] = box.tiles(W, H);
                }
            }
        });

    // Tile lists (strips in increasing order).
    const uint32_t tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
    const size_t num_tiles = size_t(tiles_x) * tiles_y;
    std::vector<uint64_t> tile_first(num_tiles + 1, 0);
    for (uint64_t i = 0; i < num_strips; ++i) {
        const TileBox& b = boxes[i];
        for (int64_t ty = b.y0; ty <= b.y1; ++ty)
            for (int64_t tx = b.x0; tx <= b.x1; ++tx)
                ++tile_first[size_t(ty) * tiles_x + size_t(tx) + 1];
    }
    for (size_t i = 0; i < num_tiles; ++i) tile_first[i + 1] += tile_first[i];
    std::vector<uint32_t> tile_strips(tile_first.back());
    {
        std::vector<uint64_t> fill(tile_first.begin(), tile_first.end() - 1);
        for (uint64_t i = 0; i < num_strips; ++i)
            for (int64_t ty = boxes[i].y0; ty <= boxes[i].y1; ++ty)
                for (int64_t tx = boxes[i].x0; tx <= boxes[i].x1; ++tx)
                    tile_strips[fill[size_t(ty) * tiles_x + size_t(tx)]++] = uint32_t(i);
    }
    boxes.reset();

    // With one thread, or when no other thread has started the zeroing yet (all busy, or
    // descheduled), it runs here first: a tile drawn before it would be stashed and copied
    // for nothing, or with every thread drawing tiles, the zeroing would wait for the last
    // of them. Otherwise the tiles start at once beside it: those drawn before the image is
    // ready keep their values, written out after the last tile.
    const size_t threads = std::min<size_t>(
        size_t(tbb::this_task_arena::max_concurrency()),
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    if (threads == 1 || !claimed.load()) {
        allocate();
        allocation.wait();
    }
    // The coverage as bits for the gutter, left uninitialised: every tile writes its words.
    CoverageBits bits;
    if (options.gutter > 0) {
        bits.words = tiles_x;
        bits.bits.reset(new uint32_t[size_t(H) * tiles_x]);
    }
    const Raster raster{colors,
                        options.filter,
                        W,
                        H,
                        patches,
                        vertices.get(),
                        strips.get(),
                        result.image,
                        result.covered,
                        options.gutter > 0 ? &bits : nullptr,
                        ready};

    struct Scratch {  // per worker
        TilePoints tile;
        std::vector<float> values;
        std::vector<StashedTile> stash;
    };
    tbb::enumerable_thread_specific<Scratch> scratch;
    std::vector<uint32_t> tile_covered(num_tiles, 0);
    const uint64_t total = num_tiles + options.gutter;
    constexpr size_t kTilesPerBatch = 256;
    for (size_t begin = 0; begin < num_tiles; begin += kTilesPerBatch) {
        const size_t end = std::min(num_tiles, begin + kTilesPerBatch);
        tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 1),
                          [&](const tbb::blocked_range<size_t>& r) {
                              Scratch& own = scratch.local();
                              for (size_t tile = r.begin(); tile != r.end(); ++tile)
                                  tile_covered[tile] = raster.draw_tile(
                                      tile, tiles_x, &tile_strips[tile_first[tile]],
                                      tile_first[tile + 1] - tile_first[tile], own.tile, own.values,
                                      own.stash);
                          });
        if (options.progress && !options.progress(end, total))
            throw Error(ErrorCode::cancelled, "unbake cancelled");
    }
    for (uint32_t c : tile_covered) result.covered_texels += c;
    allocation.wait();
    std::vector<const StashedTile*> stashed;
    for (const Scratch& own : scratch)
        for (const StashedTile& stashed_tile : own.stash) stashed.push_back(&stashed_tile);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, stashed.size(), 4), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                raster.write(stashed[i]->x0, stashed[i]->y0, stashed[i]->rows.data(),
                             stashed[i]->values.data());
        });

    const std::unique_ptr<uint32_t[]> fresh(options.gutter > 0 ? new uint32_t[size_t(H) * tiles_x]
                                                               : nullptr);
    for (uint32_t pass = 0; pass < options.gutter; ++pass) {
        dilate(result.image, bits, fresh.get());
        if (options.progress && !options.progress(num_tiles + pass + 1, total))
            throw Error(ErrorCode::cancelled, "unbake cancelled");
    }
    return result;
}

double psnr(const io::Image& a, const io::Image& b, const std::vector<uint8_t>& mask,
            uint32_t first_channels) {
    if (a.width != b.width || a.height != b.height)
        throw Error(ErrorCode::invalid_argument,
                    "psnr: images of different sizes (" + std::to_string(a.width) + "x" +
                        std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                        std::to_string(b.height) + ")");
    const size_t texels = size_t(a.width) * a.height;
    if (!mask.empty() && mask.size() != texels)
        throw Error(ErrorCode::invalid_argument, "psnr: the mask has " +
                                                     std::to_string(mask.size()) + " entries for " +
                                                     std::to_string(texels) + " texels");
    const uint32_t common = std::min(a.channels, b.channels);
    if (first_channels > common)
        throw Error(ErrorCode::invalid_argument,
                    "psnr: " + std::to_string(first_channels) + " channels asked, the images have " +
                        std::to_string(a.channels) + " and " + std::to_string(b.channels));
    const uint32_t channels = first_channels == 0 ? common : first_channels;
    if (channels == 0) throw Error(ErrorCode::invalid_argument, "psnr: an image has no channels");
    double sum = 0.0;
    uint64_t count = 0;
    for (size_t i = 0; i < texels; ++i) {
        if (!mask.empty() && !mask[i]) continue;
        for (uint32_t c = 0; c < channels; ++c) {
            const double x = std::clamp(double(a.pixels[i * a.channels + c]), 0.0, 1.0);
            const double y = std::clamp(double(b.pixels[i * b.channels + c]), 0.0, 1.0);
            sum += (x - y) * (x - y);
        }
        ++count;
    }
    if (count == 0) throw Error(ErrorCode::invalid_argument, "psnr: no texels to compare");
    const double mse = sum / double(count * channels);
    if (mse == 0.0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(1.0 / mse);
}

}  // namespace meshcolors::bake
