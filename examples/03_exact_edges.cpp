// Example 03: the same color from both faces of an edge, at every parameter.
//
// An edge's colors are stored once and read by both faces that share it, so a color (or a
// displacement) evaluated on the edge must come out bit for bit the same from either
// face, or a displaced surface opens a crack there. Two faces usually run along a shared
// edge in opposite directions: one sees the point at s, the other at 1 - s. In float,
// 1 - s is not exact for most s (1/3, 1/5, random values), so the library identifies a
// point of an edge by the edge and its *canonical parameter* t, measured from the edge's
// lower vertex and snapped to multiples of 2^-24, where t and 1 - t are both exact
// (docs/design.md section 4).
//
// This example builds two quads that share one edge in opposite directions, gives them
// different resolutions (so the edge has its own), fills random colors, and evaluates
// points of the shared edge from both faces:
//   1. through EdgePoint and ColorLayout::face_point, the way the library's own walkers
//      (bake, the crack test, the ray tracer's grid) do;
//   2. from face coordinates a caller computed itself as x and 1 - x in float.
// It returns non-zero when any pair differs.
//
// Build and run:  build/examples/03_exact_edges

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
        // 1. Two quads sharing the edge 1-4:
        //
        //      3---4---5
        //      | 0 | 1 |
        //      0---1---2
        //
        //    Each face lists the shared edge first, as its edge 0 (corner 0 to corner 1,
        //    where v = 0 and u runs along it): face 0 as 1 4 3 0 (u from vertex 1 to 4),
        //    face 1 as 4 1 2 5 (u from vertex 4 to 1), so a point at s from vertex 1 is
        //    u = s on face 0 and u = 1 - s on face 1.
        const std::vector<uint32_t> face_sizes = {4, 4};
        const std::vector<uint32_t> face_vertices = {1, 4, 3, 0, 4, 1, 2, 5};
        auto topology =
            std::make_shared<const mc::Topology>(mc::Topology::build(6, face_sizes, face_vertices));

        // 2. Resolutions 3 and 5 (not powers of two: lattice points at k/3 and k/5). The
        //    shared edge takes the larger, 5; face 0 blends towards it near the edge.
        const std::vector<uint32_t> resolutions = {3, 5};
        mc::MeshColors colors(mc::ColorLayout::build(topology, resolutions), 1, mc::ColorType::f32);
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> any(0.0f, 1.0f);
        for (uint64_t i = 0; i < colors.num_colors(); ++i) colors.colors().set(i, 0, any(rng));
        const mc::ColorLayout& layout = colors.layout();

        // 3. Which edge is shared: the one both faces list (faces 0 and 1 around it).
        uint32_t shared = 0;
        for (uint32_t e = 0; e < topology->num_edges(); ++e)
            if (topology->edge_faces(e).size() == 2) shared = e;

        // 4. Parameters that are not dyadic: k/3, k/5, k/7 and random floats.
        std::vector<float> params;
        for (uint32_t den : {3u, 5u, 7u})
            for (uint32_t k = 1; k < den; ++k) params.push_back(float(k) / float(den));
        for (int k = 0; k < 8; ++k) params.push_back(any(rng));

        uint32_t differing = 0, compared = 0;
        for (float t : params) {
            // (a) The library's way: one (edge, t), turned into a point of each face.
            const mc::EdgePoint ep{shared, mc::canonical_edge_parameter(t)};
            const std::vector<mc::FacePoint> a = {layout.face_point(ep, 0),
                                                  layout.face_point(ep, 1)};
            // (b) A caller's way: (t, 0) on face 0 and (1 - t, 0) on face 1, with 1 - t
            //     rounded in float (inexact for most t below 1/2).
            const std::vector<mc::FacePoint> b = {{0, 0, t, 0.0f}, {1, 0, 1.0f - t, 0.0f}};
            for (const auto& pair : {a, b}) {
                const std::vector<float> value = mc::evaluate(colors, pair);
                ++compared;
                if (std::memcmp(&value[0], &value[1], sizeof(float)) != 0) {
                    ++differing;
                    std::printf("t = %.9g: %.9g from face 0, %.9g from face 1\n", t, value[0],
                                value[1]);
                }
            }
        }
        std::printf("%u edge points compared from both faces, %u differ\n", compared, differing);
        return differing == 0 ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "03_exact_edges: %s\n", e.what());
        return 1;
    }
}
