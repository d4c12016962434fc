// Local resolution readjustment: only the changed element's colors change, and raising a
// resolution keeps the evaluated function.

#include "meshcolors/core/resample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/mipmap.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

// Every color of `a` not belonging to `face`/`edge` equals the color at the same site in b.
void expect_untouched(const MeshColors& a, const MeshColors& b, SiteKind kind, uint32_t element) {
    for (uint64_t i = 0; i < a.num_colors(); ++i) {
        const ColorSite s = a.layout().locate(i);
        if (s.kind == kind && s.element == element) continue;
        const uint64_t j = b.layout().index_of(s);
        for (uint32_t c = 0; c < a.channels(); ++c)
            ASSERT_EQ(a.colors().get(i, c), b.colors().get(j, c)) << "color " << i;
    }
}

TEST(Resample, FaceChangeTouchesOnlyThatFace) {
    std::mt19937 rng(21);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const auto l = testing::random_layout(c.topology, rng, 6, false, false, Positioning::quad,
                                              FaceDivision::quads);
        const MeshColors mc = testing::random_colors(l, 3, ColorType::f16, rng);
        const uint32_t f = uint32_t(rng() % c.topology->num_faces());
        for (uint32_t r : {1u, 3u, 12u}) {
            const MeshColors changed = set_face_resolution(mc, f, r);
            EXPECT_EQ(changed.layout().face_resolution(f), r);
            EXPECT_EQ(changed.layout().edge_resolutions(), mc.layout().edge_resolutions());
            expect_untouched(mc, changed, SiteKind::face, f);
        }
    }
}

TEST(Resample, EdgeChangeTouchesOnlyThatEdge) {
    std::mt19937 rng(22);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const auto l = testing::random_layout(c.topology, rng, 6, false, true, Positioning::quad);
        const MeshColors mc = testing::random_colors(l, 1, ColorType::f32, rng);
        const uint32_t e = uint32_t(rng() % c.topology->num_edges());
        for (uint32_t r : {1u, 2u, 9u}) {
            const MeshColors changed = set_edge_resolution(mc, e, r);
            EXPECT_EQ(changed.layout().edge_resolution(e), r);
            EXPECT_EQ(changed.layout().face_resolutions(), mc.layout().face_resolutions());
            expect_untouched(mc, changed, SiteKind::edge, e);
        }
    }
}

TEST(Resample, RaisingKeepsTheFunction) {
    // Doubling a quad face's (or an edge's) resolution refines its lattice: the evaluated
    // colors stay the same everywhere.
    std::mt19937 rng(23);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        const MeshColors mc = testing::random_colors(ColorLayout::uniform(c.topology, 4), 1, ColorType::f32, rng);
        const uint32_t f = uint32_t(rng() % t.num_faces());
        const uint32_t e = t.face_edge(f, 0);
        const MeshColors finer = set_edge_resolution(set_face_resolution(mc, f, 8), e, 8);
        std::uniform_real_distribution<float> d(0.0f, 1.0f);
        for (int k = 0; k < 300; ++k) {
            FacePoint p{f, uint32_t(rng() % mc.layout().num_subfaces(f)), d(rng), d(rng)};
            if (t.face_size(f) == 3 && p.u + p.v > 1.0f) { p.u = 1 - p.u; p.v = 1 - p.v; }
            if (k < 40) p.v = 0.0f;  // on edge 0 too
            const float a = evaluate(mc, std::vector<FacePoint>{p})[0];
            const float b = evaluate(finer, std::vector<FacePoint>{p})[0];
            ASSERT_NEAR(a, b, 2e-5f) << "(" << p.sub << ", " << p.u << ", " << p.v << ")";
        }
    }
}

TEST(Resample, BadArgumentsGiveClearErrors) {
    const auto& c = loaded_cages().front();
    const MeshColors mc(ColorLayout::uniform(c.topology, 2), 1, ColorType::u8);
    EXPECT_THROW(set_face_resolution(mc, c.topology->num_faces(), 4), Error);
    EXPECT_THROW(set_face_resolution(mc, 0, 0), Error);
    EXPECT_THROW(set_edge_resolution(mc, 0, kMaxResolution + 1), Error);
    EXPECT_THROW(set_edge_resolution(mc, c.topology->num_edges(), 2), Error);
}

