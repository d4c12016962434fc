// Mesh color textures: the emulated GPU lookup against the mesh colors' own evaluation on
// every level, continuity across every edge, the 4D coordinate identity, block placement,
// interpolated texels and errors.
//
// What the bilinear filter reproduces exactly (docs/atlas.md, "Exactness"):
//   - quads (Positioning::quad) and sub-faces of divided faces: everywhere, uniform or not;
//   - triangles: every lattice point, every edge on a block border, a lone triangle's
//     diagonal; a pair's shared diagonal at its lattice points only;
//   - elsewhere inside triangles (and triangle_pair quads) bilinear is not the per-cell
//     linear interpolation: the difference is fu fv (c00 + c11 - c10 - c01) in a cell, at
//     most a quarter of the cell's twist |c00 + c11 - c10 - c01|; tested as that bound.

#include "meshcolors/atlas/atlas.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {
namespace {

constexpr float kTol = 1e-5f;

// Random power-of-two face resolutions in [1, max_res], optionally random edge ones.
ColorLayout random_pow2_layout(std::shared_ptr<const Topology> t, std::mt19937& rng,
                               uint32_t min_log, uint32_t max_log, bool random_edges,
                               Positioning positioning, FaceDivision division) {
    std::uniform_int_distribution<uint32_t> d(min_log, max_log);
    std::vector<uint32_t> face(t->num_faces()), edge;
    for (auto& r : face) r = 1u << d(rng);
    if (random_edges) {
        edge.resize(t->num_edges());
        for (auto& r : edge) r = 1u << d(rng);
    }
    return ColorLayout::build(std::move(t), face, edge, positioning, division);
}

// Texel-space position of p at `level` (what the sampler computes before filtering).
glm::vec2 texel_position(const atlas::MeshColorAtlas& a, const FacePoint& p, uint32_t level) {
    const atlas::TexCoord4 t = a.coordinate(p);
    const float s = std::ldexp(1.0f, -int(level));
    return t.ts * s + t.td;
}

// Largest |c00 + c11 - c10 - c01| over channels of the bilinear cell that p falls in.
float cell_twist(const atlas::MeshColorAtlas& a, const FacePoint& p, uint32_t level) {
    const atlas::AtlasLevel& L = a.levels[level];
    const glm::vec2 x = texel_position(a, p, level) - 0.5f;
    auto at = [&](float fx, float fy, uint32_t c) {
        const uint32_t ix = uint32_t(std::clamp(fx, 0.0f, float(L.width - 1)));
        const uint32_t iy = uint32_t(std::clamp(fy, 0.0f, float(L.height - 1)));
        const float* page = a.page_texels(level, a.blocks[a.face_block[p.face] + p.sub].page);
        return page[(size_t(iy) * L.width + ix) * a.channels + c];
    };
    const float x0 = std::floor(x.x), y0 = std::floor(x.y);
    float twist = 0.0f;
    for (uint32_t c = 0; c < a.channels; ++c)
        twist = std::max(twist, std::fabs(at(x0, y0, c) + at(x0 + 1, y0 + 1, c) -
                                          at(x0 + 1, y0, c) - at(x0, y0 + 1, c)));
    return twist;
}

// The point of face f (or its sub-face) on its edge k at canonical parameter t (from the
// edge's lower vertex), from the conventions of layout.hpp.
FacePoint edge_point(const ColorLayout& l, uint32_t f, uint32_t k, float t) {
    const Topology& top = l.topology();
    const float s = top.face_edge_reversed(f, k) ? 1.0f - t : t;  // from corner k to k+1
    switch (l.face_shape(f)) {
        case FaceShape::quad: {
            const float uv[4][2] = {{s, 0}, {1, s}, {1 - s, 1}, {0, 1 - s}};
            return {f, 0, uv[k][0], uv[k][1]};
        }
        case FaceShape::triangle: {
            const float uv[3][2] = {{s, 0}, {1 - s, s}, {0, 1 - s}};
            return {f, 0, uv[k][0], uv[k][1]};
        }
        default: {
            const uint32_t n = top.face_size(f);
            if (s <= 0.5f) return {f, k, 2.0f * s, 0.0f};
            return {f, (k + 1) % n, 0.0f, 2.0f * (1.0f - s)};
        }
    }
}

struct RoundTrip {
    uint64_t exact = 0, bounded = 0;
};

// Compares sample_atlas with evaluate on every level at lattice points, edge points and
// random interior points of every block; returns how many points were checked each way.
RoundTrip check_round_trip(const MeshColors& base, const atlas::AtlasOptions& options,
                           std::mt19937& rng, bool uniform) {
    const atlas::MeshColorAtlas atlas = atlas::pack_atlas(base, options);
    RoundTrip counts;
    EXPECT_GE(atlas.levels.size(), 1u);
    std::vector<MeshColors> chain{base};
    for (size_t l = 1; l < atlas.levels.size(); ++l) chain.push_back(downsample(chain.back()));
    const uint32_t C = base.channels();
    std::vector<float> got(C), want(C);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const bool tri_pair_quads = base.layout().positioning() == Positioning::triangle_pair;
    for (uint32_t l = 0; l < atlas.levels.size(); ++l) {
        const MeshColors& mc = chain[l];
        size_t failures = 0;
        auto check = [&](const FacePoint& p, bool exact, const char* what) {
            atlas::sample_atlas(atlas, p, l, got.data());
            evaluate(mc, Span<const FacePoint>(&p, 1), Filter::linear, want.data());
            const float tol = exact ? kTol : 0.25f * cell_twist(atlas, p, l) + kTol;
            for (uint32_t c = 0; c < C; ++c) {
                if (std::fabs(got[c] - want[c]) <= tol) continue;
                if (++failures <= 5)
                    ADD_FAILURE() << what << " level " << l << " face " << p.face << " sub "
                                  << p.sub << " (" << p.u << ", " << p.v << ") channel " << c
                                  << ": atlas " << got[c] << ", mesh colors " << want[c]
                                  << " (tolerance " << tol << ")";
            }
            ++(exact ? counts.exact : counts.bounded);
        };
        for (const atlas::AtlasBlock& b : atlas.blocks) {
            const uint32_t B = b.resolution >> l;
            const float inv = 1.0f / float(B);
            const bool tri = b.shape == FaceShape::triangle;
            // Lattice points.
            for (uint32_t j = 0; j <= B; ++j)
                for (uint32_t i = 0; i + (tri ? j : 0) <= B; ++i)
                    check({b.face, b.sub, float(i) * inv, float(j) * inv}, true, "lattice");
            // Points on the border: every side of a quad or sub-face; for a triangle its
            // edges, of which the pair's diagonal is exact only at lattice points.
            const uint32_t sides = tri ? 3 : 4;
            for (uint32_t k = 0; k < sides; ++k) {
                bool diagonal = false;
                if (tri && b.partner != kInvalidIndex) {
                    const uint32_t a = b.corners[1], c = b.corners[2];
                    diagonal = (a + 1) % 3 == c ? k == a : k == c;
                }
                for (int q = 0; q < 4; ++q) {
                    const float s = unit(rng);
                    const float uv[4][2] = {{s, 0}, {1, s}, {1 - s, 1}, {0, 1 - s}};
                    const float tv[3][2] = {{s, 0}, {1 - s, s}, {0, 1 - s}};
                    const FacePoint p = tri ? FacePoint{b.face, 0, tv[k][0], tv[k][1]}
                                            : FacePoint{b.face, b.sub, uv[k][0], uv[k][1]};
                    check(p, !diagonal, diagonal ? "pair diagonal" : "edge");
                }
            }
            // Interior points.
            for (int q = 0; q < 6; ++q) {
                float u = unit(rng), v = unit(rng);
                if (tri && u + v > 1.0f) {
                    u = 1.0f - u;
                    v = 1.0f - v;
                }
                const bool exact = !tri && !tri_pair_quads;
                if (!exact && !uniform) continue;  // see the file comment
                check({b.face, b.sub, u, v}, exact, exact ? "interior" : "triangle interior");
            }
        }
    }
    return counts;
}

// Packing reports its progress (texels filled, non-decreasing, ending at the total of
// all levels' texels) and stops with Error(cancelled) when asked to.
TEST(AtlasProgress, ReportsEveryLevelAndCancels) {
    const AtlasCage& c = atlas_cage("cow");
    const MeshColors mc(ColorLayout::uniform(c.topology, 8), 3, ColorType::u8);
    std::vector<std::pair<uint64_t, uint64_t>> calls;
    atlas::AtlasOptions o;
    o.progress = [&](uint64_t done, uint64_t total) {
        calls.emplace_back(done, total);
        return true;
    };
    const atlas::MeshColorAtlas packed = atlas::pack_atlas(mc, o);
    uint64_t texels = 0;
    for (const atlas::AtlasLevelStats& s : packed.stats) texels += s.texels;
    ASSERT_EQ(calls.size(), packed.levels.size() + 1);
    EXPECT_EQ(calls.front().first, 0u);
    for (size_t k = 1; k < calls.size(); ++k) EXPECT_GT(calls[k].first, calls[k - 1].first);
    EXPECT_EQ(calls.back().first, texels);
    EXPECT_EQ(calls.back().second, texels);
    int left = 2;
    o.progress = [&](uint64_t, uint64_t) { return --left > 0; };
    try {
        atlas::pack_atlas(mc, o);
        ADD_FAILURE() << "packing went on after the callback said stop";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled) << e.what();
    }
}

