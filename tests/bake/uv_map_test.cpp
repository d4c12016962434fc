// UvMap: cage UVs interpolated like cage_position, analytic derivatives, limit UVs from a
// subdivision surface, and the checks on the cage's UVs.

#include "meshcolors/bake/uv_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>
#include <random>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "test_data.hpp"

namespace meshcolors::bake {
namespace {

using testing::BakeCage;
using testing::load_bake_cage;

/// Every bundled cage with UVs that from_cage accepts, with its map for `division`.
struct MappedCage {
    std::string name;
    BakeCage cage;
};

std::vector<MappedCage> cages_with_uvs() {
    std::vector<MappedCage> out;
    for (const std::string& path : testing::all_cages()) {
        BakeCage c;
        try {
            c = load_bake_cage(path);
        } catch (const Error&) {
            continue;  // a few shapes have degenerate faces that no layout accepts
        }
        if (!c.cage.has_uvs()) continue;
        out.push_back({testing::shape_name(path), std::move(c)});
    }
    return out;
}

std::string message_of(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(UvMap, CornersGiveTheCornerUvsExactly) {
    int mapped = 0;
    for (const MappedCage& m : cages_with_uvs()) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            std::optional<UvMap> built;
            try {
                built.emplace(UvMap::from_cage(m.cage.cage, division));
            } catch (const Error& e) {
                // Only zero-area UV faces may be refused (checked on their own below).
                EXPECT_NE(std::string(e.what()).find("zero-area UV polygon"), std::string::npos)
                    << m.name << ": " << e.what();
                continue;
            }
            const UvMap& map = *built;
            ++mapped;
            const ColorLayout layout =
                ColorLayout::uniform(m.cage.topology, 1, Positioning::quad, division);
            const Cage& cage = m.cage.cage;
            uint32_t corner = 0;
            for (uint32_t f = 0; f < cage.num_faces(); ++f) {
                for (uint32_t c = 0; c < cage.face_sizes[f]; ++c, ++corner) {
                    const FacePoint p = layout.corner_point(f, c);
                    const UvSample s = map.sample(std::vector<FacePoint>{p})[0];
                    const glm::vec2 expected = cage.uvs[cage.uv_indices[corner]];
                    ASSERT_EQ(s.uv.x, double(expected.x))
                        << m.name << " face " << f << " corner " << c;
                    ASSERT_EQ(s.uv.y, double(expected.y))
                        << m.name << " face " << f << " corner " << c;
                }
            }
        }
    }
    EXPECT_GE(mapped, 150);  // most of the 100+ cages with UVs, in both divisions
}

TEST(UvMap, SubFacesInterpolateEdgeMidpointsAndCentroid) {
    // A pentagon with known UVs: sub-face k's (1,0) is the midpoint of edge k, (1,1) the
    // centroid, (0,1) the midpoint of edge k-1, and (0.5, 0.5) their bilinear mean.
    Cage cage;
    cage.name = "pentagon";
    for (int k = 0; k < 5; ++k) {
        const double a = 2.0 * 3.14159265358979323846 * k / 5.0;
        cage.positions.push_back(glm::vec3(float(std::cos(a)), float(std::sin(a)), 0.0f));
        cage.uvs.push_back(
            glm::vec2(float(0.5 + 0.3 * std::cos(a)), float(0.5 + 0.2 * std::sin(a))));
    }
    cage.face_sizes = {5};
    cage.face_vertices = {0, 1, 2, 3, 4};
    cage.uv_indices = {0, 1, 2, 3, 4};
    const UvMap map = UvMap::from_cage(cage, FaceDivision::natural);
    glm::dvec2 centroid(0.0);
    for (const auto& uv : cage.uvs) centroid += glm::dvec2(uv) / 5.0;
    for (uint32_t k = 0; k < 5; ++k) {
        const glm::dvec2 corner(cage.uvs[k]);
        const glm::dvec2 next = 0.5 * (corner + glm::dvec2(cage.uvs[(k + 1) % 5]));
        const glm::dvec2 prev = 0.5 * (corner + glm::dvec2(cage.uvs[(k + 4) % 5]));
        const std::vector<UvSample> s = map.sample(std::vector<FacePoint>{
            {0, k, 1.0f, 0.0f}, {0, k, 1.0f, 1.0f}, {0, k, 0.0f, 1.0f}, {0, k, 0.5f, 0.5f}});
        EXPECT_NEAR(s[0].uv.x, next.x, 1e-12);
        EXPECT_NEAR(s[0].uv.y, next.y, 1e-12);
        EXPECT_NEAR(s[1].uv.x, centroid.x, 1e-12);
        EXPECT_NEAR(s[1].uv.y, centroid.y, 1e-12);
        EXPECT_NEAR(s[2].uv.x, prev.x, 1e-12);
        EXPECT_NEAR(s[2].uv.y, prev.y, 1e-12);
        const glm::dvec2 mean = 0.25 * (corner + next + centroid + prev);
        EXPECT_NEAR(s[3].uv.x, mean.x, 1e-12);
        EXPECT_NEAR(s[3].uv.y, mean.y, 1e-12);
    }
}

/// Central differences of sample() against its derivatives at random interior points
/// (of quad faces only when `quads_only`).
void check_derivatives(const UvMap& map, const ColorLayout& layout, double tolerance,
                       const std::string& name, bool quads_only = false) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.1f, 0.6f);
    const float h = 1.0f / 1024.0f;  // exact in float: the differences are not rounded
    const uint32_t faces = layout.topology().num_faces();
    for (int n = 0; n < 300; ++n) {
        const uint32_t f = uint32_t(rng() % faces);
        if (quads_only && layout.face_shape(f) != FaceShape::quad) continue;
        const uint32_t sub = uint32_t(rng() % layout.num_subfaces(f));
        const float u = unit(rng),
                    v = unit(rng) * (layout.face_shape(f) == FaceShape::triangle ? 0.6f : 1.0f);
        const std::vector<UvSample> s = map.sample(std::vector<FacePoint>{{f, sub, u, v},
                                                                          {f, sub, u + h, v},
                                                                          {f, sub, u - h, v},
                                                                          {f, sub, u, v + h},
                                                                          {f, sub, u, v - h}});
        // The step actually taken: u + h is rounded to float.
        const double step_u = double(u + h) - double(u - h), step_v = double(v + h) - double(v - h);
        const glm::dvec2 du = (s[1].uv - s[2].uv) / step_u;
        const glm::dvec2 dv = (s[3].uv - s[4].uv) / step_v;
        const double scale = 1.0 + std::max(glm::length(s[0].duv_du), glm::length(s[0].duv_dv));
        ASSERT_NEAR(s[0].duv_du.x, du.x, tolerance * scale) << name << " face " << f;
        ASSERT_NEAR(s[0].duv_du.y, du.y, tolerance * scale) << name << " face " << f;
        ASSERT_NEAR(s[0].duv_dv.x, dv.x, tolerance * scale) << name << " face " << f;
        ASSERT_NEAR(s[0].duv_dv.y, dv.y, tolerance * scale) << name << " face " << f;
    }
}

