// Tests of `meshcolors pack` and `meshcolors render --backend gl`: the atlas files and
// their JSON, and GL renders lining up with the Embree reference (same view convention).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "meshcolors/io/image.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::json_number;
using meshcolors::testing::json_real;
using meshcolors::testing::json_string;
using meshcolors::testing::read_text;
using meshcolors::testing::RunResult;
using meshcolors::testing::write_text;

namespace {

std::string cow() { return data_path("spot/cow.obj"); }
std::string cow_texture() { return data_path("spot/cow_texture.png"); }

class GlCliTest : public CliFixture {};

TEST_F(GlCliTest, PackWritesLevelsAndJson) {
    run_ok({"new", cow(), "--resolution", "8", "--fill", "checker", "--out", path("cow.mcol"),
            "--quiet"});
    const std::string json =
        run_ok({"pack", path("cow.mcol"), "--cage", cow(), "--out", path("atlas"), "--json"});
    EXPECT_EQ(json, read_text(path("atlas/atlas.json")));
    const long long levels = json_number(json, "levels");
    EXPECT_EQ(levels, 4);  // resolution 8: levels 8, 4, 2, 1
    for (long long l = 0; l < levels; ++l) {
        EXPECT_TRUE(fs::exists(path("atlas/level" + std::to_string(l) + ".png"))) << l;
    }
    EXPECT_FALSE(fs::exists(path("atlas/level" + std::to_string(levels) + ".png")));
    const meshcolors::io::Image level0 = meshcolors::io::read_image(path("atlas/level0.png"));
    EXPECT_EQ(level0.width, json_number(json, "width"));
    EXPECT_EQ(level0.height, json_number(json, "height"));
    EXPECT_EQ(json_number(json, "texels"),
              json_number(json, "width") * json_number(json, "height"));
    EXPECT_LE(json_number(json, "unique_colors"), json_number(json, "texels"));
    EXPECT_NE(json.find("\"per_level\""), std::string::npos);
    EXPECT_NE(json.find("\"waste\""), std::string::npos);
    // --float writes OpenEXR levels.
    run_ok({"pack", path("cow.mcol"), "--cage", cow(), "--out", path("atlas_f"), "--float",
            "--quiet"});
    EXPECT_TRUE(fs::exists(path("atlas_f/level0.exr")));
}

TEST_F(GlCliTest, PackErrorsAreOneLine) {
    run_ok({"new", cow(), "--resolution", "3", "--fill", "checker", "--out", path("r3.mcol"),
            "--quiet"});
    const RunResult r = run({"pack", path("r3.mcol"), "--cage", cow(), "--out", path("a")});
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const RunResult missing = run({"pack", path("r3.mcol"), "--out", path("a")});
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("--cage"), std::string::npos) << missing.err;
}

TEST_F(GlCliTest, GlRenderLinesUpWithEmbree) {
    const std::string cube = data_path("opensubdiv-shapes/catmark_cube.obj");
    run_ok({"new", cube, "--scheme", "catmark", "--resolution", "8", "--fill", "checker", "--out",
            path("cube.mcol"), "--quiet"});
    for (const char* backend : {"gl", "embree"}) {
        const RunResult r = run({"render", cube, "--colors", path("cube.mcol"), "--scheme",
                                 "catmark", "--backend", backend, "--size", "160x120", "--view",
                                 "30,25", "--out", path(std::string(backend) + ".png"), "--id-pass",
                                 path(std::string(backend) + "_id.exr"), "--quiet"});
        ASSERT_EQ(r.status, 0) << backend << ": " << r.err;
    }
    const meshcolors::io::Image gl = meshcolors::io::read_image(path("gl_id.exr"));
    const meshcolors::io::Image rt = meshcolors::io::read_image(path("embree_id.exr"));
    ASSERT_EQ(gl.width, 160u);
    ASSERT_EQ(gl.height, 120u);
    ASSERT_EQ(gl.channels, 5u);
    ASSERT_EQ(rt.width, gl.width);
    ASSERT_EQ(rt.channels, gl.channels);
    // Same view convention: the same pixels are covered and see the same face, except
    // along silhouettes and face borders (GL draws a tessellation, Embree the limit).
    uint64_t covered = 0, coverage_differs = 0, face_differs = 0;
    for (uint32_t y = 0; y < gl.height; ++y) {
        for (uint32_t x = 0; x < gl.width; ++x) {
            const bool a = gl.at(x, y, 4) > 0.5f, b = rt.at(x, y, 4) > 0.5f;
            covered += a;
            coverage_differs += a != b;
            face_differs += a && b && gl.at(x, y, 0) != rt.at(x, y, 0);
        }
    }
    EXPECT_GT(covered, 1000u);
    EXPECT_LT(double(coverage_differs), 0.02 * double(covered));
    EXPECT_LT(double(face_differs), 0.03 * double(covered));
}

