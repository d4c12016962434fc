// The crack test as a specification: mesh color displacement is watertight on every
// closed Catmull-Clark shape and on the spot cow (Loop) — exactly zero displacement
// mismatch on every edge and zero crack pixels — while a texture displacement through
// UVs cracks, at the UV seams, and both measurements find it.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "meshcolors/rt/scene.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

using testing::LoadedSurface;

// Displacement amplitude: a fraction of the bounding-box diagonal, outwards.
constexpr double kScale = 0.02;
constexpr uint32_t kResolution = 8;

rt::ImageCrackOptions fast_images(uint32_t views = 2) {
    rt::ImageCrackOptions o;
    o.views = views;
    o.size = 128;
    o.tessellation_level = 8;
    o.overlays = false;
    return o;
}

double scale_for(const LoadedSurface& s) {
    return kScale * testing::diagonal(s.cage) * testing::outward_sign(s.cage);
}

std::vector<std::string> closed_catmark_shapes() {
    std::vector<std::string> out;
    for (const std::string& path : testing::opensubdiv_shapes()) {
        const std::string name = testing::shape_name(path);
        if (name.rfind("catmark_", 0) != 0) continue;
        std::unique_ptr<LoadedSurface> s;
        try {
            s = testing::load_surface(path);
        } catch (const Error&) {
            continue;  // the strict topology refuses it (non-manifold, ...)
        }
        if (s && testing::is_closed(*s)) out.push_back(path);
    }
    return out;
}

void expect_watertight(const LoadedSurface& s, uint32_t views) {
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(s, kResolution)));
    const double scale = scale_for(s);
    const rt::EdgeCrackReport edges = rt::check_edges(s.cage, *s.surface, *map, scale);
    EXPECT_GT(edges.edges_checked, 0u) << s.name;
    EXPECT_EQ(edges.max_displacement_mismatch, 0.0) << s.name;
    EXPECT_EQ(edges.mismatched_edges, 0u) << s.name;
    // Only OpenSubdiv's double-precision evaluation from two faces differs — except across
    // infinitely sharp creases and corners, where the limit normal itself jumps.
    if (edges.max_normal_angle_degrees < 1e-4)
        EXPECT_LT(edges.max_gap_relative, 1e-9) << s.name;
    else
        EXPECT_LE(edges.max_gap, std::abs(scale) * (edges.max_normal_angle_degrees * 0.0175 + 1e-9))
            << s.name;
    const rt::ImageCrackReport images =
        rt::check_images(s.cage, *s.surface, map, scale, fast_images(views));
    EXPECT_GT(images.pixels_on_surface, 100u) << s.name;
    EXPECT_EQ(images.crack_pixels, 0u) << s.name << ": " << images.back_face_pixels
                                       << " back-face and " << images.hole_pixels << " hole pixels";
}

TEST(CrackTest, MeshColorsAreWatertightOnEveryClosedCatmarkShape) {
    const std::vector<std::string> shapes = closed_catmark_shapes();
    ASSERT_GE(shapes.size(), 20u);
    std::printf("%zu closed Catmull-Clark shapes\n", shapes.size());
    for (const std::string& path : shapes) {
        const auto s = testing::load_surface(path);
        SCOPED_TRACE(s->name);
        // More views for a few shapes with extraordinary vertices and N-gons.
        const bool more = s->name == "catmark_cube" || s->name == "catmark_nonquads" ||
                          s->name == "catmark_pyramid" || s->name == "catmark_torus";
        expect_watertight(*s, more ? 6 : 2);
    }
}

TEST(CrackTest, MeshColorsAreWatertightAtNonDyadicTessellationLevels) {
    // Levels 6 and 10 put grid points at k/6, k/3, k/10, k/5 of the edges: both faces of an
    // edge must get their displacement value at the same parameter there too.
    for (const char* name : {"catmark_cube", "catmark_pyramid", "catmark_nonquads", "catmark_torus",
                             "loop_cube", "loop_icosahedron"}) {
        const auto s = testing::load_surface(testing::data_path(std::string("opensubdiv-shapes/") +
                                                                name + ".obj"));
        ASSERT_TRUE(s) << name;
        if (!testing::is_closed(*s)) continue;
        const auto map = std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, kResolution)));
        for (uint32_t level : {6u, 10u}) {
            rt::ImageCrackOptions o = fast_images(4);
            o.tessellation_level = level;
            const rt::ImageCrackReport r =
                rt::check_images(s->cage, *s->surface, map, scale_for(*s), o);
            EXPECT_GT(r.pixels_on_surface, 1000u) << name;
            EXPECT_EQ(r.crack_pixels, 0u) << name << " at level " << level;
        }
    }
}