TEST(AtlasRoundTrip, QuadsUniformEveryLevel) {
    std::mt19937 rng(1);
    const AtlasCage& c = atlas_cage("catmark_car");
    const MeshColors mc =
        random_mesh_colors(ColorLayout::uniform(c.topology, 8), 3, ColorType::f32, rng);
    const RoundTrip n = check_round_trip(mc, {}, rng, true);
    EXPECT_GT(n.exact, 100000u);
}

// Pages (AtlasOptions::max_height): every bundled cage, natural and divided, packed into
// pages of 32 x 32 texels, reproduces its mesh colors as the single-page atlas does: the
// same exactness and bounds, every level, points of every block (the sampler reads each
// point's own page).
TEST(AtlasRoundTrip, SmallPagesEveryCage) {
    std::mt19937 rng(31);
    atlas::AtlasOptions pages;
    pages.max_width = 32;
    pages.max_height = 32;
    int cages = 0;
    uint64_t exact = 0;
    for (const AtlasCage& c : atlas_cages()) {
        SCOPED_TRACE(c.name);
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const MeshColors mc =
                random_mesh_colors(ColorLayout::uniform(c.topology, 4, Positioning::quad, division),
                                   2, ColorType::f32, rng);
            exact += check_round_trip(mc, pages, rng, true).exact;
        }
        ++cages;
    }
    EXPECT_GT(cages, 100);
    EXPECT_GT(exact, 100000u);
}

