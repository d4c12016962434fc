// Tests of `meshcolors bake` and `meshcolors unbake`: JSON reports checked against `info`,
// the images unbake writes, progress on stderr, and the one-line error contract.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

class BakeCliTest : public CliFixture {
  protected:
    std::string run_ok(const std::vector<std::string>& args) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        return r.out;
    }

    /// Exit `status` (2: bad usage or input; 4: a file that cannot be read or written), no
    /// stdout, one line "meshcolors: ..." containing every needle.
    void run_error(const std::vector<std::string>& args, const std::vector<std::string>& needles,
                   int status = 2) {
        expect_one_line_error(run(args), status, needles);
    }
};

TEST_F(BakeCliTest, JsonReportMatchesInfo) {
    const std::string out = path("cow.mcol");
    const std::string json =
        run_ok({"bake", cow(), "--texture", cow_texture(), "--out", out, "--json", "--quiet"});
    ASSERT_TRUE(fs::exists(out));
    const std::string info = run_ok({"info", cow(), "--colors", out, "--json"});
    const long long total = json_number(info.substr(info.find("\"colors\": {")), "total");
    EXPECT_GT(total, 0);
    EXPECT_EQ(json_number(json, "colors"), total);
    EXPECT_EQ(json_number(json, "bytes"), total * 3);  // u8 x 3 channels
    EXPECT_EQ(json_number(json, "bytes"), json_number(info, "color_bytes"));
    EXPECT_EQ(json_number(json, "faces"), 5856);
    EXPECT_EQ(json_number(json, "texture_texels"), 1024 * 1024);
    EXPECT_EQ(json_number(json, "texture_bytes"), 1024 * 1024 * 3);
    EXPECT_EQ(json_number(json, "resolution_min"), json_number(info, "min"));
    EXPECT_EQ(json_number(json, "resolution_max"), json_number(info, "max"));
    EXPECT_GE(json_number(json, "resolution_min"), 1);
    EXPECT_LE(json_number(json, "resolution_max"), 256);
    EXPECT_EQ(json_string(json, "scheme"), "none");
    EXPECT_EQ(json_string(json, "type"), "u8");
    EXPECT_NE(json.find("\"seconds\""), std::string::npos);
    EXPECT_NE(json.find("\"power_of_two\": true"), std::string::npos);
}

TEST_F(BakeCliTest, SchemeResolutionTypeAndChannels) {
    const std::string out = path("cow_catmark.mcol");
    const std::string json =
        run_ok({"bake", cow(), "--texture", cow_texture(), "--out", out, "--scheme", "catmark",
                "--resolution", "4", "--type", "f16", "--channels", "1", "--json", "--quiet"});
    const std::string info = run_ok({"info", cow(), "--colors", out, "--json"});
    EXPECT_EQ(json_string(info, "division"), "quads");  // catmark divides the triangles
    EXPECT_EQ(json_number(json, "colors"),
              json_number(info.substr(info.find("\"colors\": {")), "total"));
    EXPECT_EQ(json_number(json, "resolution_min"), 4);
    EXPECT_EQ(json_number(json, "resolution_max"), 4);
    EXPECT_EQ(json_number(json, "bytes"), json_number(json, "colors") * 2);
    EXPECT_EQ(json_string(json, "scheme"), "catmark");
    EXPECT_EQ(json_number(info, "channels"), 1);
}

TEST_F(BakeCliTest, BudgetLimitsTheColors) {
    const std::string json =
        run_ok({"bake", cow(), "--texture", cow_texture(), "--out", path("small.mcol"), "--budget",
                "100000", "--json", "--quiet"});
    EXPECT_LE(json_number(json, "colors"), 100000);
    EXPECT_GT(json_number(json, "colors"), 20000);
}

