// Benchmarks of the rt layer: primary rays per second with and without displacement, mesh
// color shading against 2D texture shading, BVH build time with displacement, and the
// crack check of a 1M-face cage. Run (RelWithDebInfo):
//   build-rt/bench/rt_bench --benchmark_min_time=1
// Timings are reported, never asserted.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <glm/common.hpp>
#include <memory>
#include <string>

#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "meshcolors/rt/render.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace {

using namespace meshcolors;

// A closed torus of n x m quads (ring radius 1, tube radius 0.35).
Cage torus(uint32_t n, uint32_t m) {
    Cage c;
    c.name = "torus " + std::to_string(n) + "x" + std::to_string(m);
    const double pi = 3.14159265358979323846;
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < m; ++j) {
            const double a = 2 * pi * i / n, b = 2 * pi * j / m;
            const double r = 1.0 + 0.35 * std::cos(b);
            c.positions.emplace_back(float(r * std::cos(a)), float(0.35 * std::sin(b)),
                                     float(r * std::sin(a)));
        }
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < m; ++j) {
            const uint32_t i1 = (i + 1) % n, j1 = (j + 1) % m;
            c.face_sizes.push_back(4);
            c.face_vertices.insert(c.face_vertices.end(),
                                   {i * m + j, i * m + j1, i1 * m + j1, i1 * m + j});
        }
    return c;
}

struct Model {
    Cage cage;
    std::unique_ptr<subdiv::LimitSurface> surface;
    std::shared_ptr<const MeshColors> colors;  // 1-channel noise, R = 8
    std::shared_ptr<const MeshColors> rgb;     // 3-channel checker, R = 16
};

Model make_model(Cage cage, bool with_colors = true) {
    Model m;
    m.cage = std::move(cage);
    subdiv::SurfaceOptions so;
    so.isolation = 2;
    m.surface = std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(m.cage, so));
    if (!with_colors) return m;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : m.cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    for (uint32_t channels : {1u, 3u}) {
        const uint32_t r = channels == 1 ? 8 : 16;
        const ColorLayout layout = ColorLayout::uniform(m.surface->topology(), r, Positioning::quad,
                                                        m.surface->division());
        MeshColors colors(layout, channels, channels == 1 ? ColorType::f32 : ColorType::u8);
        fill(colors, m.surface->color_positions(layout),
             builtin_fill(channels == 1 ? "noise" : "checker", lo, hi, channels));
        (channels == 1 ? m.colors : m.rgb) = std::make_shared<const MeshColors>(std::move(colors));
    }
    return m;
}

const Model& torus_model() {
    static const Model m = make_model(torus(32, 16));
    return m;
}

rt::TextureImage checker_image(uint32_t size) {
    rt::TextureImage t;
    t.width = t.height = size;
    t.channels = 3;
    t.pixels.resize(size_t(size) * size * 3);
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x)
            for (uint32_t c = 0; c < 3; ++c)
                t.pixels[(size_t(y) * size + x) * 3 + c] = ((x / 32 + y / 32) % 2) ? 0.9f : 0.1f;
    return t;
}

void report_rays(benchmark::State& state, uint64_t rays) {
    state.counters["rays/s"] =
        benchmark::Counter(double(rays), benchmark::Counter::kIsIterationInvariantRate);
}

// Primary rays per second (state.range(0): 0 undisplaced, 1 displaced), constant color.
void BM_PrimaryRays(benchmark::State& state) {
    const Model& m = torus_model();
    rt::SceneOptions so;
    if (state.range(0)) {
        so.displacement = std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_mesh_colors(m.colors));
        so.displacement_scale = 0.05;
    }
    const rt::Scene scene = rt::Scene::build(m.cage, *m.surface, so);
    rt::RenderOptions o;
    o.width = o.height = 512;
    const auto source = rt::ColorSource::constant({0.8f, 0.8f, 0.8f});
    for (auto _ : state) benchmark::DoNotOptimize(rt::render(scene, source, o).hits);
    report_rays(state, uint64_t(o.width) * o.height);
}
BENCHMARK(BM_PrimaryRays)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Shading cost: 0 mesh colors (software evaluation at the hit), 1 2D texture through the
// limit UVs (needs a cage with UVs: catmark_righthanded), same scene and view.
void BM_Shading(benchmark::State& state) {
    static const Model m = [] {
        Cage c = io::read_cage(std::string(MESHCOLORS_DATA_DIR) +
                               "/opensubdiv-shapes/catmark_righthanded.obj");
        return make_model(std::move(c));
    }();
    const rt::Scene scene = rt::Scene::build(m.cage, *m.surface, {});
    const auto texture = std::make_shared<const rt::Texture>(checker_image(1024));
    const rt::ColorSource source = state.range(0) == 0
                                       ? rt::ColorSource::from_mesh_colors(m.rgb)
                                       : rt::ColorSource::from_texture(texture, *m.surface);
    rt::RenderOptions o;
    o.width = o.height = 512;
    o.filter = state.range(1) ? TextureFilter::trilinear : TextureFilter::bilinear;
    for (auto _ : state) benchmark::DoNotOptimize(rt::render(scene, source, o).hits);
    report_rays(state, uint64_t(o.width) * o.height);
    state.SetLabel(std::string(state.range(0) == 0 ? "mesh colors" : "texture") +
                   (state.range(1) ? " trilinear" : " bilinear"));
}
BENCHMARK(BM_Shading)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// BVH build with displacement (canonical callback) of a 128 x 64 torus (8192 faces) at
// tessellation level state.range(0).
const Model& displaced_torus() {
    static const Model m = make_model(torus(128, 64));
    return m;
}

