// Tests of the `meshcolors` command: each runs the built executable (MESHCOLORS_CLI_PATH)
// and checks its exit status, stdout, stderr and the files it writes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/vec3.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "meshcolors/io/mesh_file.hpp"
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

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream s(text);
    std::string line;
    while (std::getline(s, line)) lines.push_back(line);
    return lines;
}

std::vector<double> numbers_of(const std::string& line) {
    std::vector<double> values;
    std::istringstream s(line);
    double x;
    while (s >> x) values.push_back(x);
    return values;
}

std::string json_literal(const std::string& json, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(json, m, std::regex("\"" + key + "\":\\s*(true|false|null)"))) {
        return "";
    }
    return m[1].str();
}

std::string cube() { return data_path("opensubdiv-shapes/catmark_cube.obj"); }
std::string pyramid() { return data_path("opensubdiv-shapes/catmark_pyramid.obj"); }
std::string pentagon() { return data_path("opensubdiv-shapes/bilinear_nonquads0.obj"); }

class CliTest : public CliFixture {
  protected:
    /// Runs and expects success with nothing on stderr.
    std::string run_ok(const std::vector<std::string>& args, const std::string& input = "") {
        const RunResult r = run(args, input);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        return r.out;
    }

    /// Runs and expects the error contract: exit 2 (invalid usage or input), no stdout,
    /// exactly one stderr line "meshcolors: ..." that contains every one of `needles`.
    std::string run_error(const std::vector<std::string>& args,
                          const std::vector<std::string>& needles, const std::string& input = "") {
        return run_failure(2, args, needles, input);
    }

    /// The error contract with exit status `status` (4: a file cannot be read or written).
    std::string run_failure(int status, const std::vector<std::string>& args,
                            const std::vector<std::string>& needles,
                            const std::string& input = "") {
        const RunResult r = run(args, input);
        expect_one_line_error(r, status, needles);
        return r.err;
    }

    /// `meshcolors new` with the `position` fill into `name`.
    std::string make_colors(const std::string& cage, const std::string& name,
                            const std::vector<std::string>& extra = {"--resolution", "4", "--fill",
                                                                     "position"}) {
        // The cage's own polygons unless the test asks for a scheme (the bundled cages'
        // prefixes would otherwise choose one).
        std::vector<std::string> args{"new", cage, "--out", path(name), "--quiet"};
        if (std::find(extra.begin(), extra.end(), "--scheme") == extra.end())
            args.insert(args.end(), {"--scheme", "none"});
        args.insert(args.end(), extra.begin(), extra.end());
        run_ok(args);
        EXPECT_TRUE(fs::exists(path(name)));
        return path(name);
    }
};

/// Position of vertex v normalised to the cage's bounding box, per axis (the `position`
/// fill's definition).
glm::vec3 normalised_vertex(const std::string& cage_path, uint32_t v) {
    const meshcolors::Cage cage = meshcolors::io::read_cage(cage_path);
    glm::vec3 lo = cage.positions[0], hi = cage.positions[0];
    for (const auto& p : cage.positions) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
    glm::vec3 n;
    for (int a = 0; a < 3; ++a) {
        n[a] = hi[a] > lo[a] ? (cage.positions[v][a] - lo[a]) / (hi[a] - lo[a]) : 0.0f;
    }
    return n;
}

void expect_near_rgb(const std::string& line, const glm::vec3& expected, double tolerance) {
    const std::vector<double> values = numbers_of(line);
    ASSERT_EQ(values.size(), 3u) << line;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(values[c], expected[c], tolerance) << line;
}

// --- info ----------------------------------------------------------------------------