TEST_F(BakeCliTest, ProgressGoesToStderrUnlessQuiet) {
    const RunResult r = run(
        {"bake", cow(), "--texture", cow_texture(), "--out", path("p.mcol"), "--resolution", "16"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("wrote " + path("p.mcol") + ": ", 0), 0u) << r.out;
    // Not a terminal: whole lines, every 10% at most once, ending at 100%.
    std::istringstream lines(r.err);
    std::string line, last;
    int count = 0;
    while (std::getline(lines, line)) {
        EXPECT_TRUE(std::regex_match(line, std::regex("bake: [0-9]+0%"))) << line;
        last = line;
        ++count;
    }
    EXPECT_GE(count, 2);
    EXPECT_LE(count, 10);
    EXPECT_EQ(last, "bake: 100%");
    const RunResult quiet = run({"bake", cow(), "--texture", cow_texture(), "--out", path("q.mcol"),
                                 "--resolution", "2", "--quiet"});
    EXPECT_EQ(quiet.status, 0);
    EXPECT_EQ(quiet.out, "");
    EXPECT_EQ(quiet.err, "");
}

TEST_F(BakeCliTest, UnbakeWritesAnImageOfTheGivenSize) {
    const std::string colors = path("cow.mcol");
    run_ok({"bake", cow(), "--texture", cow_texture(), "--out", colors, "--resolution", "8",
            "--quiet"});
    const std::string png = path("cow.png");
    const RunResult r = run({"unbake", colors, "--cage", cow(), "--size", "128x64", "--out", png});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("wrote " + png + ": 128x64, 3 channels, ", 0), 0u) << r.out;
    EXPECT_NE(r.err.find("unbake: 100%"), std::string::npos) << r.err;
    const meshcolors::io::Image image = meshcolors::io::read_image(png);
    EXPECT_EQ(image.width, 128u);
    EXPECT_EQ(image.height, 64u);
    EXPECT_EQ(image.channels, 3u);
    // The atlas covers about half of the texture: the rest (less the gutter) is zero.
    size_t black = 0;
    for (float v : image.pixels) black += v == 0.0f;
    EXPECT_GT(black, image.pixels.size() / 10);
    EXPECT_LT(black, image.pixels.size() * 7 / 10);

    const std::string exr = path("cow.exr");
    run_ok({"unbake", colors, "--cage", cow(), "--size", "32", "--out", exr, "--gutter", "0",
            "--filter", "nearest", "--quiet"});
    const meshcolors::io::Image square = meshcolors::io::read_image(exr);
    EXPECT_EQ(square.width, 32u);
    EXPECT_EQ(square.height, 32u);
}

TEST_F(BakeCliTest, UnbakeThroughALimitSurface) {
    const std::string colors = path("loop.mcol");
    run_ok({"bake", cow(), "--texture", cow_texture(), "--out", colors, "--scheme", "loop",
            "--resolution", "4", "--quiet"});
    run_ok({"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("loop.png"),
            "--scheme", "loop", "--quiet"});
    EXPECT_EQ(meshcolors::io::read_image(path("loop.png")).width, 64u);
    // The colors divide faces naturally (Loop); Catmull-Clark needs quads.
    run_error({"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("bad.png"),
               "--scheme", "catmark"},
              {colors, "'natural'", "catmark", "'quads'"});
    EXPECT_FALSE(fs::exists(path("bad.png")));
}

TEST_F(BakeCliTest, Errors) {
    const std::string out = path("x.mcol");
    run_error({"bake", cow(), "--out", out}, {"--texture"});
    run_error({"bake", cow(), "--texture", path("missing.png"), "--out", out}, {"missing.png"}, 4);
    { std::ofstream(path("garbage.png")) << "not a png"; }
    run_error({"bake", cow(), "--texture", path("garbage.png"), "--out", out}, {"garbage.png"});
    {
        std::ofstream obj(path("no_uvs.obj"));
        obj << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n";
    }
    run_error({"bake", path("no_uvs.obj"), "--texture", cow_texture(), "--out", out},
              {"no_uvs.obj", "has no UVs"});
    run_error({"bake", cow(), "--texture", cow_texture(), "--out", out, "--resolution", "4",
               "--match-texels"},
              {"--resolution", "--match-texels"});
    run_error({"bake", cow(), "--texture", cow_texture(), "--out", out, "--budget", "100"},
              {"budget of 100 colors"});
    run_error({"bake", cow(), "--texture", cow_texture(), "--out", out, "--scheme", "doo-sabin"},
              {"--scheme"});
    run_error({"bake", cow(), "--texture", cow_texture(), "--out", out, "--type", "u16"},
              {"--type"});
    EXPECT_FALSE(fs::exists(out));  // nothing written on any error

    run_ok(
        {"bake", cow(), "--texture", cow_texture(), "--out", out, "--resolution", "2", "--quiet"});
    run_error({"unbake", out, "--cage", cow(), "--size", "0", "--out", path("a.png")}, {"--size"});
    run_error({"unbake", out, "--cage", cow(), "--size", "64x", "--out", path("a.png")},
              {"--size"});
    run_error({"unbake", out, "--cage", cow(), "--out", path("a.png")}, {"--size"});
    run_error({"unbake", out, "--cage", data_path("opensubdiv-shapes/catmark_cube.obj"), "--size",
               "64", "--out", path("a.png")},
              {out});
}

// OpenImageIO is a module loaded on first use (io/detail/image_backend.hpp): a command that
// needs an image and cannot load it fails with one line naming the path it tried, writes
// nothing, and a command that reads no image never loads it.
TEST_F(BakeCliTest, WithoutTheOpenImageIoModuleOnlyImageCommandsFail) {
    const std::string module = path("no_such_module.so");
    const std::string out = path("cow.mcol");
    ::setenv("MESHCOLORS_OIIO_MODULE", module.c_str(), 1);
    const RunResult bake = run({"bake", cow(), "--texture", cow_texture(), "--out", out});
    const RunResult info = run({"info", cow(), "--resolution", "2", "--json"});
    ::unsetenv("MESHCOLORS_OIIO_MODULE");
    expect_one_line_error(bake, 2, {"cannot load the OpenImageIO module", module});
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(info.status, 0) << info.err;
    EXPECT_EQ(json_number(info.out, "faces"), 5856);
}

}  // namespace
