// Frame time of a mesh color texture against an ordinary 2D texture of the same texel count:
// the spot cow, the same render mesh, view and image size, trilinear filtering, through
// headless EGL (llvmpipe on CPU-only machines). Packing is the atlas layer's benchmark.
//
//   build/bench/gl_bench --benchmark_min_time=2
//
// BM_SideBySide draws both in every iteration and reports their ratio. BM_AnisotropicSideBySide
// does the same with anisotropic filtering (argument: N samples; the mesh color texture's own
// samples with the 4D coordinates against the hardware's GL_TEXTURE_MAX_ANISOTROPY = N), at
// the default view and at a grazing one (second argument 1: azimuth 60, elevation 4,
// distance 1.3 bounding radii), both textures trilinear at N = 1.
//
// BM_Tessellate: the render mesh alone (no EGL), 256 x 256 torus quads at R = 4 with its
// atlas, on the cage polygons (surface 0) or the Catmull-Clark limit (1), at 1 and 2 TBB
// threads (wall and process CPU time), on the lattice (cells 0: 8 cells per face side) or
// capped at 2 or 1 cells per face side (TessellationOptions::max_cells):
//   build/bench/gl_bench --benchmark_filter=BM_Tessellate --benchmark_min_time=0.5

// BM_AtlasTextureMemory: what the driver holds for the atlas texture: a placed atlas of
// one 8192^2 level in N pages (RGB floats uploaded page by page into rgba8), the process's
// VmRSS before and after set_atlas per texel, and the array textures it took (llvmpipe
// allocates at most 2 GiB per texture, so 10 pages of 256 MiB take two):
//   build/bench/gl_bench --benchmark_filter=BM_AtlasTextureMemory

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "bench_torus.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace {

using namespace meshcolors;

struct Fixture {
    std::unique_ptr<gl::Renderer> renderer;
    gl::RenderOptions options;
    uint64_t atlas_texels = 0, texture_texels = 0;

