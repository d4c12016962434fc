// Embree scenes against OpenSubdiv: hits land on the limit surface at the hit's own
// (face, sub, u, v) on smooth Catmull-Clark cages (quads and N-gons, so Embree's sub-patch
// encoding is decoded right), Loop and bilinear grids map hits back to their faces, normals
// point out of the model, and where Embree's rules differ from OpenSubdiv's (semi-sharp
// creases, Chaikin) the difference shows, and disappears with exact_limit.

#include "meshcolors/rt/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

struct Agreement {
    uint32_t rays = 0, misses = 0, wrong_face = 0;
    double max_distance = 0.0;    // hit position to the limit at the hit's face point / diag
    double min_normal_dot = 1.0;  // hit normal against the outward limit normal
};

// Shoots rays at random face points along their normals and compares hits with OpenSubdiv.
Agreement agreement(const testing::LoadedSurface& s, const rt::SceneOptions& options) {
    const rt::Scene scene = rt::Scene::build(s.cage, *s.surface, options);
    const Topology& t = *s.surface->topology();
    const double diag = testing::diagonal(s.cage);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> param(0.15f, 0.85f);
    Agreement a;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (s.surface->is_hole(f)) continue;
        const bool triangle = t.face_size(f) == 3 && s.surface->division() == FaceDivision::natural;
        for (uint32_t sub = 0; sub < s.surface->num_subfaces(f); ++sub)
            for (int k = 0; k < 3; ++k) {
                FacePoint p{f, sub, param(rng), param(rng)};
                if (triangle && p.u + p.v > 0.9f) p.v = 0.9f - p.u;
                const subdiv::LimitPoint lp = s.surface->evaluate(std::vector<FacePoint>{p})[0];
                const glm::dvec3 out = lp.normal * scene.orientation();
                const rt::Hit h = scene.intersect(lp.position + out * (0.002 * diag), -out);
                ++a.rays;
                if (!h.hit) {
                    ++a.misses;
                    continue;
                }
                if (h.point.face != p.face || h.point.sub != p.sub) {
                    ++a.wrong_face;
                    continue;
                }
                const subdiv::LimitPoint lh =
                    s.surface->evaluate(std::vector<FacePoint>{h.point})[0];
                a.max_distance =
                    std::max(a.max_distance, glm::length(lh.position - h.position) / diag);
                a.min_normal_dot =
                    std::min(a.min_normal_dot, glm::dot(h.normal, lh.normal * scene.orientation()));
            }
    }
    return a;
}

std::unique_ptr<testing::LoadedSurface> shape(const std::string& name) {
    return testing::load_surface(testing::data_path("opensubdiv-shapes/" + name + ".obj"));
}

// Tessellation level 32: chords deviate from the limit by ~1e-4 of the diagonal.
constexpr double kLimitTolerance = 5e-4;

TEST(SceneTest, EmbreeHitsLieOnOpenSubdivsLimitOnSmoothCatmarkCages) {
    for (const char* name : {"catmark_cube", "catmark_torus", "catmark_nonquads", "catmark_pyramid",
                             "catmark_pole8", "catmark_bishop"}) {
        SCOPED_TRACE(name);
        const auto s = shape(name);
        ASSERT_TRUE(s);
        rt::SceneOptions o;
        o.tessellation_level = 32;
        const Agreement a = agreement(*s, o);
        EXPECT_GE(a.rays, 18u);
        EXPECT_EQ(a.misses, 0u);
        // Rays aimed near a face's border may land on the neighbour on thin shapes.
        EXPECT_LE(a.wrong_face, a.rays / 50);
        EXPECT_LT(a.max_distance, kLimitTolerance);
        EXPECT_GT(a.min_normal_dot, 0.98);
    }
}

TEST(SceneTest, NonQuadSubPatchesDecodeToTheCoresSubFaces) {
    // catmark_nonquads has triangles and N-gons: each sub-face must be hit as itself.
    const auto s = shape("catmark_nonquads");
    rt::SceneOptions o;
    o.tessellation_level = 16;
    const Agreement a = agreement(*s, o);
    EXPECT_EQ(a.wrong_face, 0u);
    EXPECT_LT(a.max_distance, 2e-3);
}