TEST_F(CliTest, InfoJsonCubeAtResolution4) {
    const std::string json = run_ok({"info", cube(), "--resolution", "4", "--json"});
    EXPECT_EQ(json_number(json, "vertices"), 8);
    EXPECT_EQ(json_number(json, "edges"), 12);
    EXPECT_EQ(json_number(json, "faces"), 6);
    EXPECT_EQ(json_number(json, "quads"), 6);
    EXPECT_EQ(json_number(json, "triangles"), 0);
    EXPECT_EQ(json_number(json, "boundary_edges"), 0);
    EXPECT_EQ(json_literal(json, "closed"), "true");
    EXPECT_EQ(json_literal(json, "uvs"), "true");
    EXPECT_EQ(json_number(json, "uv_count"), 14);
    EXPECT_EQ(json_string(json, "positioning"), "quad");
    EXPECT_EQ(json_number(json, "min", "\"resolution\""), 4);
    EXPECT_EQ(json_number(json, "max", "\"resolution\""), 4);
    EXPECT_EQ(json_number(json, "total", "\"colors\""), 8 + 12 * 3 + 6 * 9);
    EXPECT_EQ(json_number(json, "vertex", "\"colors\""), 8);
    EXPECT_EQ(json_number(json, "edge", "\"colors\""), 36);
    EXPECT_EQ(json_number(json, "face", "\"colors\""), 54);
    // A well-formed object: starts and ends with braces, no "file" without --colors.
    EXPECT_EQ(json.front(), '{');
    EXPECT_EQ(json.substr(json.size() - 2), "}\n");
    EXPECT_EQ(json.find("\"file\""), std::string::npos);
}

TEST_F(CliTest, InfoSpotCowIsAllTriangles) {
    const std::string json =
        run_ok({"info", data_path("spot/cow.obj"), "--resolution=4", "--json"});
    const long long v = json_number(json, "vertices");
    const long long e = json_number(json, "edges");
    const long long f = json_number(json, "faces");
    EXPECT_EQ(v, 2930);
    EXPECT_EQ(f, 5856);
    EXPECT_EQ(json_number(json, "triangles"), f);
    EXPECT_EQ(json_number(json, "quads"), 0);
    // Triangles at R = 4: 3 colors per edge, (R-1)(R-2)/2 = 3 per face.
    EXPECT_EQ(json_number(json, "total", "\"colors\""), v + e * 3 + f * 3);
    EXPECT_EQ(json_number(json, "face", "\"colors\""), f * 3);
}

TEST_F(CliTest, InfoDefaultsToResolution1InAlignedLines) {
    const std::string text = run_ok({"info", cube()});
    const auto lines = lines_of(text);
    ASSERT_GT(lines.size(), 10u);
    size_t value_column = std::string::npos;
    for (const auto& line : lines) {
        std::smatch m;
        ASSERT_TRUE(std::regex_match(line, m, std::regex("([a-z -]+): +(\\S.*)"))) << line;
        const size_t column = size_t(m.position(2));
        if (value_column == std::string::npos) value_column = column;
        EXPECT_EQ(column, value_column) << "misaligned: " << line;
    }
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)vertices: +8\n")));
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)edges: +12\n")));
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)faces: +6\n")));
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)colors total: +8\n")));
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)closed: +yes\n")));
}

TEST_F(CliTest, InfoTriangleCountsAndNgons) {
    const std::string json = run_ok({"info", pentagon(), "--json", "--resolution", "2"});
    EXPECT_EQ(json_number(json, "faces"), 2);
    EXPECT_EQ(json_number(json, "triangles"), 1);
    EXPECT_EQ(json_number(json, "ngons"), 1);
    EXPECT_EQ(json_literal(json, "closed"), "false");
    EXPECT_EQ(json_number(json, "boundary_edges"), json_number(json, "edges"));
}

TEST_F(CliTest, InfoCountsNgonSubFaces) {
    // catmark_nonquads: 7 triangles, 7 quads, 2 hexagons and a pentagon. At R = 4 an N-gon
    // has S = 2: one centroid color and one color on each of its N spokes, (S-1)^2 = 1 in
    // each of its N sub-faces.
    const std::string json = run_ok({"info", data_path("opensubdiv-shapes/catmark_nonquads.obj"),
                                     "--json", "--resolution", "4", "--scheme", "none"});
    EXPECT_EQ(json_number(json, "ngons"), 3);
    EXPECT_EQ(json_number(json, "divided_faces"), 3);
    EXPECT_EQ(json_string(json, "division"), "natural");
    EXPECT_EQ(json_number(json, "face", "\"colors\""),
              7 * 3 + 7 * 9 + (1 + 2 * 6) * 2 + (1 + 2 * 5));
}

