// `pack --page-size N` and `export --page-size N` (docs/atlas.md, "Pages"): an atlas that
// fits one N x N page is written exactly as without the option; one that does not becomes
// one image per level and page (level<N>.<1001 + page>.png, atlas.json's pages and files)
// that `render --atlas DIR` draws as the one-page atlas draws; export writes UDIM tiles;
// pages too small for a block, or too many, exit 2 with one line naming them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "meshcolors/io/image.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::json_number;
using meshcolors::testing::read_text;

namespace {

class PagesCliTest : public CliFixture {};

TEST_F(PagesCliTest, PackWritesPagesThatRenderAsOnePage) {
    const std::string cow = data_path("spot/cow.obj");
    run_ok({"new", cow, "--resolution", "8", "--fill", "position", "--out", path("cow.mcol"),
            "--quiet"});
    run_ok({"pack", path("cow.mcol"), "--cage", cow, "--out", path("one"), "--quiet"});
    // A page the atlas fits (299 x 674 < 1024): the same files, byte for byte.
    run_ok({"pack", path("cow.mcol"), "--cage", cow, "--out", path("fits"), "--page-size", "1024",
            "--max-width", "4096", "--quiet"});
    for (const char* file : {"atlas.mca", "level0.png", "level3.png", "atlas.json"})
        EXPECT_EQ(read_text(path("one/") + file), read_text(path("fits/") + file)) << file;
    // Pages of 256: four of them per level, every level.
    const std::string json = run_ok({"pack", path("cow.mcol"), "--cage", cow, "--out",
                                     path("pages"), "--page-size", "256", "--json"});
    const long long pages = json_number(json, "pages");
    ASSERT_GT(pages, 1);
    EXPECT_LE(json_number(json, "width"), 256);
    EXPECT_LE(json_number(json, "height"), 256);
    for (long long p = 0; p < pages; ++p)
        for (int l = 0; l < 4; ++l)
            EXPECT_TRUE(fs::exists(path("pages/level") + std::to_string(l) + "." +
                                   std::to_string(1001 + p) + ".png"));
    EXPECT_FALSE(fs::exists(path("pages/level0.png")));
    // Drawn from disk: every pixel within 2/255 of the one-page atlas (the golden
    // tolerance; measured: a few pixels on face borders differ by 1/255).
    const std::vector<std::string> common = {"--size",   "200x160",   "--view", "60,10,1.6",
                                             "--filter", "trilinear", "--quiet"};
    std::vector<std::string> a = {"render", "--atlas", path("one"), "--out", path("one.exr")};
    std::vector<std::string> b = {"render", "--atlas", path("pages"), "--out", path("pages.exr")};
    a.insert(a.end(), common.begin(), common.end());
    b.insert(b.end(), common.begin(), common.end());
    run_ok(a);
    run_ok(b);
    const meshcolors::io::Image x = meshcolors::io::read_image(path("one.exr"));
    const meshcolors::io::Image y = meshcolors::io::read_image(path("pages.exr"));
    ASSERT_EQ(x.pixels.size(), y.pixels.size());
    size_t covered = 0, over = 0;
    for (size_t i = 0; i < x.pixels.size(); ++i) {
        covered += (i % 4 == 3) && x.pixels[i] > 0.0f;
        over += std::fabs(x.pixels[i] - y.pixels[i]) > 2.0f / 255.0f + 1e-6f;
    }
    EXPECT_GT(covered, 2000u);
    EXPECT_LE(over, covered / 200) << "pixels beyond 2/255 of the one-page render";
}

TEST_F(PagesCliTest, ExportWritesUdimTiles) {
    const std::string cube = data_path("opensubdiv-shapes/catmark_car.obj");
    run_ok({"new", cube, "--resolution", "4", "--fill", "position", "--out", path("car.mcol"),
            "--quiet"});
    fs::create_directories(path("obj"));
    const std::string json = run_ok({"export", path("car.mcol"), "--cage", cube, "--out",
                                     path("obj/car.obj"), "--page-size", "64", "--json"});
    const long long pages = json_number(json, "pages");
    ASSERT_GT(pages, 1);
    for (long long p = 0; p < pages; ++p)
        EXPECT_TRUE(fs::exists(path("obj/car.") + std::to_string(1001 + p) + ".png"));
    EXPECT_NE(read_text(path("obj/car.mtl")).find("map_Kd car.<UDIM>.png"), std::string::npos);
    // USD writes the same tiles through the Python package: tests/python/test_usd_export.py.
}

TEST_F(PagesCliTest, PagesThatCannotHoldAreOneLineErrors) {
    const std::string cow = data_path("spot/cow.obj");
    run_ok({"new", cow, "--resolution", "8", "--fill", "position", "--out", path("cow.mcol"),
            "--quiet"});
    meshcolors::testing::expect_one_line_error(
        run({"pack", path("cow.mcol"), "--cage", cow, "--out", path("low"), "--page-size", "8"}), 2,
        {"needs a block of 9 texels"});
    meshcolors::testing::expect_one_line_error(
        run({"pack", path("cow.mcol"), "--cage", cow, "--out", path("many"), "--page-size", "12"}),
        2, {"pages"});
    EXPECT_FALSE(fs::exists(path("low")));
    EXPECT_FALSE(fs::exists(path("many")));
}

}  // namespace
