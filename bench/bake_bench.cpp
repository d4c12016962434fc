// Bake benchmarks: texture -> mesh colors throughput on the spot cow from a generated
// 4096^2 texture (R = 1: little more than reading the texture), end-to-end bake of a 262,144-face
// cage at 9.4M colors, and unbake of the cow into its 1024^2 atlas. Numbers go to docs/bake.md
// (Performance).
//
//   build/bench/bake_bench --benchmark_min_time=1
//
// The texture is generated once per run into the temporary directory (write_image).
// Every bake reads it afresh: bake_texture uses a private TextureSystem, so the timings
// include decoding the PNG and building its mip-maps (OpenImageIO's automip).

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "meshcolors/bake/bake.hpp"
#include "meshcolors/bake/unbake.hpp"
#include "meshcolors/bake/uv_map.hpp"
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
const LoadedCage& grid(uint32_t n) {
    static const LoadedCage loaded = [n] {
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
    return loaded;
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

void BM_UnbakeCow1024(benchmark::State& state) {
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 16);
    const bake::UvMap uvs = bake::UvMap::from_cage(cow().cage, FaceDivision::natural);
    const MeshColors colors = bake::bake_texture(layout, uvs, texture_4096());
    bake::UnbakeOptions options;
    options.width = options.height = 1024;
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
BENCHMARK(BM_UnbakeCow1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