TEST(AtlasRoundTrip, QuadsNonUniformFacesAndEdges) {
    std::mt19937 rng(2);
    for (const char* name : {"catmark_car", "catmark_torus", "catmark_edgecorner"}) {
        const AtlasCage& c = atlas_cage(name);
        for (bool random_edges : {false, true}) {
            const ColorLayout layout = random_pow2_layout(c.topology, rng, 1, 3, random_edges,
                                                          Positioning::quad, FaceDivision::natural);
            const MeshColors mc = random_mesh_colors(layout, 2, ColorType::f32, rng);
            check_round_trip(mc, {}, rng, false);
        }
    }
}

// Ribbons (blocks sharing rows as well as columns): the jittered torus packs as one regular
// grid; the emulated lookup still reproduces the mesh colors on every level, uniform and with
// random face and edge resolutions (where only the regular runs of equal B stack).
TEST(AtlasRoundTrip, RibbonsOnTheJitteredTorus) {
    std::mt19937 rng(12);
    const auto torus = jittered_torus(32, 24);
    const MeshColors mc =
        random_mesh_colors(ColorLayout::uniform(torus, 8), 3, ColorType::f32, rng);
    const RoundTrip n = check_round_trip(mc, {}, rng, true);
    EXPECT_GT(n.exact, 50000u);
    EXPECT_LT(atlas::pack_atlas(mc).stats[0].waste, 1.0 / 9.0) << "one-row strips' floor";
    for (bool random_edges : {false, true}) {
        const ColorLayout layout = random_pow2_layout(torus, rng, 1, 3, random_edges,
                                                      Positioning::quad, FaceDivision::natural);
        check_round_trip(random_mesh_colors(layout, 2, ColorType::f32, rng), {}, rng, false);
    }
}

