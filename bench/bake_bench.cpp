// Bake benchmarks: texture -> mesh colors throughput on the spot cow from a generated
// 4096^2 texture (R = 1: little more than reading the texture), end-to-end bake of a 262,144-face
// cage at 9.4M colors, and unbake of the cow into its 1024^2 atlas. Numbers go to docs/bake.md
// (Performance). Side by side at 1 and 2 threads (docs/performance.md, issue 14): the bake
// of a 128^2 atlas torus at R = 8 against OpenImageIO's lookups alone on the same (s, t)
// points and filter widths (BM_LookupsOnly: the bake's own overhead is the difference), and
// the unbake; wall time and the process's CPU time.
//
//   build/bench/bake_bench --benchmark_min_time=1
//
// The texture is generated once per run into the temporary directory (write_image).
// Every bake reads it afresh: bake_texture uses a private TextureSystem, so the timings
// include decoding the PNG and building its mip-maps (OpenImageIO's automip). The side-by-side
// pair also runs from a tiled, mip-mapped copy (`tiled:1`, made once with OIIO's
// make_texture), which OIIO reads tile by tile as a pipeline's .tx textures.

#include <OpenImageIO/imagebufalgo.h>
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshcolors/bake/bake.hpp"
#include "meshcolors/bake/unbake.hpp"
#include "meshcolors/bake/uv_map.hpp"
#include "meshcolors/io/detail/image_backend.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"

using namespace meshcolors;

namespace {

/// A 4096^2 RGB 8-bit PNG: smooth gradients plus a high-frequency pattern, so that
/// mip-mapping and filtering have real work.
const std::string& texture_4096() {
    static const std::string path = [] {
        const std::string p =
            (std::filesystem::temp_directory_path() / "meshcolors_bake_bench_4096.png").string();
        io::Image image;
        image.width = image.height = 4096;
        image.channels = 3;
        image.pixels.resize(size_t(4096) * 4096 * 3);
        for (uint32_t y = 0; y < 4096; ++y)
            for (uint32_t x = 0; x < 4096; ++x) {
                const float s = float(x) / 4096.0f, t = float(y) / 4096.0f;
                image.at(x, y, 0) = s;
                image.at(x, y, 1) = t;
                image.at(x, y, 2) = 0.5f + 0.5f * std::sin(float(x ^ y) * 0.05f);
            }
        io::write_image(p, image, io::PixelFormat::u8);
        return p;
    }();
    return path;
}

/// The same texels as a tiled, mip-mapped texture (OpenImageIO's make_texture, what maketx
/// writes): what a pipeline bakes from. OIIO reads it tile by tile through its cache instead
/// of decoding the whole PNG and building its mip-maps on first use.
const std::string& texture_4096_tx() {
    static const std::string path = [] {
        const std::string p =
            (std::filesystem::temp_directory_path() / "meshcolors_bake_bench_4096.tx").string();
        OIIO::ImageSpec config;
        config.tile_width = config.tile_height = 64;
        if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture,
                                              OIIO::ImageBuf(texture_4096()), p, config))
            throw std::runtime_error("bake_bench: make_texture failed: " + OIIO::geterror());
        return p;
    }();
    return path;
}

struct LoadedCage {
    Cage cage;
    std::shared_ptr<const Topology> topology;
};

const LoadedCage& cow() {
    static const LoadedCage loaded = [] {
        LoadedCage c;
        c.cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        c.topology = std::make_shared<const Topology>(c.cage.topology());
        return c;
    }();
    return loaded;
}

/// A closed torus of n x n quads whose faces each have their own UV cell of a regular
/// n x n atlas (a seam along every edge, so vertex and edge colors average 4 and 2
/// lookups), cells inset by 1% so charts do not touch.
/// (One cage per n, made on first use.)
const LoadedCage& grid(uint32_t n) {
    static std::map<uint32_t, LoadedCage> made;
    if (auto it = made.find(n); it != made.end()) return it->second;
    return made[n] = [n] {
        LoadedCage c;
        Cage& cage = c.cage;
        cage.name = "torus grid";
        auto id = [n](uint32_t x, uint32_t y) { return (y % n) * n + (x % n); };
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x)
                cage.positions.push_back(glm::vec3(float(x), float(y), 0.0f));
        const float cell = 1.0f / float(n), inset = 0.01f * cell;
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x) {
                const uint32_t corners[4] = {id(x, y), id(x + 1, y), id(x + 1, y + 1),
                                             id(x, y + 1)};
                const float u0 = float(x) * cell + inset, u1 = float(x + 1) * cell - inset;
                const float v0 = float(y) * cell + inset, v1 = float(y + 1) * cell - inset;
                const glm::vec2 uvs[4] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
                cage.face_sizes.push_back(4);
                for (uint32_t k = 0; k < 4; ++k) {
                    cage.face_vertices.push_back(corners[k]);
                    cage.uv_indices.push_back(uint32_t(cage.uvs.size()));
                    cage.uvs.push_back(uvs[k]);
                }
            }
        c.topology = std::make_shared<const Topology>(cage.topology());
        return c;
    }();
}