TEST(CrackTest, MeshColorsAreWatertightOnTheSpotCow) {
    const auto s = testing::load_surface(testing::spot_cow());
    ASSERT_TRUE(s);
    expect_watertight(*s, 3);
}

void expect_seam_cracks(const LoadedSurface& s) {
    ASSERT_TRUE(s.cage.has_uvs());
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_texture(testing::noise_texture(s, 256), *s.surface));
    const double scale = scale_for(s);
    rt::EdgeCrackOptions eo;
    eo.worst_edges = 20;
    const rt::EdgeCrackReport edges = rt::check_edges(s.cage, *s.surface, *map, scale, eo);
    EXPECT_GT(edges.uv_seam_edges, 0u);
    EXPECT_GT(edges.max_displacement_mismatch, 0.01);
    EXPECT_GT(edges.max_gap_relative, 1e-4);
    ASSERT_FALSE(edges.worst_edges.empty());
    for (const rt::EdgeCrack& e : edges.worst_edges)
        if (e.displacement_mismatch > 0.0)
            EXPECT_TRUE(e.uv_seam)
                << "edge " << e.edge << " mismatch " << e.displacement_mismatch << " gap " << e.gap;
    const rt::ImageCrackReport images =
        rt::check_images(s.cage, *s.surface, map, scale, fast_images(4));
    EXPECT_GT(images.crack_pixels, 0u);
    std::printf(
        "%s texture: max gap %.3g (rel %.3g), mismatch %.3g, %llu seam edges, %llu "
        "crack pixels of %llu\n",
        s.name.c_str(), edges.max_gap, edges.max_gap_relative, edges.max_displacement_mismatch,
        (unsigned long long)edges.uv_seam_edges, (unsigned long long)images.crack_pixels,
        (unsigned long long)images.pixels_on_surface);
}

TEST(CrackTest, TextureDisplacementCracksAtTheSeamsOfCatmarkLefthanded) {
    expect_seam_cracks(
        *testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_lefthanded.obj")));
}

TEST(CrackTest, TextureDisplacementCracksAtTheSeamsOfCatmarkRighthanded) {
    expect_seam_cracks(
        *testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_righthanded.obj")));
}

TEST(CrackTest, TextureDisplacementCracksAtTheSeamsOfTheSpotCow) {
    expect_seam_cracks(*testing::load_surface(testing::spot_cow()));
}

TEST(CrackTest, WithoutCanonicalBordersEvenMeshColorsLeak) {
    // What the canonical evaluation buys: the same crack-free map, each border point
    // evaluated from its own face (its own position and normal), lets rays through; with
    // it (the default) the image test finds nothing.
    // catmark_cube_creases2 has infinitely sharp creases, where the faces' own normals
    // differ and border points move apart unless every side uses the shared normal.
    const auto s =
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube_creases2.obj"));
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, kResolution)));
    rt::ImageCrackOptions o = fast_images(4);
    o.size = 256;
    const rt::ImageCrackReport with = rt::check_images(s->cage, *s->surface, map, scale_for(*s), o);
    o.canonical_borders = false;
    const rt::ImageCrackReport without =
        rt::check_images(s->cage, *s->surface, map, scale_for(*s), o);
    std::printf("catmark_cube_creases2 without canonical borders: %llu crack, %llu self-intersection pixels\n",
                (unsigned long long)without.crack_pixels,
                (unsigned long long)without.self_intersection_pixels);
    EXPECT_EQ(with.crack_pixels, 0u);
    EXPECT_EQ(with.self_intersection_pixels, 0u);
    EXPECT_GT(without.crack_pixels, 100u);
    EXPECT_GT(without.crack_pixels, 10 * without.self_intersection_pixels);
}

TEST(CrackTest, OpenCagesAreRefusedByTheImageTest) {
    const auto s =
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_edgeonly.obj"));
    ASSERT_TRUE(s);
    const auto map =
        std::make_shared<const rt::DisplacementMap>(rt::DisplacementMap::constant(0.0f));
    EXPECT_THROW(rt::check_images(s->cage, *s->surface, map, 1.0, fast_images()), Error);
    // The geometric test works on open cages.
    EXPECT_GT(rt::check_edges(s->cage, *s->surface, *map, 1.0).edges_checked, 0u);
}