// Degenerate edges (a NURBS pole repeats its vertex on two corners of each face around it):
// the packed blocks read the pole's color along them on every level, uniform and non-uniform,
// on a hand-made spindle and on the 8-patch NURBS sphere of data/nurbs.
TEST(AtlasRoundTrip, DegenerateEdgesAtPoles) {
    std::mt19937 rng(21);
    TopologyOptions poles;
    poles.allow_degenerate_edges = true;
    const auto spindle = std::make_shared<const Topology>(spindle_cage(6).topology(poles));
    const auto sphere =
        std::make_shared<const Topology>(io::read_cage(data_path("nurbs/sphere.obj")).topology());
    for (const auto& t : {spindle, sphere}) {
        ASSERT_GT(t->num_degenerate_edges(), 0u);
        check_round_trip(random_mesh_colors(ColorLayout::uniform(t, 8), 3, ColorType::f32, rng), {},
                         rng, true);
        for (bool random_edges : {false, true}) {
            const ColorLayout layout = random_pow2_layout(t, rng, 0, 3, random_edges,
                                                          Positioning::quad, FaceDivision::quads);
            check_round_trip(random_mesh_colors(layout, 2, ColorType::f32, rng), {}, rng, false);
        }
    }
}

TEST(AtlasRoundTrip, TrianglesOfTheCow) {
    std::mt19937 rng(3);
    const AtlasCage& c = atlas_cage("cow");
    const MeshColors mc =
        random_mesh_colors(ColorLayout::uniform(c.topology, 4), 3, ColorType::f32, rng);
    const RoundTrip n = check_round_trip(mc, {}, rng, true);
    EXPECT_GT(n.exact, 100000u);
    EXPECT_GT(n.bounded, 10000u);
}

TEST(AtlasRoundTrip, TrianglesNonUniform) {
    std::mt19937 rng(4);
    for (const char* name : {"loop_icosahedron", "loop_triangle_edgecorner", "catmark_rook"}) {
        const AtlasCage& c = atlas_cage(name);
        for (bool random_edges : {false, true}) {
            const ColorLayout layout = random_pow2_layout(c.topology, rng, 0, 3, random_edges,
                                                          Positioning::quad, FaceDivision::natural);
            check_round_trip(random_mesh_colors(layout, 1, ColorType::f32, rng), {}, rng, false);
        }
    }
}

TEST(AtlasRoundTrip, DividedFacesBothDivisions) {
    std::mt19937 rng(5);
    for (const char* name :
         {"catmark_nonquads", "bilinear_nonquads1", "catmark_pyramid", "catmark_val2_interior"}) {
        const AtlasCage& c = atlas_cage(name);
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const MeshColors uniform =
                random_mesh_colors(ColorLayout::uniform(c.topology, 8, Positioning::quad, division),
                                   3, ColorType::f32, rng);
            check_round_trip(uniform, {}, rng, true);
            const ColorLayout layout =
                random_pow2_layout(c.topology, rng, 1, 3, true, Positioning::quad, division);
            check_round_trip(random_mesh_colors(layout, 2, ColorType::f32, rng), {}, rng, false);
        }
    }
}

TEST(AtlasRoundTrip, TrianglePairPositioningBounded) {
    std::mt19937 rng(6);
    const AtlasCage& c = atlas_cage("catmark_torus");
    const MeshColors mc = random_mesh_colors(
        ColorLayout::uniform(c.topology, 4, Positioning::triangle_pair), 1, ColorType::f32, rng);
    const RoundTrip n = check_round_trip(mc, {}, rng, true);
    EXPECT_GT(n.bounded, 0u);
}

