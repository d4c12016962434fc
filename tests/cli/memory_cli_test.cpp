// "Cannot fit": every large stage estimates its memory before allocating it and, when the
// process may not use that much (RLIMIT_AS through prlimit, or MESHCOLORS_MEMORY_LIMIT),
// fails with one line saying what it would need and what is available: exit 2, nothing on
// stdout, no output file.

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {
namespace {

std::string cube() { return data_path("opensubdiv-shapes/catmark_cube.obj"); }

class MemoryCliTest : public CliFixture {
  protected:
    /// Runs with MESHCOLORS_MEMORY_LIMIT set to `limit` (bytes or 64K, 2G, ...).
    RunResult run_limited(const std::vector<std::string>& args, const std::string& limit) const {
        setenv("MESHCOLORS_MEMORY_LIMIT", limit.c_str(), 1);
        const RunResult r = run(args);
        unsetenv("MESHCOLORS_MEMORY_LIMIT");
        return r;
    }
    /// The contract: exit 2, one line naming the stage, what it needs, what may be used
    /// and which limit says so.
    static void expect_cannot_fit(const RunResult& r, const std::string& stage,
                                  const std::string& source) {
        expect_one_line_error(
            r, 2,
            {stage, "needs about", "of memory, but this process may use", "(" + source + ")"});
    }
};

TEST_F(MemoryCliTest, NewRefusesColorsBeyondTheAddressSpaceLimit) {
    // 6 faces at R = 8192 on the Catmull-Clark surface (the file name's scheme):
    // 402,653,186 u8 RGB colors, 1.2 GB (the limit positions are computed chunk by chunk
    // and need nothing per color), under a 1 GiB address space.
    const std::vector<std::string> limit{"/usr/bin/prlimit", "--as=1073741824", "--"};
    const RunResult r = run_cli({"new", cube(), "--resolution", "8192", "--fill", "constant:0.5",
                                 "--out", path("big.mcol")},
                                dir_ + "/run", "", limit);
    expect_cannot_fit(r, "new: 402653186 colors needs about", "RLIMIT_AS");
    EXPECT_FALSE(std::filesystem::exists(path("big.mcol")));
    // What fits runs under the same limit.
    const RunResult small = run_cli({"new", cube(), "--resolution", "64", "--fill", "constant:0.5",
                                     "--out", path("small.mcol"), "--quiet"},
                                    dir_ + "/run", "", limit);
    EXPECT_EQ(small.status, 0) << small.err;
    EXPECT_TRUE(std::filesystem::exists(path("small.mcol")));
}

TEST_F(MemoryCliTest, EveryLargeStageChecksBeforeAllocating) {
    // 6 x 64^2 + 2 = 24,578 u8 RGB colors (73,734 bytes): more than a 64 KiB budget.
    const std::string big = path("cube64.mcol"), tiny = path("cube4.mcol");
    run_ok({"new", cube(), "--resolution", "64", "--fill", "checker", "--out", big, "--quiet"});
    run_ok({"new", cube(), "--resolution", "4", "--fill", "checker", "--out", tiny, "--quiet"});
    write_text(path("points.txt"), "0 0.5 0.5\n");
    write_text(path("strokes.txt"), "stamp 0 0 1 0.5 1 0 0\n");
    const std::string budget = "64K";
    const std::string source = "MESHCOLORS_MEMORY_LIMIT";

    expect_cannot_fit(run_limited({"new", cube(), "--resolution", "64", "--fill", "checker",
                                   "--out", path("new.mcol")},
                                  budget),
                      "new: 24578 colors", source);
    EXPECT_FALSE(std::filesystem::exists(path("new.mcol")));
    expect_cannot_fit(run_limited({"info", cube(), "--colors", big}, budget),
                      "reading " + big + " (24578 colors)", source);
    expect_cannot_fit(
        run_limited({"sample", big, "--cage", cube(), "--at", path("points.txt")}, budget),
        "reading " + big, source);
    expect_cannot_fit(run_limited({"pack", tiny, "--cage", cube(), "--out", path("atlas")}, "1K"),
                      "pack: placing the blocks of 6 faces", source);
    EXPECT_FALSE(std::filesystem::exists(path("atlas")));
    expect_cannot_fit(run_limited({"paint", tiny, "--cage", cube(), "--strokes",
                                   path("strokes.txt"), "--out", path("painted.mcol")},
                                  "1K"),
                      "paint: the spatial index of 98 colors", source);
    EXPECT_FALSE(std::filesystem::exists(path("painted.mcol")));
    expect_cannot_fit(
        run_limited({"edit", tiny, "--cage", cube(), "--op", "subdivide-faces", "--faces", "0",
                     "--out-cage", path("edited.obj"), "--out", path("edited.mcol")},
                    "400"),  // room to read the file (294 bytes), not to edit
        "edit: mesh colors beside", source);
    EXPECT_FALSE(std::filesystem::exists(path("edited.mcol")));
    expect_cannot_fit(run_limited({"bake", data_path("spot/cow.obj"), "--texture",
                                   data_path("spot/cow_texture.png"), "--resolution", "8", "--out",
                                   path("baked.mcol")},
                                  budget),
                      "bake: ", source);
    EXPECT_FALSE(std::filesystem::exists(path("baked.mcol")));
    // Renders: the GL render mesh and atlas; an Embree scene of triangle grids (bilinear),
    // 6 x 65^2 grid points at --tessellation 64; the crack test's scene the same way.
    expect_cannot_fit(run_limited({"render", cube(), "--colors", tiny, "--backend", "gl", "--size",
                                   "32x32", "--out", path("gl.png")},
                                  "4K"),
                      "GL render of 98 colors", source);
    EXPECT_FALSE(std::filesystem::exists(path("gl.png")));
    // Embree renders at level 64: triangle grids (bilinear) and Embree's own subdivision
    // geometry (catmark), 6 x 65^2 grid points either way; refused in 256K, run in 1G.
    struct EmbreeCase {
        const char* scheme;
        std::string stage;
    };
    const std::vector<EmbreeCase> embree = {
        {"bilinear", "Embree scene of 25350 points"},
        {"catmark", "Embree subdivision scene of 6 faces and 25350 grid points"}};
    auto embree_render = [&](const EmbreeCase& c, const std::string& limit) {
        return run_limited(
            {"render", cube(), "--scheme", c.scheme, "--colors", tiny, "--tessellation", "64",
             "--size", "32x32", "--out", path("embree.png"), "--quiet"},
            limit);
    };
    for (const EmbreeCase& c : embree) {
        expect_cannot_fit(embree_render(c, "256K"), c.stage, source);
        EXPECT_FALSE(std::filesystem::exists(path("embree.png"))) << c.scheme;
    }
    expect_cannot_fit(run_limited({"crackcheck", cube(), "--scheme", "bilinear", "--displacement",
                                   tiny, "--scale", "0.01", "--tessellation", "64", "--views", "1",
                                   "--size", "16", "--image", path("cracks.png"), "--quiet"},
                                  "256K"),
                      "Embree scene of 25350 points", source);
    EXPECT_FALSE(std::filesystem::exists(path("cracks.png")));
    // The same commands with room to spare succeed.
    EXPECT_EQ(run_limited({"info", cube(), "--colors", big, "--quiet"}, "1G").status, 0);
    for (const EmbreeCase& c : embree) EXPECT_EQ(embree_render(c, "1G").status, 0) << c.scheme;
}

}  // namespace
}  // namespace meshcolors::testing
