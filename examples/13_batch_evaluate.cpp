// Example 13: evaluating a dense batch of points, grouped by face.
//
// A renderer or a bake asks for colors at many points of every face (here 16 per face),
// but not in face order: a ray tracer's hits come in screen order, a bake's in texture
// order. Each point then reads colors far from the previous point's, and on a cage whose
// colors do not fit in the caches every point waits for memory. evaluate() can visit the
// batch grouped by face instead (BatchOrder::by_face: a counting sort of the point indices
// by face, then face after face, each result written back to its input position). The
// default (BatchOrder::automatic) keeps the input order, prefetching each point's colors a
// few points ahead: on the machine the project measures on, that was faster than grouping
// for every batch tried (docs/performance.md, "Grouping by face on the Intel CPU"), so ask
// for by_face where it measures faster on yours. The order never changes a result: every
// point gets the same bytes.
//
// On a layout where every face is a quad (or every face a triangle) of one resolution
// and every edge has it too (ColorLayout::uniform_lattice_resolution() is non-zero), evaluation
// names each point's colors directly, without the general lattice lookup, and prefetches
// the colors of the points a few places ahead.
//
// This example builds a 256 x 256 quad torus at R = 8 (4.2M u8 RGB colors, 12.6 MB),
// evaluates 16 random points in every face, shuffled, in three orders, prints how long
// each took, and returns non-zero when any result differs between the orders.
//
// Build and run:  build/examples/13_batch_evaluate

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/topology.hpp"

int main() {
    namespace mc = meshcolors;
    try {
        // 1. A closed torus of n x n quads: face (x, y) has corners (x, y), (x+1, y),
        //    (x+1, y+1), (x, y+1), indices wrapping round.
        constexpr uint32_t n = 256;
        std::vector<uint32_t> sizes(size_t(n) * n, 4), corners;
        auto id = [](uint32_t x, uint32_t y) { return (y % n) * n + (x % n); };
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x)
                for (uint32_t v : {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)})
                    corners.push_back(v);
        auto topology =
            std::make_shared<const mc::Topology>(mc::Topology::build(n * n, sizes, corners));

        // 2. Every face and edge at R = 8: a uniform layout, so every cell takes the fast
        //    path. Random u8 RGB colors.
        mc::MeshColors colors(mc::ColorLayout::uniform(topology, 8), 3, mc::ColorType::u8);
        std::mt19937 rng(13);
        uint8_t* bytes = colors.colors().data();
        for (size_t i = 0; i < colors.colors().size_bytes(); ++i) bytes[i] = uint8_t(rng());
        std::printf("%u faces, %llu colors (%.1f MB), uniform resolution %u\n",
                    topology->num_faces(), static_cast<unsigned long long>(colors.num_colors()),
                    double(colors.colors().size_bytes()) / 1e6,
                    colors.layout().uniform_lattice_resolution());

        // 3. The dense batch: 16 random points in every face, shuffled (the order a renderer
        //    would ask in).
        std::uniform_real_distribution<float> any(0.0f, 1.0f);
        std::vector<mc::FacePoint> points;
        points.reserve(size_t(topology->num_faces()) * 16);
        for (uint32_t f = 0; f < topology->num_faces(); ++f)
            for (int k = 0; k < 16; ++k) points.push_back({f, 0, any(rng), any(rng)});
        std::shuffle(points.begin(), points.end(), rng);

        // 4. The same batch in three orders. Timings are printed, not checked: they depend
        //    on the machine (docs/performance.md has measured figures).
        const mc::BatchOrder orders[] = {mc::BatchOrder::as_given, mc::BatchOrder::by_face,
                                         mc::BatchOrder::automatic};
        std::vector<std::vector<float>> results;
        for (mc::BatchOrder order : orders) {
            const auto start = std::chrono::steady_clock::now();
            results.push_back(mc::evaluate(colors, points, mc::Filter::linear, order));
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
            std::printf("%-10s %zu points: %7.1f ms (%.1f ns per point)\n", mc::to_string(order),
                        points.size(), ms, ms * 1e6 / double(points.size()));
        }

        // 5. Every order gives every point the same bytes.
        for (size_t k = 1; k < results.size(); ++k)
            if (std::memcmp(results[0].data(), results[k].data(),
                            results[0].size() * sizeof(float)) != 0) {
                std::fprintf(stderr, "%s gave other colors than %s\n", mc::to_string(orders[k]),
                             mc::to_string(orders[0]));
                return 1;
            }
        std::printf("the three orders agree bit for bit on all %zu points\n", points.size());
        return 0;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