// --- Many faces at once (set_face_resolutions) -------------------------------------------

// A random third of the faces (at least one).
std::vector<uint32_t> random_selection(const Topology& t, std::mt19937& rng) {
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (rng() % 3 == 0) faces.push_back(f);
    if (faces.empty()) faces.push_back(uint32_t(rng() % t.num_faces()));
    return faces;
}

// Every color of `a` whose element is not touched by the selection (a face not selected,
// an edge of no selected face, every vertex) equals, bit for bit, the color at the same
// site of `b`.
void expect_away_from_selection_untouched(const MeshColors& a, const MeshColors& b,
                                          const std::vector<uint32_t>& faces) {
    const Topology& t = a.layout().topology();
    std::vector<uint8_t> face_sel(t.num_faces(), 0), edge_sel(t.num_edges(), 0);
    for (uint32_t f : faces) {
        face_sel[f] = 1;
        for (uint32_t k = 0; k < t.face_size(f); ++k) edge_sel[t.face_edge(f, k)] = 1;
    }
    std::vector<float> x(a.channels()), y(a.channels());
    for (uint64_t i = 0; i < a.num_colors(); ++i) {
        const ColorSite s = a.layout().locate(i);
        if ((s.kind == SiteKind::face && face_sel[s.element]) ||
            (s.kind == SiteKind::edge && edge_sel[s.element]))
            continue;
        const uint64_t j = b.layout().index_of(s);
        a.colors().get_color(i, x.data());
        b.colors().get_color(j, y.data());
        ASSERT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0)
            << "color " << i << " (" << int(s.kind) << " " << s.element << ")";
    }
}

// Both faces of every edge give bitwise the same color at canonical parameters, dyadic
// and not.
void expect_every_edge_continuous(const MeshColors& mc) {
    const ColorLayout& l = mc.layout();
    const Topology& t = l.topology();
    const uint32_t C = mc.channels();
    std::vector<float> first(C), other(C);
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        const auto ef = t.edge_faces(e);
        if (ef.size() < 2) continue;
        for (float param : {0.5f, 1.0f / 3.0f, 0.2f, 0.7071f, 0.95f}) {
            for (size_t k = 0; k < ef.size(); ++k) {
                const FacePoint p = testing::point_on_edge(l, ef[k].face, ef[k].corner, param);
                evaluate(mc, Span<const FacePoint>(&p, 1), Filter::linear,
                         k == 0 ? first.data() : other.data());
                if (k > 0)
                    ASSERT_EQ(std::memcmp(first.data(), other.data(), C * sizeof(float)), 0)
                        << "edge " << e << " at " << param << " from face " << ef[k].face;
            }
        }
    }
}

// Half a step of the storage type for values in [0, 1] (plus float evaluation noise).
float storage_rounding(ColorType type) {
    switch (type) {
        case ColorType::u8:
            return 0.5f / 255.0f;
        case ColorType::f16:
            return 1.0f / 4096.0f;  // half an ulp of [0.5, 1)
        default:
            return 0.0f;
    }
}

