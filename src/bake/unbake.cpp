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
#include <atomic>
#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "cage_uvs.hpp"
#include "meshcolors/core/error.hpp"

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

/// The `channels` floats of one texel (a plain loop: std::copy of a few floats of a count
/// known only at run time becomes a call to memmove per texel).
void copy_channels(const float* from, uint32_t channels, float* to) {
    for (uint32_t c = 0; c < channels; ++c) to[c] = from[c];
}

/// copy_channels with non-temporal stores where the CPU has them (x86's movnti): the image
/// (50 MB at 2048^2 RGB) is far beyond the caches and its lines were written by the zeroing
/// already, so ordinary stores read every line back first and evict the colors and the
/// tile's buffers. The caller fences (_mm_sfence) before the image is read.
void stream_channels(const float* from, uint32_t channels, float* to) {
#if defined(__SSE2__)
    for (uint32_t c = 0; c < channels; ++c) {
        int bits;
        std::memcpy(&bits, &from[c], 4);
        _mm_stream_si32(reinterpret_cast<int*>(to + c), bits);
    }
#else
    copy_channels(from, channels, to);
#endif
}

/// True when none of the 8 state bytes (or flags) from `p` is 0 (empty).
bool all_filled(const uint8_t* p) {
    uint64_t word;
    std::memcpy(&word, p, 8);
    return ((word - 0x0101010101010101ull) & ~word & 0x8080808080808080ull) == 0;
}
/// True when the 8 state bytes (or flags) from `p` are all empty.
bool all_empty(const uint8_t* p) {
    uint64_t word;
    std::memcpy(&word, p, 8);
    return word == 0;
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

/// A tile drawn before the image was ready: its covered texels and their values.
struct StashedTile {
    int64_t x0, y0;
    std::vector<uint32_t> texels;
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
                       uint64_t count, TilePoints& tile, std::vector<uint32_t>& texels,
                       std::vector<float>& values, std::vector<StashedTile>& stash) const {
        tile.x0 = int64_t(tile_index % tiles_x) * kTile;
        tile.y0 = int64_t(tile_index / tiles_x) * kTile;
        const int64_t x1 = std::min<int64_t>(width, tile.x0 + kTile);
        const int64_t y1 = std::min<int64_t>(height, tile.y0 + kTile);
        std::fill(tile.set, tile.set + kTile * kTile, uint8_t(0));
        for (uint64_t k = 0; k < count; ++k)
            draw_strip(strips[tile_strips[k]], tile.x0, tile.y0, x1, y1, tile);
        // The covered texels' face points and positions, listed in texel order: the points
        // in place (the k-th covered texel is at k or later), positions and values in
        // buffers of a whole tile, sized once per worker (no growth or zero-filling per tile).
        const uint32_t channels = colors.channels();
        texels.resize(kTile * kTile);
        values.resize(size_t(kTile) * kTile * channels);
        FacePoint* listed = tile.point;  // compacted in place: the n-th covered texel is at >= n
        uint32_t* position = texels.data();
        uint32_t n = 0;
        for (uint32_t at = 0; at < kTile * kTile; ++at) {
            if (at % 8 == 0 && all_empty(&tile.set[at])) {  // 8 texels no patch covers
                at += 7;
                continue;
            }
            if (!tile.set[at]) continue;
            listed[n] = tile.point[at];
            position[n] = at;
            ++n;
        }
        if (n == 0) return 0;
        evaluate(colors, Span<const FacePoint>(listed, n), filter, values.data());
        if (ready.load(std::memory_order_acquire)) {
            write(tile.x0, tile.y0, position, values.data(), n);
        } else {
            stash.push_back({tile.x0, tile.y0, std::vector<uint32_t>(position, position + n),
                             std::vector<float>(values.data(), values.data() + n * channels)});
        }
        return n;
    }

    /// The values of n covered texels of a tile (numbered within the tile) into the image,
    /// and the texels into the coverage.
    void write(int64_t x0, int64_t y0, const uint32_t* texels, const float* values,
               size_t n) const {
        const uint32_t channels = colors.channels();
        for (size_t k = 0; k < n; ++k) {
            const uint32_t x = uint32_t(x0) + texels[k] % kTile;
            const uint32_t y = uint32_t(y0) + texels[k] / kTile;
            stream_channels(&values[k * channels], channels, &image.at(x, y, 0));
            covered[size_t(y) * width + x] = 1;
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

/// The new texels of one row in a pass of dilate (kept from pass to pass: cleared, not
/// freed).
struct DilatedRow {
    std::vector<uint32_t> x;
    std::vector<float> value;  // x.size() x channels
};

/// One pass of gutter dilation: every empty texel with a non-empty 8-neighbour takes the
/// mean of those neighbours. `state`: 0 empty, else filled (unbake's coverage, which the
/// gutter marks 2 until its last pass). Rows are read in parallel (each
/// row's new texels kept apart: x and values, no allocation per texel) and written
/// afterwards, so the pass reads only the previous state whatever the thread count.
///
/// The first pass (`previous` empty) reads every row. Runs of 8 texels that are all filled,
/// or empty with no filled texel around them (most of the image: the charts' insides and the
/// empty space between them), are skipped a word at a time: the pass costs what the charts'
/// borders hold. A later pass reads only the neighbours of the previous pass's new texels
/// (`previous`, one list per row): an empty texel with a filled neighbour would have been
/// filled by the previous pass unless that neighbour is new. `rows`: this pass's new texels
/// on return (any contents before; scratch kept from pass to pass); `filled` (one list per
/// row) gets them appended.
void dilate(io::Image& image, std::vector<uint8_t>& state, std::vector<DilatedRow>& rows,
            const std::vector<DilatedRow>& previous, std::vector<std::vector<uint32_t>>& filled) {
    const uint32_t W = image.width, H = image.height, C = image.channels;
    rows.resize(H);
    const bool every_row = previous.empty();
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, H, 16), [&](const tbb::blocked_range<uint32_t>& r) {
            float sum[kMaxChannels];
            std::vector<uint32_t> candidates;
            for (uint32_t y = r.begin(); y != r.end(); ++y) {
                DilatedRow& out = rows[y];
                out.x.clear();
                out.value.clear();
                candidates.clear();
                const uint8_t* here = &state[size_t(y) * W];
                const uint8_t* above = y > 0 ? here - W : nullptr;
                const uint8_t* below = y + 1 < H ? here + W : nullptr;
                auto filled_at = [&](uint32_t x) {
                    return here[x] || (above && above[x]) || (below && below[x]);
                };
                // Texel (x, y), empty, with a filled neighbour: the mean of its filled
                // neighbours, in a fixed order.
                auto fill = [&](uint32_t x) {
                    std::fill(sum, sum + C, 0.0f);
                    uint32_t n = 0;
                    for (int dy = -1; dy <= 1; ++dy) {
                        for (int dx = -1; dx <= 1; ++dx) {
                            const int64_t nx = int64_t(x) + dx, ny = int64_t(y) + dy;
                            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= W || ny >= H)
                                continue;
                            if (!state[size_t(ny) * W + size_t(nx)]) continue;
                            for (uint32_t c = 0; c < C; ++c)
                                sum[c] += image.at(uint32_t(nx), uint32_t(ny), c);
                            ++n;
                        }
                    }
                    for (uint32_t c = 0; c < C; ++c) sum[c] /= float(n);
                    out.x.push_back(x);
                    out.value.insert(out.value.end(), sum, sum + C);
                };
                if (!every_row) {
                    // The texels next to the previous pass's new ones, in increasing x: the
                    // three rows' lists (each increasing) merged, each x giving x - 1, x and
                    // x + 1, those not given already (they increase) visited once.
                    static const std::vector<uint32_t> none;
                    const std::vector<uint32_t>& a = y > 0 ? previous[y - 1].x : none;
                    const std::vector<uint32_t>& b = previous[y].x;
                    const std::vector<uint32_t>& c = y + 1 < H ? previous[y + 1].x : none;
                    size_t ia = 0, ib = 0, ic = 0;
                    int64_t last = -1;  // the last texel visited
                    constexpr uint32_t kEnd = std::numeric_limits<uint32_t>::max();
                    while (true) {
                        const uint32_t xa = ia < a.size() ? a[ia] : kEnd;
                        const uint32_t xb = ib < b.size() ? b[ib] : kEnd;
                        const uint32_t xc = ic < c.size() ? c[ic] : kEnd;
                        const uint32_t x = std::min({xa, xb, xc});
                        if (x == kEnd) break;
                        ia += xa == x;
                        ib += xb == x;
                        ic += xc == x;
                        const int64_t to = std::min<int64_t>(int64_t(x) + 1, int64_t(W) - 1);
                        for (int64_t v = std::max<int64_t>(last + 1, int64_t(x) - 1); v <= to; ++v)
                            if (!here[v]) candidates.push_back(uint32_t(v));  // a new neighbour
                        last = std::max<int64_t>(last, to);
                    }
                } else {
                    for (uint32_t x = 0; x < W; ++x) {
                        if (x % 8 == 0 && x + 8 <= W) {
                            if (all_filled(here + x) ||
                                (all_empty(here + x) && (!above || all_empty(above + x)) &&
                                 (!below || all_empty(below + x)) &&
                                 (x == 0 || !filled_at(x - 1)) &&
                                 (x + 8 == W || !filled_at(x + 8)))) {
                                x += 7;
                                continue;
                            }
                        }
                        if (here[x]) continue;
                        const uint32_t xa = x > 0 ? x - 1 : x, xb = x + 1 < W ? x + 1 : x;
                        bool any = false;
                        for (uint32_t nx = xa; nx <= xb && !any; ++nx) any = filled_at(nx);
                        if (any) candidates.push_back(x);
                    }
                }
                // The row's texels to fill, found first and their neighbours' pixels fetched
                // ahead: the image is far beyond the caches, and one texel's 8 neighbours
                // at a time left the misses in a row one after another.
                const float* pixels = image.pixels.data();
                for (const uint32_t x : candidates) {
                    for (int dy = -1; dy <= 1; ++dy) {
                        const int64_t ny = int64_t(y) + dy;
                        if (ny >= 0 && ny < H)
                            __builtin_prefetch(pixels + (size_t(ny) * W + x) * C);
                    }
                }
                for (const uint32_t x : candidates) fill(x);
            }
        });
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, H, 64),
                      [&](const tbb::blocked_range<uint32_t>& r) {
                          for (uint32_t y = r.begin(); y != r.end(); ++y) {
                              const DilatedRow& row = rows[y];
                              filled[y].insert(filled[y].end(), row.x.begin(), row.x.end());
                              for (size_t k = 0; k < row.x.size(); ++k) {
                                  state[size_t(y) * W + row.x[k]] = 2;
                                  copy_channels(&row.value[k * C], C, &image.at(row.x[k], y, 0));
                              }
                          }
                      });
}