TEST(AtlasRoundTrip, SeparateBlocksAndNarrowTextures) {
    std::mt19937 rng(7);
    const AtlasCage& c = atlas_cage("catmark_pawn");
    const MeshColors mc =
        random_mesh_colors(ColorLayout::uniform(c.topology, 4), 3, ColorType::f32, rng);
    atlas::AtlasOptions separate;
    separate.share_edges = false;
    check_round_trip(mc, separate, rng, true);
    atlas::AtlasOptions narrow;
    narrow.max_width = 64;  // many shelves, strips cut at every shelf end
    const atlas::MeshColorAtlas a = atlas::pack_atlas(mc, narrow);
    EXPECT_LE(a.width(0), 64u);
    check_round_trip(mc, narrow, rng, true);
}

// 8-bit data: texels stay in [0, 1], lattice points are exact.
TEST(AtlasRoundTrip, EightBitColors) {
    std::mt19937 rng(8);
    for (const char* name : {"cow", "catmark_car", "loop_triangle_edgecorner"}) {
        const AtlasCage& c = atlas_cage(name);
        const MeshColors mc =
            random_mesh_colors(ColorLayout::uniform(c.topology, 4), 3, ColorType::u8, rng);
        const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
        for (const atlas::AtlasLevel& L : a.levels)
            for (float v : L.texels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << name;
        std::vector<float> got(3), want(3);
        for (const atlas::AtlasBlock& b : a.blocks) {
            if (b.shape == FaceShape::triangle && b.partner == kInvalidIndex) continue;  // shifted
            const uint32_t B = b.resolution;
            for (uint32_t j = 0; j <= B; ++j)
                for (uint32_t i = 0; i + (b.shape == FaceShape::triangle ? j : 0) <= B; ++i) {
                    const FacePoint p{b.face, b.sub, float(i) / float(B), float(j) / float(B)};
                    atlas::sample_atlas(a, p, 0, got.data());
                    evaluate(mc, Span<const FacePoint>(&p, 1), Filter::linear, want.data());
                    for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(got[ch], want[ch], kTol) << name;
                }
        }
    }
}

// A lone triangle's interpolated texels: exact diagonal for float data; for 8-bit data
// c3 is clamped to [0, 1] and c0 absorbs the excess where c0 is inside the block.
TEST(AtlasInterpolatedTexels, LoneTriangleDiagonal) {
    const std::vector<uint32_t> sizes = {3}, verts = {0, 1, 2};
    auto t = std::make_shared<const Topology>(Topology::build(3, sizes, verts));
    const ColorLayout layout = ColorLayout::uniform(t, 4);
    for (ColorType type : {ColorType::f32, ColorType::u8}) {
        MeshColors mc(layout, 1, type);
        // Edge 1 (corners 1-2, the diagonal: the triangle has no boundary edge it prefers
        // over the others, all are boundary; any diagonal works) bright, the rest dark.
        for (uint64_t i = 0; i < mc.num_colors(); ++i) mc.colors().set(i, 0, 0.0f);
        const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
        ASSERT_EQ(a.blocks.size(), 1u);
        const atlas::AtlasBlock& b = a.blocks[0];
        // Light the diagonal's edge and its two corners.
        const uint32_t cd1 = b.corners[1], cd2 = b.corners[2];
        const uint32_t e = t->face_edge(0, (cd1 + 1) % 3 == cd2 ? cd1 : cd2);
        for (uint32_t v : t->edge_vertices(e)) mc.colors().set(v, 0, 1.0f);
        for (uint32_t k = 0; k + 1 < layout.edge_resolution(e); ++k)
            mc.colors().set(layout.edge_color_index(e, k), 0, 1.0f);
        const atlas::MeshColorAtlas lit = atlas::pack_atlas(mc);
        float lo = 1.0f, hi = 0.0f;
        for (float v : lit.levels[0].texels) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        if (type == ColorType::u8) {
            EXPECT_GE(lo, 0.0f);
            EXPECT_LE(hi, 1.0f);
        } else {
            EXPECT_FLOAT_EQ(hi, 2.0f);  // c3 = 1 + 1 - 0, unclamped
        }
        // Along the diagonal: exact for float data; for 8-bit data exact where c0 could
        // absorb the excess (the inner cells), within excess / 4 in the two end cells.
        std::vector<float> got(1), want(1);
        for (int q = 1; q < 64; ++q) {
            const float s = float(q) / 64.0f;
            const FacePoint p = edge_point(layout, 0, (cd1 + 1) % 3 == cd2 ? cd1 : cd2, s);
            atlas::sample_atlas(lit, p, 0, got.data());
            evaluate(mc, Span<const FacePoint>(&p, 1), Filter::linear, want.data());
            const bool end_cell = s < 0.25f || s > 0.75f;
            const float tol = type == ColorType::u8 && end_cell ? 0.25f : kTol;
            EXPECT_NEAR(got[0], want[0], tol) << to_string(type) << " s " << s;
        }
    }
}

// 8-bit textures: a lone triangle's diagonal is the edge whose interpolated texels stay in
// [0, 1] where one does, so nothing is shifted and the filter matches everywhere. Colors
// 0.2 + 0.8 (w0 + w2): across edge 2-0 (the diagonal the triangle would take without
// colors: all its edges are boundary, the last one wins) the extrapolation exceeds 1.
TEST(AtlasInterpolatedTexels, EightBitDiagonalNeedsNoShift) {
    const std::vector<uint32_t> sizes = {3}, verts = {0, 1, 2};
    auto t = std::make_shared<const Topology>(Topology::build(3, sizes, verts));
    const ColorLayout layout = ColorLayout::uniform(t, 8);
    MeshColors mc(layout, 1, ColorType::u8);
    for (uint64_t i = 0; i < mc.num_colors(); ++i) {
        const FacePoint p = layout.site_point(layout.locate(i));
        mc.colors().set(i, 0, 0.2f + 0.8f * (1.0f - p.u));
    }
    const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
    ASSERT_EQ(a.blocks.size(), 1u);
    const auto& c = a.blocks[0].corners;
    EXPECT_NE(c[0], 1u) << "the diagonal should not be edge 2-0";
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    for (int q = 0; q < 2000; ++q) {
        float u = d(rng), v = d(rng);
        if (u + v > 1.0f) {
            u = 1.0f - u;
            v = 1.0f - v;
        }
        const FacePoint p{0, 0, u, v};
        float got, want;
        atlas::sample_atlas(a, p, 0, &got);
        evaluate(mc, Span<const FacePoint>(&p, 1), Filter::linear, &want);
        EXPECT_NEAR(got, want, 1.0f / 255.0f) << "u " << u << " v " << v;
    }
}

TEST(AtlasContinuity, EveryEdgeFromBothFacesEveryLevel) {
    std::mt19937 rng(9);
    for (const char* name : {"cow", "catmark_car", "catmark_nonquads", "catmark_pyramid",
                             "loop_icosahedron", "catmark_rook"}) {
        const AtlasCage& c = atlas_cage(name);
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const ColorLayout layout =
                random_pow2_layout(c.topology, rng, 0, 3, false, Positioning::quad, division);
            const MeshColors mc = random_mesh_colors(layout, 2, ColorType::f32, rng);
            const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
            const Topology& t = *c.topology;
            std::uniform_real_distribution<float> unit(0.0f, 1.0f);
            float worst = 0.0f;
            uint64_t checked = 0;
            for (uint32_t l = 0; l < a.levels.size(); ++l) {
                for (uint32_t e = 0; e < t.num_edges(); ++e) {
                    const auto faces = t.edge_faces(e);
                    if (faces.size() < 2) continue;
                    for (int q = 0; q < 5; ++q) {
                        const float s = q == 0 ? 0.5f : unit(rng);
                        float first[2], other[2];
                        atlas::sample_atlas(
                            a, edge_point(layout, faces[0].face, faces[0].corner, s), l, first);
                        for (size_t k = 1; k < faces.size(); ++k) {
                            atlas::sample_atlas(
                                a, edge_point(layout, faces[k].face, faces[k].corner, s), l, other);
                            for (int ch = 0; ch < 2; ++ch)
                                worst = std::max(worst, std::fabs(first[ch] - other[ch]));
                            ++checked;
                        }
                    }
                }
            }
            EXPECT_LE(worst, 1e-6f) << name << " " << to_string(division);
            EXPECT_GT(checked, 0u);
        }
    }
}

