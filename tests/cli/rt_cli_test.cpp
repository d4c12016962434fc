// Tests of `meshcolors render --backend embree` and `meshcolors crackcheck`: images and ID
// passes written, JSON reports, the exit status contract (0 watertight, 1 cracks, 2 error,
// 3 self-intersections with --fail-on-self-intersection) and one-line errors.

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

class RtCliTest : public CliFixture {
  protected:
    // 1-channel f32 noise mesh colors for a cage.
    std::string noise_mcol(const std::string& cage, const std::string& scheme, const char* name) {
        const std::string out = path(name);
        const RunResult r =
            run({"new", cage, "--scheme", scheme, "--resolution", "8", "--fill", "noise",
                 "--channels", "1", "--type", "f32", "--out", out, "--quiet"});
        EXPECT_EQ(r.status, 0) << r.err;
        return out;
    }
};

const std::string kTorus = data_path("opensubdiv-shapes/catmark_torus.obj");
const std::string kRighthanded = data_path("opensubdiv-shapes/catmark_righthanded.obj");

TEST_F(RtCliTest, RenderWritesAnImageAndAnIdPass) {
    const std::string colors = path("torus.mcol");
    ASSERT_EQ(run({"new", kTorus, "--scheme", "catmark", "--resolution", "8", "--fill", "checker",
                   "--out", colors, "--quiet"})
                  .status,
              0);
    const RunResult r = run({"render", kTorus, "--colors", colors, "--out", path("t.png"),
                             "--backend", "embree", "--size", "64x48", "--view", "30,40",
                             "--filter", "trilinear", "--id-pass", path("id.exr")});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("render: wrote"), std::string::npos);
    const meshcolors::io::Image image = meshcolors::io::read_image(path("t.png"));
    EXPECT_EQ(image.width, 64u);
    EXPECT_EQ(image.height, 48u);
    EXPECT_EQ(image.channels, 4u);
    const meshcolors::io::Image id = meshcolors::io::read_image(path("id.exr"));
    ASSERT_EQ(id.channels, 5u);
    size_t hits = 0;
    for (uint32_t y = 0; y < id.height; ++y)
        for (uint32_t x = 0; x < id.width; ++x) {
            const bool hit = id.at(x, y, 4) == 1.0f;
            hits += hit;
            EXPECT_EQ(hit, image.at(x, y, 3) > 0.5f);
            if (hit) EXPECT_LT(id.at(x, y, 0), 32.0f);  // the torus has 32 faces
        }
    EXPECT_GT(hits, 200u);
}

TEST_F(RtCliTest, RenderWithATextureAndDisplacementQuietly) {
    const std::string disp = noise_mcol(kRighthanded, "catmark", "d.mcol");
    const RunResult r =
        run({"render", kRighthanded, "--texture", data_path("spot/cow_texture.png"), "--out",
             path("r.png"), "--size", "32", "--displacement", disp, "--scale", "0.01", "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(fs::exists(path("r.png")));
}

TEST_F(RtCliTest, RenderErrorsAreOneLineWithTheirStatus) {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"render", kTorus, "--out", path("x.png")},  // neither --colors nor --texture
             {"render", kTorus, "--texture", "missing.png", "--out", path("x.png")},
             {"render", kTorus, "--texture", data_path("spot/cow_texture.png"), "--out",
              path("x.png"), "--backend", "vulkan"},
             {"render", kTorus, "--texture", data_path("spot/cow_texture.png"), "--out",
              path("x.png"), "--view", "0,95"},
             {"render", kTorus, "--texture", data_path("spot/cow_texture.png"), "--out",
              path("x.png"), "--size", "0x10"}}) {
        const RunResult r = run(args);
        // A file that cannot be read is an I/O failure (4); the rest is bad usage (2).
        const bool missing = std::find(args.begin(), args.end(), "missing.png") != args.end();
        EXPECT_EQ(r.status, missing ? 4 : 2) << args.back();
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("meshcolors: ", 0), 0u) << r.err;
    }
}