TEST(UvMap, CageDerivativesMatchFiniteDifferences) {
    const BakeCage& cow = testing::cow();
    check_derivatives(UvMap::from_cage(cow.cage, FaceDivision::natural),
                      ColorLayout::uniform(cow.topology, 1), 1e-9, "cow");
    check_derivatives(UvMap::from_cage(cow.cage, FaceDivision::quads),
                      ColorLayout::uniform(cow.topology, 1, Positioning::quad, FaceDivision::quads),
                      1e-9, "cow (quads)");
    for (const char* name : {"catmark_xord_interior", "catmark_nonquads", "bilinear_nonquads1"}) {
        const BakeCage c =
            load_bake_cage(testing::data_path(std::string("opensubdiv-shapes/") + name + ".obj"));
        check_derivatives(
            UvMap::from_cage(c.cage, FaceDivision::quads),
            ColorLayout::uniform(c.topology, 1, Positioning::quad, FaceDivision::quads), 1e-9,
            name);
    }
}

TEST(UvMap, SurfaceAgreesWithEvaluateUvAndHasDerivatives) {
    for (const char* name : {"catmark_xord_interior", "catmark_nonquads", "catmark_fvar_bound1",
                             "catmark_hole_test1"}) {
        const BakeCage c =
            load_bake_cage(testing::data_path(std::string("opensubdiv-shapes/") + name + ".obj"));
        subdiv::SurfaceOptions options;
        options.scheme = subdiv::Scheme::catmark;
        options.topology.allow_non_manifold_edges = true;
        options.topology.allow_inconsistent_orientation = true;
        const subdiv::LimitSurface surface = subdiv::LimitSurface::build(c.cage, options);
        const UvMap map = UvMap::from_surface(c.cage, surface);
        EXPECT_EQ(map.division(), FaceDivision::quads);
        const ColorLayout layout =
            ColorLayout::uniform(c.topology, 1, Positioning::quad, FaceDivision::quads);
        std::vector<FacePoint> points;
        uint32_t holes = 0;
        for (uint32_t f = 0; f < c.cage.num_faces(); ++f) {
            EXPECT_EQ(map.has_face(f), !surface.is_hole(f));
            if (surface.is_hole(f)) {
                ++holes;
                continue;
            }
            for (uint32_t s = 0; s < layout.num_subfaces(f); ++s)
                points.push_back({f, s, 0.25f, 0.75f});
        }
        std::vector<glm::dvec2> uv(points.size()), du(points.size()), dv(points.size());
        surface.evaluate_uv(points, uv.data(), du.data(), dv.data());
        const std::vector<UvSample> s = map.sample(points);
        for (size_t i = 0; i < points.size(); ++i) {
            ASSERT_EQ(s[i].uv, uv[i]) << name << " point " << i;
            ASSERT_EQ(s[i].duv_du, du[i]) << name << " point " << i;
            ASSERT_EQ(s[i].duv_dv, dv[i]) << name << " point " << i;
        }
        if (std::string(name) == "catmark_hole_test1") {
            EXPECT_GT(holes, 0u);
            // Hole faces give their cage UVs.
            const UvMap cage_map = UvMap::from_cage(c.cage, FaceDivision::quads);
            for (uint32_t f = 0; f < c.cage.num_faces(); ++f) {
                if (!surface.is_hole(f)) continue;
                const std::vector<FacePoint> q{{f, 0, 0.3f, 0.6f}};
                EXPECT_EQ(map.sample(q)[0].uv, cage_map.sample(q)[0].uv);
            }
        } else {
            // Cubic patches: central differences are off by O(h^2) = 1e-6 times the
            // third derivative. Quads only: LimitSurface's derivatives on the sub-faces of
            // non-quad faces are twice the finite differences (reported to subdiv).
            check_derivatives(map, layout, 1e-4, name, true);
        }
    }
}