TEST(SetFaceResolutions, DoublingReproducesTheSurfaceAndKeepsTheRest) {
    std::mt19937 rng(31);
    size_t points = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        for (ColorType type : {ColorType::u8, ColorType::f16, ColorType::f32}) {
            SCOPED_TRACE(int(type));
            const FaceDivision division =
                type == ColorType::f16 ? FaceDivision::quads : FaceDivision::natural;
            const Positioning positioning =
                type == ColorType::u8 ? Positioning::triangle_pair : Positioning::quad;
            const auto l =
                testing::random_layout(c.topology, rng, 4, true, false, positioning, division);
            const MeshColors mc = testing::random_colors(l, 2, type, rng);
            const std::vector<uint32_t> faces = random_selection(t, rng);
            std::vector<uint32_t> doubled;
            for (uint32_t f : faces) doubled.push_back(2 * l.face_resolution(f));
            const MeshColors finer = set_face_resolutions(mc, faces, doubled);
            for (size_t i = 0; i < faces.size(); ++i)
                ASSERT_EQ(finer.layout().face_resolution(faces[i]), doubled[i]);
            expect_away_from_selection_untouched(mc, finer, faces);
            expect_every_edge_continuous(finer);
            // The old surface, everywhere (random points: not dyadic), within rounding. A
            // doubled face reproduces it where its new lattice resolves every edge it
            // blends towards: a face coarser than its edges carries their detail as a
            // Coons correction (edge detail times a linear ramp), which is bilinear on the
            // new cells of a bilinear quad when the old edge resolution is at most the new
            // face resolution, but not linear on the half-cells of triangles and triangle
            // pairs, which reproduce it only when the old face had no correction at all.
            std::vector<uint8_t> resolved(t.num_faces(), 1);
            for (uint32_t f : faces) {
                const bool bilinear =
                    l.face_shape(f) != FaceShape::triangle && l.positioning() == Positioning::quad;
                const uint32_t limit = (bilinear ? 2 : 1) * l.face_resolution(f);
                for (uint32_t k = 0; k < t.face_size(f); ++k)
                    if (l.edge_resolution(t.face_edge(f, k)) > limit) resolved[f] = 0;
            }
            std::uniform_real_distribution<float> d(0.0f, 1.0f);
            const float tol = storage_rounding(type);
            for (int k = 0; k < 200; ++k) {
                const uint32_t f =
                    k % 2 ? faces[rng() % faces.size()] : uint32_t(rng() % t.num_faces());
                if (!resolved[f]) continue;
                FacePoint p{f, uint32_t(rng() % l.num_subfaces(f)), d(rng), d(rng)};
                if (l.face_shape(f) == FaceShape::triangle && p.u + p.v > 1.0f) {
                    p.u = 1 - p.u;
                    p.v = 1 - p.v;
                }
                if (k % 7 == 0) p.v = 0.0f;  // on a face border too
                const std::vector<float> a = evaluate(mc, std::vector<FacePoint>{p});
                const std::vector<float> b = evaluate(finer, std::vector<FacePoint>{p});
                // Each resampled color is rounded once to the storage type; the new
                // evaluation combines them with its weights (Coons corrections make some
                // negative), so the bound is the rounding times the sum of |weights|.
                ColorWeights w;
                color_weights(finer.layout(), p, Filter::linear, w);
                float weight_sum = 0.0f;
                for (uint32_t q = 0; q < w.count; ++q) weight_sum += std::abs(w.weight[q]);
                for (size_t ch = 0; ch < a.size(); ++ch)
                    ASSERT_NEAR(a[ch], b[ch], tol * weight_sum + 2e-6f)
                        << "face " << f << " (" << p.sub << ", " << p.u << ", " << p.v
                        << "), resolution " << l.face_resolution(f) << " -> "
                        << finer.layout().face_resolution(f) << ", edge 0 "
                        << l.edge_resolution(t.face_edge(f, 0)) << " -> "
                        << finer.layout().edge_resolution(t.face_edge(f, 0));
                ++points;
            }
        }
    }
    EXPECT_GT(points, 30000u);
}

TEST(SetFaceResolutions, HalvingFiltersAndKeepsTheRest) {
    std::mt19937 rng(32);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        const auto l = testing::random_layout(c.topology, rng, 8, true, false, Positioning::quad);
        const MeshColors mc = testing::random_colors(l, 3, ColorType::f32, rng);
        const std::vector<uint32_t> faces = random_selection(t, rng);
        std::vector<uint32_t> halved;
        for (uint32_t f : faces) halved.push_back(std::max(1u, l.face_resolution(f) / 2));
        const MeshColors coarser = set_face_resolutions(mc, faces, halved);
        expect_away_from_selection_untouched(mc, coarser, faces);
        expect_every_edge_continuous(coarser);
        // Edges follow the layout's rule: the largest resolution of their faces.
        for (uint32_t e = 0; e < t.num_edges(); ++e) {
            uint32_t r = 1;
            for (const FaceCorner& fc : t.edge_faces(e))
                r = std::max(r, coarser.layout().face_resolution(fc.face));
            ASSERT_EQ(coarser.layout().edge_resolution(e), r) << "edge " << e;
        }
    }
}

