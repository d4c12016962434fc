// Bad input and honest outputs (issue 9): files that hold no cage, unknown OBJ statements
// and --strict, the exit status of every kind of failure, outputs checked before any work,
// files written as one set, float colors never clipped through 8 bits, bake's texel density
// and budget, the one default scheme rule, and .mcol files known by their header.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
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
using meshcolors::testing::json_real;
using meshcolors::testing::json_string;
using meshcolors::testing::read_text;
using meshcolors::testing::RunResult;
using meshcolors::testing::write_text;

namespace {

std::string cube() { return data_path("opensubdiv-shapes/catmark_cube.obj"); }
std::string cow() { return data_path("spot/cow.obj"); }
std::string cow_texture() { return data_path("spot/cow_texture.png"); }

class RobustnessCliTest : public CliFixture {
  protected:
    /// The error contract with exit status `status`: nothing on stdout, one stderr line
    /// "meshcolors: ..." (after any warnings) holding every needle.
    std::string expect_failure(int status, const std::vector<std::string>& args,
                               const std::vector<std::string>& needles) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, status) << r.out << r.err;
        EXPECT_EQ(r.out, "");
        const size_t last = r.err.rfind("meshcolors: ", r.err.size() >= 2 ? r.err.size() - 2 : 0);
        EXPECT_NE(last, std::string::npos) << r.err;
        const std::string line = last == std::string::npos ? r.err : r.err.substr(last);
        EXPECT_EQ(line.find("warning:"), std::string::npos) << r.err;
        EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << r.err;
        for (const auto& needle : needles)
            EXPECT_NE(line.find(needle), std::string::npos)
                << "the error lacks '" << needle << "': " << r.err;
        return r.err;
    }

    /// `meshcolors new` at resolution 4 into `name` (fill: noise unless `extra` has one).
    std::string new_colors(const std::string& cage, const std::string& name,
                           std::vector<std::string> extra = {}) {
        if (std::find(extra.begin(), extra.end(), "--fill") == extra.end())
            extra.insert(extra.end(), {"--fill", "noise"});
        std::vector<std::string> args{"new",   cage,       "--resolution", "4",
                                      "--out", path(name), "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
        return path(name);
    }

    /// The names in this test's scratch directory but run/.
    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_))
            if (entry.path().filename() != "run") names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
};

// --- files that hold no cage ----------------------------------------------------------

