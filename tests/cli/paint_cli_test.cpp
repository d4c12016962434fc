// Tests of `meshcolors paint`: only colors within a stamp's radius change, those a stamp
// surely reaches take its value (brute force over the cage positions of every color,
// computed here from the files; the exact sets are the core tests' job), every other color
// keeps its bytes; each malformed line, a point off the
// surface and a bad option is one line naming it, a non-zero exit and no output file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/point_index.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::json_number;
using meshcolors::testing::RunResult;
using meshcolors::testing::write_text;

namespace {

std::string cube() { return data_path("opensubdiv-shapes/catmark_cube.obj"); }

class PaintCliTest : public CliFixture {
  protected:
    void SetUp() override {
        CliFixture::SetUp();
        // The cube's own polygons (--scheme none), resolution 4, 3 u8 channels.
        const RunResult r = run({"new", cube(), "--scheme", "none", "--resolution", "4", "--fill",
                                 "checker", "--out", path("cube.mcol"), "--quiet"});
        ASSERT_EQ(r.status, 0) << r.err;
    }

    RunResult paint(const std::string& strokes, std::vector<std::string> extra = {}) {
        write_text(path("strokes.txt"), strokes);
        std::vector<std::string> args{
            "paint",     path("cube.mcol"),   "--cage", cube(),          "--scheme", "none",
            "--strokes", path("strokes.txt"), "--out",  path("out.mcol")};
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    }

