#include "cli_harness.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_data.hpp"

extern char** environ;

namespace meshcolors::testing {

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

RunResult run_cli(const std::vector<std::string>& args, const std::string& dir,
                  const std::string& input, const std::vector<std::string>& prefix) {
    const std::string in_path = dir + "/stdin", out_path = dir + "/stdout",
                      err_path = dir + "/stderr";
    write_text(in_path, input);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, in_path.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    std::vector<std::string> storage = prefix;
    storage.push_back(MESHCOLORS_CLI_PATH);
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    RunResult result;
    const int rc = posix_spawn(&pid, storage[0].c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        ADD_FAILURE() << "posix_spawn failed: " << rc;
        return result;
    }
    int wstatus = 0;
    waitpid(pid, &wstatus, 0);
    result.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    result.out = read_text(out_path);
    result.err = read_text(err_path);
    return result;
}

long long json_number(const std::string& json, const std::string& key, const std::string& after) {
    size_t start = 0;
    if (!after.empty()) {
        start = json.find(after);
        if (start == std::string::npos) return -1;
    }
    std::smatch m;
    const std::string tail = json.substr(start);
    if (!std::regex_search(tail, m, std::regex("\"" + key + "\":\\s*(-?[0-9]+)"))) return -1;
    return std::stoll(m[1].str());
}

double json_real(const std::string& json, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(json, m, std::regex("\"" + key + "\":\\s*(-?[0-9.eE+-]+)")))
        return std::nan("");
    return std::stod(m[1].str());
}

std::string json_string(const std::string& json, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(json, m, std::regex("\"" + key + "\":\\s*\"([^\"]*)\""))) return "";
    return m[1].str();
}

void CliFixture::SetUp() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = scratch_dir(std::string("cli_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::create_directories(dir_ + "/run");
}

void expect_one_line_error(const RunResult& r, int status,
                           const std::vector<std::string>& needles) {
    EXPECT_EQ(r.status, status) << r.out << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("meshcolors: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    if (!r.err.empty()) EXPECT_EQ(r.err.back(), '\n');
    for (const auto& needle : needles)
        EXPECT_NE(r.err.find(needle), std::string::npos)
            << "stderr lacks '" << needle << "': " << r.err;
}

}  // namespace meshcolors::testing