/// `v` resized to n zeros. Where the system can, the memory is first asked for in huge
/// pages (2 MB on x86-64) before it is written: zeroing a new allocation is mostly the
/// kernel's page faults (one per 4 KB page otherwise, 12,800 for a 2048^2 RGB float image).
template <typename T>
void zeroed(std::vector<T>& v, size_t n) {
    v.clear();
    v.reserve(n);
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = uintptr_t(2) << 20;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(v.data()) + huge - 1) & ~(huge - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(v.data() + n)) & ~(huge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
    v.assign(n, T(0));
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
    // the tile lists are made and the tiles are drawn (below). The gutter marks its texels
    // in the coverage too (2), and takes them out again after its last pass.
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
        zeroed(result.image.pixels, size_t(W) * H * colors.channels());
        zeroed(result.covered, size_t(W) * H);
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
    const Raster raster{
        colors,       options.filter, W,    H, patches, vertices.get(), strips.get(),
        result.image, result.covered, ready};

    struct Scratch {  // per worker
        TilePoints tile;
        std::vector<uint32_t> texels;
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
                                      tile_first[tile + 1] - tile_first[tile], own.tile, own.texels,
                                      own.values, own.stash);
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
                raster.write(stashed[i]->x0, stashed[i]->y0, stashed[i]->texels.data(),
                             stashed[i]->values.data(), stashed[i]->texels.size());
        });

    std::vector<DilatedRow> dilated_rows, previous_rows;
    std::vector<std::vector<uint32_t>> filled(options.gutter > 0 ? H : 0);  // per row
    for (uint32_t pass = 0; pass < options.gutter; ++pass) {
        dilate(result.image, result.covered, dilated_rows, previous_rows, filled);
        std::swap(dilated_rows, previous_rows);
        if (options.progress && !options.progress(num_tiles + pass + 1, total))
            throw Error(ErrorCode::cancelled, "unbake cancelled");
    }
    // The gutter's texels (2) out of the coverage again.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, filled.size(), 64),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t y = r.begin(); y != r.end(); ++y)
                              for (const uint32_t x : filled[y]) result.covered[y * W + x] = 0;
                      });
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