// At every level, every block's origin is origin_s / 2^l + origin_d, and the coordinate
// of every lattice point lands on a texel centre of its own block.
TEST(AtlasCoordinates, FourDimensionalIdentityEveryLevel) {
    std::mt19937 rng(10);
    for (const char* name : {"cow", "catmark_car", "catmark_nonquads"}) {
        const AtlasCage& c = atlas_cage(name);
        const ColorLayout layout = random_pow2_layout(c.topology, rng, 2, 4, false,
                                                      Positioning::quad, FaceDivision::natural);
        const atlas::MeshColorAtlas a = atlas::pack_atlas(MeshColors(layout, 1, ColorType::f32));
        ASSERT_GE(a.levels.size(), 2u) << name;  // B >= 2 for sub-faces of R = 4
        for (uint32_t l = 0; l < a.levels.size(); ++l) {
            const uint32_t step = 1u << l;
            for (const atlas::AtlasBlock& b : a.blocks) {
                ASSERT_EQ(b.origin_s.x % step, 0u);
                ASSERT_EQ(b.origin_s.y % step, 0u);
                ASSERT_EQ(b.resolution % step, 0u);
                const uint32_t B = b.resolution >> l;
                const float ox = float((b.origin_s.x >> l) + b.origin_d.x);
                const float oy = float((b.origin_s.y >> l) + b.origin_d.y);
                const bool tri = b.shape == FaceShape::triangle;
                for (uint32_t j = 0; j <= B; ++j)
                    for (uint32_t i = 0; i + (tri ? j : 0) <= B; ++i) {
                        const FacePoint p{b.face, b.sub, float(i) / float(B), float(j) / float(B)};
                        const glm::vec2 x = texel_position(a, p, l) - glm::vec2(ox, oy) - 0.5f;
                        ASSERT_NEAR(x.x, std::round(x.x), 1e-3f) << name << " level " << l;
                        ASSERT_NEAR(x.y, std::round(x.y), 1e-3f) << name << " level " << l;
                        ASSERT_GE(std::round(x.x), 0.0f);
                        ASSERT_LE(std::round(x.x), float(B));
                        ASSERT_GE(std::round(x.y), 0.0f);
                        ASSERT_LE(std::round(x.y), float(B));
                    }
                EXPECT_LE(ox + float(B) + 1.0f, float(a.width(l)));
                EXPECT_LE(oy + float(B) + 1.0f, float(a.height(l)));
            }
        }
    }
}