    Fixture() {
        const std::string data = MESHCOLORS_DATA_DIR;
        const Cage cage = io::read_cage(data + "/spot/cow.obj");
        auto topology = std::make_shared<const Topology>(cage.topology());
        MeshColors colors(ColorLayout::uniform(topology, 8), 3, ColorType::u8);
        glm::vec3 lo = cage.positions[0], hi = lo;
        for (const auto& p : cage.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        fill(colors, color_positions(cage, colors.layout()), builtin_fill("noise", lo, hi, 3));
        const atlas::MeshColorAtlas atlas = atlas::pack_atlas(colors);
        atlas_texels = uint64_t(atlas.levels[0].width) * atlas.levels[0].height;
        // A square 2D texture with as many texels as the atlas's level 0, from the cow's
        // own texture (nearest resampling: the content does not matter for timing).
        const io::Image source = io::read_image(data + "/spot/cow_texture.png");
        const uint32_t side = uint32_t(std::lround(std::sqrt(double(atlas_texels))));
        texture_texels = uint64_t(side) * side;
        std::vector<float> pixels(size_t(side) * side * source.channels);
        for (uint32_t y = 0; y < side; ++y)
            for (uint32_t x = 0; x < side; ++x)
                for (uint32_t c = 0; c < source.channels; ++c)
                    pixels[(size_t(y) * side + x) * source.channels + c] =
                        source.at(x * source.width / side, y * source.height / side, c);
        renderer = std::make_unique<gl::Renderer>();
        renderer->set_mesh(gl::tessellate(cage, colors.layout(), nullptr, &atlas));
        renderer->set_atlas(atlas);
        renderer->set_texture(side, side, source.channels, pixels.data());
        options.width = options.height = 1024;
        options.filter = TextureFilter::trilinear;
        options.shading = gl::Shading::headlight;
    }
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

void draw(gl::TextureKind kind, uint32_t anisotropy = 1, View view = View{}) {
    Fixture& f = fixture();
    f.options.texture = kind;
    f.options.anisotropy = anisotropy;
    f.options.view = view;
    f.renderer->draw(f.options);
}

// The torus, its surface, a layout at R = 4 and its atlas, made once.
struct TessellationModel {
    Cage cage;
    std::unique_ptr<subdiv::LimitSurface> surface;
    std::unique_ptr<ColorLayout> layout;
    atlas::MeshColorAtlas atlas;
};

const TessellationModel& tessellation_model() {
    static const TessellationModel m = [] {
        TessellationModel t;
        t.cage = bench::torus_cage(256, 256);
        subdiv::SurfaceOptions so;
        so.scheme = subdiv::Scheme::catmark;
        t.surface = std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(t.cage, so));
        t.layout = std::make_unique<ColorLayout>(ColorLayout::uniform(
            t.surface->topology(), 4, Positioning::quad, t.surface->division()));
        t.atlas = atlas::pack_atlas(MeshColors(*t.layout, 3, ColorType::u8));
        return t;
    }();
    return m;
}

void BM_Tessellate(benchmark::State& state) {
    const TessellationModel& m = tessellation_model();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    const subdiv::LimitSurface* surface = state.range(1) ? m.surface.get() : nullptr;
    gl::TessellationOptions options;
    options.max_cells = uint32_t(state.range(2));
    size_t vertices = 0;
    for (auto _ : state) {
        const gl::RenderMesh mesh = gl::tessellate(m.cage, *m.layout, surface, &m.atlas, options);
        vertices = mesh.vertices.size();
        benchmark::DoNotOptimize(mesh.vertices.data());
    }
    state.counters["vertices"] = double(vertices);
}
BENCHMARK(BM_Tessellate)
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 2, 1}})
    ->ArgNames({"threads", "surface", "cells"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

/// VmRSS of this process in bytes (/proc/self/status).
uint64_t resident_bytes() {
    std::FILE* file = std::fopen("/proc/self/status", "r");
    if (file == nullptr) return 0;
    char line[256];
    uint64_t kib = 0;
    while (std::fgets(line, sizeof line, file))
        if (std::strncmp(line, "VmRSS:", 6) == 0) kib = std::strtoull(line + 6, nullptr, 10);
    std::fclose(file);
    return kib * 1024;
}

void BM_AtlasTextureMemory(benchmark::State& state) {
    const uint32_t pages = uint32_t(state.range(0)), side = 8192;
    atlas::MeshColorAtlas placed;  // one level, one block: only the sizes matter here
    placed.channels = 3;
    placed.pages = pages;
    placed.levels.push_back({side, side, {}});
    placed.blocks.push_back(atlas::AtlasBlock{});
    placed.face_block.push_back(0);
    gl::Renderer renderer;
    for (auto _ : state) {
        const uint64_t before = resident_bytes();
        renderer.set_atlas(
            placed, gl::TexelFormat::rgba8,
            [&](uint32_t, uint32_t page, uint32_t, uint32_t rows, std::vector<float>& texels) {
                texels.assign(size_t(side) * rows * placed.channels, 0.25f + 0.05f * float(page));
            });
        const uint64_t after = resident_bytes();
        state.counters["rss_bytes_per_texel"] =
            double(after - before) / (double(side) * side * pages);
        state.counters["textures"] = double(renderer.atlas_textures());
        state.counters["texture_gib"] =
            double(renderer.atlas_texture_bytes(placed, gl::TexelFormat::rgba8)) / double(1 << 30);
    }
}
BENCHMARK(BM_AtlasTextureMemory)->Arg(1)->Arg(4)->Arg(10)->Iterations(1)->Unit(benchmark::kSecond);

void BM_MeshColorTexture(benchmark::State& state) {
    draw(gl::TextureKind::mesh_colors);  // warm-up: shader variants, texture residency
    for (auto _ : state) draw(gl::TextureKind::mesh_colors);
    state.counters["texels"] = double(fixture().atlas_texels);
}
BENCHMARK(BM_MeshColorTexture)->Unit(benchmark::kMillisecond);

void BM_Texture2D(benchmark::State& state) {
    draw(gl::TextureKind::texture_2d);
    for (auto _ : state) draw(gl::TextureKind::texture_2d);
    state.counters["texels"] = double(fixture().texture_texels);
}
BENCHMARK(BM_Texture2D)->Unit(benchmark::kMillisecond);

// Both textures drawn alternately in every iteration; their mean frame times and ratio.
void side_by_side(benchmark::State& state, uint32_t anisotropy, View view) {
    draw(gl::TextureKind::mesh_colors, anisotropy, view);
    draw(gl::TextureKind::texture_2d, anisotropy, view);
    double mesh_colors = 0.0, texture = 0.0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        draw(gl::TextureKind::mesh_colors, anisotropy, view);
        auto t1 = std::chrono::steady_clock::now();
        draw(gl::TextureKind::texture_2d, anisotropy, view);
        auto t2 = std::chrono::steady_clock::now();
        mesh_colors += std::chrono::duration<double, std::milli>(t1 - t0).count();
        texture += std::chrono::duration<double, std::milli>(t2 - t1).count();
    }
    const double n = double(state.iterations());
    state.counters["mesh_color_ms"] = mesh_colors / n;
    state.counters["texture_2d_ms"] = texture / n;
    state.counters["ratio"] = mesh_colors / texture;
}

void BM_SideBySide(benchmark::State& state) { side_by_side(state, 1, View{}); }
BENCHMARK(BM_SideBySide)->Unit(benchmark::kMillisecond);

void BM_AnisotropicSideBySide(benchmark::State& state) {
    side_by_side(state, uint32_t(state.range(0)),
                 state.range(1) ? View{60.0, 4.0, 1.3} : View{});
    state.counters["hw_max_aniso"] = double(fixture().renderer->max_texture_anisotropy());
}
BENCHMARK(BM_AnisotropicSideBySide)
    ->ArgNames({"N", "grazing"})
    ->ArgsProduct({{1, 8, 16}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