TEST_F(RtCliTest, CrackcheckMeshColorsIsWatertight) {
    const std::string disp = noise_mcol(kRighthanded, "catmark", "d.mcol");
    const RunResult r = run({"crackcheck", kRighthanded, "--displacement", disp, "--scale", "0.01",
                             "--views", "2", "--size", "96", "--json", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_GT(json_number(r.out, "edges_checked"), 100);
    EXPECT_EQ(json_real(r.out, "max_displacement_mismatch"), 0.0);
    EXPECT_EQ(json_number(r.out, "crack_pixels"), 0);
    EXPECT_GT(json_number(r.out, "pixels_on_surface"), 1000);
    EXPECT_LT(json_real(r.out, "max_gap_relative"), 1e-9);
    EXPECT_NE(r.out.find("\"watertight\": true"), std::string::npos);
}

// On a cage without triangles the two face divisions are one lattice: colors made on the
// cage's polygons ('natural') render and crackcheck on the Catmull-Clark surface
// ('quads'), as `new --scheme none` on the billion-color torus needs. A cage with a
// triangle still refuses them, naming both divisions.
TEST_F(RtCliTest, NaturalColorsOfAnAllQuadCageFitTheCatmarkSurface) {
    const std::string natural = path("natural.mcol");
    run_ok({"new", kRighthanded, "--scheme", "none", "--resolution", "6", "--fill", "noise",
            "--channels", "1", "--type", "f32", "--out", natural, "--quiet"});
    EXPECT_EQ(
        json_string(run_ok({"info", kRighthanded, "--colors", natural, "--json"}), "division"),
        "natural");
    RunResult r = run({"render", kRighthanded, "--scheme", "catmark", "--colors", natural, "--size",
                       "48x32", "--out", path("r.png"), "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(path("r.png")));
    r = run({"crackcheck", kRighthanded, "--scheme", "catmark", "--displacement", natural,
             "--scale", "0.01", "--views", "1", "--size", "48", "--json", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("\"watertight\": true"), std::string::npos) << r.out;
    write_text(path("points.txt"), "0 0.5 0.5\n");
    EXPECT_EQ(run({"sample", natural, "--cage", kRighthanded, "--scheme", "catmark", "--at",
                   path("points.txt"), "--quiet"})
                  .status,
              0);

    const std::string nonquads = data_path("opensubdiv-shapes/catmark_nonquads.obj");
    const std::string tri = path("tri.mcol");
    run_ok({"new", nonquads, "--scheme", "none", "--resolution", "4", "--fill", "noise",
            "--channels", "1", "--type", "f32", "--out", tri, "--quiet"});
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"render", nonquads, "--scheme", "catmark", "--colors", tri, "--size", "32x32",
              "--out", path("t.png")},
             {"crackcheck", nonquads, "--scheme", "catmark", "--displacement", tri, "--scale",
              "0.01", "--views", "1", "--size", "32", "--image", path("t.png")}}) {
        r = run(args);
        meshcolors::testing::expect_one_line_error(
            r, 2, {tri, "divides faces as 'natural' but the catmark surface needs 'quads'"});
        EXPECT_FALSE(fs::exists(path("t.png")));
    }
}

TEST_F(RtCliTest, CrackcheckTextureFindsCracksAndWritesTheOverlay) {
    // A texture whose values jump at the UV seams: the cow's own color texture (red).
    const RunResult r = run({"crackcheck", kRighthanded, "--displacement-texture",
                             data_path("spot/cow_texture.png"), "--scale", "0.05", "--views", "4",
                             "--size", "96", "--json", "--image", path("cracks.png")});
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_GT(json_real(r.out, "max_displacement_mismatch"), 0.0);
    EXPECT_GT(json_real(r.out, "max_gap"), 0.0);
    EXPECT_NE(r.out.find("\"uv_seam\": true"), std::string::npos);
    EXPECT_NE(r.out.find("\"watertight\": false"), std::string::npos);
    EXPECT_NE(r.err.find("crackcheck: "), std::string::npos);  // progress on stderr
    const meshcolors::io::Image overlay = meshcolors::io::read_image(path("cracks.png"));
    EXPECT_EQ(overlay.width, 4u * 96u);
    EXPECT_EQ(overlay.height, 96u);
}

TEST_F(RtCliTest, CrackcheckOnAnOpenCageSkipsTheImageTest) {
    const std::string cage = data_path("opensubdiv-shapes/catmark_edgeonly.obj");
    const std::string disp = noise_mcol(cage, "catmark", "d.mcol");
    const RunResult r =
        run({"crackcheck", cage, "--displacement", disp, "--scale", "0.01", "--json", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("skipped"), std::string::npos);
    // No outside, so no handedness and no left-handed warning.
    EXPECT_EQ(json_string(r.out, "orientation"), "open");
    const std::string direction = json_string(r.out, "displacement_direction");
    EXPECT_TRUE(direction == "along the normal" || direction == "both") << direction;
}

TEST_F(RtCliTest, CrackcheckErrors) {
    const std::string disp = noise_mcol(kTorus, "catmark", "d.mcol");
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"crackcheck", kTorus, "--displacement", disp},  // no --scale
             {"crackcheck", kTorus, "--scale", "1"},          // no map
             {"crackcheck", kTorus, "--displacement", disp, "--displacement-texture", "x.png",
              "--scale", "1"},
             {"crackcheck", kTorus, "--displacement", disp, "--scale", "nan"},
             {"crackcheck", kTorus, "--displacement", disp, "--scale", "1", "--scheme", "loop"},
             {"crackcheck", kTorus, "--displacement", "missing.mcol", "--scale", "1"}}) {
        const RunResult r = run(args);
        const bool missing = std::find(args.begin(), args.end(), "missing.mcol") != args.end();
        EXPECT_EQ(r.status, missing ? 4 : 2) << r.out;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
}

const std::string kLefthanded = data_path("opensubdiv-shapes/catmark_lefthanded.obj");

TEST_F(RtCliTest, CrackcheckTellsFoldsFromCracksOnTheLeftHandedCage) {
    // The reproduction: noise at R = 8, --scale 0.05 (inwards on this clockwise
    // cage) folds the thin model through itself; it used to be called 62,455 crack pixels.
    const std::string disp = noise_mcol(kLefthanded, "catmark", "d.mcol");
    const std::vector<std::string> args = {"crackcheck",     kLefthanded, "--scheme",   "catmark",
                                           "--displacement", disp,        "--scale",    "0.05",
                                           "--json",         "--image",   path("f.png")};
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(json_number(r.out, "crack_pixels"), 0);
    EXPECT_GT(json_number(r.out, "self_intersection_pixels"), 10000);
    EXPECT_EQ(json_string(r.out, "orientation"), "left-handed");
    EXPECT_EQ(json_string(r.out, "displacement_direction"), "inward");
    EXPECT_NE(r.out.find("\"self_intersections\": true"), std::string::npos);
    EXPECT_NE(r.out.find("\"watertight\": true"), std::string::npos);
    EXPECT_NE(r.err.find("warning: " + kLefthanded + " is left-handed"), std::string::npos)
        << r.err;
    // Magenta marks the folds in the overlay; no red or yellow crack pixel.
    const meshcolors::io::Image overlay = meshcolors::io::read_image(path("f.png"));
    size_t magenta = 0, crack = 0;
    for (uint32_t y = 0; y < overlay.height; ++y)
        for (uint32_t x = 0; x < overlay.width; ++x) {
            const float red = overlay.at(x, y, 0), green = overlay.at(x, y, 1),
                        blue = overlay.at(x, y, 2);
            magenta += red == 1.0f && green == 0.0f && blue == 1.0f;
            crack += red == 1.0f && blue == 0.0f;
        }
    EXPECT_GT(magenta, 10000u);
    EXPECT_EQ(crack, 0u);
    // Folds fail the check only when asked to.
    std::vector<std::string> strict = args;
    strict.push_back("--fail-on-self-intersection");
    EXPECT_EQ(run(strict).status, 3);
    // Outwards (a negative scale on this cage) the model does not fold.
    const RunResult out = run({"crackcheck", kLefthanded, "--displacement", disp, "--scale",
                               "-0.05", "--json", "--quiet", "--fail-on-self-intersection"});
    EXPECT_EQ(json_string(out.out, "displacement_direction"), "outward");
    EXPECT_EQ(json_number(out.out, "crack_pixels"), 0);
    EXPECT_LE(json_number(out.out, "self_intersection_pixels"), 1);
}

TEST_F(RtCliTest, CrackcheckOnTheRightHandedCageFindsNoCracks) {
    const std::string disp = noise_mcol(kRighthanded, "catmark", "d.mcol");
    const RunResult r = run({"crackcheck", kRighthanded, "--displacement", disp, "--scale", "0.05",
                             "--fail-on-self-intersection"});
    // 8 fold pixels (the "8 crack pixels"), no crack: exit 3 only because asked.
    EXPECT_EQ(r.status, 3) << r.out << r.err;
    EXPECT_NE(r.out.find("crack pixels:              0 of"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("self-intersection pixels:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("displacement:              outward"), std::string::npos) << r.out;
    EXPECT_EQ(r.err.find("left-handed"), std::string::npos) << r.err;
}

TEST_F(RtCliTest, CracksStillExitOneWithSelfIntersectionsAllowed) {
    const RunResult r = run({"crackcheck", kRighthanded, "--displacement-texture",
                             data_path("spot/cow_texture.png"), "--scale", "0.05", "--views", "2",
                             "--size", "96", "--json", "--quiet", "--fail-on-self-intersection"});
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_GT(json_number(r.out, "crack_pixels"), 0);
}

TEST_F(RtCliTest, SharpEdgesAreListedAndExemptOneByOne) {
    // catmark_cube_creases2: infinitely sharp creases open gaps for any map displaced
    // along the normal; they are listed, and the check stays watertight.
    const std::string cage = data_path("opensubdiv-shapes/catmark_cube_creases2.obj");
    const std::string disp = noise_mcol(cage, "catmark", "d.mcol");
    const RunResult r = run({"crackcheck", cage, "--displacement", disp, "--scale", "0.05",
                             "--views", "2", "--size", "64", "--json", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    const long long sharp = json_number(r.out, "sharp_edges");
    EXPECT_GT(sharp, 0);
    EXPECT_LT(sharp, json_number(r.out, "edges_checked"));
    EXPECT_GT(json_real(r.out, "max_gap_relative"), 1e-4);
    EXPECT_LT(json_real(r.out, "max_smooth_gap_relative"), 1e-9);
    EXPECT_NE(r.out.find("\"sharp_edge_ids\": ["), std::string::npos);
}

TEST_F(RtCliTest, DisplacementChannelsAreChosenNotIgnored) {
    const std::string rgb = path("rgb.mcol");
    ASSERT_EQ(run({"new", kTorus, "--scheme", "catmark", "--resolution", "4", "--fill", "noise",
                   "--channels", "3", "--type", "f32", "--out", rgb, "--quiet"})
                  .status,
              0);
    // Several channels: the note says which one is used.
    const RunResult r = run({"crackcheck", kTorus, "--displacement", rgb, "--scale", "0.01",
                             "--views", "1", "--size", "32", "--channel", "2", "--json"});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(json_number(r.out, "displacement_channel"), 2);
    EXPECT_NE(r.err.find(rgb + " has 3 channels; using channel 2"), std::string::npos) << r.err;
    // Out of range: one line naming the file and its channel count, exit 2, for both
    // commands that take a displacement.
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"crackcheck", kTorus, "--displacement", rgb, "--scale", "0.01", "--channel", "3"},
             {"render", kTorus, "--colors", rgb, "--out", path("x.png"), "--displacement", rgb,
              "--channel", "3"}}) {
        const RunResult bad = run(args);
        EXPECT_EQ(bad.status, 2) << args[0];
        EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
        EXPECT_NE(bad.err.find(rgb + " has 3 channels; --channel 3 is out of range"),
                  std::string::npos)
            << bad.err;
        EXPECT_FALSE(fs::exists(path("x.png")));
    }
}

TEST_F(RtCliTest, WrapIsAnOptionOfEveryTextureReader) {
    const RunResult r = run({"crackcheck", kRighthanded, "--displacement-texture",
                             data_path("spot/cow_texture.png"), "--scale", "0.01", "--views", "0",
                             "--wrap", "clamp", "--json", "--quiet"});
    EXPECT_EQ(json_string(r.out, "wrap"), "clamp");
    for (const std::string command : {"crackcheck", "render", "bake"}) {
        const RunResult bad =
            run({command, kRighthanded, "--wrap", "black", "--texture",
                 data_path("spot/cow_texture.png"), "--displacement-texture",
                 data_path("spot/cow_texture.png"), "--scale", "1", "--out", path("w.out")});
        EXPECT_EQ(bad.status, 2) << command << bad.err;
    }
    const RunResult help = run({"crackcheck", "--help"});
    EXPECT_NE(help.out.find("--wrap"), std::string::npos);
    EXPECT_NE(help.out.find("--fail-on-self-intersection"), std::string::npos);
    EXPECT_NE(help.out.find("--channel"), std::string::npos);
}

}  // namespace

namespace {

// The reproduction of inexact edges: noise at R = 8 on cages whose neighbouring
// faces run along their edges in opposite directions, checked at non-dyadic samples per
// edge (k/3 from one face and (3-k)/3 from the other used to differ by one float step:
// exit 1, mismatch 5.96e-8 on 4 edges of catmark_cube) and at tessellation 6.
TEST_F(RtCliTest, CrackcheckIsWatertightAtNonDyadicParameters) {
    for (const char* name : {"catmark_cube", "loop_cube", "catmark_pyramid"}) {
        const std::string cage = data_path(std::string("opensubdiv-shapes/") + name + ".obj");
        const std::string scheme = std::string(name).substr(0, std::string(name).find('_'));
        const std::string disp = noise_mcol(cage, scheme, "d.mcol");
        for (const char* samples : {"3", "5", "7", "12"}) {
            const RunResult r =
                run({"crackcheck", cage, "--scheme", scheme, "--displacement", disp, "--scale",
                     "0.1", "--samples", samples, "--views", "0", "--json", "--quiet"});
            EXPECT_EQ(r.status, 0) << name << " --samples " << samples << ": " << r.out;
            EXPECT_EQ(json_real(r.out, "max_displacement_mismatch"), 0.0) << name << " " << samples;
        }
        const RunResult r =
            run({"crackcheck", cage, "--scheme", scheme, "--displacement", disp, "--scale", "0.1",
                 "--tessellation", "6", "--views", "2", "--size", "96", "--json", "--quiet"});
        EXPECT_EQ(r.status, 0) << name << " --tessellation 6: " << r.out;
        EXPECT_EQ(json_number(r.out, "crack_pixels"), 0) << name;
    }
}

}  // namespace