TEST_F(RobustnessCliTest, FilesThatHoldNoCageAreRefusedAndNothingIsWritten) {
    struct Case {
        const char* name;
        std::string text;
        const char* needle;
    };
    const std::vector<Case> cases = {
        {"letter.obj", "Dear reader,\nthis is not a mesh.\n", "line 1 'Dear reader,'"},
        {"empty.obj", "", "empty"},
        {"points.obj", "v 0 0 0\nv 1 0 0\n", "no 'f' statements"},
        {"binary.obj", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "is not text"},
        {"nurbs.obj",
         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\ncstype bspline\ndeg 1 1\nsurf 0 1 0 1 1 2 3 4\nend\n",
         "nurbs.obj:7: surf has no 'parm u' before its end (line 8)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        write_text(path(c.name), c.text);
        expect_failure(2,
                       {"new", path(c.name), "--resolution", "2", "--fill", "checker", "--out",
                        path("out.mcol"), "--quiet"},
                       {c.name, c.needle});
        expect_failure(2, {"info", path(c.name), "--quiet"}, {c.name});
        EXPECT_FALSE(fs::exists(path("out.mcol")));
    }
}

TEST_F(RobustnessCliTest, UnknownStatementsWarnUnlessQuietAndStrictRefusesThem) {
    write_text(path("odd.obj"), read_text(cube()) + "frobnicate 1 2 3\n");
    const RunResult r = run({"info", path("odd.obj")});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("meshcolors: warning: " + path("odd.obj") + ":"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("unknown OBJ statement 'frobnicate' ignored"), std::string::npos) << r.err;
    EXPECT_EQ(run({"info", path("odd.obj"), "--quiet"}).err, "");
    // --strict on every command that loads a cage.
    for (const std::string command : {"info", "new", "bake", "render", "crackcheck"}) {
        SCOPED_TRACE(command);
        const RunResult help = run({command, "--help"});
        EXPECT_NE(help.out.find("--strict"), std::string::npos);
    }
    expect_failure(2, {"info", path("odd.obj"), "--strict"}, {"odd.obj:", "frobnicate", "strict"});
    expect_failure(2,
                   {"new", path("odd.obj"), "--strict", "--resolution", "2", "--fill", "checker",
                    "--out", path("odd.mcol")},
                   {"frobnicate"});
    EXPECT_FALSE(fs::exists(path("odd.mcol")));
}

// --- exit statuses ----------------------------------------------------------------------

TEST_F(RobustnessCliTest, EveryKindOfFailureHasItsExitStatus) {
    // 2: invalid usage or input.
    expect_failure(2, {"info", cube(), "--resolution", "0"}, {"--resolution"});
    expect_failure(2, {"info", cube(), "--scheme", "sqrt3"}, {"sqrt3"});
    // 4: a file that cannot be read or written.
    expect_failure(4, {"info", path("missing.obj")}, {"missing.obj"});
    expect_failure(4,
                   {"new", cube(), "--resolution", "2", "--fill", "checker", "--out",
                    path("no/such/dir/x.mcol")},
                   {"--out", "no/such/dir"});
    fs::create_directories(path("a-directory"));
    expect_failure(
        4, {"new", cube(), "--resolution", "2", "--fill", "checker", "--out", path("a-directory")},
        {"--out", "a directory"});
    EXPECT_TRUE(fs::is_empty(path("a-directory")));
    // 5: the rendering backend failed at run time. With no EGL vendor library, glvnd's EGL
    // cannot make a context.
    const std::string colors = new_colors(cow(), "cow.mcol");
    ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json", 1);
    expect_failure(5,
                   {"render", cow(), "--colors", colors, "--backend", "gl", "--out",
                    path("cow.png"), "--size", "16"},
                   {"EGL"});
    ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
    EXPECT_FALSE(fs::exists(path("cow.png")));
}

// --- outputs checked before any work, inputs before any write ---------------------------

TEST_F(RobustnessCliTest, UnwritableOutputsFailBeforeAnyWork) {
    const std::string colors = new_colors(cow(), "cow.mcol");
    // No progress line, no render: the one line is the error.
    const std::vector<std::vector<std::string>> commands = {
        {"bake", cow(), "--texture", cow_texture(), "--out", path("none/cow.mcol")},
        {"render", cow(), "--colors", colors, "--out", path("none/cow.png"), "--size", "32"},
        {"render", cow(), "--colors", colors, "--out", path("cow.png"), "--id-pass",
         path("none/id.exr"), "--size", "32"},
        {"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("none/tex.png")},
        {"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("tex.png"), "--compare",
         cow_texture(), "--diff", path("none/diff.png")},
        {"pack", colors, "--cage", cow(), "--out", path("cow.mcol/atlas")},
    };
    for (const auto& args : commands) {
        SCOPED_TRACE(args[0] + " " + args[args.size() - 1]);
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 4) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.find("%"), std::string::npos) << "work began: " << r.err;
    }
    EXPECT_EQ(files(), std::vector<std::string>{"cow.mcol"});
}

TEST_F(RobustnessCliTest, UnbakeCompareWithBadReferenceLeavesNoOutput) {
    const std::string colors = new_colors(cow(), "cow.mcol");
    write_text(path("not-an-image.png"), "this is text, not a PNG\n");
    expect_failure(2,
                   {"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("tex.png"),
                    "--compare", path("not-an-image.png")},
                   {"not-an-image.png"});
    expect_failure(4,
                   {"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("tex.png"),
                    "--compare", path("missing.png")},
                   {"missing.png"});
    // A reference of another size is known before the work, too.
    expect_failure(2,
                   {"unbake", colors, "--cage", cow(), "--size", "64", "--out", path("tex.png"),
                    "--compare", cow_texture()},
                   {"--compare", "64x64"});
    EXPECT_FALSE(fs::exists(path("tex.png")));
}

// --- multi-file outputs are one set -----------------------------------------------------

TEST_F(RobustnessCliTest, RenderImageAndIdPassAreWrittenTogetherOrNotAtAll) {
    const std::string colors = new_colors(cow(), "cow.mcol");
    // PNG cannot hold the 5-channel ID pass: the second file fails after the image was
    // written to its temporary.
    expect_failure(2,
                   {"render", cow(), "--colors", colors, "--out", path("cow.png"), "--id-pass",
                    path("id.png"), "--size", "32", "--quiet"},
                   {path("id.png") + ":", "at most 4 channels"});
    EXPECT_EQ(files(), std::vector<std::string>{"cow.mcol"});
    const RunResult ok = run({"render", cow(), "--colors", colors, "--out", path("cow.png"),
                              "--id-pass", path("id.exr"), "--size", "32", "--quiet"});
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_EQ(files(), (std::vector<std::string>{"cow.mcol", "cow.png", "id.exr"}));
}

