// Local resolution benchmarks: set_face_resolutions on the spot cow (5856 triangles, R = 4,
// 3 u8 channels), doubling or halving a selection in one layout rebuild, against changing
// the same faces one at a time with set_face_resolution (a rebuild per face). Numbers go
// to docs/performance.md ("Local resolution and transfer").
//
//   build/bench/resample_bench --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "meshcolors/core/resample.hpp"
#include "meshcolors/io/mesh_file.hpp"

using namespace meshcolors;

namespace {

const MeshColors& cow_colors() {
    static const MeshColors mc = [] {
        const Cage cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        MeshColors m(ColorLayout::uniform(std::make_shared<const Topology>(cage.topology()), 4), 3,
                     ColorType::u8);
        std::mt19937 rng(1);
        for (uint64_t i = 0; i < m.num_colors(); ++i)
            for (uint32_t c = 0; c < 3; ++c) m.colors().set(i, c, float(rng() % 256) / 255.0f);
        return m;
    }();
    return mc;
}

// Every k-th face.
std::vector<uint32_t> every(uint32_t k) {
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < cow_colors().layout().topology().num_faces(); f += k)
        faces.push_back(f);
    return faces;
}

void counters(benchmark::State& state, const std::vector<uint32_t>& faces) {
    state.counters["faces"] = double(faces.size());
    state.counters["faces/s"] =
        benchmark::Counter(double(faces.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// Args: every k-th face selected, its new resolution (from 4: 8 doubles, sampling the
// old surface; 2 halves, with the mip-map filter on the lowered faces and edges).
void BM_SetFaceResolutions(benchmark::State& state) {
    const std::vector<uint32_t> faces = every(uint32_t(state.range(0)));
    const std::vector<uint32_t> r = {uint32_t(state.range(1))};
    for (auto _ : state) benchmark::DoNotOptimize(set_face_resolutions(cow_colors(), faces, r));
    counters(state, faces);
}
BENCHMARK(BM_SetFaceResolutions)
    ->ArgsProduct({{1, 10, 100}, {8, 2}})
    ->Unit(benchmark::kMillisecond);

// The same doubling of every 100th face (59 faces), one set_face_resolution per face.
void BM_SetFaceResolution_OneByOne(benchmark::State& state) {
    const std::vector<uint32_t> faces = every(uint32_t(state.range(0)));
    for (auto _ : state) {
        MeshColors m = cow_colors();
        for (uint32_t f : faces) m = set_face_resolution(m, f, 8);
        benchmark::DoNotOptimize(m);
    }
    counters(state, faces);
}
BENCHMARK(BM_SetFaceResolution_OneByOne)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
