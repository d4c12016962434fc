#pragma once
/// \file progress.hpp
/// Progress of a long command on stderr: one updating line ("bake: 42%") when stderr is a
/// terminal, a line per 10% otherwise, nothing when quiet; and interruption: while a
/// ProgressLine is alive, the first SIGINT or SIGTERM makes its callback ask the library
/// to stop (Error(cancelled): temporaries removed, exit status 130), a second one ends the
/// process at once. Outside them the signals keep their default action. Private to the cli
/// target.

#include <cstdint>
#include <string>

#include "meshcolors/core/progress.hpp"

namespace meshcolors::cli {

/// Installs the SIGINT / SIGTERM handler described above (once, from main).
void install_interrupt_handler();

class ProgressLine {
  public:
    ProgressLine(std::string label, bool quiet);
    /// Ends an updating line that an error left open, so the error message starts a line.
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// The callback for the library's progress options: it reports (unless quiet) and
    /// returns false once the process was interrupted. It refers to this object, which
    /// must outlive the operation.
    ProgressFunction callback();

  private:
    void report(uint64_t done, uint64_t total);

    std::string label_;
    bool quiet_;
    bool tty_;
    bool open_ = false;  // an updating line without its newline
    int last_ = -1;      // last percentage printed
};

}  // namespace meshcolors::cli