TEST_F(RobustnessCliTest, PackWritesAllLevelsAndAtlasJsonOrNone) {
    const std::string colors = new_colors(cow(), "cow.mcol");
    // atlas.json cannot be written (a directory is in its place): no level appears either.
    fs::create_directories(path("atlas/atlas.json"));
    expect_failure(4, {"pack", colors, "--cage", cow(), "--out", path("atlas"), "--quiet"},
                   {"atlas.json"});
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(path("atlas")))
        left.push_back(entry.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"atlas.json"});
    // A directory pack created itself is removed again.
    fs::remove_all(path("atlas"));
    write_text(path("nested"), "a file where pack wants a directory\n");
    expect_failure(4, {"pack", colors, "--cage", cow(), "--out", path("nested/atlas")}, {});
    EXPECT_EQ(files(), (std::vector<std::string>{"cow.mcol", "nested"}));
}

// --- float colors are not clipped through 8 bits ----------------------------------------

TEST_F(RobustnessCliTest, PackKeepsFloatColorsOutsideZeroOneInFloatLevels) {
    for (const std::string type : {"f32", "f16"}) {
        SCOPED_TRACE(type);
        const std::string colors =
            new_colors(cow(), type + ".mcol", {"--fill", "constant:2.5", "--type", type});
        const RunResult r = run({"pack", colors, "--cage", cow(), "--out", path(type), "--json"});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("level0.exr"), std::string::npos) << r.out;
        EXPECT_FALSE(fs::exists(path(type + "/level0.png")));
        const meshcolors::io::Image level0 = meshcolors::io::read_image(path(type + "/level0.exr"));
        const float largest = *std::max_element(level0.pixels.begin(), level0.pixels.end());
        EXPECT_EQ(largest, 2.5f);  // clipped, it would be 1
    }
    // 8-bit colors keep 8-bit PNG levels.
    const std::string u8 = new_colors(cow(), "u8.mcol");
    const RunResult r = run({"pack", u8, "--cage", cow(), "--out", path("u8"), "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(path("u8/level0.png")));
}

TEST_F(RobustnessCliTest, GlRenderOfFloatColorsDoesNotClipThemTo8Bits) {
    // Unlit is not an option of the command: with the headlight a color of 0.5 and one of
    // 2.5 differ however the light falls, unless the texture clipped 2.5 to 1 and the light
    // made both bright. Compare 2.5 against 1.0: equal images mean clipping at upload.
    const std::string big =
        new_colors(cow(), "big.mcol", {"--fill", "constant:2.5", "--type", "f32"});
    const std::string one =
        new_colors(cow(), "one.mcol", {"--fill", "constant:1", "--type", "f32"});
    for (const auto& [colors, out] :
         {std::pair{big, std::string("big.exr")}, std::pair{one, std::string("one.exr")}}) {
        const RunResult r = run({"render", cow(), "--colors", colors, "--backend", "gl", "--out",
                                 path(out), "--size", "32", "--quiet"});
        if (r.status == 5) GTEST_SKIP() << "no OpenGL here: " << r.err;
        ASSERT_EQ(r.status, 0) << r.err;
    }
    const meshcolors::io::Image a = meshcolors::io::read_image(path("big.exr"));
    const meshcolors::io::Image b = meshcolors::io::read_image(path("one.exr"));
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    double larger = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) larger += a.pixels[i] > b.pixels[i] + 1e-3f;
    EXPECT_GT(larger, 0.0) << "2.5 rendered exactly as 1.0: clipped to 8 bits";
    // Nor does the framebuffer clip: a float image keeps the lit values above 1.
    float brightest = 0.0f;
    for (float x : a.pixels) brightest = std::max(brightest, x);
    EXPECT_GT(brightest, 1.0f) << "the rendered image was clipped to [0, 1]";
}

// --- bake: texel density, degenerate UVs, a default budget ------------------------------

