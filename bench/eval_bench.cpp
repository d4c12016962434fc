// Evaluation against its yardstick: mesh colors on the 1M-quad torus (1024 x 1024 faces,
// R = 8, u8 RGB: 67,108,864 colors) and a plain 2D texture of the same texel count
// (8192 x 8192 u8 RGB, one 8 x 8 tile per face, tile (f mod 1024, f div 1024)), looked up
// at the same points in the same run, bilinearly and nearest.
//
// Methods: "texture2d" (the yardstick, below), "general" (color_weights for every point,
// then the weighted sum: what evaluate did before its fast paths), "as_given" (evaluate,
// BatchOrder::as_given: fast paths and prefetch, input order) and "automatic" (evaluate's
// default: grouped by face where it pays). Point sets: 2^18 random points over all faces,
// in random order and sorted by face; and dense batches of 16 points in every face
// (16,777,216 points, as a renderer or a bake asks), in random order and in face order.
//
//   taskset -c 1 build/bench/eval_bench --benchmark_min_time=0.3
//
// docs/performance.md compares builds with medians of repetitions, the binaries alternating
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=true), and dense sets on
// methods 0 and 3 only (the general path takes seconds per dense batch).
//
// BM_EvalTraffic: the memory traffic of evaluate's kernel on those 2^18 sets alone (the same
// colors and topology lines, prefetched the same way, none of the arithmetic; below), the
// yardstick for "no slower than its memory traffic allows":
//
//   taskset -c 1 build/bench/eval_bench --benchmark_filter='BM_Eval(Traffic)?/.*points:0'
//
// BM_EvalCow: a uniform triangle layout, the spot cow (data/spot/cow.obj, 5,856 triangles)
// at R = 16 (749,570 u8 RGB colors, 2.25 MB, as bake_bench's unbake) and R = 64 (36 MB),
// "general" against evaluate ("as_given" and the default "automatic": the one-pass
// UniformTriangles kernel). Point sets: the unbake's batches
// (a 12-step grid in every face, 78 points a face, three neighbouring faces drawn row by
// row as texels of a tile in scanline order are, so runs of 1 to 12 points on one face;
// evaluated 936 points, twelve faces, a call), and 2^18 random points over all faces in one
// call, random order:
//
//   taskset -c 1 build/bench/eval_bench --benchmark_filter=BM_EvalCow --benchmark_min_time=0.3

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "bench_torus.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/io/mesh_file.hpp"

using namespace meshcolors;

namespace {

constexpr uint32_t kFacesPerSide = 1024;  // the torus: kFacesPerSide^2 quads
constexpr uint32_t kResolution = 8;
constexpr uint32_t kTile = 8;  // texels per tile side: 64 texels per face, as many as colors

const std::shared_ptr<const Topology>& topology() {
    static const auto t = bench::torus_topology(kFacesPerSide);
    return t;
}

const MeshColors& mesh_colors() {
    static const MeshColors mc = [] {
        MeshColors m(ColorLayout::uniform(topology(), kResolution), 3, ColorType::u8);
        std::mt19937_64 rng(7);
        uint8_t* bytes = m.colors().data();
        for (size_t i = 0; i < m.colors().size_bytes(); ++i) bytes[i] = uint8_t(rng());
        return m;
    }();
    return mc;
}

// The yardstick: a W x H u8 RGB image, face f's 8 x 8 tile at (f mod 1024, f div 1024),
// texel centres at (k + 1/2) / 8 of the face, clamped to the tile (no filtering across
// faces, as a per-face texture does).
struct Texture2D {
    static constexpr uint32_t kWidth = kFacesPerSide * kTile;  // and height
    std::vector<uint8_t> texels;

    Texture2D() : texels(size_t(kWidth) * kWidth * 3) {
        std::mt19937_64 rng(8);
        for (uint8_t& b : texels) b = uint8_t(rng());
    }

