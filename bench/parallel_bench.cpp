// The stages that run on TBB, each at 1 and 2 threads (tbb::global_control), side by side
// in one run: fills (in place on the cage), the mip chain, the geometric crack test and
// writing / reading a .mcol file. Wall time (UseRealTime) and the whole process's CPU time
// (MeasureProcessCPUTime: every worker counted), so that a loaded machine shows itself as
// CPU time well below threads x wall time. Run (RelWithDebInfo):
//   build/bench/parallel_bench --benchmark_min_time=1
// Timings are reported, never asserted.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>
#include <string>

#include "bench_torus.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace {

using namespace meshcolors;

const Cage& torus512() {
    static const Cage cage = bench::torus_cage(512, 512);
    return cage;
}

const std::shared_ptr<const Topology>& torus512_topology() {
    static const auto topology = std::make_shared<const Topology>(torus512().topology());
    return topology;
}

// A stage at 1 and 2 threads, wall time and the process's CPU time.
void at_one_and_two_threads(benchmark::internal::Benchmark* b) {
    b->Arg(1)->Arg(2)->ArgName("threads");
    b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
}

// fill_on_cage, 512 x 512 quads at R = 8 (16.8M u8 RGB colors), fill range(1): 0 checker,
// 1 noise, 2 checker wrapped in a lambda (a FillFunction the fill does not know: one call
// through the std::function per color, as before issue 14); range(0): threads.
void BM_FillOnCage(benchmark::State& state) {
    const size_t threads = size_t(state.range(0));
    const char* name = state.range(1) == 1 ? "noise" : "checker";
    const Cage& cage = torus512();
    MeshColors colors(ColorLayout::uniform(torus512_topology(), 8), 3, ColorType::u8);
    const FillFunction builtin = builtin_fill(name, glm::vec3(-3.0f), glm::vec3(3.0f), 3);
    const FillFunction fn =
        state.range(1) == 2 ? FillFunction([&](const glm::vec3& p, float* out) { builtin(p, out); })
                            : builtin;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (auto _ : state) {
        fill_on_cage(colors, cage, fn);
        benchmark::DoNotOptimize(colors.colors().data());
    }
    state.SetLabel(state.range(1) == 2 ? "checker, per color" : name);
    state.counters["colors_per_s"] = benchmark::Counter(
        double(colors.num_colors()) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FillOnCage)
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->ArgNames({"threads", "noise"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// build_mip_chain, 512 x 512 quads at R = 4 (4.2M u8 RGB colors, 3 levels).
void BM_MipChain(benchmark::State& state) {
    const size_t threads = size_t(state.range(0));
    static const MeshColors base = [] {
        MeshColors colors(ColorLayout::uniform(torus512_topology(), 4), 3, ColorType::u8);
        fill_on_cage(colors, torus512(),
                     builtin_fill("noise", glm::vec3(-3.0f), glm::vec3(3.0f), 3));
        return colors;
    }();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (auto _ : state) {
        const auto chain = build_mip_chain(base);
        benchmark::DoNotOptimize(chain.back().colors().data());
    }
    state.counters["colors_per_s"] = benchmark::Counter(
        double(base.num_colors()) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MipChain)->Apply(at_one_and_two_threads);

// The geometric crack test (rt::check_edges) on a 256 x 256 Catmull-Clark torus (131,072
// edges, 17 points per edge from both faces), displaced by noise mesh colors at R = 4.
void BM_CheckEdges(benchmark::State& state) {
    const size_t threads = size_t(state.range(0));
    struct Scene {
        Cage cage;
        std::unique_ptr<subdiv::LimitSurface> surface;
        std::shared_ptr<const rt::DisplacementMap> map;
    };
    static const Scene scene = [] {
        Scene s;
        s.cage = bench::torus_cage(256, 256);
        subdiv::SurfaceOptions so;
        so.isolation = 2;
        s.surface = std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(s.cage, so));
        auto colors = std::make_shared<MeshColors>(
            ColorLayout::uniform(s.surface->topology(), 4, Positioning::quad,
                                 s.surface->division()),
            1, ColorType::f32);
        fill_on_cage(*colors, s.cage, builtin_fill("noise", glm::vec3(-3.0f), glm::vec3(3.0f), 1));
        s.map = std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_mesh_colors(std::move(colors)));
        return s;
    }();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (auto _ : state) {
        const auto report = rt::check_edges(scene.cage, *scene.surface, *scene.map, 0.01);
        benchmark::DoNotOptimize(report.max_gap);
        state.counters["edges"] = double(report.edges_checked);
    }
}
BENCHMARK(BM_CheckEdges)->Apply(at_one_and_two_threads);

// Writing and reading the .mcol file of 1024 x 1024 quads at R = 4 (16.8M u8 RGB colors,
// 50 MB) in /tmp: streamed through 1 MiB chunks (checksum on the way), one thread.
void BM_FileWriteRead(benchmark::State& state) {
    static const auto topology = bench::torus_topology(1024);
    static const MeshColors colors = [] {
        MeshColors c(ColorLayout::uniform(topology, 4), 3, ColorType::u8);
        const Cage cage = bench::torus_cage(1024, 1024);
        fill_on_cage(c, cage, builtin_fill("checker", glm::vec3(-3.0f), glm::vec3(3.0f), 3));
        return c;
    }();
    const std::string path = "/tmp/meshcolors_parallel_bench.mcol";
    const bool read = state.range(0) == 1;
    if (read) write_mesh_colors(path, colors);
    for (auto _ : state) {
        if (read) {
            const MeshColors back = read_mesh_colors(path, topology);
            benchmark::DoNotOptimize(back.colors().data());
        } else {
            write_mesh_colors(path, colors);
        }
    }
    std::remove(path.c_str());
    state.SetLabel(read ? "read" : "write");
    state.SetBytesProcessed(int64_t(colors.colors().size_bytes()) * state.iterations());
}
BENCHMARK(BM_FileWriteRead)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("read")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