TEST(SetFaceResolutions, HalvingEverythingIsTheMipMapFilter) {
    // Lowering every face by two is downsample() on every edge and face color (vertex
    // colors are kept: neighbouring faces share them).
    std::mt19937 rng(33);
    for (const auto* c : testing::strict_cages()) {
        SCOPED_TRACE(c->name);
        const Topology& t = *c->topology;
        const MeshColors mc =
            testing::random_colors(ColorLayout::uniform(c->topology, 4), 2, ColorType::f32, rng);
        std::vector<uint32_t> all(t.num_faces());
        for (uint32_t f = 0; f < t.num_faces(); ++f) all[f] = f;
        const MeshColors lowered = set_face_resolutions(mc, all, std::vector<uint32_t>{2});
        const MeshColors mip = downsample(mc);
        ASSERT_EQ(lowered.num_colors(), mip.num_colors());
        for (uint64_t i = 0; i < mip.num_colors(); ++i)
            for (uint32_t ch = 0; ch < 2; ++ch) {
                if (i < t.num_vertices())
                    ASSERT_EQ(lowered.colors().get(i, ch), mc.colors().get(i, ch));
                else
                    ASSERT_EQ(lowered.colors().get(i, ch), mip.colors().get(i, ch))
                        << "color " << i;
            }
    }
}

TEST(SetFaceResolutions, OneRebuildForEveryListedFace) {
    // The same result as changing the faces one at a time with the same edge rule, and a
    // single value applies to every listed face.
    std::mt19937 rng(34);
    const auto& c = loaded_cages().front();
    const MeshColors mc =
        testing::random_colors(ColorLayout::uniform(c.topology, 2), 1, ColorType::f32, rng);
    const std::vector<uint32_t> faces = {0, 1};
    const MeshColors both = set_face_resolutions(mc, faces, std::vector<uint32_t>{4});
    const MeshColors one_by_one = set_face_resolutions(
        set_face_resolutions(mc, std::vector<uint32_t>{0}, std::vector<uint32_t>{4}),
        std::vector<uint32_t>{1}, std::vector<uint32_t>{4});
    ASSERT_EQ(both.layout().face_resolutions(), one_by_one.layout().face_resolutions());
    ASSERT_EQ(both.layout().edge_resolutions(), one_by_one.layout().edge_resolutions());
    for (uint64_t i = 0; i < both.num_colors(); ++i)
        ASSERT_NEAR(both.colors().get(i, 0), one_by_one.colors().get(i, 0), 1e-6f) << i;
}

TEST(SetFaceResolutions, BadArgumentsGiveClearErrors) {
    const auto& c = loaded_cages().front();
    const MeshColors mc(ColorLayout::uniform(c.topology, 2), 1, ColorType::u8);
    const uint32_t F = c.topology->num_faces();
    auto message = [&](std::vector<uint32_t> faces, std::vector<uint32_t> res) {
        try {
            (void)set_face_resolutions(mc, faces, res);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({F}, {4}).find("face " + std::to_string(F)), std::string::npos);
    EXPECT_NE(message({0}, {0}).find("resolution 0"), std::string::npos);
    EXPECT_NE(message({0}, {kMaxResolution + 1}).find("outside"), std::string::npos);
    EXPECT_NE(message({0, 1}, {2, 4, 8}).find("3 resolutions for 2 faces"), std::string::npos);
    EXPECT_NE(message({0, 0}, {2, 4}).find("listed twice"), std::string::npos);
    EXPECT_EQ(message({0, 0}, {4, 4}), "no error");
    EXPECT_EQ(message({}, {4}), "no error");
}

TEST(ResolutionForColorCount, PowersOfTwoNearTheCount) {
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, 64.0), 8u);
    EXPECT_EQ(resolution_for_color_count(3, FaceDivision::natural, 32.0), 8u);
    EXPECT_EQ(resolution_for_color_count(5, FaceDivision::natural, 80.0), 8u);
    EXPECT_EQ(resolution_for_color_count(3, FaceDivision::quads, 48.0), 8u);
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, 0.0), 1u);
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, -1.0), 1u);
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, NAN), 1u);
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, 1e30), kMaxResolution);
    EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, 1e6, 100), 64u);
    for (uint32_t r = 1; r <= 1024; r *= 2)
        EXPECT_EQ(resolution_for_color_count(4, FaceDivision::natural, double(r) * r), r);
}

}  // namespace
}  // namespace meshcolors
