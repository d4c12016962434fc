// Exact shared edges at non-dyadic parameters, measured by the crack test itself: the
// geometric test at 3, 5, 7 and 12 samples per edge finds exactly zero displacement
// mismatch on every closed cage of each scheme (before canonical edge parameters, k/3
// from one face and (3-k)/3 from the other were one float step apart on every edge whose
// faces run along it in opposite directions), and the image test at tessellation levels
// that are not powers of two finds no crack pixel.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

TEST(ExactEdges, GeometricTestAtNonDyadicSamplesOnEveryClosedCage) {
    uint32_t cages = 0;
    for (const std::string& path : testing::all_cages()) {
        std::unique_ptr<testing::LoadedSurface> s;
        try {
            s = testing::load_surface(path);
        } catch (const Error&) {
            continue;  // refused by the strict topology
        }
        if (!s || !testing::is_closed(*s)) continue;
        SCOPED_TRACE(s->name);
        ++cages;
        // A resolution that is not a power of two, so edge samples fall between colors.
        const auto map = rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 6));
        for (uint32_t samples : {3u, 5u, 7u, 12u}) {
            rt::EdgeCrackOptions o;
            o.samples_per_edge = samples;
            const rt::EdgeCrackReport r =
                rt::check_edges(s->cage, *s->surface, map, 0.05 * testing::diagonal(s->cage), o);
            ASSERT_GT(r.edges_checked, 0u);
            EXPECT_EQ(r.max_displacement_mismatch, 0.0) << samples << " samples per edge";
            EXPECT_EQ(r.mismatched_edges, 0u) << samples << " samples per edge";
        }
    }
    EXPECT_GT(cages, 20u);
}

TEST(ExactEdges, ImageTestAtTessellationSixAndTwelve) {
    for (const char* name :
         {"opensubdiv-shapes/catmark_cube.obj", "opensubdiv-shapes/loop_cube.obj",
          "opensubdiv-shapes/catmark_pyramid.obj"}) {
        const auto s = testing::load_surface(testing::data_path(name));
        ASSERT_TRUE(s);
        SCOPED_TRACE(s->name);
        const auto map = std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 8)));
        for (uint32_t level : {6u, 12u}) {
            rt::ImageCrackOptions o;
            o.views = 3;
            o.size = 128;
            o.tessellation_level = level;
            o.overlays = false;
            const rt::ImageCrackReport r = rt::check_images(
                s->cage, *s->surface, map,
                0.05 * testing::diagonal(s->cage) * testing::outward_sign(s->cage), o);
            EXPECT_GT(r.pixels_on_surface, 1000u);
            EXPECT_EQ(r.crack_pixels, 0u) << "tessellation " << level;
        }
    }
}

// The crack test reports progress over edges and image rows, and stops with
// Error(cancelled) when asked to (the CLI's Ctrl-C).
TEST(CrackProgress, EdgesAndImagesReportAndCancel) {
    const auto s = testing::load_surface(testing::data_path("opensubdiv-shapes/catmark_cube.obj"));
    ASSERT_TRUE(s);
    const auto map = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 4)));
    uint64_t last = 0, total = 0;
    rt::EdgeCrackOptions eo;
    eo.progress = [&](uint64_t done, uint64_t all) {
        EXPECT_GE(done, last);
        last = done;
        total = all;
        return true;
    };
    const rt::EdgeCrackReport edges = rt::check_edges(s->cage, *s->surface, *map, 0.1, eo);
    EXPECT_EQ(last, edges.edges_checked);
    EXPECT_EQ(total, edges.edges_checked);
    rt::ImageCrackOptions io;
    io.views = 3;
    io.size = 32;
    last = 0;
    io.progress = [&](uint64_t done, uint64_t all) {
        EXPECT_GE(done, last);
        last = done;
        total = all;
        return true;
    };
    rt::check_images(s->cage, *s->surface, map, 0.1, io);
    EXPECT_EQ(last, 3u * 32u);
    EXPECT_EQ(total, 3u * 32u);
    eo.progress = [](uint64_t, uint64_t) { return false; };
    io.progress = eo.progress;
    for (int test = 0; test < 2; ++test) {
        try {
            if (test == 0)
                rt::check_edges(s->cage, *s->surface, *map, 0.1, eo);
            else
                rt::check_images(s->cage, *s->surface, map, 0.1, io);
            ADD_FAILURE() << "the crack test went on after the callback said stop";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::cancelled) << e.what();
        }
    }
}

}  // namespace
}  // namespace meshcolors
