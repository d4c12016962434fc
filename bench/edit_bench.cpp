// Edit throughput (core/edit.hpp) on a generated closed quad torus of 512 x 512 faces at
// resolution 4 (262,144 faces, 4.5M colors), beside the floor every edit pays: rebuilding
// the topology and the layout of a cage that size. Numbers go to docs/performance.md
// ("Editing (issue 11)").
//
//   build/bench/edit_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "meshcolors/core/edit.hpp"
#include "meshcolors/core/layout.hpp"

#include "bench_torus.hpp"

using namespace meshcolors;

namespace {

constexpr uint32_t kN = 512;

struct Painted {
    Cage cage;
    MeshColors colors;
};

const Painted& painted() {
    static const Painted p = [] {
        Painted out;
        out.cage = bench::torus_cage(kN, kN);
        auto t = std::make_shared<const Topology>(out.cage.topology());
        out.colors = MeshColors(ColorLayout::uniform(t, 4), 3, ColorType::u8);
        std::mt19937 rng(11);
        uint8_t* bytes = out.colors.colors().data();
        for (size_t i = 0; i < out.colors.colors().size_bytes(); ++i) bytes[i] = uint8_t(rng());
        return out;
    }();
    return p;
}

// Every k-th face, k = range(0).
std::vector<uint32_t> every(uint32_t k) {
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < kN * kN; f += k) faces.push_back(f);
    return faces;
}

void counters(benchmark::State& state, const EditResult& r) {
    state.counters["faces"] = double(r.colors.topology().num_faces());
    state.counters["colors"] = double(r.colors.num_colors());
    state.counters["resampled"] = double(r.colors_resampled);
    state.counters["colors/s"] = benchmark::Counter(double(r.colors.num_colors()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

// The floor: topology and layout of the same cage, no colors.
void BM_RebuildFloor(benchmark::State& state) {
    const Painted& p = painted();
    uint64_t colors = 0;
    for (auto _ : state) {
        auto t = std::make_shared<const Topology>(p.cage.topology());
        colors = ColorLayout::uniform(t, 4).num_colors();
        benchmark::DoNotOptimize(colors);
    }
    state.counters["colors"] = double(colors);
}
BENCHMARK(BM_RebuildFloor)->Unit(benchmark::kMillisecond);

void BM_SubdivideFaces(benchmark::State& state) {
    const Painted& p = painted();
    const std::vector<uint32_t> faces = every(uint32_t(state.range(0)));
    EditResult r;
    for (auto _ : state) {
        r = subdivide_faces(p.cage, p.colors, faces);
        benchmark::DoNotOptimize(r.colors_copied);
    }
    counters(state, r);
    state.counters["selected"] = double(faces.size());
}
BENCHMARK(BM_SubdivideFaces)
    ->Arg(262144)
    ->Arg(100)
    ->Arg(1)
    ->ArgNames({"every"})
    ->Unit(benchmark::kMillisecond);

// range(0) 0: split_edge at t = 1/3; 1: collapse_edge; on the same edge.
void BM_EdgeEdit(benchmark::State& state) {
    const Painted& p = painted();
    EditResult r;
    for (auto _ : state) {
        r = state.range(0) ? collapse_edge(p.cage, p.colors, 12345)
                           : split_edge(p.cage, p.colors, 12345, 1.0f / 3.0f);
        benchmark::DoNotOptimize(r.colors_copied);
    }
    counters(state, r);
}
BENCHMARK(BM_EdgeEdit)->Arg(0)->Arg(1)->ArgNames({"collapse"})->Unit(benchmark::kMillisecond);

void BM_DeleteFaces(benchmark::State& state) {
    const Painted& p = painted();
    const std::vector<uint32_t> faces = every(uint32_t(state.range(0)));
    EditResult r;
    for (auto _ : state) {
        r = delete_faces(p.cage, p.colors, faces);
        benchmark::DoNotOptimize(r.colors_copied);
    }
    counters(state, r);
}
BENCHMARK(BM_DeleteFaces)
    ->Arg(262144)
    ->Arg(100)
    ->ArgNames({"every"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
