// Color layout: exact counts against closed forms, index <-> site bijection, and the
// placement of every color, over every bundled cage.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/layout.hpp"

namespace meshcolors {
namespace {

using testing::closed_form_count;
using testing::loaded_cages;

TEST(Layout, CountsEqualClosedFormsOnEveryCage) {
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        bool all_quads = true, all_tris = true;
        for (uint32_t f = 0; f < t.num_faces(); ++f) {
            all_quads &= t.face_size(f) == 4;
            all_tris &= t.face_size(f) == 3;
        }
        for (uint32_t R : {1u, 2u, 3u, 4u, 5u, 8u, 16u}) {
            SCOPED_TRACE(R);
            const auto l = ColorLayout::uniform(c.topology, R);
            const uint64_t V = t.num_vertices(), E = t.num_edges(), F = t.num_faces(), r = R;
            EXPECT_EQ(l.num_colors(), closed_form_count(t, R, FaceDivision::natural));
            EXPECT_EQ(ColorLayout::uniform(c.topology, R, Positioning::quad, FaceDivision::quads).num_colors(),
                      closed_form_count(t, R, FaceDivision::quads));
            EXPECT_EQ(l.num_vertex_colors(), V);
            EXPECT_EQ(l.num_edge_colors(), E * (r - 1));
            EXPECT_EQ(l.num_colors(), l.num_vertex_colors() + l.num_edge_colors() + l.num_face_colors());
            if (all_quads) EXPECT_EQ(l.num_colors(), V + E * (r - 1) + F * (r - 1) * (r - 1));
            if (all_tris) EXPECT_EQ(l.num_colors(), V + E * (r - 1) + F * (r - 1) * (r - 2) / 2);
        }
    }
}

TEST(Layout, SlidesSequence) {
    // R = 1: vertex colors only; R = 2: one color per edge; R = 4: three per edge and
    // interior colors (docs/design.md section 1) -- on a single quad and a single triangle.
    auto quad = std::make_shared<const Topology>(
        Topology::build(4, std::vector<uint32_t>{4}, std::vector<uint32_t>{0, 1, 2, 3}));
    auto tri = std::make_shared<const Topology>(
        Topology::build(3, std::vector<uint32_t>{3}, std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(ColorLayout::uniform(quad, 1).num_colors(), 4u);
    EXPECT_EQ(ColorLayout::uniform(quad, 2).num_colors(), 4u + 4u + 1u);
    EXPECT_EQ(ColorLayout::uniform(quad, 4).num_colors(), 25u);
    EXPECT_EQ(ColorLayout::uniform(tri, 1).num_colors(), 3u);
    EXPECT_EQ(ColorLayout::uniform(tri, 2).num_colors(), 6u);
    EXPECT_EQ(ColorLayout::uniform(tri, 4).num_colors(), 15u);
}

TEST(Layout, IndexSiteBijectionOnEveryCage) {
    std::mt19937 rng(7);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        for (int trial = 0; trial < 3; ++trial) {
            const auto l = trial == 0 ? ColorLayout::uniform(c.topology, 6)
                                      : testing::random_layout(c.topology, rng, 9, false, true,
                                                               Positioning::quad,
                                                               trial == 2 ? FaceDivision::quads
                                                                          : FaceDivision::natural);
            std::vector<uint8_t> seen(l.num_colors(), 0);
            for (uint64_t i = 0; i < l.num_colors(); ++i) {
                const ColorSite s = l.locate(i);
                ASSERT_EQ(l.index_of(s), i) << "index " << i;
            }
            // Enumerate sites independently of locate(): every lattice point of every
            // element must name a distinct index.
            const Topology& t = l.topology();
            auto mark = [&](uint64_t i) {
                ASSERT_LT(i, seen.size());
                ASSERT_EQ(seen[i], 0) << "index " << i << " named twice";
                seen[i] = 1;
            };
            for (uint32_t v = 0; v < t.num_vertices(); ++v) mark(l.index_of({SiteKind::vertex, v, 0, 0, 0}));
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                for (uint32_t k = 1; k < l.edge_resolution(e); ++k)
                    mark(l.index_of({SiteKind::edge, e, 0, k, 0}));
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                const uint32_t n = t.face_size(f), R = l.face_resolution(f);
                if (l.face_shape(f) == FaceShape::quad) {
                    for (uint32_t j = 1; j < R; ++j)
                        for (uint32_t i = 1; i < R; ++i) mark(l.index_of({SiteKind::face, f, 0, i, j}));
                } else if (l.face_shape(f) == FaceShape::triangle) {
                    for (uint32_t j = 1; j < R; ++j)
                        for (uint32_t i = 1; i + j < R; ++i) mark(l.index_of({SiteKind::face, f, 0, i, j}));
                } else {
                    const uint32_t S = (R + 1) / 2;
                    mark(l.index_of({SiteKind::face, f, 0, S, S}));
                    for (uint32_t k = 0; k < n; ++k) {
                        for (uint32_t m = 1; m < S; ++m) mark(l.index_of({SiteKind::face, f, k, S, m}));
                        for (uint32_t j = 1; j < S; ++j)
                            for (uint32_t i = 1; i < S; ++i) mark(l.index_of({SiteKind::face, f, k, i, j}));
                    }
                }
            }
            for (uint64_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], 1) << "index " << i << " never named";
        }
    }
}