// Blocks never overlap: every texel a block uses off its shareable border belongs to that
// block alone, and border texels are shared only between blocks that have them on their
// borders (the shared edge columns). A block uses its whole (B+1)^2 square, except a lone
// triangle: its staircase and the interpolated texels beyond its diagonal (its legs are its
// border), which leaves room for a twin turned half a turn beside it.
TEST(AtlasPlacement, BlocksNeverOverlap) {
    std::mt19937 rng(11);
    size_t twins = 0;
    for (const char* name : {"cow", "catmark_car", "catmark_nonquads", "catmark_val2_foldover",
                             "loop_triangle_edgeonly", "loop_nonman_verts"}) {
        const AtlasCage& c = atlas_cage(name);
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const ColorLayout layout =
                random_pow2_layout(c.topology, rng, 1, 3, false, Positioning::quad, division);
            const atlas::MeshColorAtlas a =
                atlas::pack_atlas(MeshColors(layout, 1, ColorType::f32));
            for (const atlas::AtlasBlock& b : a.blocks) twins += b.twin != kInvalidIndex;
            expect_blocks_inside_their_pages(a, name);
        }
    }
    EXPECT_GT(twins, 10u) << "the cages above have lone triangles to twin";
}

TEST(AtlasLevels, StopWhereTheSmallestBlockReachesOne) {
    const AtlasCage& c = atlas_cage("catmark_car");
    std::vector<uint32_t> res(c.topology->num_faces(), 8);
    res[5] = 2;  // one small face: blocks of B = 8 and its B = 8 neighbours... and B = 2
    const ColorLayout layout = ColorLayout::build(c.topology, res);
    const MeshColors mc(layout, 1, ColorType::f32);
    const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
    uint32_t smallest = kMaxResolution;
    for (const atlas::AtlasBlock& b : a.blocks) smallest = std::min(smallest, b.resolution);
    uint32_t expected = 1;
    while ((1u << expected) <= smallest) ++expected;
    EXPECT_EQ(a.levels.size(), expected);
    atlas::AtlasOptions two;
    two.levels = 1;
    EXPECT_EQ(atlas::pack_atlas(mc, two).levels.size(), 1u);
    // Level sizes shrink, and the statistics count the level's own colors.
    for (size_t l = 1; l < a.levels.size(); ++l) {
        EXPECT_LT(a.width(uint32_t(l)), a.width(uint32_t(l - 1)));
        EXPECT_LT(a.stats[l].unique_colors, a.stats[l - 1].unique_colors);
    }
}

