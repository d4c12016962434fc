// USD through `python -m meshcolors.usd` (usd_tool.hpp).

#include "usd_tool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "progress.hpp"

extern char** environ;

namespace meshcolors::cli {
namespace {

struct Finished {
    int status = -1;  // exit status, or -1 when it did not exit normally
    int signal = 0;   // the signal that ended it, or 0
    std::string out, err;
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The last non-empty line of a text (a Python traceback ends with the exception).
std::string last_line(const std::string& text) {
    size_t end = text.find_last_not_of("\r\n ");
    if (end == std::string::npos) return {};
    const size_t start = text.find_last_of('\n', end);
    return text.substr(start == std::string::npos ? 0 : start + 1,
                       end + 1 - (start == std::string::npos ? 0 : start + 1));
}

// What a command needs from Python, for the messages that say what to install.
struct Needs {
    const char* purpose;   // "USD"
    const char* packages;  // "the meshcolors package and usd-core"
    const char* install;   // what to run
};

const Needs kUsdNeeds = {
    "USD", "the meshcolors package and usd-core",
    "python3 -m pip install usd-core, and the meshcolors package (python3 -m pip install . from "
    "the repository root, or PYTHONPATH=build/python after scripts/build.sh), or set "
    "MESHCOLORS_PYTHON to a Python that has both"};
const Needs kBatchNeeds = {
    "batch", "the meshcolors package",
    "python3 -m pip install . from the repository root (and dask distributed for a cluster), or "
    "PYTHONPATH=build/python after scripts/build.sh, or set MESHCOLORS_PYTHON to a Python that "
    "has it"};

Error cannot_run(const Needs& needs, const std::string& python, const std::string& why) {
    return Error(ErrorCode::unsupported, std::string(needs.purpose) + " needs Python 3 with " +
                                             needs.packages + ", but '" + python +
                                             "' cannot be run" + why +
                                             ": install Python 3 or set MESHCOLORS_PYTHON to "
                                             "an interpreter");
}

// Runs argv[0] (searched on PATH) with stdin from /dev/null. With `dir`, stdout and stderr go
// to files there and are returned; without, the child writes to this process's own, in a
// process group of its own, and the first SIGINT or SIGTERM this process gets is passed on
// to it as one SIGINT (so that it can stop cleanly; a terminal's Ctrl-C would otherwise
// reach it too). Throws Error(unsupported) when the program cannot be started at all.
Finished run(const std::vector<std::string>& argv, const std::string& dir, const Needs& needs) {
    const bool capture = !dir.empty();
    const std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    if (capture) {
        posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0600);
        posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0600);
    }
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    if (!capture) {
        posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
        posix_spawnattr_setpgroup(&attributes, 0);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int started = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (started != 0)
        throw cannot_run(needs, argv[0], std::string(" (") + std::strerror(started) + ")");
    int wstatus = 0;
    if (capture) {
        while (waitpid(pid, &wstatus, 0) < 0) {
            if (errno != EINTR) throw Error(ErrorCode::internal, "waitpid failed");
        }
    } else {
        // A quiet ProgressLine turns the first signal into a flag that its callback reads.
        ProgressLine interrupt("", true);
        const ProgressFunction running = interrupt.callback();
        bool passed_on = false;
        for (;;) {
            const pid_t done = waitpid(pid, &wstatus, WNOHANG);
            if (done == pid) break;
            if (done < 0 && errno != EINTR) throw Error(ErrorCode::internal, "waitpid failed");
            if (!passed_on && !running(0, 1)) {
                kill(pid, SIGINT);
                passed_on = true;
            }
            usleep(20000);
        }
    }
    Finished f;
    f.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
    f.signal = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
    if (capture) {
        f.out = read_text(out_path);
        f.err = read_text(err_path);
    }
    return f;
}

std::string python_name() {
    const char* env = std::getenv("MESHCOLORS_PYTHON");
    return env && *env ? std::string(env) : std::string("python3");
}

}  // namespace

bool is_usd_path(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    std::string e = ext;
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return e == ".usda" || e == ".usdc" || e == ".usd";
}

TemporaryDirectory::TemporaryDirectory(const std::string& near) {
    std::filesystem::path dir = std::filesystem::path(near).parent_path();
    if (dir.empty()) dir = ".";
    std::string pattern = (dir / ".meshcolors-usd-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
        // Beside the file is best (same file system); the system's temporary directory
        // serves a read-only input's directory.
        pattern = (std::filesystem::temp_directory_path() / "meshcolors-usd-XXXXXX").string();
        if (!mkdtemp(pattern.data()))
            throw Error(ErrorCode::io, "cannot create a temporary directory beside " + near + ": " +
                                           std::strerror(errno));
    }
    path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

namespace {

// The error for an interpreter that did not import the package (`f` is its run), or none
// when the failure was something else.
std::optional<Error> missing_package(const std::string& python, const Finished& f,
                                     const Needs& needs) {
    if (f.status == 127)  // a spawn that could only fail in the child (exec failed)
        return cannot_run(needs, python, "");
    const std::string why = last_line(f.err);
    if (f.status != 1 || why.find("No module named") == std::string::npos) return std::nullopt;
    std::string missing = needs.packages;
    if (why.find("'pxr") != std::string::npos)
        missing = "usd-core (the pxr module)";
    else if (why.find("'meshcolors") != std::string::npos)
        missing = "the meshcolors package";
    return Error(ErrorCode::unsupported, std::string(needs.purpose) + " needs " + missing + " in " +
                                             python + " (" + why + "): " + needs.install);
}

// The interpreter, after checking that it imports `module`.
std::string python_with(const std::string& module, const Needs& needs) {
    const std::string python = python_name();
    TemporaryDirectory dir(std::filesystem::temp_directory_path() / "x");
    const Finished f = run({python, "-c", "import " + module}, dir.path(), needs);
    if (f.status == 0) return python;
    if (std::optional<Error> e = missing_package(python, f, needs)) throw *e;
    throw Error(ErrorCode::unsupported, std::string(needs.purpose) + " needs " + needs.packages +
                                            ", but " + python + " failed to import " + module +
                                            " (" + last_line(f.err) + "): " + needs.install);
}

}  // namespace

std::string usd_python() { return python_with("meshcolors.usd", kUsdNeeds); }

int run_batch_tool(const std::vector<std::string>& args) {
    const std::string python = python_with("meshcolors.batch", kBatchNeeds);
    std::vector<std::string> argv = {python, "-m", "meshcolors.batch"};
    argv.insert(argv.end(), args.begin(), args.end());
    const Finished f = run(argv, "", kBatchNeeds);
    // Stopped by the interrupt passed on to it before it could catch it (while starting).
    if (f.signal == SIGINT || f.signal == SIGTERM)
        throw Error(ErrorCode::cancelled, "batch: interrupted");
    if (f.signal != 0)
        throw Error(ErrorCode::internal, python + " -m meshcolors.batch died of signal " +
                                             std::to_string(f.signal) + " (" + strsignal(f.signal) +
                                             ")");
    return f.status;
}

std::string run_usd_tool(const std::string& python, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {python, "-m", "meshcolors.usd"};
    argv.insert(argv.end(), args.begin(), args.end());
    TemporaryDirectory dir(std::filesystem::temp_directory_path() / "x");
    const Finished f = run(argv, dir.path(), kUsdNeeds);
    if (f.status == 0) return f.out;
    if (std::optional<Error> e = missing_package(python, f, kUsdNeeds)) throw *e;
    std::string message = last_line(f.err);
    const std::string prefix = "meshcolors.usd: ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    if (f.status == 2) throw Error(ErrorCode::invalid_argument, message);
    if (f.status == 4) throw Error(ErrorCode::io, message);
    throw Error(ErrorCode::internal, python + " -m meshcolors.usd " +
                                         (args.empty() ? "" : args[0]) + " failed (exit " +
                                         std::to_string(f.status) + "): " + message);
}

std::string usd_to_obj(const std::string& usd_path, const std::string& obj_path,
                       const std::string& prim) {
    std::vector<std::string> args = {"to-obj", usd_path, "--out", obj_path};
    if (!prim.empty()) args.insert(args.end(), {"--prim", prim});
    // No separate check of the interpreter: the conversion is the first work, and a missing
    // package fails it with the same message.
    const std::string out = run_usd_tool(python_name(), args);
    // {"prim": "...", "scheme": "catmark"}: the scheme is the last string value.
    const size_t key = out.find("\"scheme\": \"");
    if (key == std::string::npos) return "none";
    const size_t start = key + 11;
    return out.substr(start, out.find('"', start) - start);
}

const UsdCage& usd_cage(const std::string& path) {
    // One conversion per file and run: choose_scheme and load_cage both ask.
    static std::map<std::string, UsdCage> cache;
    auto found = cache.find(path);
    if (found != cache.end()) return found->second;
    TemporaryDirectory dir(std::filesystem::temp_directory_path() / "cage");
    const std::string obj = dir.path() + "/cage.obj";
    UsdCage converted;
    converted.scheme = usd_to_obj(path, obj);
    converted.cage = io::read_cage(obj);
    converted.cage.name = path;
    return cache.emplace(path, std::move(converted)).first->second;
}

}  // namespace meshcolors::cli