TEST_F(GlCliTest, GlAndEmbreeRendersAgree) {
    // The reference against the GPU: the same mesh color model (the cow's Loop limit
    // surface, smooth noise at resolution 8), view, size, bilinear filter and headlight,
    // through Embree and through OpenGL; PSNR over the pixels both backends cover.
    // Measured 54.6 dB on llvmpipe (12,876 pixels); the threshold keeps 4.6 dB of margin
    // for other GL drivers' rasterisation rules.
    constexpr double kMinPsnr = 50.0;
    const std::string cow = data_path("spot/cow.obj");
    run_ok({"new", cow, "--scheme", "loop", "--resolution", "8", "--fill", "noise", "--out",
            path("cow.mcol"), "--quiet"});
    for (const char* backend : {"gl", "embree"}) {
        const RunResult r =
            run({"render", cow, "--colors", path("cow.mcol"), "--scheme", "loop", "--backend",
                 backend, "--size", "256x256", "--view", "60,15", "--filter", "bilinear", "--out",
                 path(std::string("cow_") + backend + ".png"), "--id-pass",
                 path(std::string("cow_") + backend + "_id.exr"), "--quiet"});
        ASSERT_EQ(r.status, 0) << backend << ": " << r.err;
    }
    const meshcolors::io::Image gl = meshcolors::io::read_image(path("cow_gl.png"));
    const meshcolors::io::Image rt = meshcolors::io::read_image(path("cow_embree.png"));
    const meshcolors::io::Image gl_id = meshcolors::io::read_image(path("cow_gl_id.exr"));
    const meshcolors::io::Image rt_id = meshcolors::io::read_image(path("cow_embree_id.exr"));
    ASSERT_EQ(gl.width, rt.width);
    ASSERT_EQ(gl.height, rt.height);
    double sum = 0.0;
    uint64_t count = 0;
    for (uint32_t y = 0; y < gl.height; ++y)
        for (uint32_t x = 0; x < gl.width; ++x) {
            if (gl_id.at(x, y, 4) < 0.5f || rt_id.at(x, y, 4) < 0.5f) continue;
            for (uint32_t c = 0; c < 3; ++c) {
                const double d = double(gl.at(x, y, c)) - double(rt.at(x, y, c));
                sum += d * d;
            }
            ++count;
        }
    ASSERT_GT(count, 10000u);
    const double psnr = 10.0 * std::log10(1.0 / std::max(1e-12, sum / double(3 * count)));
    std::printf("[ gl-embree ] %llu pixels, PSNR %.2f dB\n", (unsigned long long)count, psnr);
    EXPECT_GE(psnr, kMinPsnr);
}