TEST(CrackTest, AJumpingFunctionIsFoundByBothTests) {
    // A map that differs per face: every edge cracks, and the image test calls what it
    // sees through the openings cracks, not self-intersections. Guards against a test
    // that cannot fail.
    const auto s = testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube.obj"));
    const auto map = std::make_shared<const rt::DisplacementMap>(rt::DisplacementMap::from_function(
        [](Span<const FacePoint> points, float* out) {
            for (size_t i = 0; i < points.size(); ++i) out[i] = float(points[i].face % 2);
        },
        0.0f, 1.0f));
    const double scale = scale_for(*s);
    const rt::EdgeCrackReport edges = rt::check_edges(s->cage, *s->surface, *map, scale);
    EXPECT_EQ(edges.max_displacement_mismatch, 1.0);
    EXPECT_NEAR(edges.max_gap, std::abs(scale), 1e-6 * std::abs(scale) + 1e-12);
    const rt::ImageCrackReport images =
        rt::check_images(s->cage, *s->surface, map, scale, fast_images());
    EXPECT_GT(images.crack_pixels, 100u);
    EXPECT_EQ(images.self_intersection_pixels, 0u);
}

// The displaced surface of a thin cage passing through itself is a fold, not a crack:
// catmark_lefthanded (clockwise, so a positive scale goes inwards) and catmark_righthanded
// displaced by mesh colors, as `crackcheck --scale 0.05` does with its default views.
rt::ImageCrackReport handed(const std::string& name, double scale) {
    const auto s = testing::load_surface(testing::data_path("opensubdiv-shapes/" + name + ".obj"));
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, kResolution)));
    EXPECT_EQ(rt::check_edges(s->cage, *s->surface, *map, scale).max_displacement_mismatch, 0.0);
    rt::ImageCrackOptions o;
    o.overlays = false;
    const rt::ImageCrackReport r = rt::check_images(s->cage, *s->surface, map, scale, o);
    std::printf("%s at scale %g: %llu crack, %llu self-intersection pixels of %llu\n",
                name.c_str(), scale, (unsigned long long)r.crack_pixels,
                (unsigned long long)r.self_intersection_pixels,
                (unsigned long long)r.pixels_on_surface);
    uint64_t sum = 0;
    for (const rt::ViewCracks& v : r.views) sum += v.self_intersection_pixels;
    EXPECT_EQ(sum, r.self_intersection_pixels);
    return r;
}

TEST(CrackTest, TheLeftHandedCageFoldsWithoutCracking) {
    const rt::ImageCrackReport r = handed("catmark_lefthanded", 0.05);
    EXPECT_EQ(r.orientation, -1.0);
    EXPECT_EQ(r.crack_pixels, 0u);
    EXPECT_GT(r.self_intersection_pixels, 10000u);  // 62,455 measured
}

TEST(CrackTest, TheRightHandedCageFoldsWithoutCracking) {
    const rt::ImageCrackReport r = handed("catmark_righthanded", 0.05);
    EXPECT_EQ(r.orientation, 1.0);
    EXPECT_EQ(r.crack_pixels, 0u);
    EXPECT_GT(r.self_intersection_pixels, 0u);  // 8 measured
}

TEST(CrackTest, AStronglyDisplacedCubeFoldsThroughItselfWithoutCracks) {
    // Mesh colors (exactly continuous) pushing the sphere-like limit of catmark_cube
    // inwards by up to about its diameter: where they push furthest the surface passes
    // through the centre and out of the other side, folding through itself, and nothing
    // is a crack.
    const auto s = testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube.obj"));
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, kResolution)));
    ASSERT_GE(map->min_value(), 0.0f);
    // Inwards by up to half the diagonal (measured: 6,068 of 18,100 pixels fold).
    const double scale =
        -0.5 * testing::diagonal(s->cage) * testing::outward_sign(s->cage) / map->max_value();
    EXPECT_EQ(rt::displacement_direction(*map, scale, rt::cage_orientation(s->cage)),
              rt::DisplacementDirection::inward);
    EXPECT_EQ(rt::check_edges(s->cage, *s->surface, *map, scale).max_displacement_mismatch, 0.0);
    const rt::ImageCrackReport r =
        rt::check_images(s->cage, *s->surface, map, scale, fast_images(4));
    std::printf("folded cube: %llu crack, %llu self-intersection pixels of %llu\n",
                (unsigned long long)r.crack_pixels, (unsigned long long)r.self_intersection_pixels,
                (unsigned long long)r.pixels_on_surface);
    EXPECT_EQ(r.crack_pixels, 0u);
    EXPECT_GT(r.self_intersection_pixels, 1000u);
}