    const uint8_t* texel(uint32_t face, uint32_t x, uint32_t y) const {
        const uint32_t tx = face % kFacesPerSide, ty = face / kFacesPerSide;
        return texels.data() + (size_t(ty * kTile + y) * kWidth + tx * kTile + x) * 3;
    }

    void bilinear(const FacePoint& p, float* out) const {
        const float tmax = float(kTile - 1);
        const float x = std::min(std::max(p.u * float(kTile) - 0.5f, 0.0f), tmax);
        const float y = std::min(std::max(p.v * float(kTile) - 0.5f, 0.0f), tmax);
        const uint32_t x0 = uint32_t(x), y0 = uint32_t(y);
        const uint32_t x1 = std::min(x0 + 1, kTile - 1), y1 = std::min(y0 + 1, kTile - 1);
        const float fx = x - float(x0), fy = y - float(y0);
        const uint8_t* a = texel(p.face, x0, y0);
        const uint8_t* b = texel(p.face, x1, y0);
        const uint8_t* c = texel(p.face, x0, y1);
        const uint8_t* d = texel(p.face, x1, y1);
        const float wa = (1 - fx) * (1 - fy), wb = fx * (1 - fy), wc = (1 - fx) * fy, wd = fx * fy;
        for (int k = 0; k < 3; ++k)
            out[k] = wa * ColorBuffer::u8_to_float(a[k]) + wb * ColorBuffer::u8_to_float(b[k]) +
                     wc * ColorBuffer::u8_to_float(c[k]) + wd * ColorBuffer::u8_to_float(d[k]);
    }

