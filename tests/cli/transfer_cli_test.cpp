// Tests of `meshcolors transfer`: the JSON report against what the command was given (a
// re-modelled cube with a far-away part), progress on stderr and --quiet, and the error
// contract: one line, the exit status of its kind, nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using meshcolors::testing::CliFixture;
using meshcolors::testing::data_path;
using meshcolors::testing::json_number;
using meshcolors::testing::json_string;
using meshcolors::testing::RunResult;
using meshcolors::testing::write_text;

namespace {

class TransferCliTest : public CliFixture {
  protected:
    void SetUp() override {
        CliFixture::SetUp();
        for (const char* scheme : {"catmark", "none"})
            run_ok({"new", cube(), "--resolution", "4", "--fill", "position", "--scheme", scheme,
                    "--out", path(std::string("cube_") + scheme + ".mcol"), "--quiet"});
        // catmark_cube's 8 vertices, three moved a little, and a square far away (faces 6
        // and 7, vertices 9-12).
        write_text(path("edited.obj"),
                   "v 0.0 -1.42 1.0\nv 1.414214 0.0 1.01\nv -1.414214 0.0 1.0\n"
                   "v 0.0 1.414214 1.0\nv -1.414214 0.0 -1.0\nv 0.0 1.414214 -1.0\n"
                   "v 0.0 -1.414214 -1.0\nv 1.41 0.01 -1.0\n"
                   "v 20 0 0\nv 21 0 0\nv 21 1 0\nv 20 1 0\n"
                   "f 1 2 4 3\nf 3 4 6 5\nf 5 6 8 7\nf 7 8 2 1\nf 2 8 6 4\nf 7 1 3 5\n"
                   "f 9 10 11\nf 9 11 12\n");
    }
    static std::string cube() { return data_path("opensubdiv-shapes/catmark_cube.obj"); }
};

TEST_F(TransferCliTest, JsonReportsTheFarPartAndWritesTheFile) {
    for (const char* scheme : {"catmark", "none"}) {
        SCOPED_TRACE(scheme);
        const std::string out = path(std::string("edited_") + scheme + ".mcol");
        const RunResult r = run({"transfer", path(std::string("cube_") + scheme + ".mcol"),
                                 "--cage", cube(), "--to", path("edited.obj"), "--out", out,
                                 "--scheme", scheme, "--json", "--quiet"});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");  // --quiet: no progress
        // 12 vertices, 19 edges, 6 quads and 2 triangles at R = 4 (the .mcol's resolution);
        // under catmark the triangles are divided into quads.
        const long long colors = json_number(r.out, "colors");
        const long long unmatched = json_number(r.out, "unmatched");
        EXPECT_EQ(json_number(r.out, "matched") + unmatched, colors);
        EXPECT_EQ(json_number(r.out, "resolution"), 4);
        EXPECT_EQ(json_string(r.out, "scheme"), scheme);
        // The far square: its 4 vertices, 5 edges (3 colors each) and 2 faces' inner colors.
        const long long inner = std::string(scheme) == "none" ? 2 * 3 : 2 * (1 + 3 * 1 + 3 * 1);
        EXPECT_EQ(unmatched, 4 + 5 * 3 + inner) << r.out;
        EXPECT_NE(r.out.find("\"face\": 6"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("\"face\": 7"), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find("\"face\": 5"), std::string::npos) << r.out;
        EXPECT_TRUE(fs::exists(out));
        // The written file is for the edited cage: info reads it against that cage.
        const RunResult info = run({"info", path("edited.obj"), "--colors", out});
        EXPECT_EQ(info.status, 0) << info.err;
    }
}

TEST_F(TransferCliTest, ProgressOnStderrUnlessQuiet) {
    const RunResult r = run({"transfer", path("cube_catmark.mcol"), "--cage", cube(), "--to",
                             path("edited.obj"), "--out", path("a.mcol")});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("transfer: 100%"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("unmatched on 2 faces (6, 7)"), std::string::npos) << r.out;
}

TEST_F(TransferCliTest, BadInputGivesOneLineAndWritesNothing) {
    struct Case {
        std::vector<std::string> args;
        int status;
        std::string says;
    };
    const std::string out = path("never.mcol");
    const std::vector<Case> cases = {
        {{"--to", path("missing.obj")}, 4, "missing.obj"},
        {{"--to", path("edited.obj"), "--max-distance", "-1"}, 2, "--max-distance"},
        {{"--to", path("edited.obj"), "--max-distance", "abc"}, 2, "--max-distance"},
        {{"--to", path("edited.obj"), "--resolution", "0"}, 2, "--resolution"},
        // Either face division fits the cube (no triangles); Loop itself refuses it.
        {{"--to", path("edited.obj"), "--scheme", "loop"}, 2, "the Loop scheme needs triangles"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {
            "transfer", path("cube_catmark.mcol"), "--cage", cube(), "--out", out};
        args.insert(args.end(), c.args.begin(), c.args.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.status, c.status) << c.says << ": " << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
        EXPECT_FALSE(fs::exists(out)) << c.says;
    }
    // FILE made for another cage.
    const RunResult r = run({"transfer", path("cube_catmark.mcol"), "--cage",
                             data_path("spot/cow.obj"), "--to", path("edited.obj"), "--out", out});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