TEST(SceneTest, EmbreeFacePointDecoding) {
    // Quads pass through; other faces: sub-patch 4*floor(V/2) + floor(U/2), local - 0.5.
    const FacePoint q = rt::embree_face_point(4, 7, 0.25f, 0.75f);
    EXPECT_EQ(q.face, 7u);
    EXPECT_EQ(q.sub, 0u);
    EXPECT_EQ(q.u, 0.25f);
    EXPECT_EQ(q.v, 0.75f);
    const FacePoint p = rt::embree_face_point(5, 3, 2.75f, 2.5f);  // l = 1, h = 1
    EXPECT_EQ(p.sub, 4u + 1u > 4u ? 4u : 5u);                      // clamped to N - 1
    const FacePoint t = rt::embree_face_point(6, 3, 4.5f + 0.25f, 0.5f + 0.75f);
    EXPECT_EQ(t.sub, 2u);
    EXPECT_FLOAT_EQ(t.u, 0.25f);
    EXPECT_FLOAT_EQ(t.v, 0.75f);
}

TEST(SceneTest, LoopAndBilinearGridsMapHitsToTheirFaces) {
    for (const char* name :
         {"loop_cube", "loop_icosahedron", "bilinear_cube", "bilinear_nonquads0"}) {
        SCOPED_TRACE(name);
        const auto s = shape(name);
        ASSERT_TRUE(s);
        rt::SceneOptions o;
        o.tessellation_level = 32;
        const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, o);
        EXPECT_FALSE(scene.stats().embree_subdivision);
        EXPECT_GT(scene.stats().grid_vertices, 0u);
        const Agreement a = agreement(*s, o);
        EXPECT_EQ(a.misses, 0u);
        EXPECT_LE(a.wrong_face, a.rays / 50);
        EXPECT_LT(a.max_distance, kLimitTolerance);
        EXPECT_GT(a.min_normal_dot, 0.98);
    }
}

TEST(SceneTest, TheSpotCowIsALoopGrid) {
    const auto s = testing::load_surface(testing::spot_cow());
    rt::SceneOptions o;
    o.tessellation_level = 4;
    const Agreement a = agreement(*s, o);
    EXPECT_EQ(a.misses, 0u);
    EXPECT_LT(a.max_distance, 5e-3);
    EXPECT_GT(a.min_normal_dot, 0.9);
}

TEST(SceneTest, EmbreesSemiSharpCreasesDifferFromOpenSubdivs) {
    // Documented difference (docs/crack-test.md): Embree's semi-sharp crease rule moves the
    // surface by about 1.5% of the diagonal on catmark_cube_creases1; with exact_limit the
    // points are OpenSubdiv's and the difference is gone.
    const auto s = shape("catmark_cube_creases1");
    rt::SceneOptions o;
    o.tessellation_level = 32;
    const Agreement embree = agreement(*s, o);
    o.exact_limit = true;
    const Agreement exact = agreement(*s, o);
    EXPECT_GT(embree.max_distance, 10 * kLimitTolerance);
    EXPECT_LT(exact.max_distance, kLimitTolerance);
}

TEST(SceneTest, ChaikinCreasesAreApproximated) {
    const auto s = shape("catmark_chaikin1");
    ASSERT_TRUE(s->surface->rules().chaikin_creases);
    rt::SceneOptions o;
    o.tessellation_level = 32;
    const Agreement embree = agreement(*s, o);
    o.exact_limit = true;
    const Agreement exact = agreement(*s, o);
    EXPECT_GT(embree.max_distance, 2 * exact.max_distance);
    EXPECT_LT(exact.max_distance, kLimitTolerance);
}

TEST(SceneTest, NormalsPointOutOfClockwiseCagesToo) {
    for (const char* name : {"catmark_lefthanded", "catmark_righthanded"}) {
        SCOPED_TRACE(name);
        const auto s = shape(name);
        const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
        const glm::dvec3 c = 0.5 * (scene.box_min() + scene.box_max());
        const glm::dvec3 eye = c + glm::dvec3(0.1, 0.2, 5.0) * testing::diagonal(s->cage);
        const rt::Hit h = scene.intersect(eye, glm::normalize(c - eye));
        ASSERT_TRUE(h.hit);
        EXPECT_TRUE(h.front_face);
    }
    EXPECT_EQ(rt::Scene::build(shape("catmark_lefthanded")->cage,
                               *shape("catmark_lefthanded")->surface, {})
                      .orientation() *
                  rt::Scene::build(shape("catmark_righthanded")->cage,
                                   *shape("catmark_righthanded")->surface, {})
                      .orientation(),
              -1.0);
}

TEST(SceneTest, BadOptionsAreErrors) {
    const auto s = shape("catmark_cube");
    rt::SceneOptions o;
    o.tessellation_level = 0;
    EXPECT_THROW(rt::Scene::build(s->cage, *s->surface, o), Error);
    o.tessellation_level = 1000;
    EXPECT_THROW(rt::Scene::build(s->cage, *s->surface, o), Error);
}

}  // namespace
}  // namespace meshcolors