TEST(Layout, ColorsSitAtTheirSites) {
    // Evaluating at a color's own site returns that color (interpolation property).
    std::mt19937 rng(11);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        for (Positioning pos : {Positioning::quad, Positioning::triangle_pair}) {
            const auto l = testing::random_layout(c.topology, rng, 8, false, true, pos,
                                                  pos == Positioning::quad ? FaceDivision::quads
                                                                           : FaceDivision::natural);
            const MeshColors mc = testing::random_colors(l, 2, ColorType::f32, rng);
            ColorWeights w;
            for (uint64_t i = 0; i < l.num_colors(); ++i) {
                const FacePoint p = l.site_point(l.locate(i));
                if (p.face == kInvalidIndex) continue;  // unused vertex
                for (Filter filter : {Filter::nearest, Filter::linear}) {
                    color_weights(l, p, filter, w);
                    float value = 0.0f;
                    for (uint32_t k = 0; k < w.count; ++k) value += w.weight[k] * mc.colors().get(w.index[k], 0);
                    ASSERT_NEAR(value, mc.colors().get(i, 0), 2e-5f)
                        << "color " << i << " filter " << to_string(filter);
                }
            }
        }
    }
}

TEST(Layout, RejectsAbsurdResolutions) {
    auto quad = std::make_shared<const Topology>(
        Topology::build(4, std::vector<uint32_t>{4}, std::vector<uint32_t>{0, 1, 2, 3}));
    for (uint32_t r : {0u, kMaxResolution + 1, 0xffffffffu}) {
        try {
            (void)ColorLayout::uniform(quad, r);
            ADD_FAILURE() << r;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
            EXPECT_NE(std::string(e.what()).find(std::to_string(r)), std::string::npos);
        }
    }
    EXPECT_THROW(ColorLayout::build(quad, std::vector<uint32_t>{4}, std::vector<uint32_t>{4, 4}),
                 Error);
    EXPECT_THROW(ColorLayout::build(quad, std::vector<uint32_t>{4, 4}), Error);
    // Too many colors in total: 2^32 colors would not fit the limit.
    std::vector<uint32_t> sizes(80, 4), verts;
    for (uint32_t f = 0; f < 80; ++f)
        for (uint32_t k = 0; k < 4; ++k) verts.push_back(f * 4 + k);
    auto many = std::make_shared<const Topology>(Topology::build(320, sizes, verts));
    try {
        (void)ColorLayout::uniform(many, kMaxResolution);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("more than"), std::string::npos);
    }
}

TEST(Layout, EdgeResolutionDefaultsToLargerFace) {
    // Two quads sharing edge 1-4 at resolutions 2 and 8.
    auto t = std::make_shared<const Topology>(Topology::build(
        6, std::vector<uint32_t>{4, 4}, std::vector<uint32_t>{0, 1, 4, 3, 1, 2, 5, 4}));
    const auto l = ColorLayout::build(t, std::vector<uint32_t>{2, 8});
    EXPECT_EQ(l.edge_resolution(t->find_edge(1, 4)), 8u);
    EXPECT_EQ(l.edge_resolution(t->find_edge(0, 1)), 2u);
    EXPECT_EQ(l.edge_resolution(t->find_edge(2, 5)), 8u);
}

}  // namespace
}  // namespace meshcolors
