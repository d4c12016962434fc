#pragma once
// Private to the io layer: reading whole files and looking at file names.

#include <string>

namespace meshcolors::io::detail {

/// The whole contents of a file. Throws Error(io) "cannot read <path>: <strerror>" when the
/// file cannot be opened or read (missing, a directory, no permission, ...).
std::string read_file_contents(const std::string& path);

/// The extension of `path` in lower case, dot included (".obj"); "" when there is none.
std::string lower_extension(const std::string& path);

}  // namespace meshcolors::io::detail
