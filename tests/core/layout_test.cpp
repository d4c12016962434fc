// Color layout: exact counts against brute force over the lattice and the paper's closed
// forms, index <-> site bijection, and the placement of every color, over every bundled
// cage.

#include "meshcolors/core/layout.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

// Counts by brute force: every lattice point of every face (borders included) is named
// by where it lies on the cage — a vertex, an edge with its canonical rational parameter,
// or a point inside one face (a divided face's spokes and centroid named once) — with no
// use of the layout's formulas. The distinct named points that hold a color (vertices,
// interior points, and edge points on the edge's own lattice) are exactly the layout's
// colors.
uint64_t brute_force_count(const Topology& t, uint32_t R, FaceDivision division) {
    std::set<std::tuple<int, uint64_t, uint64_t, uint64_t, uint64_t>> keys;
    const uint64_t r = R;
    auto edge_key = [&](uint32_t f, uint32_t k, uint64_t step, uint64_t steps) {
        // step of steps along face f's edge k from its corner k; the edge has R intervals.
        const uint64_t canon = t.face_edge_reversed(f, k) ? steps - step : step;
        if ((canon * r) % steps != 0) return;  // between the edge's lattice points
        keys.insert({1, t.face_edge(f, k), canon * r / steps, 0, 0});
    };
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const uint32_t n = t.face_size(f);
        const bool tri = n == 3 && division == FaceDivision::natural;
        if (n == 4 || tri) {
            for (uint64_t j = 0; j <= r; ++j)
                for (uint64_t i = 0; i <= r; ++i) {
                    if (tri && i + j > r) continue;
                    const bool corner = tri ? (j == 0 && (i == 0 || i == r)) || j == r
                                            : (i == 0 || i == r) && (j == 0 || j == r);
                    if (corner) {
                        const uint32_t c = tri ? (j == r   ? 2
                                                  : i == r ? 1
                                                           : 0)
                                               : (j == 0 ? (i == 0 ? 0 : 1) : (i == r ? 2 : 3));
                        keys.insert({0, t.face_vertex(f, c), 0, 0, 0});
                    } else if (j == 0)
                        edge_key(f, 0, i, r);
                    else if (tri && i + j == r)
                        edge_key(f, 1, j, r);
                    else if (tri && i == 0)
                        edge_key(f, 2, r - j, r);
                    else if (!tri && i == r)
                        edge_key(f, 1, j, r);
                    else if (!tri && j == r)
                        edge_key(f, 2, r - i, r);
                    else if (!tri && i == 0)
                        edge_key(f, 3, r - j, r);
                    else
                        keys.insert({2, f, 0, i, j});
                }
            continue;
        }
        // Divided: sub-face k has corners vertex k, mid of edge k, centroid, mid of edge k-1.
        const uint64_t S = (r + 1) / 2;
        for (uint32_t k = 0; k < n; ++k)
            for (uint64_t j = 0; j <= S; ++j)
                for (uint64_t i = 0; i <= S; ++i) {
                    if (i == 0 && j == 0)
                        keys.insert({0, t.face_vertex(f, k), 0, 0, 0});
                    else if (j == 0)
                        edge_key(f, k, i, 2 * S);
                    else if (i == 0)
                        edge_key(f, (k + n - 1) % n, 2 * S - j, 2 * S);
                    else if (i == S && j == S)
                        keys.insert({2, f, n, 0, 0});  // centroid
                    else if (i == S)
                        keys.insert({2, f, k, S, j});  // spoke k
                    else if (j == S)
                        keys.insert({2, f, (k + n - 1) % n, S, i});  // spoke k-1
                    else
                        keys.insert({2, f, k, i, j});
                }
    }
    // Isolated vertices hold a color too.
    for (uint32_t v = 0; v < t.num_vertices(); ++v) keys.insert({0, v, 0, 0, 0});
    return keys.size();
}

