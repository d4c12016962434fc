// The atlas on disk and level filling on TBB (issue 12): pack_atlas of the spot cow (R = 8,
// all 4 levels) and of a closed 256 x 256 quad torus (R = 4, all 3 levels) on 1 and 2
// threads (tbb::global_control; level filling is parallel, the placement is not), and
// writing / reading the cow's atlas directory (atlas.mca, cage.obj, 8-bit PNG levels).
// Numbers go to docs/performance.md ("Atlas on disk").
//
//   build/bench/atlas_file_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/io/mesh_file.hpp"

#include "bench_torus.hpp"

using namespace meshcolors;

namespace {

MeshColors random_colors(std::shared_ptr<const Topology> t, uint32_t R) {
    MeshColors mc(ColorLayout::uniform(std::move(t), R), 3, ColorType::u8);
    std::mt19937 rng(1);
    for (uint64_t i = 0; i < mc.num_colors(); ++i)
        for (uint32_t c = 0; c < 3; ++c) mc.colors().set(i, c, float(rng() % 256) / 255.0f);
    return mc;
}

const Cage& cow_cage() {
    static const Cage cage = io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj");
    return cage;
}

const MeshColors& cow_colors() {
    static const MeshColors mc =
        random_colors(std::make_shared<const Topology>(cow_cage().topology()), 8);
    return mc;
}

const MeshColors& torus_colors() {
    static const MeshColors mc = random_colors(bench::torus_topology(256), 4);
    return mc;
}

// range(0): threads; range(1): 0 the torus, 1 the cow.
void BM_PackThreads(benchmark::State& state) {
    const MeshColors& mc = state.range(1) ? cow_colors() : torus_colors();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    atlas::MeshColorAtlas a;
    for (auto _ : state) {
        a = atlas::pack_atlas(mc);
        benchmark::DoNotOptimize(a.levels.data());
    }
    state.counters["faces"] = double(mc.topology().num_faces());
}
BENCHMARK(BM_PackThreads)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->ArgNames({"threads", "cow"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::string scratch() {
    const std::string dir =
        (std::filesystem::temp_directory_path() / "meshcolors_atlas_file_bench").string();
    std::filesystem::create_directories(dir);
    return dir;
}

const atlas::AtlasDescription& cow_description() {
    static const atlas::AtlasDescription d = [] {
        const atlas::AtlasOptions options;
        const atlas::MeshColorAtlas a = atlas::pack_atlas(cow_colors(), options);
        return atlas::describe_atlas(a, cow_colors(), options, atlas::LevelFormat::u8);
    }();
    return d;
}

void BM_WriteCowAtlas(benchmark::State& state) {
    const std::string dir = scratch();
    for (auto _ : state) {
        AtomicFileSet files;
        atlas::write_atlas_directory(dir, cow_cage(), cow_description(), files);
        files.commit();
    }
}
BENCHMARK(BM_WriteCowAtlas)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadCowAtlas(benchmark::State& state) {
    const std::string dir = scratch();
    {
        AtomicFileSet files;
        atlas::write_atlas_directory(dir, cow_cage(), cow_description(), files);
        files.commit();
    }
    for (auto _ : state) {
        atlas::AtlasDirectory d = atlas::read_atlas_directory(dir);
        benchmark::DoNotOptimize(d.description.atlas.levels.data());
    }
}
BENCHMARK(BM_ReadCowAtlas)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
