// Painting benchmarks (issues 11 and 14): the point index over the color positions of a
// 1,048,576-face quad torus at R = 4 (16,785,408 colors) — its build time and memory —
// and the latency of one brush stamp whose radius covers about 1,000 colors (median and
// worst over every iteration), next to the same stamp found by a brute-force scan, and an
// index update after an edit next to a rebuild; and the same builds, stamps and strokes
// through the BlockPointIndex paint uses at scale (positions computed on the fly). Numbers
// go to docs/performance.md.
//
//   build/bench/paint_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "bench_torus.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/paint.hpp"
#include "meshcolors/core/point_index.hpp"

using namespace meshcolors;

namespace {

constexpr uint32_t kGrid = 1024;  // faces per side: 1,048,576 quads
constexpr uint32_t kResolution = 4;

struct Model {
    Cage cage;
    ColorLayout layout;
    std::vector<glm::vec3> positions;
};

const Model& model() {
    static const Model m = [] {
        Model out;
        out.cage = bench::torus_cage(kGrid, kGrid, 1.0, 0.4);
        out.layout = ColorLayout::uniform(std::make_shared<const Topology>(out.cage.topology()),
                                          kResolution);
        out.positions = color_positions(out.cage, out.layout);
        return out;
    }();
    return m;
}

/// The cage positions of a range of the model's colors (what BlockPointIndex computes).
PositionRange cage_positions_of(const Model& m) {
    return [&m](uint64_t b, uint64_t e, glm::vec3* out) {
        color_positions(m.cage, m.layout, b, e, out);
    };
}

const PointIndex& index() {
    static const PointIndex i = PointIndex::build(model().positions);
    return i;
}

/// A radius whose stamps reach about `target` colors (measured, then scaled by the square
/// root of the ratio, twice: the colors lie on a surface).
float radius_for(uint64_t target) {
    std::mt19937 rng(5);
    float r = 0.01f;
    for (int round = 0; round < 3; ++round) {
        uint64_t sum = 0;
        for (int k = 0; k < 64; ++k) {
            sum += index().query(model().positions[rng() % model().positions.size()], r).size();
        }
        r *= float(std::sqrt(double(target) / std::max<double>(1.0, double(sum) / 64)));
    }
    return r;
}

/// Wall-clock and this thread's CPU time, in milliseconds. On a shared machine the wall
/// clock also counts the time the thread waited for a core; the CPU time does not.
struct Clock {
    double wall, cpu;
    static Clock now() {
        timespec t{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
        const double cpu = double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
        const double wall = std::chrono::duration<double, std::milli>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count();
        return {wall, cpu};
    }
};

/// Median and worst latencies (wall and CPU) of every iteration, as counters.
struct Latencies {
    std::vector<double> wall, cpu;
    uint64_t reached = 0;
    void add(const Clock& start, uint64_t colors) {
        const Clock end = Clock::now();
        wall.push_back(end.wall - start.wall);
        cpu.push_back(end.cpu - start.cpu);
        reached += colors;
    }
    void report(benchmark::State& state) {
        std::sort(wall.begin(), wall.end());
        std::sort(cpu.begin(), cpu.end());
        if (wall.empty()) return;
        state.counters["median_ms"] = wall[wall.size() / 2];
        state.counters["worst_ms"] = wall.back();
        state.counters["median_cpu_ms"] = cpu[cpu.size() / 2];
        state.counters["worst_cpu_ms"] = cpu.back();
        state.counters["colors_per_stamp"] = double(reached) / double(wall.size());
        state.counters["colors"] = double(model().positions.size());
    }
};

/// The counters of an index build: points, MiB and bytes per point of the index.
void report_index_size(benchmark::State& state, size_t bytes) {
    const double points = double(model().positions.size());
    state.counters["points"] = points;
    state.counters["MiB"] = double(bytes) / (1024.0 * 1024.0);
    state.counters["bytes_per_point"] = double(bytes) / points;
}

// Index build: time per build (range(0): threads, 0 = all cores) and bytes per point.
void BM_PointIndexBuild(benchmark::State& state) {
    const Model& m = model();
    PointIndexOptions options;
    options.threads = uint32_t(state.range(0));
    size_t bytes = 0;
    for (auto _ : state) {
        const PointIndex built = PointIndex::build(m.positions, options);
        bytes = built.memory_bytes();
        benchmark::DoNotOptimize(bytes);
    }
    report_index_size(state, bytes);
}
BENCHMARK(BM_PointIndexBuild)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(2);

/// Runs `once(centre)` (returning how many colors it reached) at a random color position
/// per iteration, and reports the latencies.
template <typename Once>
void time_at_random_colors(benchmark::State& state, const Once& once) {
    const Model& m = model();
    std::mt19937 rng(7);
    Latencies latencies;
    for (auto _ : state) {
        const glm::vec3 centre = m.positions[rng() % m.positions.size()];
        const Clock start = Clock::now();
        const uint64_t reached = once(centre);
        latencies.add(start, reached);
    }
    latencies.report(state);
}

/// The brushes of the paint benchmarks: reaching about 1,000 colors, half opacity.
Brush thousand_color_brush() {
    Brush brush;
    brush.radius = radius_for(1000);
    brush.value = {1.0f, 0.2f, 0.1f};
    brush.opacity = 0.5f;
    return brush;
}

// One stamp (query, undo record, blend, reported elements) of a brush covering ~1,000
// colors at a random color position, u8 RGB colors; the latency of every iteration.
template <typename Index>
void stamp_at_random_colors(benchmark::State& state, const Index& index) {
    MeshColors colors(model().layout, 3, ColorType::u8);
    const Brush brush = thousand_color_brush();
    time_at_random_colors(state, [&](const glm::vec3& centre) {
        const PaintChange change = stamp(colors, index, centre, brush);
        benchmark::DoNotOptimize(change.colors.data());
        return uint64_t(change.colors.size());
    });
    state.counters["radius"] = brush.radius;
}
void BM_PaintStamp(benchmark::State& state) { stamp_at_random_colors(state, index()); }
BENCHMARK(BM_PaintStamp)->Unit(benchmark::kMicrosecond);

// The same query by a brute-force scan of every color position: what the index saves.
void BM_StampQueryBruteForce(benchmark::State& state) {
    const std::vector<glm::vec3>& positions = model().positions;
    const float radius = radius_for(1000);
    std::vector<uint64_t> found;
    time_at_random_colors(state, [&](const glm::vec3& centre) {
        found.clear();
        for (uint64_t i = 0; i < positions.size(); ++i) {
            if (within_radius(positions[i], centre, radius)) found.push_back(i);
        }
        benchmark::DoNotOptimize(found.data());
        return uint64_t(found.size());
    });
}
BENCHMARK(BM_StampQueryBruteForce)->Unit(benchmark::kMillisecond);

// Index query alone (no painting), for the share of the stamp the search takes.
void BM_StampQueryIndex(benchmark::State& state) {
    const float radius = radius_for(1000);
    std::vector<PointHit> hits;
    time_at_random_colors(state, [&](const glm::vec3& centre) {
        index().query(centre, radius, hits);
        benchmark::DoNotOptimize(hits.data());
        return uint64_t(hits.size());
    });
}
BENCHMARK(BM_StampQueryIndex)->Unit(benchmark::kMicrosecond);

// The index paint uses at scale (BlockPointIndex): blocks of 256 consecutive colors boxed,
// positions computed on the fly (the cage's, color_positions over a range). Build time
// (range(0): threads, 0 = all) and bytes per color, against BM_PointIndexBuild (whose
// positions, 12 bytes per color, are computed before it and not counted in its time).
/// The model's BlockPointIndex with blocks of `block_size` colors (built once per size).
const BlockPointIndex& block_index(uint32_t block_size = 256) {
    static std::map<uint32_t, BlockPointIndex> built;
    auto it = built.find(block_size);
    if (it == built.end()) {
        BlockPointIndexOptions o;
        o.block_size = block_size;
        const ColorLayout& l = model().layout;
        o.breaks = {l.num_vertex_colors(), l.num_vertex_colors() + l.num_edge_colors()};
        it = built
                 .emplace(block_size,
                          BlockPointIndex::build(l.num_colors(), cage_positions_of(model()), o))
                 .first;
    }
    return it->second;
}

void BM_BlockIndexBuild(benchmark::State& state) {
    const Model& m = model();
    BlockPointIndexOptions options;
    options.threads = uint32_t(state.range(0));
    options.breaks = {m.layout.num_vertex_colors(),
                      m.layout.num_vertex_colors() + m.layout.num_edge_colors()};
    size_t bytes = 0;
    for (auto _ : state) {
        const BlockPointIndex built =
            BlockPointIndex::build(m.layout.num_colors(), cage_positions_of(m), options);
        bytes = built.memory_bytes();
        benchmark::DoNotOptimize(bytes);
    }
    report_index_size(state, bytes);
}
BENCHMARK(BM_BlockIndexBuild)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(2);

// BM_PaintStamp through the BlockPointIndex: the same stamps, the same colors changed.
// range(0): colors per block (the CLI's 256, and smaller blocks: fewer positions computed
// per stamp, more memory).
void BM_PaintStampBlocks(benchmark::State& state) {
    const BlockPointIndex& index = block_index(uint32_t(state.range(0)));
    state.counters["index_MiB"] = double(index.memory_bytes()) / (1024.0 * 1024.0);
    stamp_at_random_colors(state, index);
}
BENCHMARK(BM_PaintStampBlocks)->Arg(256)->Arg(64)->Arg(32)->Unit(benchmark::kMicrosecond);

// A stroke of 64 stamps at spacing 0.25 (each stamp overlaps the ones before): the
// BlockPointIndex computes a block's positions once per stroke (its cache).
template <typename Index>
void stroke_at_random_colors(benchmark::State& state, const Index& index) {
    MeshColors colors(model().layout, 3, ColorType::u8);
    const Brush brush = thousand_color_brush();
    const float step = 16.0f * brush.radius;  // 64 stamps at 0.25 radius
    time_at_random_colors(state, [&](const glm::vec3& centre) {
        const std::vector<glm::vec3> line{centre, centre + glm::vec3(step, 0.0f, 0.0f)};
        const PaintChange change = stroke(colors, index, line, 0.25f, brush);
        benchmark::DoNotOptimize(change.colors.data());
        return uint64_t(change.colors.size());
    });
}
void BM_PaintStroke(benchmark::State& state) { stroke_at_random_colors(state, index()); }
BENCHMARK(BM_PaintStroke)->Unit(benchmark::kMillisecond);
void BM_PaintStrokeBlocks(benchmark::State& state) {
    stroke_at_random_colors(state, block_index());
}
BENCHMARK(BM_PaintStrokeBlocks)->Unit(benchmark::kMillisecond);

// A geometry edit: the colors of range(0) neighbouring faces move (a vertex drag on a
// dense model); PointIndex::move refits their leaves' boxes.
void BM_IndexMove(benchmark::State& state) {
    const Model& m = model();
    PointIndex moving = PointIndex::build(m.positions);
    const uint32_t faces = uint32_t(state.range(0));
    std::vector<uint64_t> which;
    for (uint32_t f = 0; f < faces; ++f) {
        const uint32_t face = (f / 32) * kGrid + f % 32;  // a 32-face-wide patch
        for (uint64_t k = 0; k < m.layout.face_color_count(face); ++k)
            which.push_back(m.layout.face_color_offset(face) + k);
    }
    std::vector<glm::vec3> where(which.size());
    float lift = 0.0f;
    for (auto _ : state) {
        lift += 0.001f;
        for (size_t k = 0; k < which.size(); ++k)
            where[k] = m.positions[which[k]] + glm::vec3(0.0f, 0.0f, lift);
        moving.move(which, where);
    }
    state.counters["moved"] = double(which.size());
}
BENCHMARK(BM_IndexMove)->Arg(64)->Arg(4096)->Unit(benchmark::kMicrosecond);

// An edit that renumbers: colors of face 0 removed and 25 added (as after raising its
// resolution), every later color shifted. remap (range(0) = 1) against a rebuild (0).
void BM_IndexAfterRenumberingEdit(benchmark::State& state) {
    const Model& m = model();
    const uint64_t removed_first = m.layout.face_color_offset(0);
    const uint64_t removed = m.layout.face_color_count(0);
    std::vector<uint64_t> map(m.positions.size());
    std::vector<glm::vec3> next;
    next.reserve(m.positions.size() + 25);
    for (uint64_t i = 0; i < m.positions.size(); ++i) {
        if (i >= removed_first && i < removed_first + removed) {
            map[i] = kNoPoint;
            continue;
        }
        map[i] = next.size();
        next.push_back(m.positions[i]);
    }
    for (int k = 0; k < 25; ++k)
        next.push_back(m.positions[removed_first] + glm::vec3(0.001f * float(k)));
    for (auto _ : state) {
        state.PauseTiming();
        PointIndex updated = PointIndex::build(m.positions);
        state.ResumeTiming();
        if (state.range(0)) {
            updated.remap(map, next);
        } else {
            updated = PointIndex::build(next);
        }
        benchmark::DoNotOptimize(updated.size());
    }
}
BENCHMARK(BM_IndexAfterRenumberingEdit)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