TEST(Layout, CountsEqualDistinctLatticePointsOnEveryCage) {
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        for (FaceDivision div : {FaceDivision::natural, FaceDivision::quads}) {
            bool divided = false;
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                const uint32_t n = t.face_size(f);
                divided |= n != 4 && (n != 3 || div == FaceDivision::quads);
            }
            for (uint32_t R : {1u, 2u, 3u, 4u, 5u, 6u, 8u}) {
                // Odd R on divided faces: their half-edge lattice points fall between the
                // edge's colors, which only the edge's own lattice names.
                if (divided && R % 2 == 1 && R > 1) continue;
                SCOPED_TRACE(R);
                const auto l = ColorLayout::uniform(c.topology, R, Positioning::quad, div);
                EXPECT_EQ(l.num_colors(), brute_force_count(t, R, div));
            }
        }
    }
}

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
            EXPECT_EQ(l.num_vertex_colors(), V);
            EXPECT_EQ(l.num_edge_colors(), E * (r - 1));
            EXPECT_EQ(l.num_colors(),
                      l.num_vertex_colors() + l.num_edge_colors() + l.num_face_colors());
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
            const auto l = trial == 0
                               ? ColorLayout::uniform(c.topology, 6)
                               : testing::random_layout(
                                     c.topology, rng, 9, false, true, Positioning::quad,
                                     trial == 2 ? FaceDivision::quads : FaceDivision::natural);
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
            for (uint32_t v = 0; v < t.num_vertices(); ++v)
                mark(l.index_of({SiteKind::vertex, v, 0, 0, 0}));
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                for (uint32_t k = 1; k < l.edge_resolution(e); ++k)
                    mark(l.index_of({SiteKind::edge, e, 0, k, 0}));
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                const uint32_t n = t.face_size(f), R = l.face_resolution(f);
                if (l.face_shape(f) == FaceShape::quad) {
                    for (uint32_t j = 1; j < R; ++j)
                        for (uint32_t i = 1; i < R; ++i)
                            mark(l.index_of({SiteKind::face, f, 0, i, j}));
                } else if (l.face_shape(f) == FaceShape::triangle) {
                    for (uint32_t j = 1; j < R; ++j)
                        for (uint32_t i = 1; i + j < R; ++i)
                            mark(l.index_of({SiteKind::face, f, 0, i, j}));
                } else {
                    const uint32_t S = (R + 1) / 2;
                    mark(l.index_of({SiteKind::face, f, 0, S, S}));
                    for (uint32_t k = 0; k < n; ++k) {
                        for (uint32_t m = 1; m < S; ++m)
                            mark(l.index_of({SiteKind::face, f, k, S, m}));
                        for (uint32_t j = 1; j < S; ++j)
                            for (uint32_t i = 1; i < S; ++i)
                                mark(l.index_of({SiteKind::face, f, k, i, j}));
                    }
                }
            }
            for (uint64_t i = 0; i < seen.size(); ++i)
                ASSERT_EQ(seen[i], 1) << "index " << i << " never named";
        }
    }
}

TEST(Layout, ColorsSitAtTheirSites) {
    // Evaluating at a color's own site returns that color (interpolation property).
    std::mt19937 rng(11);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        for (Positioning pos : {Positioning::quad, Positioning::triangle_pair}) {
            const auto l = testing::random_layout(
                c.topology, rng, 8, false, true, pos,
                pos == Positioning::quad ? FaceDivision::quads : FaceDivision::natural);
            const MeshColors mc = testing::random_colors(l, 2, ColorType::f32, rng);
            ColorWeights w;
            for (uint64_t i = 0; i < l.num_colors(); ++i) {
                const FacePoint p = l.site_point(l.locate(i));
                if (p.face == kInvalidIndex) continue;  // unused vertex
                for (Filter filter : {Filter::nearest, Filter::linear}) {
                    color_weights(l, p, filter, w);
                    float value = 0.0f;
                    for (uint32_t k = 0; k < w.count; ++k)
                        value += w.weight[k] * mc.colors().get(w.index[k], 0);
                    ASSERT_NEAR(value, mc.colors().get(i, 0), 2e-5f)
                        << "color " << i << " filter " << to_string(filter);
                }
            }
        }
    }
}

