// Tessellation grid points (src/rt/grid_points.hpp, private to rt): every grid point on a
// cage edge or vertex is displaced by the same value from each face that holds it, for
// every grid level, powers of two or not (the tracer's --tessellation 3, 5, 6, 7, 12).

#include "../../src/rt/grid_points.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

TEST(GridPoints, BorderPointsEvaluateAlikeFromEveryFace) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> any(0.0f, 1.0f);
    uint64_t groups = 0, compared = 0;
    for (const std::string& path : testing::all_cages()) {
        const auto s = testing::load_surface(path);
        if (!s) continue;
        SCOPED_TRACE(s->name);
        const auto& topology = s->surface->topology();
        const Topology& t = *topology;
        for (uint32_t n : {3u, 5u, 6u, 7u, 12u}) {
            // Face resolutions that are not the grid's, so the points fall between lattice
            // points; edge resolutions default (the largest of the faces').
            std::vector<uint32_t> res(t.num_faces());
            for (uint32_t& r : res) r = 1 + rng() % 9;
            const ColorLayout layout =
                ColorLayout::build(topology, res, {}, Positioning::quad, s->surface->division());
            MeshColors mc(layout, 1, ColorType::f32);
            for (uint64_t i = 0; i < mc.num_colors(); ++i) mc.colors().set(i, 0, any(rng));
            const rt::GridPoints grid(layout);
            // Group every grid point by the canonical point all its faces agree on.
            std::map<std::tuple<uint32_t, uint32_t, float, float>, std::vector<FacePoint>> sites;
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                const bool divided = layout.face_shape(f) == FaceShape::divided;
                const uint32_t level = divided ? (n + 1) / 2 : n;
                for (uint32_t sub = 0; sub < layout.num_subfaces(f); ++sub)
                    for (uint32_t j = 0; j <= level; ++j)
                        for (uint32_t i = 0; i <= level; ++i) {
                            if (grid.is_triangle(f) && i + j > level) continue;
                            const FacePoint c = grid.canonical(f, sub, i, j, level);
                            sites[{c.face, c.sub, c.u, c.v}].push_back(
                                grid.own(f, sub, i, j, level));
                        }
            }
            for (const auto& [key, own] : sites) {
                if (own.size() < 2) continue;
                ++groups;
                const std::vector<float> d = evaluate(mc, own, Filter::linear);
                for (size_t k = 1; k < own.size(); ++k) {
                    ASSERT_EQ(std::memcmp(&d[0], &d[k], sizeof(float)), 0)
                        << "level " << n << ": face " << own[0].face << " (" << own[0].u << ", "
                        << own[0].v << ") gives " << d[0] << ", face " << own[k].face << " ("
                        << own[k].u << ", " << own[k].v << ") gives " << d[k];
                    ++compared;
                }
            }
        }
    }
    EXPECT_GT(groups, 10000u);
    EXPECT_GT(compared, 10000u);
}

}  // namespace
}  // namespace meshcolors
