// Transfer benchmarks: the spot cow's mesh colors (R = 4 and 8, Loop limit surface or the
// cage polygons) transferred onto the cow stretched by 2% along x (the docs/cli.md
// example), with 1 and 3 seed candidates per color. Counter "colors/s": colors of the new
// layout per second. Numbers go to docs/performance.md ("Local resolution and transfer").
//
//   build/bench/transfer_bench --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "meshcolors/transfer/transfer.hpp"

using namespace meshcolors;

namespace {

struct Fixture {
    Cage old_cage, new_cage;
    subdiv::LimitSurface old_surface, new_surface;
};

subdiv::SurfaceOptions loop() {
    subdiv::SurfaceOptions o;
    o.scheme = subdiv::Scheme::loop;
    return o;
}

const Fixture& cows() {
    static const Fixture f = [] {
        Cage old_cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        Cage new_cage = old_cage;
        for (glm::vec3& p : new_cage.positions) p.x *= 1.02f;
        subdiv::LimitSurface os = subdiv::LimitSurface::build(old_cage, loop());
        subdiv::LimitSurface ns = subdiv::LimitSurface::build(new_cage, loop());
        return Fixture{std::move(old_cage), std::move(new_cage), std::move(os), std::move(ns)};
    }();
    return f;
}

// Args: resolution, with the limit surface (1) or the cage (0), candidates.
void BM_Transfer(benchmark::State& state) {
    const Fixture& f = cows();
    const uint32_t R = uint32_t(state.range(0));
    const bool limit = state.range(1) != 0;
    const ColorLayout old_l = ColorLayout::uniform(f.old_surface.topology(), R);
    const ColorLayout new_l = ColorLayout::uniform(f.new_surface.topology(), R);
    MeshColors old_colors(old_l, 3, ColorType::u8);
    transfer::TransferOptions o;
    o.candidates = uint32_t(state.range(2));
    uint64_t unmatched = 0;
    for (auto _ : state) {
        const auto r =
            transfer::transfer_colors(old_colors, f.old_cage, limit ? &f.old_surface : nullptr,
                                      new_l, f.new_cage, limit ? &f.new_surface : nullptr, o);
        unmatched = r.report.unmatched;
        benchmark::DoNotOptimize(r.colors);
    }
    state.counters["colors"] = double(new_l.num_colors());
    state.counters["unmatched"] = double(unmatched);
    state.counters["colors/s"] = benchmark::Counter(double(new_l.num_colors()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Transfer)
    ->Args({4, 1, 3})
    ->Args({4, 1, 1})
    ->Args({4, 0, 3})
    ->Args({8, 1, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
