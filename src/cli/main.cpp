// The `meshcolors` command: dispatches to a subcommand and turns every exception into one
// line on stderr and the exit status of its kind (exit_status_for).

#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "progress.hpp"

#ifndef MESHCOLORS_VERSION
#define MESHCOLORS_VERSION "unknown"
#endif

namespace meshcolors::cli {
namespace {

std::string top_usage() {
    std::string text =
        "Usage: meshcolors <command> [options]\n"
        "       meshcolors --help | --version\n\n"
        "Mesh colors: colors stored on the vertices, edges and faces of a polygon cage,\n"
        "with no UV mapping.\n\n"
        "Commands:\n";
    for (const auto& command : all_commands()) {
        const size_t pad = command.spec.name.size() < 11 ? 12 - command.spec.name.size() : 1;
        text += "  " + command.spec.name + std::string(pad, ' ') +
                command.spec.summary + "\n";
    }
    text += "\nRun 'meshcolors <command> --help' for the options of a command.\n";
    return text;
}

int dispatch(const std::vector<std::string>& argv) {
    if (argv.empty()) {
        std::fputs(top_usage().c_str(), stderr);
        return kExitError;
    }
    const std::string& first = argv[0];
    if (first == "--help" || first == "-h") {
        print(top_usage());
        return 0;
    }
    if (first == "--version") {
        print("meshcolors " MESHCOLORS_VERSION "\n");
        return 0;
    }
    const bool help_command = first == "help";
    const std::vector<std::string> rest(argv.begin() + 1, argv.end());
    const std::string name = help_command ? (rest.empty() ? "" : rest[0]) : first;
    if (help_command && rest.size() > 1) {
        throw UsageError("help: unexpected argument '" + rest[1] + "'");
    }
    if (help_command && name.empty()) {
        print(top_usage());
        return 0;
    }
    if (name.rfind("-", 0) == 0) {
        throw UsageError("unknown option " + name + " (see 'meshcolors --help')");
    }
    std::string names;
    for (const auto& command : all_commands()) {
        if (command.spec.name == name) {
            if (help_command) {
                print(format_help(command.spec));
                return 0;
            }
            const Args args = parse_args(command.spec, rest);
            if (args.help()) {
                print(format_help(command.spec));
                return 0;
            }
            return command.run(args);
        }
        names += (names.empty() ? "" : ", ") + command.spec.name;
    }
    throw UsageError("unknown command '" + name + "' (commands: " + names + ")");
}

}  // namespace

int exit_status_for(ErrorCode code) {
    switch (code) {
        case ErrorCode::invalid_argument:
        case ErrorCode::invalid_topology:
        case ErrorCode::parse:
        case ErrorCode::corrupt_file:
        case ErrorCode::unsupported:
            return kExitError;
        case ErrorCode::io:
            return kExitIo;
        case ErrorCode::backend:
            return kExitBackend;
        case ErrorCode::internal:
            return kExitInternal;
        case ErrorCode::cancelled:
            return kExitCancelled;
    }
    return kExitInternal;
}

namespace {

/// One line: newlines inside a message would break "one line per error".
std::string one_line(std::string message) {
    for (char& c : message) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return message;
}

}  // namespace
}  // namespace meshcolors::cli

int main(int argc, char** argv) {
    using namespace meshcolors::cli;
    int status = kExitError;
    std::string error;
    int error_status = kExitError;
    install_interrupt_handler();
#if defined(__GLIBC__)
    // Buffers of 1 MiB and more get mappings of their own, so that a freed one (a reader's
    // or a build's temporary) goes back to the system at once instead of staying in the
    // heap, and in the peak, under the next large buffer (glibc otherwise raises this
    // threshold each time it frees such a mapping; docs/performance.md, peak memory).
    mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
    try {
        status = dispatch(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const std::bad_alloc&) {
        error = "out of memory";  // most often an input too large for this machine
    } catch (const meshcolors::Error& e) {
        error = e.what();
        error_status = exit_status_for(e.code());
    } catch (const UsageError& e) {
        error = e.what();
    } catch (const std::system_error& e) {  // std::filesystem and friends: the OS refused
        error = e.what();
        error_status = kExitIo;
    } catch (const std::exception& e) {
        // Neither bad input nor a known failure: something broke inside.
        error = std::string("internal error: ") + e.what();
        error_status = kExitInternal;
    } catch (...) {
        error = "internal error: unknown exception";
        error_status = kExitInternal;
    }
    if (error.empty() && (std::fflush(stdout) != 0 || std::ferror(stdout))) {
        error = "cannot write to standard output";
        error_status = kExitIo;
    }
    if (!error.empty()) {
        std::fprintf(stderr, "meshcolors: %s\n", one_line(error).c_str());
        return error_status;
    }
    return status;
}
