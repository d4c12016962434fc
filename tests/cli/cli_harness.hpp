#pragma once
// What every test of the `meshcolors` command shares: running the built executable
// (MESHCOLORS_CLI_PATH) with captured stdout and stderr, reading what it wrote, and a
// fixture with a scratch directory per test.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace meshcolors::testing {

struct RunResult {
    int status = -1;  ///< exit status, or 128 + signal
    std::string out;
    std::string err;
};

std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);

/// Runs `meshcolors args...` with `input` on stdin; stdout and stderr go through files in
/// `dir` (which must exist). With a `prefix` (a program and its arguments, e.g. prlimit's),
/// runs `prefix... meshcolors args...` instead.
RunResult run_cli(const std::vector<std::string>& args, const std::string& dir,
                  const std::string& input = "", const std::vector<std::string>& prefix = {});

/// First integer value of `"key": N` in `json` (after `after`, if given: the opening of a
/// nested object such as "\"colors\""), or -1.
long long json_number(const std::string& json, const std::string& key,
                      const std::string& after = "");
/// First number value of `"key": X`, or NaN.
double json_real(const std::string& json, const std::string& key);
/// First string value of `"key": "..."`, or "".
std::string json_string(const std::string& json, const std::string& key);

/// The error contract: exit `status`, nothing on stdout, one line "meshcolors: ..." on
/// stderr that contains every needle.
void expect_one_line_error(const RunResult& r, int status,
                           const std::vector<std::string>& needles = {});

/// A scratch directory per test and the command run in it.
class CliFixture : public ::testing::Test {
  protected:
    void SetUp() override;
    /// A file in this test's scratch directory.
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    RunResult run(const std::vector<std::string>& args, const std::string& input = "") const {
        return run_cli(args, dir_ + "/run", input);
    }
    /// Runs and expects exit status 0; returns stdout.
    std::string run_ok(const std::vector<std::string>& args, const std::string& input = "") const {
        const RunResult r = run(args, input);
        EXPECT_EQ(r.status, 0) << r.err;
        return r.out;
    }

    std::string dir_;
};

}  // namespace meshcolors::testing