TEST(CrackTest, DisplacementDirectionFollowsTheCagesOrientation) {
    const auto one = rt::DisplacementMap::constant(1.0f);
    const auto none = rt::DisplacementMap::constant(0.0f);
    const auto mixed =
        rt::DisplacementMap::from_function([](Span<const FacePoint>, float*) {}, -1.0f, 1.0f);
    using D = rt::DisplacementDirection;
    EXPECT_EQ(rt::displacement_direction(one, 0.1, 1.0), D::outward);
    EXPECT_EQ(rt::displacement_direction(one, -0.1, 1.0), D::inward);
    EXPECT_EQ(rt::displacement_direction(one, 0.1, -1.0), D::inward);
    EXPECT_EQ(rt::displacement_direction(one, -0.1, -1.0), D::outward);
    EXPECT_EQ(rt::displacement_direction(none, 0.1, 1.0), D::none);
    EXPECT_EQ(rt::displacement_direction(mixed, 0.1, 1.0), D::both);
    EXPECT_STREQ(rt::to_string(D::inward), "inward");
    const auto left =
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_lefthanded.obj"));
    const auto right =
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_righthanded.obj"));
    EXPECT_EQ(rt::cage_orientation(left->cage), -1.0);
    EXPECT_EQ(rt::cage_orientation(right->cage), 1.0);
}

TEST(CrackTest, OnlySharpEdgesAreExemptFromTheGapCriterion) {
    // catmark_cube_creases2 has infinitely sharp creases. A continuous map opens gaps
    // there only (the normal jumps); the smooth edges stay closed. A map that jumps
    // across the smooth edges still opens them, crease or not elsewhere.
    const auto s =
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube_creases2.obj"));
    const double scale = scale_for(*s);
    rt::EdgeCrackOptions eo;
    eo.worst_edges = 1000;
    const rt::DisplacementMap smooth =
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, kResolution));
    const rt::EdgeCrackReport a = rt::check_edges(s->cage, *s->surface, smooth, scale, eo);
    EXPECT_GT(a.sharp_edges, 0u);
    EXPECT_LT(a.sharp_edges, a.edges_checked);
    EXPECT_EQ(a.sharp_edge_ids.size(), std::min<uint64_t>(a.sharp_edges, eo.listed_sharp_edges));
    EXPECT_GT(a.max_gap_relative, 1e-4);         // at the creases
    EXPECT_LT(a.max_smooth_gap_relative, 1e-9);  // nowhere else
    for (const rt::EdgeCrack& e : a.worst_edges) {
        EXPECT_EQ(e.sharp, e.normal_angle_degrees > eo.sharp_angle_degrees);
        if (e.gap > 1e-9 * a.bbox_diagonal) EXPECT_TRUE(e.sharp) << "edge " << e.edge;
    }
    const rt::DisplacementMap jump = rt::DisplacementMap::from_function(
        [](Span<const FacePoint> points, float* out) {
            for (size_t i = 0; i < points.size(); ++i) out[i] = float(points[i].face % 2);
        },
        0.0f, 1.0f);
    const rt::EdgeCrackReport b = rt::check_edges(s->cage, *s->surface, jump, scale, eo);
    EXPECT_EQ(b.sharp_edges, a.sharp_edges);
    EXPECT_GT(b.max_smooth_gap_relative, 1e-3);
}

TEST(CrackTest, TextureSeamsOnTheBorderCloseUnderRepeatAndOpenUnderClamp) {
    // A torus whose UV seams lie on the texture's border, displaced by a periodic texture:
    // under repeat both sides of a seam read the same texels (u = 0 and u = 1 name the
    // same place), under clamp each side reads its own border column.
    const auto s = testing::seamed_torus(16, 8);
    const double scale = 0.05 * testing::diagonal(s->cage);
    rt::EdgeCrackReport edges[2];
    rt::ImageCrackReport images[2];
    int k = 0;
    for (WrapMode wrap : {WrapMode::repeat, WrapMode::clamp}) {
        const auto map = std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_texture(testing::periodic_texture(64, wrap), *s->surface));
        rt::EdgeCrackOptions eo;
        eo.worst_edges = 100;
        edges[k] = rt::check_edges(s->cage, *s->surface, *map, scale, eo);
        images[k] = rt::check_images(s->cage, *s->surface, map, scale, fast_images(4));
        std::printf("seamed torus, %s: mismatch %.3g on %llu edges (%llu seam edges), %llu crack "
                    "pixels\n",
                    to_string(wrap), edges[k].max_displacement_mismatch,
                    (unsigned long long)edges[k].mismatched_edges,
                    (unsigned long long)edges[k].uv_seam_edges,
                    (unsigned long long)images[k].crack_pixels);
        EXPECT_EQ(edges[k].uv_seam_edges, 16u + 8u) << to_string(wrap);
        ++k;
    }
    EXPECT_LT(edges[0].max_displacement_mismatch, 1e-5);
    EXPECT_EQ(images[0].crack_pixels, 0u);
    EXPECT_GT(edges[1].max_displacement_mismatch, 0.01);
    EXPECT_GT(images[1].crack_pixels, 0u);
    for (const rt::EdgeCrack& e : edges[1].worst_edges)
        if (e.displacement_mismatch > 1e-5) EXPECT_TRUE(e.uv_seam) << "edge " << e.edge;
}