// An 8-bit output image cannot hold what a float render holds: the command says how many
// samples it clips (and a float format keeps them, silently).
TEST_F(RobustnessCliTest, EightBitOutputsSayWhatTheyClip) {
    const std::string big =
        new_colors(cow(), "big.mcol", {"--fill", "constant:2.5", "--type", "f32"});
    RunResult r = run({"render", cow(), "--colors", big, "--out", path("big.png"), "--size", "32"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("samples outside [0, 1] are clipped in this 8-bit format"),
              std::string::npos)
        << r.err;
    r = run({"render", cow(), "--colors", big, "--out", path("big.exr"), "--size", "32"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("clipped"), std::string::npos) << r.err;
    const std::string one = new_colors(cow(), "one.mcol", {"--fill", "constant:0.5"});
    r = run({"render", cow(), "--colors", one, "--out", path("one.png"), "--size", "32"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("clipped"), std::string::npos) << r.err;
}

// Ctrl-C during a long operation stops it at its next progress check: exit 130, the
// library's "cancelled" message, and no output file or temporary left behind. The signal
// comes 4 s in: the bake (R = 64, about 10 s) has begun by then even on a loaded machine
// (at 1.5 s, under a CI build beside benchmarks, it was once still reading its inputs,
// before any progress check, and the signal's default action ended it without a message).
TEST_F(RobustnessCliTest, InterruptedBakeStopsCleanlyWithStatus130) {
    const std::string out = path("big.mcol");
    const std::string command =
        "timeout --preserve-status -s INT 4 '" MESHCOLORS_CLI_PATH "' bake '" + cow() +
        "' --texture '" + cow_texture() + "' --resolution 64 --out '" + out + "' --quiet 2>'" +
        path("err.txt") + "'";
    const int raw = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << raw;
    EXPECT_EQ(WEXITSTATUS(raw), 130);
    const std::string err = read_text(path("err.txt"));
    EXPECT_NE(err.find("cancelled"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(path("")))
        EXPECT_EQ(entry.path().filename().string().find("big.mcol"), std::string::npos)
            << "left behind: " << entry.path();
}

TEST_F(RobustnessCliTest, BakeOnOverlappingUvsWarnsAndStaysUnderTheDefaultBudget) {
    // catmark_pawn maps every one of its 588 faces onto the whole texture.
    const std::string pawn = data_path("opensubdiv-shapes/catmark_pawn.obj");
    const std::string err =
        expect_failure(2, {"bake", pawn, "--texture", cow_texture(), "--out", path("pawn.mcol")},
                       {"--max-colors 16777216", "38538241 colors"});
    EXPECT_NE(
        err.find("warning: " + pawn + ": the faces' UV areas add up to 588 times the texture"),
        std::string::npos)
        << err;
    EXPECT_FALSE(fs::exists(path("pawn.mcol")));
    // Raised or fitted explicitly, it bakes, and the JSON says what the density came out as.
    const RunResult r = run({"bake", pawn, "--texture", cow_texture(), "--out", path("pawn.mcol"),
                             "--max-resolution", "4", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(json_real(r.out, "uv_area"), 588.0, 1e-6);
    const double texels = 588.0 * 1024.0 * 1024.0;
    EXPECT_NEAR(json_real(r.out, "covered_texels"), texels, 1e-3);
    EXPECT_NEAR(json_real(r.out, "colors_per_texel"), double(json_number(r.out, "colors")) / texels,
                1e-12);
    EXPECT_EQ(json_number(r.out, "degenerate_uv_faces"), 0);
}

TEST_F(RobustnessCliTest, BakeNamesFacesWithoutUvArea) {
    // Two quads; the second has all four corners on one UV point.
    write_text(path("flat.obj"),
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0 0\nvt 1e-9 0\nvt 1e-9 1e-9\nvt 0 1e-9\n"
               "f 1/1 2/2 3/3 4/4\nf 2/5 5/6 6/7 3/8\n");
    const RunResult r = run({"bake", path("flat.obj"), "--texture", cow_texture(), "--out",
                             path("flat.mcol"), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("1 of 2 faces have no UV area (first: face 1)"), std::string::npos)
        << r.err;
    EXPECT_EQ(json_number(r.out, "degenerate_uv_faces"), 1);
    EXPECT_NEAR(json_real(r.out, "uv_area"), 1.0, 1e-6);
}

// --- one default scheme rule ----------------------------------------------------------------

TEST_F(RobustnessCliTest, EveryCommandSaysWhichSchemeItChoseAndWhy) {
    const auto info_json = [&](const std::vector<std::string>& extra, const std::string& cage) {
        std::vector<std::string> args{"info", cage, "--json"};
        args.insert(args.end(), extra.begin(), extra.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
        return r.out;
    };
    std::string j = info_json({}, cube());
    EXPECT_EQ(json_string(j, "scheme"), "catmark");
    EXPECT_EQ(json_string(j, "scheme_source"), "from the file name prefix 'catmark_'");
    j = info_json({}, cow());
    EXPECT_EQ(json_string(j, "scheme"), "none");
    EXPECT_EQ(json_string(j, "scheme_source"), "default: the cage's own polygons");
    j = info_json({"--scheme", "bilinear"}, cow());
    EXPECT_EQ(json_string(j, "scheme"), "bilinear");
    EXPECT_EQ(json_string(j, "scheme_source"), "the --scheme option");
    // The same rule in new, bake and unbake's text, and in every --help that takes --scheme.
    const RunResult made =
        run({"new", cube(), "--resolution", "2", "--fill", "checker", "--out", path("cube.mcol")});
    EXPECT_NE(made.out.find("scheme: catmark (from the file name prefix 'catmark_')"),
              std::string::npos)
        << made.out;
    for (const std::string command :
         {"info", "new", "sample", "bake", "unbake", "render", "crackcheck"}) {
        SCOPED_TRACE(command);
        EXPECT_NE(run({command, "--help"}).out.find("file name"), std::string::npos);
    }
}

TEST_F(RobustnessCliTest, RenderTakesTheSchemeTheColorsWereMadeFor) {
    // new on the cow (no prefix) makes colors for its own triangles; render, which needs a
    // limit surface, takes loop (it divides triangles as they are) and says why.
    const std::string colors = new_colors(cow(), "cow.mcol");
    const RunResult r =
        run({"render", cow(), "--colors", colors, "--out", path("cow.png"), "--size", "32"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("scheme: loop (the natural face division of " + colors), std::string::npos)
        << r.err;
    // On a cage without triangles either division fits (the same lattice): the cube's
    // colors made on its polygons render on its Catmull-Clark surface.
    const std::string cube_none = new_colors(cube(), "cube.mcol", {"--scheme", "none"});
    const RunResult cube_render = run({"render", cube(), "--colors", cube_none, "--out",
                                       path("cube.png"), "--size", "32", "--quiet"});
    EXPECT_EQ(cube_render.status, 0) << cube_render.err;
    // On one with triangles a mismatch names the fix that fits.
    const std::string nonquads = data_path("opensubdiv-shapes/catmark_nonquads.obj");
    const std::string none = new_colors(nonquads, "nonquads.mcol", {"--scheme", "none"});
    expect_failure(2,
                   {"render", nonquads, "--colors", none, "--out", path("nq.png"), "--size", "32"},
                   {"nonquads.mcol", "--scheme catmark"});
    // sample and unbake can work on the cage's own polygons: --scheme none fits too.
    const RunResult sampled =
        run({"sample", none, "--cage", nonquads, "--at", "-"});  // the name says catmark
    EXPECT_EQ(sampled.status, 2);
    EXPECT_NE(sampled.err.find("use --scheme none (the cage's own polygons)"), std::string::npos)
        << sampled.err;
    expect_failure(
        2, {"render", cow(), "--scheme", "none", "--colors", colors, "--out", path("x.png")},
        {"--scheme loop"});
}

// --- .mcol files are known by their header --------------------------------------------------

TEST_F(RobustnessCliTest, MeshColorsFilesAreKnownByTheirHeaderNotTheirName) {
    const std::string torus = data_path("opensubdiv-shapes/catmark_torus.obj");
    // new --out x writes x, exactly.
    const std::string plain = new_colors(torus, "height", {"--channels", "1", "--type", "f32"});
    EXPECT_TRUE(fs::exists(plain));
    EXPECT_EQ(files(), std::vector<std::string>{"height"});
    const RunResult info = run({"info", torus, "--colors", plain, "--json"});
    EXPECT_EQ(info.status, 0) << info.err;
    // A displacement without the extension is still mesh colors.
    const RunResult check = run({"crackcheck", torus, "--displacement", plain, "--scale", "0.01",
                                 "--views", "0", "--samples", "4", "--quiet"});
    EXPECT_EQ(check.status, 0) << check.err;
    // And an image named .mcol is not.
    fs::copy_file(cow_texture(), path("fake.mcol"));
    expect_failure(2,
                   {"crackcheck", torus, "--displacement", path("fake.mcol"), "--scale", "0.01",
                    "--views", "0"},
                   {"fake.mcol", "not a .mcol file"});
}

}  // namespace