TEST_F(CliTest, InfoOnEveryBundledCage) {
    // Every cage either gives consistent counts or one clear error line, never a crash.
    // At R = 2: one color per edge, one per quad, one (the centroid) per N-gon.
    const std::vector<std::string> cages = meshcolors::testing::all_cages();
    size_t accepted = 0;
    for (const std::string& cage : cages) {
        SCOPED_TRACE(cage);
        const RunResult r = run({"info", cage, "--resolution", "2", "--json", "--scheme", "none",
                                 "--allow-non-manifold", "--allow-inconsistent-orientation"});
        if (r.status == 2) {
            EXPECT_EQ(r.out, "");
            EXPECT_EQ(r.err.rfind("meshcolors: ", 0), 0u) << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
            continue;
        }
        ASSERT_EQ(r.status, 0) << r.err;
        const std::string& json = r.out;
        const long long v = json_number(json, "vertices"), e = json_number(json, "edges");
        const long long quads = json_number(json, "quads"), ngons = json_number(json, "ngons");
        EXPECT_EQ(json_number(json, "triangles") + quads + ngons, json_number(json, "faces"));
        EXPECT_EQ(json_number(json, "vertex", "\"colors\""), v);
        EXPECT_EQ(json_number(json, "edge", "\"colors\""), e);
        EXPECT_EQ(json_number(json, "face", "\"colors\""), quads + ngons);
        EXPECT_EQ(json_number(json, "total", "\"colors\""), v + e + quads + ngons);
        ++accepted;
    }
    // Only a handful of deliberately broken shapes (repeated vertices in a face) may fail.
    EXPECT_GE(accepted + 8, cages.size());
}

TEST_F(CliTest, InfoPositioningTrianglePair) {
    const std::string json =
        run_ok({"info", cube(), "--json", "--resolution", "4", "--positioning", "triangle-pair"});
    EXPECT_EQ(json_string(json, "positioning"), "triangle-pair");
    // Same lattice, same count.
    EXPECT_EQ(json_number(json, "total", "\"colors\""), 98);
}

TEST_F(CliTest, InfoNonManifoldNeedsTheOption) {
    // catmark_val2_nonman: two edges with 4 faces, and faces 13/14 disagreeing on
    // orientation. Each rejection points at the option that accepts it.
    const std::string cage = data_path("opensubdiv-shapes/catmark_val2_nonman.obj");
    run_error({"info", cage}, {"catmark_val2_nonman.obj", "non-manifold", "--allow-non-manifold"});
    run_error({"info", cage, "--allow-non-manifold"},
              {"orientation", "--allow-inconsistent-orientation"});
    const std::string json = run_ok(
        {"info", cage, "--allow-non-manifold", "--allow-inconsistent-orientation", "--json"});
    EXPECT_EQ(json_number(json, "non_manifold_edges"), 2);

    const std::string edge100 = data_path("opensubdiv-shapes/catmark_nonman_edge100.obj");
    run_error({"info", edge100}, {"--allow-non-manifold"});
    EXPECT_EQ(json_number(run_ok({"info", edge100, "--allow-non-manifold", "--json"}),
                          "non_manifold_edges"),
              1);
    // new and sample accept the same options and agree on the topology.
    const std::string file = path("edge100.mcol");
    run_ok({"new", edge100, "--allow-non-manifold", "--resolution", "2", "--fill", "noise", "--out",
            file, "--quiet"});
    run_error({"sample", "--scheme", "none", file, "--cage", edge100, "--at", "-"},
              {"--allow-non-manifold"}, "0 0 0\n");
    EXPECT_EQ(lines_of(run_ok({"sample", "--scheme", "none", file, "--cage", edge100, "--at", "-",
                               "--allow-non-manifold"},
                              "0 0 0\n99 0.5 0.5\n"))
                  .size(),
              2u);
}

TEST_F(CliTest, InfoQuietIsAccepted) {
    const std::string json = run_ok({"info", cube(), "--quiet", "--json"});
    EXPECT_EQ(json_number(json, "vertices"), 8);
}

// --- new, info --colors, sample --------------------------------------------------------