// The two face divisions differ only on triangles: on a cage without one they are the
// same lattice (face shapes, sub-faces, offsets, every color's site, the weights of every
// point), so colors of either fit a surface of the other (divisions_agree). On a cage with
// a triangle they are two lattices, and divisions_agree says so.
TEST(Layout, DivisionsAgreeExactlyOnCagesWithoutTriangles) {
    uint32_t without = 0, with = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        bool triangles = false;
        for (uint32_t f = 0; f < t.num_faces(); ++f) triangles |= t.face_size(f) == 3;
        for (FaceDivision d : {FaceDivision::natural, FaceDivision::quads})
            EXPECT_TRUE(divisions_agree(t, d, d));
        ASSERT_EQ(divisions_agree(t, FaceDivision::natural, FaceDivision::quads), !triangles);
        ASSERT_EQ(divisions_agree(t, FaceDivision::quads, FaceDivision::natural), !triangles);
        if (triangles) {
            ++with;
            EXPECT_NE(ColorLayout::uniform(c.topology, 4, Positioning::quad, FaceDivision::natural)
                          .num_colors(),
                      ColorLayout::uniform(c.topology, 4, Positioning::quad, FaceDivision::quads)
                          .num_colors());
            continue;
        }
        ++without;
        for (int trial = 0; trial < 3; ++trial) {
            // The same resolutions under both divisions (one seed per trial).
            auto make = [&](FaceDivision d) {
                std::mt19937 rng(100 + trial);
                return trial == 0 ? ColorLayout::uniform(c.topology, 5, Positioning::quad, d)
                                  : testing::random_layout(c.topology, rng, 9, trial == 2, true,
                                                           Positioning::quad, d);
            };
            const ColorLayout n = make(FaceDivision::natural), q = make(FaceDivision::quads);
            ASSERT_EQ(n.num_colors(), q.num_colors());
            ASSERT_EQ(n.num_edge_colors(), q.num_edge_colors());
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                ASSERT_EQ(n.edge_color_offset(e), q.edge_color_offset(e)) << "edge " << e;
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                ASSERT_EQ(n.face_shape(f), q.face_shape(f)) << "face " << f;
                ASSERT_EQ(n.face_color_offset(f), q.face_color_offset(f)) << "face " << f;
                ASSERT_EQ(n.face_color_count(f), q.face_color_count(f)) << "face " << f;
                ASSERT_EQ(n.num_subfaces(f), q.num_subfaces(f)) << "face " << f;
                ASSERT_EQ(n.lattice_resolution(f), q.lattice_resolution(f)) << "face " << f;
            }
            for (uint64_t i = 0; i < n.num_colors(); ++i) {
                const ColorSite s = n.locate(i);
                ASSERT_TRUE(s == q.locate(i)) << "color " << i;
                const FacePoint a = n.site_point(s), b = q.site_point(s);
                ASSERT_TRUE(a.face == b.face && a.sub == b.sub && a.u == b.u && a.v == b.v)
                    << "color " << i;
            }
            // The same colors evaluate to the same bits at the same points, both filters.
            std::mt19937 rng(200 + trial);
            const MeshColors cn = testing::random_colors(n, 3, ColorType::u8, rng);
            MeshColors cq(q, 3, ColorType::u8);
            std::copy(cn.colors().data(), cn.colors().data() + cn.colors().size_bytes(),
                      cq.colors().data());
            std::uniform_real_distribution<float> d(0.0f, 1.0f);
            std::vector<FacePoint> points;
            for (int k = 0; k < 500; ++k) {
                const uint32_t f = uint32_t(rng() % t.num_faces());
                points.push_back({f, uint32_t(rng() % n.num_subfaces(f)), d(rng), d(rng)});
            }
            for (Filter filter : {Filter::nearest, Filter::linear}) {
                const std::vector<float> en = evaluate(cn, points, filter);
                const std::vector<float> eq = evaluate(cq, points, filter);
                ASSERT_EQ(en, eq) << to_string(filter);
            }
        }
    }
    EXPECT_GT(without, 50u);  // most OpenSubdiv shapes
    EXPECT_GT(with, 10u);     // the cow, loop_*, catmark_nonquads, ...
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