TEST_F(GlCliTest, GlRendersATexture) {
    const RunResult r =
        run({"render", cow(), "--texture", cow_texture(), "--scheme", "loop", "--backend", "gl",
             "--size", "128x128", "--filter", "trilinear", "--out", path("cow.png"), "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    const meshcolors::io::Image image = meshcolors::io::read_image(path("cow.png"));
    EXPECT_EQ(image.width, 128u);
    uint64_t opaque = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) opaque += image.at(x, y, 3) > 0.5f;
    EXPECT_GT(opaque, 1000u);
}

// --backend gl --scheme none draws the cage's polygons (colors of the natural division);
// --cells N caps the render mesh's cells per face side and draws the same texels (on the
// cow's planar triangles the same pixels, but for rasterisation ties along the other
// triangle edges); --cells is gl only and at least 1; the memory check refuses a render
// that does not fit with one line, exit 2, no image.
TEST_F(GlCliTest, CellsAndSchemeNoneDrawTheCagePolygons) {
    run_ok({"new", cow(), "--resolution", "4", "--fill", "position", "--out", path("cow.mcol"),
            "--quiet"});
    const auto render = [&](const std::vector<std::string>& extra, const std::string& out) {
        std::vector<std::string> args = {"render",   cow(),     "--colors",  path("cow.mcol"),
                                         "--scheme", "none",    "--backend", "gl",
                                         "--size",   "128x128", "--filter",  "trilinear",
                                         "--out",    path(out), "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    };
    ASSERT_EQ(render({}, "lattice.png").status, 0);
    ASSERT_EQ(render({"--cells", "1"}, "coarse.png").status, 0);
    const meshcolors::io::Image a = meshcolors::io::read_image(path("lattice.png"));
    const meshcolors::io::Image b = meshcolors::io::read_image(path("coarse.png"));
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    uint64_t covered = 0, differ = 0;
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = 0; x < a.width; ++x) {
            if (a.at(x, y, 3) == 0.0f && b.at(x, y, 3) == 0.0f) continue;
            ++covered;
            float worst = 0.0f;
            for (uint32_t c = 0; c < 4; ++c)
                worst = std::max(worst, std::fabs(a.at(x, y, c) - b.at(x, y, c)));
            differ += worst > 2.0f / 255.0f;
        }
    EXPECT_GT(covered, 3000u);
    EXPECT_LE(differ, covered / 100) << differ << " of " << covered << " pixels differ";
    for (const char* bad : {"0", "65537", "x"}) {
        const RunResult r = render({"--cells", bad}, "bad.png");
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_NE(r.err.find("--cells"), std::string::npos) << r.err;
    }
    const RunResult embree = run({"render", cow(), "--colors", path("cow.mcol"), "--scheme", "loop",
                                  "--cells", "2", "--out", path("bad.png")});
    EXPECT_EQ(embree.status, 2);
    EXPECT_NE(embree.err.find("--cells needs --backend gl"), std::string::npos) << embree.err;
    ::setenv("MESHCOLORS_MEMORY_LIMIT", "1M", 1);
    const RunResult small = render({}, "bad.png");
    ::unsetenv("MESHCOLORS_MEMORY_LIMIT");
    EXPECT_EQ(small.status, 2);
    EXPECT_NE(small.err.find("GL render of"), std::string::npos) << small.err;
    EXPECT_EQ(std::count(small.err.begin(), small.err.end(), '\n'), 1) << small.err;
    EXPECT_FALSE(fs::exists(path("bad.png")));
}

// --filter anisotropic[:N]: trilinear with N samples along the footprint, gl only; a bad N
// or the Embree backend is a usage error (exit 2) that writes nothing.
TEST_F(GlCliTest, AnisotropicFilterIsGlOnlyWithNFromTwoToSixteen) {
    const std::string plane = data_path("plane/bilinear_plane.obj");
    run_ok({"new", plane, "--scheme", "bilinear", "--resolution", "16", "--fill", "checker",
            "--out", path("plane.mcol"), "--quiet"});
    for (const char* filter : {"anisotropic", "anisotropic:2", "anisotropic:16"}) {
        const RunResult r = run({"render", plane, "--colors", path("plane.mcol"), "--backend",
                                 "gl", "--size", "64x32", "--view", "20,5,1.0", "--filter",
                                 filter, "--out", path("plane.png"), "--quiet"});
        EXPECT_EQ(r.status, 0) << filter << ": " << r.err;
        EXPECT_TRUE(fs::exists(path("plane.png"))) << filter;
        fs::remove(path("plane.png"));
    }
    for (const char* filter : {"anisotropic:1", "anisotropic:17", "anisotropic:", "anisotropic8"}) {
        const RunResult r = run({"render", plane, "--colors", path("plane.mcol"), "--backend",
                                 "gl", "--size", "64x32", "--filter", filter, "--out",
                                 path("bad.png"), "--quiet"});
        EXPECT_EQ(r.status, 2) << filter;
        EXPECT_NE(r.err.find("--filter"), std::string::npos) << filter << ": " << r.err;
        EXPECT_FALSE(fs::exists(path("bad.png"))) << filter;
    }
    const RunResult embree = run({"render", plane, "--colors", path("plane.mcol"), "--size",
                                  "64x32", "--filter", "anisotropic:4", "--out", path("bad.png")});
    EXPECT_EQ(embree.status, 2);
    EXPECT_NE(embree.err.find("only --backend gl"), std::string::npos) << embree.err;
    EXPECT_FALSE(fs::exists(path("bad.png")));
}

}  // namespace