rt::SceneOptions displaced_options(uint32_t level) {
    rt::SceneOptions so;
    so.tessellation_level = level;
    so.displacement = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(displaced_torus().colors));
    so.displacement_scale = 0.02;
    return so;
}

void BM_BuildDisplaced(benchmark::State& state) {
    const Model& m = displaced_torus();
    const rt::SceneOptions so = displaced_options(uint32_t(state.range(0)));
    uint64_t points = 0;
    for (auto _ : state) {
        const rt::Scene scene = rt::Scene::build(m.cage, *m.surface, so);
        points = scene.stats().displaced_points;
    }
    state.counters["displaced_points"] = double(points);
}
BENCHMARK(BM_BuildDisplaced)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

// The triangle-grid scene (Catmull-Clark drawn as grids, SceneOptions::embree_subdivision
// false), displaced, of a 128 x 64 torus at tessellation level 8 (8192 x 81 grid points),
// at 1 and 2 TBB threads (range(0)): grids written and displaced face by face, then
// Embree's BVH build.
//   build/bench/rt_bench --benchmark_filter=BM_BuildGrids --benchmark_min_time=0.5
void BM_BuildGrids(benchmark::State& state) {
    const Model& m = displaced_torus();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    rt::SceneOptions so = displaced_options(8);
    so.embree_subdivision = false;
    uint64_t points = 0;
    for (auto _ : state) {
        const rt::Scene scene = rt::Scene::build(m.cage, *m.surface, so);
        points = scene.stats().grid_vertices;
    }
    state.counters["grid_points"] = double(points);
}
BENCHMARK(BM_BuildGrids)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The crack check of a 1024 x 1024 torus (1M faces, 2M edges): the geometric test at 5
// points per edge and the image test (2 views, 256^2, tessellation level 2). One iteration.
void BM_CrackCheck1M(benchmark::State& state) {
    static const Model m = [] {
        Model model = make_model(torus(1024, 1024), false);
        const ColorLayout layout = ColorLayout::uniform(
            model.surface->topology(), 2, Positioning::quad, model.surface->division());
        MeshColors colors(layout, 1, ColorType::f32);
        fill(colors, model.surface->color_positions(layout),
             builtin_fill("noise", glm::vec3(-1.4f), glm::vec3(1.4f), 1));
        model.colors = std::make_shared<const MeshColors>(std::move(colors));
        return model;
    }();
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(m.colors));
    rt::EdgeCrackOptions eo;
    eo.samples_per_edge = 4;
    rt::ImageCrackOptions io;
    io.views = 2;
    io.size = 256;
    io.tessellation_level = 2;
    io.overlays = false;
    for (auto _ : state) {
        const auto edges = rt::check_edges(m.cage, *m.surface, *map, 0.002, eo);
        const auto images = rt::check_images(m.cage, *m.surface, map, 0.002, io);
        state.counters["edges"] = double(edges.edges_checked);
        state.counters["edge_seconds"] = edges.seconds;
        state.counters["image_build_seconds"] = images.build_seconds;
        state.counters["image_trace_seconds"] = images.trace_seconds;
        state.counters["crack_pixels"] = double(images.crack_pixels);
        state.counters["mismatch"] = edges.max_displacement_mismatch;
    }
}
BENCHMARK(BM_CrackCheck1M)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