TEST(AtlasErrors, NonPowerOfTwoNamesTheFace) {
    const AtlasCage& c = atlas_cage("catmark_cube");
    std::vector<uint32_t> res(c.topology->num_faces(), 4);
    res[3] = 3;
    const MeshColors mc(ColorLayout::build(c.topology, res), 1, ColorType::f32);
    try {
        atlas::pack_atlas(mc);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("face 3"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("power"), std::string::npos) << e.what();
    }
    std::vector<uint32_t> edges(c.topology->num_edges(), 4);
    edges[2] = 6;
    const MeshColors me(ColorLayout::build(c.topology, std::vector<uint32_t>(6, 4), edges), 1,
                        ColorType::f32);
    try {
        atlas::pack_atlas(me);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("edge 2 (of face"), std::string::npos) << e.what();
    }
}

TEST(AtlasErrors, LevelsWidthAndSampling) {
    const AtlasCage& c = atlas_cage("catmark_cube");
    const MeshColors mc(ColorLayout::uniform(c.topology, 4), 1, ColorType::f32);
    atlas::AtlasOptions too_many;
    too_many.levels = 4;  // B = 4 allows 3
    EXPECT_THROW(atlas::pack_atlas(mc, too_many), Error);
    atlas::AtlasOptions narrow;
    narrow.max_width = 4;  // a block needs 5
    try {
        atlas::pack_atlas(mc, narrow);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("face 0"), std::string::npos) << e.what();
    }
    const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
    float out[1];
    EXPECT_THROW(atlas::sample_atlas(a, {0, 0, 0.5f, 0.5f}, 3, out), Error);
    EXPECT_THROW(atlas::level_top_down(a, 3), Error);
}

TEST(AtlasImages, TopDownFlipsRows) {
    std::mt19937 rng(12);
    const AtlasCage& c = atlas_cage("catmark_cube");
    const MeshColors mc =
        random_mesh_colors(ColorLayout::uniform(c.topology, 2), 3, ColorType::f32, rng);
    const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
    const std::vector<float> img = atlas::level_top_down(a, 0);
    const atlas::AtlasLevel& L = a.levels[0];
    ASSERT_EQ(img.size(), L.texels.size());
    for (uint32_t y = 0; y < L.height; ++y)
        for (uint32_t x = 0; x < L.width * 3; ++x)
            ASSERT_EQ(img[size_t(L.height - 1 - y) * L.width * 3 + x],
                      L.texels[size_t(y) * L.width * 3 + x]);
}

}  // namespace
}  // namespace meshcolors::testing