TEST(CrackTest, AVertexOfValence360IsWatertight) {
    // Every face around a vertex takes part in its normal (no fixed-size array).
    const auto s = testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_pole360.obj"));
    ASSERT_TRUE(s);
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 4)));
    const double scale = scale_for(*s);
    const rt::EdgeCrackReport edges = rt::check_edges(s->cage, *s->surface, *map, scale);
    EXPECT_EQ(edges.max_displacement_mismatch, 0.0);
    EXPECT_LT(edges.max_smooth_gap_relative, 1e-9);
    if (testing::is_closed(*s)) {
        const rt::ImageCrackReport images =
            rt::check_images(s->cage, *s->surface, map, scale, fast_images(4));
        EXPECT_EQ(images.crack_pixels, 0u);
    }
}

bool same_report(const rt::EdgeCrackReport& a, const rt::EdgeCrackReport& b) {
    auto same_edges = [](const std::vector<rt::EdgeCrack>& x, const std::vector<rt::EdgeCrack>& y) {
        if (x.size() != y.size()) return false;
        for (size_t i = 0; i < x.size(); ++i)
            if (x[i].edge != y[i].edge || x[i].gap != y[i].gap ||
                x[i].displacement_mismatch != y[i].displacement_mismatch ||
                x[i].normal_angle_degrees != y[i].normal_angle_degrees ||
                x[i].uv_seam != y[i].uv_seam || x[i].sharp != y[i].sharp)
                return false;
        return true;
    };
    return a.edges_checked == b.edges_checked && a.points_checked == b.points_checked &&
           a.uv_seam_edges == b.uv_seam_edges && a.mismatched_edges == b.mismatched_edges &&
           a.max_gap == b.max_gap && a.max_displacement_mismatch == b.max_displacement_mismatch &&
           a.max_normal_angle_degrees == b.max_normal_angle_degrees &&
           a.max_smooth_gap == b.max_smooth_gap && a.sharp_edges == b.sharp_edges &&
           a.sharp_edge_ids == b.sharp_edge_ids && same_edges(a.worst_edges, b.worst_edges);
}

TEST(CrackTest, TheGeometricTestIsTheSameForAnyThreadCount) {
    // Seams (a texture through UVs) and creases give non-zero gaps, mismatches and sharp
    // edges to compare; the seamed torus has enough edges for many chunks.
    std::vector<std::unique_ptr<LoadedSurface>> surfaces;
    surfaces.push_back(
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_righthanded.obj")));
    surfaces.push_back(
        testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube_creases0.obj")));
    surfaces.push_back(testing::load_surface(testing::spot_cow()));
    // 96 x 64 quads with seams: 12,288 edges, many chunks of the parallel loop.
    surfaces.push_back(testing::seamed_torus(96, 64));
    for (const auto& s : surfaces) {
        ASSERT_TRUE(s);
        SCOPED_TRACE(s->name);
        const auto map = std::make_shared<const rt::DisplacementMap>(
            s->cage.has_uvs()
                ? rt::DisplacementMap::from_texture(testing::noise_texture(*s, 64), *s->surface)
                : rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 4)));
        rt::EdgeCrackOptions eo;
        eo.worst_edges = 1000;
        eo.listed_sharp_edges = 1000;
        rt::EdgeCrackReport one, two;
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one = rt::check_edges(s->cage, *s->surface, *map, scale_for(*s), eo);
        }
        // (The torus's seams lie on the texture's border, where repeat wrapping reads the
        // same texels from both sides: no gap there, but 12,288 edges of measures.)
        if (s->name != "seamed torus") EXPECT_GT(one.max_gap, 0.0);
        EXPECT_GT(one.max_normal_angle_degrees + one.max_displacement_mismatch, 0.0);
        // Several runs with more threads than cores: a race shows in one of them.
        for (size_t threads : {2, 4, 2, 4}) {
            SCOPED_TRACE(std::to_string(threads) + " threads");
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            two = rt::check_edges(s->cage, *s->surface, *map, scale_for(*s), eo);
            EXPECT_TRUE(same_report(one, two));
        }
    }
}

}  // namespace
}  // namespace meshcolors