    void nearest(const FacePoint& p, float* out) const {
        const uint32_t x = std::min(uint32_t(p.u * float(kTile)), kTile - 1);
        const uint32_t y = std::min(uint32_t(p.v * float(kTile)), kTile - 1);
        const uint8_t* t = texel(p.face, x, y);
        for (int k = 0; k < 3; ++k) out[k] = ColorBuffer::u8_to_float(t[k]);
    }
};

const Texture2D& texture() {
    static const Texture2D t;
    return t;
}

enum PointSet { kRandom = 0, kSorted = 1, kDenseRandom = 2, kDenseSorted = 3 };

const std::vector<FacePoint>& points(int set) {
    static std::vector<FacePoint> sets[4];
    std::vector<FacePoint>& pts = sets[set];
    if (!pts.empty()) return pts;
    const uint32_t F = topology()->num_faces();
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    if (set <= kSorted) {
        pts.resize(1 << 18);
        for (auto& p : pts) p = {uint32_t(rng() % F), 0, d(rng), d(rng)};
        if (set == kSorted)
            std::stable_sort(pts.begin(), pts.end(), [](const FacePoint& a, const FacePoint& b) {
                return a.face < b.face;
            });
    } else {
        pts.reserve(size_t(F) * 16);
        for (uint32_t f = 0; f < F; ++f)
            for (int k = 0; k < 16; ++k) pts.push_back({f, 0, d(rng), d(rng)});
        if (set == kDenseRandom) std::shuffle(pts.begin(), pts.end(), rng);
    }
    return pts;
}

enum Method { kTexture2D = 0, kGeneral = 1, kAsGiven = 2, kAutomatic = 3 };

// Evaluation as it was before the fast paths (8307474): every point validated, then
// color_weights for every point and the weighted sum (u8 through the same table).
void general_path(const MeshColors& mc, Span<const FacePoint> pts, Filter filter, float* out) {
    for (size_t i = 0; i < pts.size(); ++i) validate_point(mc.layout(), pts[i], i);
    const uint8_t* bytes = mc.colors().data();
    ColorWeights w;
    for (size_t i = 0; i < pts.size(); ++i) {
        color_weights(mc.layout(), pts[i], filter, w);
        float* o = out + i * 3;
        o[0] = o[1] = o[2] = 0.0f;
        for (uint32_t k = 0; k < w.count; ++k)
            for (uint32_t c = 0; c < 3; ++c)
                o[c] += w.weight[k] * ColorBuffer::u8_to_float(bytes[size_t(w.index[k]) * 3 + c]);
    }
}

// range(0): method, range(1): 1 linear / 0 nearest, range(2): point set.
void BM_Eval(benchmark::State& state) {
    const int method = int(state.range(0));
    const Filter filter = state.range(1) ? Filter::linear : Filter::nearest;
    const std::vector<FacePoint>& pts = points(int(state.range(2)));
    const MeshColors& mc = mesh_colors();
    const Texture2D& tex = texture();
    std::vector<float> out(pts.size() * 3);
    for (auto _ : state) {
        switch (method) {
            case kTexture2D:
                if (filter == Filter::linear)
                    for (size_t i = 0; i < pts.size(); ++i) tex.bilinear(pts[i], &out[i * 3]);
                else
                    for (size_t i = 0; i < pts.size(); ++i) tex.nearest(pts[i], &out[i * 3]);
                break;
            case kGeneral:
                general_path(mc, pts, filter, out.data());
                break;
            case kAsGiven:
                evaluate(mc, pts, filter, out.data(), 0, BatchOrder::as_given);
                break;
            default:
                evaluate(mc, pts, filter, out.data());
                break;
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["ns/point"] = benchmark::Counter(
        double(pts.size()) * 1e-9,
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void EvalArgs(benchmark::internal::Benchmark* b) {
    for (int set : {kRandom, kSorted, kDenseRandom, kDenseSorted})
        for (int linear : {1, 0})
            for (int method : {kTexture2D, kGeneral, kAsGiven, kAutomatic})
                b->Args({method, linear, set});
    b->ArgNames({"method", "linear", "points"})->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_Eval)->Apply(EvalArgs);

// ---- the memory traffic alone ----
//
// BM_EvalTraffic replays, for each point of a 2^18 set, what evaluate's one-pass kernel for
// uniform quads (UniformQuads, BatchOrder::as_given) reads and writes, with none of its
// arithmetic: the colors it reads (color_weights names them, found before the timing), the
// face's corner-vertex line where one is a vertex or an edge color and its corner-edge line
// where one is an edge color, and the 3 floats it writes. Prefetched as evaluate does it
// (the topology 2 * 24 points ahead, the colors 24 ahead), and the colors' addresses wait
// on the topology's loads where evaluate's do (a dependency on the loaded words, masked to
// nothing by a zero the compiler cannot see). Per point it streams one record in place of
// the FacePoint: 16 bytes for nearest (the face, which topology, one color index, padding:
// a FacePoint's size) and 20 for linear (four color indices). Its time is what the
// kernel's memory traffic costs on this machine; evaluate's time over it, what its
// per-point work adds.
//
//   taskset -c 1 build/bench/eval_bench --benchmark_filter='BM_Eval(Traffic)?/.*points:0'

// Words per record (K colors, S words) and the records of one set: word 0 is the face with
// the topology it needs in bits 30 (corner vertices) and 31 (corner edges).
template <uint32_t K>
constexpr uint32_t kTraceWords = K == 1 ? 4 : 1 + K;

template <uint32_t K>
const std::vector<uint32_t>& trace(int set) {
    static std::vector<uint32_t> traces[2];
    std::vector<uint32_t>& t = traces[set];
    if (!t.empty()) return t;
    const ColorLayout& layout = mesh_colors().layout();
    const uint64_t vertex_colors = layout.num_vertex_colors(), face0 = layout.face_color_offset(0);
    const std::vector<FacePoint>& pts = points(set);
    t.assign(pts.size() * kTraceWords<K>, 0);
    ColorWeights w;
    for (size_t i = 0; i < pts.size(); ++i) {
        color_weights(layout, pts[i], K == 1 ? Filter::nearest : Filter::linear, w);
        uint32_t* r = t.data() + i * kTraceWords<K>;
        uint32_t topo = 0;
        for (uint32_t k = 0; k < K; ++k) {
            const uint64_t index = w.index[k < w.count ? k : 0];  // (a zero weight: skipped)
            r[1 + k] = uint32_t(index);
            if (index < vertex_colors)
                topo |= 1;
            else if (index < face0)
                topo |= 3;
        }
        r[0] = pts[i].face | (topo << 30);
    }
    return t;
}

template <uint32_t K>
void replay(const std::vector<uint32_t>& t, const uint32_t* corner_vertices,
            const uint32_t* corner_edges, const uint8_t* colors, uint32_t zero, float* out) {
    constexpr uint32_t S = kTraceWords<K>;
    constexpr size_t D = 24;  // evaluate's prefetch distance
    const size_t n = t.size() / S;
    const uint32_t* rec = t.data();
    auto face = [](const uint32_t* r) { return size_t(r[0] & 0x3fffffffu) * 4; };
    auto depend = [&](const uint32_t* r) {  // 0, after the topology's loads where needed
        uint32_t d = 0;
        if (r[0] & (1u << 30)) d ^= corner_vertices[face(r)];
        if (r[0] & (1u << 31)) d ^= corner_edges[face(r)];
        return d & zero;
    };
    for (size_t k = 0; k < n; ++k) {
        if (k + 2 * D < n) {
            const uint32_t* r = rec + (k + 2 * D) * S;
            if (r[0] & (1u << 30)) __builtin_prefetch(corner_vertices + face(r));
            if (r[0] & (1u << 31)) __builtin_prefetch(corner_edges + face(r));
        }
        if (k + D < n) {
            const uint32_t* r = rec + (k + D) * S;
            const uint32_t d = depend(r);
            for (uint32_t c = 0; c < K; ++c) __builtin_prefetch(colors + size_t(r[1 + c] ^ d) * 3);
        }
        const uint32_t* r = rec + k * S;
        const uint32_t d = depend(r);
        float* o = out + k * 3;
        for (uint32_t ch = 0; ch < 3; ++ch) {
            float sum = 0.0f;
            for (uint32_t c = 0; c < K; ++c)
                sum += (K == 1 ? 1.0f : 0.25f) *
                       ColorBuffer::u8_to_float(colors[size_t(r[1 + c] ^ d) * 3 + ch]);
            o[ch] = sum;
        }
    }
}

// range(0): 1 linear / 0 nearest, range(1): point set (kRandom or kSorted).
void BM_EvalTraffic(benchmark::State& state) {
    const bool linear = state.range(0) != 0;
    const int set = int(state.range(1));
    const MeshColors& mc = mesh_colors();
    const Topology& topo = mc.layout().topology();
    const std::vector<uint32_t>& t = linear ? trace<4>(set) : trace<1>(set);
    std::vector<float> out(points(set).size() * 3);
    volatile uint32_t zero = 0;
    auto run = [&] {
        if (linear)
            replay<4>(t, topo.corner_vertices().data(), topo.corner_edges().data(),
                      mc.colors().data(), zero, out.data());
        else
            replay<1>(t, topo.corner_vertices().data(), topo.corner_edges().data(),
                      mc.colors().data(), zero, out.data());
    };
    if (!linear) {  // the replay reads the colors evaluate reads: the same results
        std::vector<float> expected(out.size());
        evaluate(mc, points(set), Filter::nearest, expected.data());
        run();
        if (out != expected) state.SkipWithError("the replay read other colors than evaluate");
    }
    for (auto _ : state) {
        run();
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["ns/point"] = benchmark::Counter(
        double(points(set).size()) * 1e-9,
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EvalTraffic)
    ->ArgsProduct({{1, 0}, {kRandom, kSorted}})
    ->ArgNames({"linear", "points"})
    ->Unit(benchmark::kMillisecond);

// ---- a uniform triangle layout: the cow at R = 16 ----

// The cow's colors at R = 16 (as the unbake benchmark's) or 64 (36 MB: beyond a core's
// caches).
const MeshColors& cow_colors(uint32_t resolution) {
    static const auto topology = [] {
        const Cage cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        return std::make_shared<const Topology>(cage.topology());
    }();
    auto make = [&] {
        MeshColors m(ColorLayout::uniform(topology, resolution), 3, ColorType::u8);
        std::mt19937_64 rng(9);
        uint8_t* bytes = m.colors().data();
        for (size_t i = 0; i < m.colors().size_bytes(); ++i) bytes[i] = uint8_t(rng());
        return m;
    };
    static std::unique_ptr<MeshColors> at16, at64;
    std::unique_ptr<MeshColors>& mc = resolution == 16 ? at16 : at64;
    if (!mc) mc = std::make_unique<MeshColors>(make());
    return *mc;
}

enum CowSet { kTiles = 0, kCowRandom = 1 };
constexpr uint32_t kGrid = 12;        // grid steps per face side: 78 points a face
constexpr uint32_t kFacesAcross = 3;  // faces drawn side by side, row by row
constexpr uint32_t kBatchFaces = 12;  // faces per evaluate call (936 points)

const std::vector<FacePoint>& cow_points(int set) {
    static std::vector<FacePoint> sets[2];
    std::vector<FacePoint>& pts = sets[set];
    if (!pts.empty()) return pts;
    const uint32_t F = cow_colors(16).layout().topology().num_faces();
    if (set == kTiles) {
        for (uint32_t f0 = 0; f0 < F; f0 += kFacesAcross)
            for (uint32_t j = 0; j < kGrid; ++j)
                for (uint32_t f = f0; f < std::min(F, f0 + kFacesAcross); ++f)
                    for (uint32_t i = 0; i + j < kGrid; ++i)
                        pts.push_back({f, 0, (float(i) + 1.0f / 3.0f) / float(kGrid),
                                       (float(j) + 1.0f / 3.0f) / float(kGrid)});
        return pts;
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    pts.resize(1 << 18);
    for (auto& p : pts) {
        p = {uint32_t(rng() % F), 0, d(rng), d(rng)};
        if (p.u + p.v > 1.0f) p = {p.face, 0, 1.0f - p.u, 1.0f - p.v};
    }
    return pts;
}

// range(0): method (kGeneral, kAsGiven or kAutomatic), range(1): 1 linear / 0 nearest, range(2):
// set, range(3): resolution.
void BM_EvalCow(benchmark::State& state) {
    const int method = int(state.range(0));
    const Filter filter = state.range(1) ? Filter::linear : Filter::nearest;
    const int set = int(state.range(2));
    const std::vector<FacePoint>& pts = cow_points(set);
    const MeshColors& mc = cow_colors(uint32_t(state.range(3)));
    const size_t batch = set == kTiles ? size_t(kBatchFaces) * kGrid * (kGrid + 1) / 2 : pts.size();
    std::vector<float> out(pts.size() * 3);
    for (auto _ : state) {
        for (size_t begin = 0; begin < pts.size(); begin += batch) {
            const Span<const FacePoint> b(pts.data() + begin, std::min(batch, pts.size() - begin));
            if (method == kGeneral)
                general_path(mc, b, filter, &out[begin * 3]);
            else
                evaluate(mc, b, filter, &out[begin * 3], 0,
                         method == kAsGiven ? BatchOrder::as_given : BatchOrder::automatic);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["ns/point"] = benchmark::Counter(
        double(pts.size()) * 1e-9,
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EvalCow)
    ->ArgsProduct({{kGeneral, kAsGiven, kAutomatic}, {1, 0}, {kTiles, kCowRandom}, {16, 64}})
    ->ArgNames({"method", "linear", "points", "R"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
