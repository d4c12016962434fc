// `meshcolors pack` writes a self-describing atlas and `render --atlas DIR` draws it without
// the .mcol (docs/atlas.md, "On disk"): the same pixels as `render CAGE --colors FILE
// --backend gl`, which packs the same colors in memory with the same (default) options.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "meshcolors/io/image.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::RunResult;

namespace {

class AtlasCliTest : public CliFixture {
  protected:
    /// Renders `cage` with `mcol` from memory and the atlas packed from it from disk, with
    /// the same options, and expects the same image, pixel for pixel.
    void expect_same_render(const std::string& cage, const std::string& mcol,
                            const std::string& scheme, const std::string& filter,
                            const std::string& view) {
        const std::string dir = path("atlas_" + scheme + "_" + filter);
        run_ok({"pack", mcol, "--cage", cage, "--scheme", scheme, "--out", dir, "--quiet"});
        ASSERT_TRUE(fs::exists(dir + "/atlas.mca"));
        ASSERT_TRUE(fs::exists(dir + "/cage.obj"));
        const std::vector<std::string> common = {"--size",   "200x160", "--view", view,
                                                 "--filter", filter,    "--quiet"};
        std::vector<std::string> memory = {
            "render", cage,        "--colors", mcol,    "--scheme",
            scheme,   "--backend", "gl",       "--out", path("memory.exr")};
        std::vector<std::string> disk = {"render", "--atlas", dir, "--out", path("disk.exr")};
        memory.insert(memory.end(), common.begin(), common.end());
        disk.insert(disk.end(), common.begin(), common.end());
        run_ok(memory);
        run_ok(disk);
        const meshcolors::io::Image a = meshcolors::io::read_image(path("memory.exr"));
        const meshcolors::io::Image b = meshcolors::io::read_image(path("disk.exr"));
        ASSERT_EQ(a.width, b.width);
        ASSERT_EQ(a.height, b.height);
        size_t covered = 0, differ = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            differ += a.pixels[i] != b.pixels[i];
            covered += (i % 4 == 3) && a.pixels[i] > 0.0f;
        }
        EXPECT_GT(covered, 2000u);
        EXPECT_EQ(differ, 0u) << cage << " " << filter;
    }
};

TEST_F(AtlasCliTest, RenderAtlasIsTheRenderFromColors) {
    // 8-bit colors (PNG levels, shifted c0 on lone triangles), Loop, triangles.
    const std::string cow = data_path("spot/cow.obj");
    run_ok({"new", cow, "--scheme", "loop", "--resolution", "8", "--fill", "noise", "--out",
            path("cow.mcol"), "--quiet"});
    expect_same_render(cow, path("cow.mcol"), "loop", "trilinear", "60,15,1.2");
    expect_same_render(cow, path("cow.mcol"), "loop", "bilinear", "200,10");
    // Float colors (OpenEXR levels, rgba32f), Catmull-Clark, N-gons divided.
    const std::string car = data_path("opensubdiv-shapes/catmark_car.obj");
    run_ok({"new", car, "--scheme", "catmark", "--resolution", "4", "--fill", "noise", "--type",
            "f32", "--out", path("car.mcol"), "--quiet"});
    expect_same_render(car, path("car.mcol"), "catmark", "trilinear", "30,20");
}

TEST_F(AtlasCliTest, FloatAtlasesKeepFloatLevels) {
    const std::string cube = data_path("opensubdiv-shapes/catmark_cube.obj");
    run_ok({"new", cube, "--scheme", "catmark", "--resolution", "4", "--fill", "noise", "--type",
            "f16", "--out", path("cube.mcol"), "--quiet"});
    run_ok({"pack", path("cube.mcol"), "--cage", cube, "--out", path("a"), "--quiet"});
    EXPECT_TRUE(fs::exists(path("a/level0.exr")));
    EXPECT_FALSE(fs::exists(path("a/level0.png")));
    run_ok({"render", "--atlas", path("a"), "--out", path("a.png"), "--size", "64", "--quiet"});
}

TEST_F(AtlasCliTest, RenderAtlasErrorsAreOneLine) {
    const std::string cube = data_path("opensubdiv-shapes/catmark_cube.obj");
    run_ok({"new", cube, "--scheme", "catmark", "--resolution", "4", "--fill", "checker", "--out",
            path("cube.mcol"), "--quiet"});
    run_ok({"pack", path("cube.mcol"), "--cage", cube, "--out", path("a"), "--quiet"});
    auto expect_error = [&](const std::vector<std::string>& args, int status,
                            const std::string& says) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, status) << r.err;
        EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(path("x.png")));
    };
    expect_error({"render", cube, "--atlas", path("a"), "--out", path("x.png")}, 2, "give no CAGE");
    expect_error(
        {"render", "--atlas", path("a"), "--colors", path("cube.mcol"), "--out", path("x.png")}, 2,
        "--colors does not apply");
    expect_error({"render", "--atlas", path("a"), "--backend", "embree", "--out", path("x.png")}, 2,
                 "--backend gl");
    expect_error({"render", "--atlas", path("none"), "--out", path("x.png")}, 4,
                 "no such atlas directory");
    // A truncated description: corrupt input, exit 2, naming the file.
    const std::string mca = path("a/atlas.mca");
    fs::resize_file(mca, fs::file_size(mca) / 2);
    expect_error({"render", "--atlas", path("a"), "--out", path("x.png")}, 2, "atlas.mca");
}

}  // namespace