TEST_F(CliTest, NewInfoSampleRoundTrip) {
    const RunResult made = run({"new", cube(), "--resolution", "4", "--fill", "position", "--out",
                                path("cube.mcol"), "--scheme", "none"});
    ASSERT_EQ(made.status, 0) << made.err;
    EXPECT_EQ(made.err, "");
    ASSERT_EQ(lines_of(made.out).size(), 1u) << made.out;
    EXPECT_NE(made.out.find("98 colors"), std::string::npos) << made.out;
    EXPECT_NE(made.out.find("cube.mcol"), std::string::npos) << made.out;

    const std::string json = run_ok({"info", cube(), "--colors", path("cube.mcol"), "--json"});
    EXPECT_EQ(json_number(json, "total", "\"colors\""), 98);
    EXPECT_EQ(json_number(json, "min", "\"resolution\""), 4);
    EXPECT_EQ(json_number(json, "channels", "\"file\""), 3);
    EXPECT_EQ(json_string(json, "type"), "u8");
    EXPECT_EQ(json_number(json, "color_bytes", "\"file\""), 98 * 3);
    EXPECT_EQ(json_number(json, "file_bytes", "\"file\""),
              static_cast<long long>(fs::file_size(path("cube.mcol"))));
    const std::string text = run_ok({"info", cube(), "--colors", path("cube.mcol")});
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)channels: +3\n"))) << text;
    EXPECT_TRUE(std::regex_search(text, std::regex("(^|\n)type: +u8\n"))) << text;

    // Face 0 of catmark_cube is `f 1 2 4 3`: corners (0,0), (1,0), (1,1), (0,1) are
    // vertices 0, 1, 3, 2.
    write_text(path("points.txt"),
               "# corners of face 0\n"
               "0 0 0\n"
               "0 1 0\n"
               "\n"
               "0 1 1\n"
               "   0 0 1\n"
               "0 0.5 0.5\n");
    const std::string out = run_ok({"sample", "--scheme", "none", path("cube.mcol"), "--cage",
                                    cube(), "--at", path("points.txt")});
    const auto lines = lines_of(out);
    ASSERT_EQ(lines.size(), 5u) << out;
    const double tolerance = 1.0 / 255.0;
    expect_near_rgb(lines[0], normalised_vertex(cube(), 0), tolerance);
    expect_near_rgb(lines[1], normalised_vertex(cube(), 1), tolerance);
    expect_near_rgb(lines[2], normalised_vertex(cube(), 3), tolerance);
    expect_near_rgb(lines[3], normalised_vertex(cube(), 2), tolerance);
    // The face centre is lattice point (2, 2): the mean of the four corners.
    const glm::vec3 centre = (normalised_vertex(cube(), 0) + normalised_vertex(cube(), 1) +
                              normalised_vertex(cube(), 2) + normalised_vertex(cube(), 3)) *
                             0.25f;
    expect_near_rgb(lines[4], centre, tolerance);

    // The same points from standard input, and nearest = linear on lattice points.
    EXPECT_EQ(
        run_ok({"sample", "--scheme", "none", path("cube.mcol"), "--cage", cube(), "--at", "-"},
               read_text(path("points.txt"))),
        out);
    EXPECT_EQ(run_ok({"sample", "--scheme", "none", path("cube.mcol"), "--cage", cube(), "--at",
                      path("points.txt"), "--filter", "nearest"}),
              out);
}

