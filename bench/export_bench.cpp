// Export benchmarks (exchange layer): writing an asset from a packed atlas, packing not
// included (it is atlas_bench's). The spot cow at R = 8 to OBJ + MTL + PNG and to .glb (the
// Loop limit surface, one grid cell per lattice cell), and a closed 1024 x 1024 quad torus
// (1M quads) to OBJ at R = 4 and to .glb at R = 1 (the cage polygons: four vertices per
// quad; at R = 4 its render mesh would hold 26M vertices). Numbers go to
// docs/performance.md ("Export"), beside the same cages written as plain OBJ.
//
//   build/bench/export_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/exchange/export.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

#include "bench_torus.hpp"

using namespace meshcolors;

namespace {

struct Input {
    Cage cage;
    MeshColors colors;
    atlas::MeshColorAtlas atlas;
};

Input make_input(Cage cage, uint32_t R) {
    Input in;
    in.cage = std::move(cage);
    in.colors =
        MeshColors(ColorLayout::uniform(std::make_shared<const Topology>(in.cage.topology()), R), 3,
                   ColorType::u8);
    std::mt19937 rng(1);
    for (uint64_t i = 0; i < in.colors.num_colors(); ++i)
        for (uint32_t c = 0; c < 3; ++c) in.colors.colors().set(i, c, float(rng() % 256) / 255.0f);
    atlas::AtlasOptions options;
    options.range = atlas::TexelRange::unit;
    in.atlas = atlas::pack_atlas(in.colors, options);
    return in;
}

const Input& cow() {
    static const Input in = make_input(io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj"), 8);
    return in;
}

std::string out_path(const char* name) {
    return (std::filesystem::temp_directory_path() / name).string();
}

void report(benchmark::State& state, const exchange::ExportResult& r) {
    state.counters["faces"] = double(r.faces);
    state.counters["vertices"] = double(r.vertices);
    state.counters["texels"] = double(r.width) * r.height;
}

void BM_ExportCowObj(benchmark::State& state) {
    const Input& in = cow();
    exchange::ExportResult r;
    for (auto _ : state)
        r = exchange::export_obj(out_path("mc_bench_cow.obj"), in.cage, in.colors, in.atlas);
    report(state, r);
}
BENCHMARK(BM_ExportCowObj)->Unit(benchmark::kMillisecond);

void BM_ExportCowGlbLimit(benchmark::State& state) {
    const Input& in = cow();
    subdiv::SurfaceOptions so;
    so.scheme = subdiv::Scheme::loop;
    const subdiv::LimitSurface surface = subdiv::LimitSurface::build(in.cage, so);
    exchange::ExportResult r;
    for (auto _ : state)
        r = exchange::export_glb(out_path("mc_bench_cow.glb"), in.cage, in.colors, &surface,
                                 in.atlas);
    report(state, r);
}
BENCHMARK(BM_ExportCowGlbLimit)->Unit(benchmark::kMillisecond);

void BM_ExportTorusObj(benchmark::State& state) {
    static const Input in = make_input(bench::torus_cage(1024, 1024), 4);
    exchange::ExportResult r;
    for (auto _ : state)
        r = exchange::export_obj(out_path("mc_bench_torus.obj"), in.cage, in.colors, in.atlas);
    report(state, r);
}
BENCHMARK(BM_ExportTorusObj)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ExportTorusGlbCage(benchmark::State& state) {
    static const Input in = make_input(bench::torus_cage(1024, 1024), 1);
    exchange::ExportResult r;
    for (auto _ : state)
        r = exchange::export_glb(out_path("mc_bench_torus.glb"), in.cage, in.colors, nullptr,
                                 in.atlas);
    report(state, r);
}
BENCHMARK(BM_ExportTorusGlbCage)->Unit(benchmark::kMillisecond)->Iterations(1);

// For comparison: the same cages written as plain OBJ (positions and faces, no texture
// coordinates, no texture) by the io layer.
void BM_PlainObjCow(benchmark::State& state) {
    const Input& in = cow();
    for (auto _ : state) io::write_obj(out_path("mc_bench_plain_cow.obj"), in.cage);
}
BENCHMARK(BM_PlainObjCow)->Unit(benchmark::kMillisecond);

void BM_PlainObjTorus(benchmark::State& state) {
    const Cage cage = bench::torus_cage(1024, 1024);
    for (auto _ : state) io::write_obj(out_path("mc_bench_plain_torus.obj"), cage);
}
BENCHMARK(BM_PlainObjTorus)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