// is_affine on every face and sub-face of every bundled cage, both divisions, against the
// samples: where it says affine, the map at inner points is the affine extension of three
// corners (within rounding); where not, the corners' bilinear twist a - b + c - d is not
// zero. Triangles are always affine; faces of a surface map never are, its holes as cage
// faces.
TEST(UvMap, IsAffineExactlyWhereTheMapIs) {
    uint64_t affine = 0, bilinear = 0;
    for (const MappedCage& m : cages_with_uvs()) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            std::optional<UvMap> built;
            try {
                built.emplace(UvMap::from_cage(m.cage.cage, division));
            } catch (const Error&) {
                continue;
            }
            const UvMap& map = *built;
            const ColorLayout layout =
                ColorLayout::uniform(m.cage.topology, 1, Positioning::quad, division);
            for (uint32_t f = 0; f < m.cage.cage.num_faces(); ++f) {
                for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
                    const bool triangle = layout.face_shape(f) == FaceShape::triangle;
                    const auto at = [&](float u, float v) {
                        return map.sample(std::vector<FacePoint>{{f, s, u, v}})[0].uv;
                    };
                    const glm::dvec2 a = at(0, 0), b = at(1, 0), d = at(0, 1);
                    const glm::dvec2 c = triangle ? b + d - a : at(1, 1);
                    const double size = std::max(glm::length(b - a), glm::length(d - a));
                    if (map.is_affine(f, s)) {
                        ++affine;
                        for (const auto& [u, v] : {std::pair{0.25f, 0.5f}, {0.5f, 0.125f}}) {
                            const glm::dvec2 expected =
                                a + (b - a) * double(u) + (d - a) * double(v);
                            ASSERT_LE(glm::length(at(u, v) - expected), 1e-12 * size)
                                << m.name << " face " << f << " sub-face " << s;
                        }
                    } else {
                        ++bilinear;
                        ASSERT_FALSE(triangle) << m.name << " face " << f;
                        ASSERT_NE(a - b + c - d, glm::dvec2(0.0))
                            << m.name << " face " << f << " sub-face " << s;
                    }
                }
            }
        }
    }
    EXPECT_GT(affine, 1000u);
    EXPECT_GT(bilinear, 1000u);
    // A surface map: no face with limit UVs is affine; holes map as cage faces.
    const BakeCage c =
        load_bake_cage(testing::data_path("opensubdiv-shapes/catmark_hole_test1.obj"));
    subdiv::SurfaceOptions options;
    options.scheme = subdiv::Scheme::catmark;
    const subdiv::LimitSurface surface = subdiv::LimitSurface::build(c.cage, options);
    const UvMap map = UvMap::from_surface(c.cage, surface);
    const UvMap cage_map = UvMap::from_cage(c.cage, surface.division());
    uint32_t holes = 0;
    for (uint32_t f = 0; f < c.cage.num_faces(); ++f) {
        holes += surface.is_hole(f) ? 1 : 0;
        EXPECT_EQ(map.is_affine(f, 0), surface.is_hole(f) && cage_map.is_affine(f, 0)) << f;
    }
    EXPECT_GT(holes, 0u);
}