    /// Exit `status`, no stdout, one line with every needle (errors print under --quiet,
    /// which keeps the progress lines out), and no output file.
    void expect_error(const std::string& strokes, const std::vector<std::string>& needles,
                      std::vector<std::string> extra = {}, int status = 2) {
        extra.push_back("--quiet");
        expect_one_line_error(paint(strokes, extra), status, needles);
        EXPECT_FALSE(fs::exists(path("out.mcol")));
    }
};

TEST_F(PaintCliTest, ChangesOnlyTheColorsWithinTheStamps) {
    // Vertex 0 of the cube is (0, -1.414214, 1); a stamp there and a stroke along an edge.
    const RunResult r = paint(
        "# two commands\n"
        "stamp 0 -1.414214 1 0.6 1 0 0\n"
        "\n"
        "stroke 0.3 0.5 0 0 1 : 1.414214 0 1  1.414214 0 -1\n",
        {"--falloff", "constant", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto cage =
        std::make_shared<meshcolors::Topology>(meshcolors::io::read_cage(cube()).topology());
    const meshcolors::MeshColors before = meshcolors::read_mesh_colors(path("cube.mcol"), cage);
    const meshcolors::MeshColors after = meshcolors::read_mesh_colors(path("out.mcol"), cage);
    const auto positions =
        meshcolors::color_positions(meshcolors::io::read_cage(cube()), before.layout());
    // Brute force: within the stamp's radius, or within 0.3 of the stroke's segment (the
    // stamps lie on it at spacing 0.15, so a point within 0.3 - 0.075 of it is surely hit).
    uint64_t reached = 0, changed = 0;
    for (uint64_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i];
        const double d0 = meshcolors::distance_squared(p, glm::vec3(0.0f, -1.414214f, 1.0f));
        const bool in_stamp = d0 <= 0.6 * 0.6 * (1 + 1e-6);
        const double dx = p.x - 1.414214, dy = p.y;
        const double dz = std::max(0.0, std::abs(double(p.z)) - 1.0);
        const double seg = dx * dx + dy * dy + dz * dz;
        const bool in_stroke = seg <= 0.225 * 0.225;
        const bool near_stroke = seg <= 0.3 * 0.3 * (1 + 1e-6);
        const size_t n = before.colors().bytes_per_color();
        const bool same =
            std::memcmp(before.colors().data() + i * n, after.colors().data() + i * n, n) == 0;
        changed += !same;
        if (!in_stamp && !near_stroke) {
            ASSERT_TRUE(same) << "color " << i << " outside every stamp changed";
        }
        if (in_stamp && !near_stroke) {
            ASSERT_EQ(after.colors().get(i, 0), 1.0f);
            ASSERT_EQ(after.colors().get(i, 1), 0.0f);
        }
        if (in_stroke) ASSERT_EQ(after.colors().get(i, 2), 1.0f) << "color " << i;
        reached += in_stamp || in_stroke;
    }
    EXPECT_GE(json_number(r.out, "colors_reached"), (long long)reached);
    EXPECT_GT(changed, 0u);
    EXPECT_EQ(json_number(r.out, "commands"), 2);
    EXPECT_GE(json_number(r.out, "stamps"), 1 + 14);  // length 2 at spacing 0.15
    EXPECT_EQ(json_number(r.out, "colors"), (long long)before.num_colors());
}

TEST_F(PaintCliTest, TextOutputQuietAndProgress) {
    RunResult r = paint("stamp 0 -1.414214 1 0.5 1 1 1\n");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + path("out.mcol")), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1 commands (1 stamps)"), std::string::npos) << r.out;
    fs::remove(path("out.mcol"));
    r = paint("stamp 0 -1.414214 1 0.5 1 1 1\n", {"--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(fs::exists(path("out.mcol")));
}

TEST_F(PaintCliTest, MalformedLinesNameTheFileAndLine) {
    const std::string file = path("strokes.txt");
    expect_error("stamp 0 0 1 0.5 1 1 1\nstamp 0 0 1\n", {file + ":2:", "stamp"});
    expect_error("# ok\nsplash 0 0 0\n", {file + ":2:", "unknown command 'splash'"});
    expect_error("stamp 0 0 one 0.5 1 1 1\n", {file + ":1:", "'one'"});
    expect_error("stamp 0 0 1 -0.5 1 1 1\n", {file + ":1:", "radius"});
    expect_error("stamp 0 0 1 0.5 nan 1 1\n", {file + ":1:", "not a finite number"});
    expect_error("stroke 0.5 0.5 1 1 1 0 0 1\n", {file + ":1:", "':'"});
    expect_error("stroke 0.5 0.5 1 1 1 : 0 0 1 0 0\n", {file + ":1:", "triples"});
    expect_error("stroke 0.5 1 1 1 : 0 0 1\n", {file + ":1:"});  // spacing and 2 values
    expect_error("stamp 0 -1.414214 1 0.5 1 1\n", {file + ":1:", "2 values", "3 channels"});
    expect_error("# nothing\n\n", {"no stamp or stroke"});
}

TEST_F(PaintCliTest, OffTheSurfaceIsAnErrorNamingTheLine) {
    const std::string file = path("strokes.txt");
    expect_error("stamp 0 -1.414214 1 0.5 1 1 1\nstamp 10 10 10 0.5 1 1 1\n",
                 {file + ":2:", "off the surface", "(10, 10, 10)"});
    expect_error("stroke 0.2 0.5 1 1 1 : 1.414214 0 1  5 5 5\n",
                 {file + ":1:", "stroke point 2", "off the surface"});
}

TEST_F(PaintCliTest, BadOptionsAndFiles) {
    expect_error("stamp 0 -1.414214 1 0.5 1 1 1\n", {"--blend", "'mix'"}, {"--blend", "mix"});
    expect_error("stamp 0 -1.414214 1 0.5 1 1 1\n", {"--falloff"}, {"--falloff", "linear"});
    expect_error("stamp 0 -1.414214 1 0.5 1 1 1\n", {"--opacity"}, {"--opacity", "2"});
    const RunResult r = run({"paint", path("cube.mcol"), "--cage", cube(), "--strokes",
                             path("missing.txt"), "--out", path("out.mcol")});
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_NE(r.err.find("missing.txt"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("out.mcol")));
}

TEST_F(PaintCliTest, UnwritableOutputFailsBeforeAnyWork) {
    write_text(path("strokes.txt"), "stamp 0 -1.414214 1 0.5 1 1 1\n");
    const RunResult r = run({"paint", path("cube.mcol"), "--cage", cube(), "--strokes",
                             path("strokes.txt"), "--out", path("none/out.mcol")});
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.find("%"), std::string::npos) << "work began: " << r.err;
    EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST_F(PaintCliTest, LimitSurfacePositionsWithAScheme) {
    // On the Catmull-Clark limit surface the cube's corners pull inwards: a small stamp at
    // a cage corner is off the surface, one at the limit corner reaches colors.
    const RunResult made = run({"new", cube(), "--scheme", "catmark", "--resolution", "4", "--fill",
                                "checker", "--out", path("limit.mcol"), "--quiet"});
    ASSERT_EQ(made.status, 0) << made.err;
    write_text(path("at.txt"), "0 0 0\n");
    const RunResult sampled = run({"sample", path("limit.mcol"), "--cage", cube(), "--scheme",
                                   "catmark", "--at", path("at.txt")});
    ASSERT_EQ(sampled.status, 0) << sampled.err;
    std::istringstream in(sampled.out);
    double x, y, z;
    in >> x >> y >> z;
    write_text(path("strokes.txt"), "stamp " + std::to_string(x) + " " + std::to_string(y) + " " +
                                        std::to_string(z) + " 0.05 1 0 0\n");
    RunResult r = run({"paint", path("limit.mcol"), "--cage", cube(), "--scheme", "catmark",
                       "--strokes", path("strokes.txt"), "--out", path("out.mcol"), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_GE(json_number(r.out, "colors_reached"), 1);
    write_text(path("strokes.txt"), "stamp 0 -1.414214 1 0.05 1 0 0\n");
    r = run({"paint", path("limit.mcol"), "--cage", cube(), "--scheme", "catmark", "--strokes",
             path("strokes.txt"), "--out", path("out2.mcol")});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("off the surface"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("out2.mcol")));
}

}  // namespace
