#pragma once
/// \file error.hpp
/// The one exception type of meshcolors: every bad input, I/O failure or corrupt file is
/// reported by throwing meshcolors::Error with a code and a message that names the file,
/// face, edge or value at fault. Hot loops never throw.

#include <stdexcept>
#include <string>

namespace meshcolors {

/// What kind of failure an Error reports.
enum class ErrorCode {
    invalid_argument,  ///< a parameter is out of range (resolution, face index, NaN, ...)
    invalid_topology,  ///< a cage is malformed: non-manifold, degenerate, bad indices
    parse,             ///< a text file (OBJ, PLY, OFF) cannot be understood
    corrupt_file,      ///< a binary file is truncated, corrupted, forged or of another cage
    io,                ///< the operating system refused a read or a write
    unsupported,       ///< valid input that this build or this operation cannot handle
    cancelled,         ///< the caller's progress callback asked to stop
    backend,           ///< a runtime failure of EGL, OpenGL, Embree or another device backend
    internal,          ///< an invariant of meshcolors itself failed: a bug
};

/// Short lower-case name of a code ("invalid topology"), for messages.
const char* to_string(ErrorCode code) noexcept;

/// The exception thrown by every layer for bad input, I/O, cancellation, backend failures and
/// failed invariants. The code tells them apart (the CLI maps each to its own exit status).
class Error : public std::runtime_error {
public:
    Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
    ErrorCode code() const noexcept { return code_; }

private:
    ErrorCode code_;
};

}  // namespace meshcolors