TEST_F(CliTest, NewQuietPrintsNothing) {
    const RunResult r = run({"new", cube(), "--resolution", "2", "--fill", "checker", "--out",
                             path("c.mcol"), "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(fs::exists(path("c.mcol")));
}

TEST_F(CliTest, NewConstantFloatSingleChannel) {
    const std::string file = make_colors(
        cube(), "d.mcol",
        {"--resolution", "3", "--fill", "constant:0.25", "--channels", "1", "--type", "f32"});
    const std::string json = run_ok({"info", cube(), "--colors", file, "--json"});
    EXPECT_EQ(json_number(json, "channels", "\"file\""), 1);
    EXPECT_EQ(json_string(json, "type"), "f32");
    EXPECT_EQ(json_number(json, "color_bytes", "\"file\""),
              json_number(json, "total", "\"colors\"") * 4);
    const std::string out =
        run_ok({"sample", "--scheme", "none", file, "--cage", cube(), "--at", "-"},
               "0 0.3 0.7\n5 0.9 0.1\n2 1 1\n");
    const auto lines = lines_of(out);
    ASSERT_EQ(lines.size(), 3u) << out;
    for (const auto& line : lines) {
        const auto values = numbers_of(line);
        ASSERT_EQ(values.size(), 1u) << line;
        EXPECT_NEAR(values[0], 0.25, 1e-6) << line;
    }
}

TEST_F(CliTest, NewEveryTypeAndPositioning) {
    for (const char* type : {"u8", "f16", "f32"}) {
        for (const char* positioning : {"quad", "triangle-pair"}) {
            SCOPED_TRACE(std::string(type) + " " + positioning);
            const std::string name = std::string(type) + "-" + positioning + ".mcol";
            make_colors(cube(), name,
                        {"--resolution", "2", "--fill", "linear", "--type", type, "--positioning",
                         positioning, "--channels", "4"});
            const std::string json = run_ok({"info", cube(), "--colors", path(name), "--json"});
            EXPECT_EQ(json_string(json, "type"), type);
            EXPECT_EQ(json_string(json, "positioning"), positioning);
            EXPECT_EQ(json_number(json, "channels", "\"file\""), 4);
            const std::string out =
                run_ok({"sample", "--scheme", "none", path(name), "--cage", cube(), "--at", "-"},
                       "1 0.25 0.75\n");
            EXPECT_EQ(numbers_of(out).size(), 4u) << out;
        }
    }
}

TEST_F(CliTest, SampleNgonSubFaces) {
    const std::string file = make_colors(pentagon(), "p.mcol");
    // Face 1 is the pentagon `f 4 5 6 7 8`: sub-face k's corner (0,0) is its vertex k.
    const std::string out =
        run_ok({"sample", "--scheme", "none", file, "--cage", pentagon(), "--at", "-"},
               "1 0 0 0\n1 2 0 0\n1 4 0 0\n1 0 0\n0 0 0 0\n0 1 0\n");
    const auto lines = lines_of(out);
    ASSERT_EQ(lines.size(), 6u) << out;
    const double tolerance = 1.0 / 255.0;
    expect_near_rgb(lines[0], normalised_vertex(pentagon(), 3), tolerance);
    expect_near_rgb(lines[1], normalised_vertex(pentagon(), 5), tolerance);
    expect_near_rgb(lines[2], normalised_vertex(pentagon(), 7), tolerance);
    expect_near_rgb(lines[3], normalised_vertex(pentagon(), 3), tolerance);  // sub 0
    expect_near_rgb(lines[4], normalised_vertex(pentagon(), 0), tolerance);
    expect_near_rgb(lines[5], normalised_vertex(pentagon(), 1), tolerance);
}

TEST_F(CliTest, SampleEmptyPointsFilePrintsNothing) {
    const std::string file = make_colors(cube(), "e.mcol");
    EXPECT_EQ(run_ok({"sample", "--scheme", "none", file, "--cage", cube(), "--at", "-"},
                     "# nothing\n\n"),
              "");
}

// --- errors --------------------------------------------------------------------------

// A file that cannot be read is an I/O failure: exit 4 (docs/cli.md, "Exit codes").
TEST_F(CliTest, MissingCageFile) {
    run_failure(4, {"info", path("no-such-cage.obj")}, {"no-such-cage.obj"});
    run_failure(4,
                {"new", path("no-such-cage.obj"), "--resolution", "2", "--fill", "checker", "--out",
                 path("x.mcol")},
                {"no-such-cage.obj"});
    EXPECT_FALSE(fs::exists(path("x.mcol")));
}

TEST_F(CliTest, MissingColorsAndPointsFiles) {
    run_failure(4, {"info", cube(), "--colors", path("none.mcol")}, {"none.mcol"});
    run_failure(4, {"sample", "--scheme", "none", path("none.mcol"), "--cage", cube(), "--at", "-"},
                {"none.mcol"});
    const std::string file = make_colors(cube(), "f.mcol");
    run_failure(4, {"sample", "--scheme", "none", file, "--cage", cube(), "--at", path("none.txt")},
                {"none.txt"});
}

TEST_F(CliTest, UnknownSubcommandAndTopLevelOption) {
    run_error({"frobnicate"}, {"frobnicate", "info"});
    run_error({"--bogus"}, {"--bogus"});
    run_error({"help", "frobnicate"}, {"frobnicate"});
}

TEST_F(CliTest, UnknownAndMalformedOptions) {
    run_error({"info", cube(), "--bogus"}, {"--bogus", "info"});
    run_error({"info", cube(), "-x"}, {"-x"});
    run_error({"info", cube(), "--json=yes"}, {"--json", "takes no value"});
    run_error({"info", cube(), "--resolution"}, {"--resolution", "needs a value"});
    run_error({"info", cube(), "--resolution", "--json"}, {"--resolution", "needs a value"});
    run_error({"info", cube(), "--resolution", "2", "--resolution", "3"},
              {"--resolution", "more than once"});
    run_error({"info"}, {"CAGE"});
    run_error({"info", cube(), cube()}, {"unexpected argument"});
    run_error({"info", cube(), "--resolution", "2", "--colors", path("x.mcol")},
              {"--resolution", "--colors"});
    run_error({"new", cube(), "--resolution", "2", "--fill", "checker"}, {"--out"});
    run_error({"new", cube(), "--fill", "checker", "--out", path("x.mcol")}, {"--resolution"});
    run_error({"new", cube(), "--resolution", "2", "--out", path("x.mcol")}, {"--fill"});
    run_error({"sample", "--scheme", "none", path("x.mcol"), "--at", "-"}, {"--cage"});
    run_error({"sample", "--scheme", "none", path("x.mcol"), "--cage", cube()}, {"--at"});
    EXPECT_FALSE(fs::exists(path("x.mcol")));
}

TEST_F(CliTest, BadResolution) {
    for (const std::string bad :
         {"abc", "0", "100000", "-1", "4.5", "1e3", " 4", "4x", "99999999999999999999"}) {
        SCOPED_TRACE(bad);
        run_error({"info", cube(), "--resolution", bad}, {"--resolution", bad});
        run_error(
            {"new", cube(), "--resolution", bad, "--fill", "checker", "--out", path("x.mcol")},
            {"--resolution", bad});
    }
    run_error({"info", cube(), "--resolution="}, {"--resolution", "''"});
    run_error({"info", cube(), "--resolution", "8193"}, {"--resolution", "8193", "8192"});
    EXPECT_FALSE(fs::exists(path("x.mcol")));
}

TEST_F(CliTest, BadNewOptionValues) {
    const auto base = [&](std::vector<std::string> extra) {
        std::vector<std::string> args{"new", cube(), "--out", path("x.mcol")};
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    run_error(base({"--resolution", "2", "--fill", "sparkle"}), {"sparkle"});
    run_error(base({"--resolution", "2", "--fill", "checker", "--type", "f64"}),
              {"--type", "f64", "u8"});
    run_error(base({"--resolution", "2", "--fill", "checker", "--channels", "0"}),
              {"--channels", "0"});
    run_error(base({"--resolution", "2", "--fill", "checker", "--channels", "65"}),
              {"--channels", "65"});
    run_error(base({"--resolution", "2", "--fill", "checker", "--positioning", "hex"}),
              {"--positioning", "hex", "triangle-pair"});
    run_error({"info", cube(), "--positioning", "triangle_pair"}, {"--positioning"});
    EXPECT_FALSE(fs::exists(path("x.mcol")));
}

TEST_F(CliTest, BadPointsFiles) {
    const std::string file = make_colors(cube(), "g.mcol");
    const auto sample_error = [&](const std::string& points, std::vector<std::string> needles) {
        write_text(path("points.txt"), points);
        SCOPED_TRACE(points);
        run_error(
            {"sample", "--scheme", "none", file, "--cage", cube(), "--at", path("points.txt")},
            needles);
    };
    sample_error("# header\n\n0 0.5 0.5\n99 0.5 0.5\n",
                 {"points.txt:4: face 99 is out of range (cage has 6 faces)"});
    sample_error("0 nan 0.5\n", {"points.txt:1:", "nan"});
    sample_error("0 0 0\n0 0.5 NaN\n", {"points.txt:2:", "NaN"});
    sample_error("0 inf 0.5\n", {"points.txt:1:", "inf"});
    sample_error("0 0.5\n", {"points.txt:1:", "got 2"});
    sample_error("0 0 0\n\n0 0 0.5 0.5 1\n", {"points.txt:3:", "got 5"});
    sample_error("0 abc 0.5\n", {"points.txt:1:", "abc"});
    sample_error("x 0.5 0.5\n", {"points.txt:1:", "face", "'x'"});
    sample_error("-1 0.5 0.5\n", {"points.txt:1:", "'-1'"});
    sample_error("0 1.5 0.5\n", {"points.txt:1:", "1.5", "[0, 1]"});
    sample_error("0 0.5 -0.25\n", {"points.txt:1:", "-0.25"});
    sample_error("0 1 0.5 0.5\n", {"points.txt:1:", "sub-face 1"});
    // From standard input the name is <stdin>.
    run_error({"sample", "--scheme", "none", file, "--cage", cube(), "--at", "-"},
              {"<stdin>:2:", "face 6"}, "0 0 0\n6 0 0\n");
}

TEST_F(CliTest, BadPointsOnTrianglesAndNgons) {
    const std::string file = make_colors(pentagon(), "h.mcol");
    const auto sample_error = [&](const std::string& points, std::vector<std::string> needles) {
        SCOPED_TRACE(points);
        run_error({"sample", "--scheme", "none", file, "--cage", pentagon(), "--at", "-"}, needles,
                  points);
    };
    sample_error("0 0.7 0.7\n", {"<stdin>:1:", "triangle"});  // face 0 is a triangle
    sample_error("1 5 0 0\n", {"<stdin>:1:", "sub-face 5", "5 sub-faces"});
    sample_error("0 1 0 0\n", {"<stdin>:1:", "sub-face 1"});
    sample_error("2 0 0\n", {"<stdin>:1:", "face 2 is out of range (cage has 2 faces)"});
}

TEST_F(CliTest, ColorsFileForAnotherCage) {
    const std::string file = make_colors(cube(), "cube.mcol");
    run_error({"info", pyramid(), "--colors", file}, {});
    run_error({"sample", "--scheme", "none", file, "--cage", pyramid(), "--at", "-"}, {},
              "0 0 0\n");
    // A file that is not mesh colors at all.
    run_error({"info", cube(), "--colors", cube()}, {});
}

TEST_F(CliTest, OutputIntoMissingDirectoryLeavesNothing) {
    const std::string out = path("missing/sub/out.mcol");
    run_failure(4, {"new", cube(), "--resolution", "2", "--fill", "checker", "--out", out},
                {"out.mcol"});
    EXPECT_FALSE(fs::exists(path("missing")));
    // Nothing but the test's own run/ folder appeared.
    std::vector<std::string> entries;
    for (const auto& entry : fs::directory_iterator(dir_)) {
        entries.push_back(entry.path().filename().string());
    }
    EXPECT_EQ(entries, std::vector<std::string>{"run"});
}

TEST_F(CliTest, FailedNewKeepsExistingFile) {
    const std::string file = make_colors(cube(), "keep.mcol");
    const std::string before = read_text(file);
    run_error({"new", cube(), "--resolution", "2", "--fill", "sparkle", "--out", file},
              {"sparkle"});
    EXPECT_EQ(read_text(file), before);
}

// --- help and version ----------------------------------------------------------------

TEST_F(CliTest, HelpForEveryCommand) {
    for (const std::string flag : {"--help", "-h"}) {
        const std::string top = run_ok({flag});
        EXPECT_NE(top.find("Usage: meshcolors"), std::string::npos) << top;
        for (const char* command : {"info", "new", "sample"}) {
            EXPECT_NE(top.find(std::string("  ") + command), std::string::npos) << top;
        }
    }
    EXPECT_EQ(run_ok({"help"}), run_ok({"--help"}));
    for (const std::string command : {"info", "new", "sample"}) {
        SCOPED_TRACE(command);
        const std::string help = run_ok({command, "--help"});
        EXPECT_EQ(help.rfind("Usage: meshcolors " + command, 0), 0u) << help;
        EXPECT_NE(help.find("--quiet"), std::string::npos) << help;
        EXPECT_EQ(run_ok({command, "-h"}), help);
        EXPECT_EQ(run_ok({"help", command}), help);
        // --help wins over anything else on the line.
        EXPECT_EQ(run_ok({command, "--bogus", "--help"}), help);
    }
    const std::string help_new = run_ok({"new", "--help"});
    for (const char* text : {"--resolution", "--fill", "--out", "--channels", "--type",
                             "--positioning", "checker", "position", "constant:V"}) {
        EXPECT_NE(help_new.find(text), std::string::npos) << text;
    }
    const std::string help_sample = run_ok({"sample", "--scheme", "none", "--help"});
    for (const char* text : {"--cage", "--at", "--filter", "nearest"}) {
        EXPECT_NE(help_sample.find(text), std::string::npos) << text;
    }
}

TEST_F(CliTest, NoArgumentsPrintsUsageToStderr) {
    const RunResult r = run({});
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find("Usage: meshcolors"), std::string::npos) << r.err;
}

TEST_F(CliTest, Version) {
    EXPECT_EQ(run_ok({"--version"}), "meshcolors " MESHCOLORS_TEST_VERSION "\n");
}

}  // namespace
