// Atlas benchmarks: pack_atlas (blocks, triangle pairs, strips, shelves and every mip
// level's texels, mesh mip-maps included) on a closed 1024 x 1024 quad torus at R = 4 and
// on the spot cow at R = 8; placement alone (levels = 1 on a one-channel layout) for
// comparison, with ribbons (the default) and with one-row strips (max_rows = 1). Numbers go
// to docs/atlas.md ("Performance") and docs/performance.md.
//
//   build/bench/atlas_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/io/mesh_file.hpp"

#include "bench_torus.hpp"

using namespace meshcolors;

namespace {

MeshColors random_colors(std::shared_ptr<const Topology> t, uint32_t R, uint32_t channels) {
    MeshColors mc(ColorLayout::uniform(std::move(t), R), channels, ColorType::u8);
    std::mt19937 rng(1);
    for (uint64_t i = 0; i < mc.num_colors(); ++i)
        for (uint32_t c = 0; c < channels; ++c) mc.colors().set(i, c, float(rng() % 256) / 255.0f);
    return mc;
}

const MeshColors& torus_colors() {
    static const MeshColors mc = random_colors(bench::torus_topology(1024), 4, 3);
    return mc;
}

const MeshColors& cow_colors() {
    static const MeshColors mc = [] {
        const Cage cage = io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj");
        return random_colors(std::make_shared<const Topology>(cage.topology()), 8, 3);
    }();
    return mc;
}

void report(benchmark::State& state, const MeshColors& mc, const atlas::MeshColorAtlas& a) {
    const double faces = mc.topology().num_faces();
    state.counters["faces"] = faces;
    state.counters["levels"] = double(a.levels.size());
    state.counters["waste0"] = a.stats[0].waste;
    state.counters["s/Mfaces"] = benchmark::Counter(
        faces / 1e6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// range(0): levels (1: level 0 only, 0: all); range(1): 0 the 1024² torus, 1 the cow;
// range(2): AtlasOptions::max_rows (0: ribbons, the default; 1: one-row strips only).
void BM_Pack(benchmark::State& state) {
    const MeshColors& mc = state.range(1) ? cow_colors() : torus_colors();
    atlas::AtlasOptions o;
    o.levels = uint32_t(state.range(0));
    o.max_rows = uint32_t(state.range(2));
    atlas::MeshColorAtlas a;
    for (auto _ : state) {
        a = atlas::pack_atlas(mc, o);
        benchmark::DoNotOptimize(a.levels.data());
    }
    report(state, mc, a);
}
BENCHMARK(BM_Pack)
    ->Args({1, 0, 0})
    ->Args({1, 0, 1})
    ->Args({0, 0, 0})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({0, 1, 0})
    ->ArgNames({"levels", "cow", "max_rows"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
