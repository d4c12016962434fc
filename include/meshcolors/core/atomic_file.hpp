#pragma once
/// \file atomic_file.hpp
/// Writing a file so that readers see either the old file or the complete new one, never
/// a partial file: data goes to a temporary file beside the target, which is renamed over
/// the target only when commit() succeeds. An AtomicFile destroyed without commit()
/// removes its temporary file.

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace meshcolors {

class AtomicFile {
public:
    /// Creates the temporary file; throws Error(io) naming `path` if that fails.
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Appends bytes; throws Error(io) on failure (disk full, ...).
    void write(const void* data, size_t size);
    /// Flushes, closes and renames onto the target path; throws Error(io) on failure.
    void commit();

    const std::string& path() const { return path_; }
    const std::string& temporary_path() const { return temp_path_; }

private:
    std::string path_;
    std::string temp_path_;
    std::FILE* file_ = nullptr;
    bool committed_ = false;
};

/// Writes `size` bytes to `path` atomically.
void write_file_atomically(const std::string& path, const void* data, size_t size);

/// Several files written as one set (an image and its ID pass, the levels of an atlas and
/// its atlas.json): add() creates, for each target, an empty temporary file beside it whose
/// name keeps the target's extension (libraries that choose the format by extension keep
/// working); the caller writes the temporary, by any means; commit() renames every
/// temporary onto its target only after all were written. Destroyed without commit() (an
/// error on the way), it removes every temporary: no target changes.
class AtomicFileSet {
  public:
    AtomicFileSet() = default;
    ~AtomicFileSet();
    AtomicFileSet(const AtomicFileSet&) = delete;
    AtomicFileSet& operator=(const AtomicFileSet&) = delete;

    /// The temporary path to write for `target`. Throws Error(io) naming `target`.
    std::string add(const std::string& target);
    /// Renames every temporary onto its target, in the order added. Throws Error(io).
    void commit();

  private:
    struct Entry {
        std::string target, temporary;
    };
    std::vector<Entry> entries_;
    bool committed_ = false;
};

/// The permission bits a plain create gives a new file (0666 less the process's umask),
/// found without changing the umask (which is process-wide: other threads create files).
unsigned new_file_mode();

}  // namespace meshcolors
