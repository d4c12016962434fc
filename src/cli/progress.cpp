#include "progress.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <utility>

namespace meshcolors::cli {
namespace {

// Set by the signal handler; read by the callbacks. Lock-free atomics are signal-safe.
std::atomic<int> g_interrupted{0};
// How many ProgressLines are alive: an operation that polls is running.
std::atomic<int> g_polling{0};

extern "C" void on_interrupt(int sig) {
    if (g_polling.load() > 0 && g_interrupted.fetch_add(1) == 0) return;  // stop at a check
    std::signal(sig, SIG_DFL);  // nothing polls, or a second signal: the default action
    std::raise(sig);
}

}  // namespace

void install_interrupt_handler() {
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
}

ProgressLine::ProgressLine(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(::isatty(2) == 1) {
    g_polling.fetch_add(1);
}

ProgressLine::~ProgressLine() {
    g_polling.fetch_sub(1);
    if (open_) std::fputc('\n', stderr);
}

ProgressFunction ProgressLine::callback() {
    return [this](uint64_t done, uint64_t total) {
        if (g_interrupted.load() > 0) return false;
        if (!quiet_) report(done, total);
        return true;
    };
}

void ProgressLine::report(uint64_t done, uint64_t total) {
    const int percent = total == 0 ? 100 : int(done * 100 / total);
    if (tty_) {
        if (percent == last_) return;
        std::fprintf(stderr, "\r%s: %d%%", label_.c_str(), percent);
        open_ = percent < 100;
        if (!open_) std::fputc('\n', stderr);
        std::fflush(stderr);
    } else {
        // A line at every 10% step (from 10% to 100%), each once.
        const int step = percent / 10 * 10;
        if (step <= last_ || step == 0) return;
        std::fprintf(stderr, "%s: %d%%\n", label_.c_str(), step);
        last_ = step;
        return;
    }
    last_ = percent;
}

}  // namespace meshcolors::cli
