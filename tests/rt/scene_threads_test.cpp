// The triangle-grid scene build (grids counted, then written and displaced face by face on
// TBB) gives the same scene for any thread count: every ray meets the same surface, at the
// same distance, face point and normal, with 1, 2 and 4 threads and again, on every bundled
// cage and on a torus of enough faces for several steps of the build.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <glm/geometric.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/rt/scene.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

struct Ray {
    glm::dvec3 origin, direction;
};

/// Rays along the limit normal at three random points of every face (towards the surface).
std::vector<Ray> rays_at_faces(const testing::LoadedSurface& s) {
    const Topology& t = *s.surface->topology();
    const double diag = testing::diagonal(s.cage);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> param(0.05f, 0.6f);
    std::vector<FacePoint> points;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (s.surface->is_hole(f)) continue;
        for (int k = 0; k < 3; ++k) points.push_back({f, 0, param(rng), param(rng)});
    }
    std::vector<Ray> rays;
    for (const subdiv::LimitPoint& p : s.surface->evaluate(points)) {
        const glm::dvec3 n =
            glm::length(p.normal) > 0.0 ? glm::normalize(p.normal) : glm::dvec3(0.0, 0.0, 1.0);
        rays.push_back({p.position + n * (0.05 * diag), -n});
    }
    return rays;
}

/// What the scene answers to every ray, as comparable bytes.
std::vector<double> trace(const rt::Scene& scene, const std::vector<Ray>& rays) {
    std::vector<double> out;
    for (const Ray& r : rays) {
        const rt::Hit h = scene.intersect(r.origin, r.direction, 0.0, 1e30);
        out.insert(out.end(),
                   {double(h.hit), h.t, double(h.point.face), double(h.point.sub),
                    double(h.point.u), double(h.point.v), h.normal.x, h.normal.y, h.normal.z});
    }
    return out;
}

rt::Scene build_with(size_t threads, const testing::LoadedSurface& s,
                     const rt::SceneOptions& options) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return rt::Scene::build(s.cage, *s.surface, options);
}

void expect_same_for_any_thread_count(const testing::LoadedSurface& s,
                                      const rt::SceneOptions& options) {
    const std::vector<Ray> rays = rays_at_faces(s);
    const rt::Scene one = build_with(1, s, options);
    const std::vector<double> reference = trace(one, rays);
    uint64_t hits = 0;
    for (size_t k = 0; k < reference.size(); k += 9) hits += reference[k] != 0.0;
    EXPECT_GT(hits, 0u);
    for (size_t threads : {2, 4, 2, 4}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const rt::Scene other = build_with(threads, s, options);
        EXPECT_EQ(other.stats().grid_vertices, one.stats().grid_vertices);
        EXPECT_EQ(other.stats().displaced_points, one.stats().displaced_points);
        ASSERT_EQ(trace(other, rays), reference);
    }
}

rt::SceneOptions displaced_grids(const testing::LoadedSurface& s, uint32_t level) {
    rt::SceneOptions o;
    o.embree_subdivision = false;  // Catmull-Clark as triangle grids too
    o.tessellation_level = level;
    o.displacement = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(s, 4)));
    o.displacement_scale = 0.02 * testing::diagonal(s.cage) * testing::outward_sign(s.cage);
    return o;
}

TEST(SceneThreads, DisplacedGridsAreTheSameForAnyThreadCount) {
    uint32_t tested = 0;
    for (const std::string& path : testing::all_cages()) {
        const auto s = testing::load_surface(path);
        if (!s) continue;
        SCOPED_TRACE(s->name);
        // Triangle grids of cages with holes are not built: a grid point's canonical face
        // may be the hole (GridPoints knows no holes); Catmull-Clark draws them as Embree
        // subdivision geometry.
        bool holes = false;
        for (uint32_t f = 0; f < s->cage.num_faces(); ++f) holes = holes || s->surface->is_hole(f);
        if (holes) continue;
        expect_same_for_any_thread_count(*s, displaced_grids(*s, 4));
        ++tested;
    }
    EXPECT_GT(tested, 30u);
}

TEST(SceneThreads, ManyFacesTakeSeveralStepsAndReportProgress) {
    // 160 x 128 quads: two steps of 16,384 faces.
    const auto s = testing::seamed_torus(160, 128);
    ASSERT_TRUE(s);
    rt::SceneOptions o = displaced_grids(*s, 2);
    expect_same_for_any_thread_count(*s, o);
    testing::ProgressRecord record;
    o.progress = record.callback();
    rt::Scene::build(s->cage, *s->surface, o);
    EXPECT_TRUE(record.increasing);
    EXPECT_EQ(record.last, record.total);
    EXPECT_GE(record.calls, 3u);
    o.progress = [](uint64_t, uint64_t) { return false; };
    try {
        rt::Scene::build(s->cage, *s->surface, o);
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
    }
}

}  // namespace
}  // namespace meshcolors