void BM_BakeCow4096(benchmark::State& state) {
    const uint32_t resolution = uint32_t(state.range(0));
    const std::string& texture = texture_4096();
    const ColorLayout layout = ColorLayout::uniform(cow().topology, resolution);
    const bake::UvMap uvs = bake::UvMap::from_cage(cow().cage, FaceDivision::natural);
    for (auto _ : state) {
        MeshColors colors = bake::bake_texture(layout, uvs, texture);
        benchmark::DoNotOptimize(colors.colors().data());
    }
    state.counters["colors"] = double(layout.num_colors());
    state.counters["colors_per_s"] = benchmark::Counter(
        double(layout.num_colors()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BakeCow4096)->Arg(1)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BakeLargeCage(benchmark::State& state) {
    const LoadedCage& g = grid(512);
    const std::string& texture = texture_4096();
    for (auto _ : state) {
        // End to end: UV map, layout and bake.
        const bake::UvMap uvs = bake::UvMap::from_cage(g.cage, FaceDivision::natural);
        const ColorLayout layout = ColorLayout::uniform(g.topology, 6);
        MeshColors colors = bake::bake_texture(layout, uvs, texture);
        benchmark::DoNotOptimize(colors.colors().data());
        state.counters["colors"] = double(layout.num_colors());
        state.counters["colors_per_s"] = benchmark::Counter(
            double(layout.num_colors()), benchmark::Counter::kIsIterationInvariantRate);
    }
    state.counters["faces"] = double(g.cage.num_faces());
}
BENCHMARK(BM_BakeLargeCage)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// A stage at 1 and 2 threads, wall time and the process's CPU time.
/// The side-by-side model: the 128^2 atlas torus at R = 16 (4,194,304 colors, 4.5M lookups).
struct SideBySide {
    bake::UvMap uvs;
    ColorLayout layout;
};
const SideBySide& side_by_side() {
    static const SideBySide model{bake::UvMap::from_cage(grid(128).cage, FaceDivision::natural),
                                  ColorLayout::uniform(grid(128).topology, 16)};
    return model;
}

/// Colors per TBB task of bake_texture (bake.cpp's kChunkColors): the lookups below come in
/// the same chunks, so that they fill OpenImageIO's batches as the bake's do.
constexpr uint64_t kBakeChunkColors = 1024;

/// Every lookup bake_texture makes on the side-by-side model, in its order and its chunks
/// (bake.hpp's seam rule: every face around a vertex or edge color; a footprint of one
/// lattice step): per chunk of kBakeChunkColors colors, s, t and the four derivatives of
/// each of its points, interleaved as io::detail::Texture::look_up takes them; gathered
/// here once.
struct Lookups {
    std::vector<std::vector<float>> chunks;  // per chunk: points x 6
    size_t count = 0;                        // points in all
};
const Lookups& side_by_side_lookups() {
    static const Lookups lookups = [] {
        const SideBySide& m = side_by_side();
        const Topology& t = m.layout.topology();
        Lookups l;
        for (uint64_t begin = 0; begin < m.layout.num_colors(); begin += kBakeChunkColors) {
            std::vector<FacePoint> points;
            const uint64_t end = std::min(m.layout.num_colors(), begin + kBakeChunkColors);
            for (uint64_t i = begin; i < end; ++i) {
                const ColorSite site = m.layout.locate(i);
                if (site.kind == SiteKind::face) {
                    points.push_back(m.layout.site_point(site));
                } else if (site.kind == SiteKind::vertex) {
                    for (const FaceCorner& fc : t.vertex_faces(site.element))
                        points.push_back(m.layout.corner_point(fc.face, fc.corner));
                } else {
                    for (const FaceCorner& fc : t.edge_faces(site.element))
                        points.push_back(m.layout.edge_point(
                            fc.face, fc.corner, site.i, m.layout.edge_resolution(site.element)));
                }
            }
            const std::vector<bake::UvSample> samples = m.uvs.sample(points);
            std::vector<float> st;
            for (size_t p = 0; p < points.size(); ++p) {
                const bake::UvSample& u = samples[p];
                const float h = 1.0f / float(m.layout.lattice_resolution(points[p].face));
                st.insert(st.end(),
                          {float(u.uv.x), float(1.0 - u.uv.y), float(u.duv_du.x) * h,
                           float(-u.duv_du.y) * h, float(u.duv_dv.x) * h, float(-u.duv_dv.y) * h});
            }
            l.count += points.size();
            l.chunks.push_back(std::move(st));
        }
        return l;
    }();
    return lookups;
}

// OpenImageIO alone, through the very calls bake_texture makes: the image backend's
// open_texture (a fresh private TextureSystem set up as for every bake, so the texture is
// read, and for the PNG mip-mapped, again) and its look_up (Tex::BatchWidth lanes per
// texture() call, one Perthread per worker), chunk by chunk on TBB as the bake's chunks
// (simple partitioner, one chunk per task). What the bake adds beyond this: gathering the
// points, sampling the UVs, averaging into colors and its rounds (progress). range(1) = 0:
// one lookup only (what reading and mip-mapping the texture costs, to subtract). range(2) =
// 1: the tiled, mip-mapped copy of the texture (texture_4096_tx).
void BM_LookupsOnly(benchmark::State& state) {
    const Lookups& all = side_by_side_lookups();
    Lookups first;
    if (state.range(1) == 0) {
        first.chunks.push_back({all.chunks[0].begin(), all.chunks[0].begin() + 6});
        first.count = 1;
    }
    const Lookups& l = state.range(1) == 0 ? first : all;
    const std::string& texture = state.range(2) ? texture_4096_tx() : texture_4096();
    constexpr int channels = 3;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    tbb::enumerable_thread_specific<std::vector<float>> values;
    for (auto _ : state) {
        std::unique_ptr<io::detail::Texture> lookups;
        io::detail::check(
            io::detail::image_backend().open_texture(texture, WrapMode::repeat, lookups));
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, l.chunks.size(), 1),
            [&](const tbb::blocked_range<size_t>& r) {
                std::vector<float>& out = values.local();
                for (size_t c = r.begin(); c != r.end(); ++c) {
                    const size_t n = l.chunks[c].size() / 6;
                    out.resize(n * channels);
                    if (!lookups->look_up(n, l.chunks[c].data(), channels, out.data()))
                        throw std::runtime_error("bake_bench: " + lookups->error());
                    benchmark::DoNotOptimize(out.data());
                }
            },
            tbb::simple_partitioner());
    }
    state.counters["lookups"] = double(l.count);
    state.counters["lookups_per_s"] =
        benchmark::Counter(double(l.count), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LookupsOnly)
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"threads", "all", "tiled"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// bake_texture on the same model: gathering the points, sampling the UVs, the same lookups
// and the averaging, into u8 colors. range(1) = 1: from the tiled, mip-mapped texture.
void BM_BakeSideBySide(benchmark::State& state) {
    const SideBySide& m = side_by_side();
    const std::string& texture = state.range(1) ? texture_4096_tx() : texture_4096();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    for (auto _ : state) {
        MeshColors colors = bake::bake_texture(m.layout, m.uvs, texture);
        benchmark::DoNotOptimize(colors.colors().data());
    }
    state.counters["colors"] = double(m.layout.num_colors());
    state.counters["colors_per_s"] = benchmark::Counter(
        double(m.layout.num_colors()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BakeSideBySide)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "tiled"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Unbake of the cow at R = 16 into its atlas at range(0)^2 texels, 1 and 2 threads
// (range(1)), range(2) gutter passes (4, the default, and 0: the gutter's share): covered
// texels per second.
void BM_UnbakeCow(benchmark::State& state) {
    static const bake::UvMap uvs = bake::UvMap::from_cage(cow().cage, FaceDivision::natural);
    static const MeshColors colors =
        bake::bake_texture(ColorLayout::uniform(cow().topology, 16), uvs, texture_4096());
    bake::UnbakeOptions options;
    options.width = options.height = uint32_t(state.range(0));
    options.gutter = uint32_t(state.range(2));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(1)));
    uint64_t covered = 0;
    for (auto _ : state) {
        const bake::UnbakeResult r = bake::unbake(colors, uvs, options);
        covered = r.covered_texels;
        benchmark::DoNotOptimize(r.image.pixels.data());
    }
    state.counters["covered_texels"] = double(covered);
    state.counters["texels_per_s"] =
        benchmark::Counter(double(covered), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_UnbakeCow)
    ->ArgsProduct({{1024, 2048}, {1, 2}, {4, 0}})
    ->ArgNames({"size", "threads", "gutter"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
