// Tests of `meshcolors edit`: every operation writes a cage and mesh colors that the other
// commands accept, tags stay, --json reports the counts and map; every bad input is one
// line, exit 2, and neither output file.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::json_number;
using meshcolors::testing::read_text;
using meshcolors::testing::RunResult;

namespace {

std::string shape(const std::string& name) {
    return data_path("opensubdiv-shapes/" + name + ".obj");
}

class EditCli : public CliFixture {
  protected:
    // Mesh colors at resolution 4 on `cage` (its own scheme rule), in the scratch directory.
    std::string paint(const std::string& cage, const std::string& name) {
        const RunResult r = run({"new", cage, "--resolution", "4", "--fill", "checker", "--out",
                                 path(name), "--quiet"});
        EXPECT_EQ(r.status, 0) << r.err;
        return path(name);
    }

    // Runs an edit into out.obj / out.mcol and returns its --json output.
    std::string edit_ok(const std::string& cage, const std::string& colors,
                        std::vector<std::string> extra) {
        std::vector<std::string> args{"edit",  colors,           "--cage",
                                      cage,    "--out-cage",     path("catmark_out.obj"),
                                      "--out", path("out.mcol"), "--json"};
        args.insert(args.end(), extra.begin(), extra.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        EXPECT_TRUE(fs::exists(path("catmark_out.obj")));
        EXPECT_TRUE(fs::exists(path("out.mcol")));
        // The result is a cage and mesh colors the other commands take.
        const RunResult info = run({"info", path("catmark_out.obj"), "--colors", path("out.mcol")});
        EXPECT_EQ(info.status, 0) << info.err;
        return r.out;
    }

    // Expects the error contract and that neither output exists.
    void edit_error(const std::string& cage, const std::string& colors,
                    std::vector<std::string> extra, const std::vector<std::string>& needles) {
        std::vector<std::string> args{"edit",       colors,          "--cage", cage,
                                      "--out-cage", path("bad.obj"), "--out",  path("bad.mcol")};
        args.insert(args.end(), extra.begin(), extra.end());
        expect_one_line_error(run(args), 2, needles);
        EXPECT_FALSE(fs::exists(path("bad.obj")));
        EXPECT_FALSE(fs::exists(path("bad.mcol")));
    }
};

TEST_F(EditCli, SubdivideFaces) {
    const std::string cube = shape("catmark_cube");
    const std::string json =
        edit_ok(cube, paint(cube, "c.mcol"), {"--op", "subdivide-faces", "--faces", "0-1,3"});
    EXPECT_EQ(json_number(json, "faces", "\"after\""), 6 - 3 + 12);
    EXPECT_EQ(json_number(json, "faces_changed"), 3);
    EXPECT_EQ(json_number(json, "colors_resampled"),
              json_number(json, "colors", "\"after\"") - json_number(json, "colors_copied"));
}

TEST_F(EditCli, SubdivideEverythingCopiesEveryColor) {
    const std::string cube = shape("catmark_cube");
    const std::string json =
        edit_ok(cube, paint(cube, "c.mcol"), {"--op", "subdivide-faces", "--faces", "all"});
    EXPECT_EQ(json_number(json, "colors_resampled"), 0);
    EXPECT_EQ(json_number(json, "colors", "\"after\""), json_number(json, "colors", "\"before\""));
}

TEST_F(EditCli, SplitFaceEachWay) {
    const std::string cube = shape("catmark_cube");
    const std::string colors = paint(cube, "c.mcol");
    for (const char* how : {"u", "v", "quads", "triangles"}) {
        const std::string json =
            edit_ok(cube, colors, {"--op", "split-face", "--faces", "2", "--split", how});
        const long long expected = std::string(how) == "quads" ? 9 : 7;
        EXPECT_EQ(json_number(json, "faces", "\"after\""), expected) << how;
    }
}

TEST_F(EditCli, SplitEdgeKeepsCreaseTagsOnBothHalves) {
    const std::string cage = shape("catmark_cube_creases0");
    const std::string json = edit_ok(cage, paint(cage, "c.mcol"),
                                     {"--op", "split-edge", "--vertices", "0,1", "--t", "0.25"});
    EXPECT_EQ(json_number(json, "vertices", "\"after\""), 9);
    EXPECT_EQ(json_number(json, "edges_split"), 1);
    const std::string obj = read_text(path("catmark_out.obj"));
    // Edge 0-1 (sharpness 2) is now 0-8 and 1-8, both in the tag that held it; the other
    // tags stay as they were.
    EXPECT_NE(obj.find("t crease 4/2/0 0 8 1 8 2 2\n"), std::string::npos) << obj;
    EXPECT_NE(obj.find("t crease 2/1/0 1 3 2\n"), std::string::npos) << obj;
    EXPECT_NE(obj.find("t interpolateboundary 1/0/0 2\n"), std::string::npos) << obj;
}

TEST_F(EditCli, CollapseEdge) {
    const std::string cage = shape("catmark_quadstrips");
    const std::string json =
        edit_ok(cage, paint(cage, "c.mcol"), {"--op", "collapse-edge", "--edge", "0"});
    EXPECT_EQ(json_number(json, "vertices", "\"after\""),
              json_number(json, "vertices", "\"before\"") - 1);
    EXPECT_EQ(json_number(json, "edges_removed"), 1);
}

TEST_F(EditCli, DeleteFacesKeepsHoleTagsOnTheirFaces) {
    const std::string cage = shape("catmark_hole_test1");
    const std::string json =
        edit_ok(cage, paint(cage, "c.mcol"), {"--op", "delete-faces", "--faces", "0"});
    EXPECT_EQ(json_number(json, "faces_removed"), 1);
    EXPECT_EQ(json_number(json, "colors_resampled"), 0);
    // The hole on old face 1 is on new face 0.
    EXPECT_NE(read_text(path("catmark_out.obj")).find("t hole 1/0/0 0"), std::string::npos);
}

TEST_F(EditCli, MergeTriangles) {
    const std::string cage = shape("loop_cube");
    const std::string json =
        edit_ok(cage, paint(cage, "c.mcol"), {"--op", "merge-triangles", "--edge", "3"});
    EXPECT_EQ(json_number(json, "faces", "\"after\""),
              json_number(json, "faces", "\"before\"") - 1);
}

TEST_F(EditCli, SetResolution) {
    const std::string cube = shape("catmark_cube");
    const std::string colors = paint(cube, "c.mcol");
    std::string json =
        edit_ok(cube, colors, {"--op", "set-resolution", "--faces", "0", "--resolution", "8"});
    EXPECT_EQ(json_number(json, "colors", "\"after\""), 98 - 9 + 49 + 4 * 4);
    json = edit_ok(cube, colors, {"--op", "set-resolution", "--faces", "all", "--density", "1000"});
    EXPECT_GT(json_number(json, "colors", "\"after\""), 98);
}

// --texture applies bake's texel-density rule to the selection: over every face it picks
// the layout `bake --match-texels` picks for the same texture.
TEST_F(EditCli, SetResolutionFromATextureIsBakesTexelRule) {
    const std::string cube = shape("catmark_cube");
    const std::string texture = data_path("spot/cow_texture.png");
    const std::string json =
        edit_ok(cube, paint(cube, "c.mcol"),
                {"--op", "set-resolution", "--faces", "all", "--texture", texture});
    const std::string baked =
        run_ok({"bake", cube, "--texture", texture, "--out", path("b.mcol"), "--json", "--quiet"});
    EXPECT_EQ(json_number(json, "colors", "\"after\""), json_number(baked, "colors"));
    EXPECT_GT(json_number(json, "colors", "\"after\""), 98);
}

TEST_F(EditCli, BadInputIsOneLineAndWritesNothing) {
    const std::string cube = shape("catmark_cube");
    const std::string colors = paint(cube, "c.mcol");
    edit_error(cube, colors, {"--op", "subdivide-faces", "--faces", "0-6"},
               {"--faces", "face 6", "out of range"});
    edit_error(cube, colors, {"--op", "subdivide-faces", "--faces", "3-1"}, {"backwards"});
    edit_error(cube, colors, {"--op", "subdivide-faces", "--faces", "x"}, {"--faces", "'x'"});
    edit_error(cube, colors, {"--op", "subdivide-faces"}, {"--faces"});
    edit_error(cube, colors, {"--op", "twist", "--faces", "0"}, {"--op", "twist"});
    edit_error(cube, colors, {"--op", "split-edge", "--edge", "12"}, {"edge 12", "out of range"});
    edit_error(cube, colors, {"--op", "split-edge", "--vertices", "0,7"}, {"no edge", "0", "7"});
    edit_error(cube, colors, {"--op", "split-edge", "--edge", "1", "--t", "1"}, {"--t"});
    edit_error(cube, colors, {"--op", "split-edge"}, {"--edge"});
    edit_error(cube, colors, {"--op", "split-edge", "--edge", "1", "--faces", "0"},
               {"--faces", "split-edge"});
    edit_error(cube, colors, {"--op", "merge-triangles", "--edge", "0"}, {"not a triangle"});
    edit_error(cube, colors, {"--op", "split-face", "--faces", "0", "--split", "w"}, {"--split"});
    edit_error(cube, colors, {"--op", "set-resolution", "--faces", "0"},
               {"--resolution", "--density", "--texture"});
    edit_error(cube, colors,
               {"--op", "set-resolution", "--faces", "0", "--resolution", "2", "--density", "9"},
               {"--resolution", "--density", "--texture"});
    const std::string plain = shape("catmark_chaikin2");  // a cage without UVs
    edit_error(
        plain, paint(plain, "p.mcol"),
        {"--op", "set-resolution", "--faces", "0", "--texture", data_path("spot/cow_texture.png")},
        {"no UVs"});
    edit_error(cube, colors, {"--op", "set-resolution", "--faces", "0", "--resolution", "0"},
               {"--resolution"});
    edit_error(cube, colors, {"--op", "set-resolution", "--faces", "0", "--density", "-1"},
               {"--density"});
    edit_error(cube, colors, {"--op", "delete-faces", "--faces", "all"},
               {"delete-faces", "every face"});
    const std::string tet = shape("loop_tetrahedron");
    edit_error(tet, paint(tet, "t.mcol"), {"--op", "collapse-edge", "--edge", "0"},
               {"collapse-edge"});
    // Deleting faces around a vertex from two sides would leave it with two fans.
    const std::string cow = data_path("spot/cow.obj");
    edit_error(cow, paint(cow, "cow.mcol"), {"--op", "delete-faces", "--faces", "0,2,4,6,8"},
               {"delete-faces", "non-manifold at vertex"});
    // Colors of another cage.
    edit_error(shape("catmark_pyramid"), colors, {"--op", "subdivide-faces", "--faces", "0"},
               {"c.mcol"});
}

TEST_F(EditCli, HelpNamesEveryOperation) {
    const RunResult r = run({"edit", "--help"});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out.rfind("Usage: meshcolors edit", 0), 0u) << r.out;
    for (const char* op :
         {"set-resolution", "subdivide-faces", "split-face", "split-edge", "collapse-edge",
          "delete-faces", "merge-triangles", "--out-cage", "--json"})
        EXPECT_NE(r.out.find(op), std::string::npos) << op;
    EXPECT_NE(run({"--help"}).out.find("  edit "), std::string::npos);
}

TEST_F(EditCli, OutputNamesAreChecked) {
    const std::string cube = shape("catmark_cube");
    const std::string colors = paint(cube, "c.mcol");
    RunResult r = run({"edit", colors, "--cage", cube, "--op", "delete-faces", "--faces", "0",
                       "--out-cage", path("x.ply"), "--out", path("x.mcol")});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(".obj"), std::string::npos) << r.err;
    r = run({"edit", colors, "--cage", cube, "--op", "delete-faces", "--faces", "0", "--out-cage",
             path("no/such/dir/x.obj"), "--out", path("x.mcol")});
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_FALSE(fs::exists(path("x.mcol")));
}

}  // namespace