TEST(UvMap, RealAssetsWithDegenerateUvFacesAreRefused) {
    // catmark_righthanded's extruded sides have UVs collapsed onto lines (184 of its 434
    // faces): from_cage refuses it, naming the first such face.
    const BakeCage hand =
        load_bake_cage(testing::data_path("opensubdiv-shapes/catmark_righthanded.obj"));
    const std::string message =
        message_of([&] { UvMap::from_cage(hand.cage, FaceDivision::quads); });
    EXPECT_NE(message.find("face 63 has a zero-area UV polygon"), std::string::npos) << message;
    EXPECT_NE(message.find("catmark_righthanded.obj"), std::string::npos) << message;
}

TEST(UvMap, RejectsCagesWithoutUvs) {
    Cage cage = testing::cow().cage;
    cage.uvs.clear();
    cage.uv_indices.clear();
    const std::string message = message_of([&] { UvMap::from_cage(cage, FaceDivision::natural); });
    EXPECT_NE(message.find("has no UVs"), std::string::npos) << message;
    EXPECT_NE(message.find("cow.obj"), std::string::npos) << message;
}

Cage two_triangles() {
    Cage cage;
    cage.name = "two_triangles";
    cage.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    cage.face_sizes = {3, 3};
    cage.face_vertices = {0, 1, 2, 0, 2, 3};
    cage.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    cage.uv_indices = {0, 1, 2, 0, 2, 3};
    return cage;
}

TEST(UvMap, RejectsNonFiniteUvs) {
    Cage cage = two_triangles();
    EXPECT_NO_THROW(UvMap::from_cage(cage, FaceDivision::natural));
    cage.uvs[3].y = std::numeric_limits<float>::quiet_NaN();
    std::string message = message_of([&] { UvMap::from_cage(cage, FaceDivision::natural); });
    EXPECT_NE(message.find("two_triangles: UV 3 is not finite"), std::string::npos) << message;
    cage.uvs[3].y = 1.0f;
    cage.uvs[1].x = std::numeric_limits<float>::infinity();
    message = message_of([&] { UvMap::from_cage(cage, FaceDivision::natural); });
    EXPECT_NE(message.find("UV 1 is not finite"), std::string::npos) << message;
}

TEST(UvMap, RejectsZeroAreaUvPolygons) {
    Cage cage = two_triangles();
    cage.uvs.push_back({0.5f, 0.5f});
    cage.uv_indices = {0, 1, 2, 0, 2, 4};  // face 1: (0,0), (1,1), (0.5,0.5) are collinear
    std::string message = message_of([&] { UvMap::from_cage(cage, FaceDivision::natural); });
    EXPECT_NE(message.find("face 1 has a zero-area UV polygon"), std::string::npos) << message;
    cage.uv_indices = {0, 0, 0, 0, 2, 3};  // face 0: one UV at all corners
    message = message_of([&] { UvMap::from_cage(cage, FaceDivision::natural); });
    EXPECT_NE(message.find("face 0 has a zero-area UV polygon"), std::string::npos) << message;
    // A tiny but proper triangle is fine.
    cage.uvs = {{0.5f, 0.5f}, {0.5001f, 0.5f}, {0.5f, 0.5001f}, {0.5001f, 0.5001f}};
    cage.uv_indices = {0, 1, 3, 0, 3, 2};
    EXPECT_NO_THROW(UvMap::from_cage(cage, FaceDivision::natural));
}

TEST(UvMap, RejectsPointsOffTheFaces) {
    const UvMap map = UvMap::from_cage(two_triangles(), FaceDivision::natural);
    EXPECT_THROW(map.sample(std::vector<FacePoint>{{2, 0, 0.1f, 0.1f}}), Error);
    EXPECT_THROW(map.sample(std::vector<FacePoint>{{0, 1, 0.1f, 0.1f}}), Error);
    EXPECT_THROW(map.sample(std::vector<FacePoint>{{0, 0, 1.5f, 0.1f}}), Error);
    EXPECT_THROW(map.sample(std::vector<FacePoint>{{0, 0, std::nanf(""), 0.1f}}), Error);
}

}  // namespace
}  // namespace meshcolors::bake
