#include "meshcolors/core/atomic_file.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "meshcolors/core/error.hpp"

namespace meshcolors {

namespace {
std::string errno_text() { return std::strerror(errno); }

/// The umask from /proc/self/status ("Umask:\t0022"); 022 where it cannot be read.
mode_t current_umask() {
    std::FILE* status = std::fopen("/proc/self/status", "r");
    mode_t mask = 022;
    if (status == nullptr) return mask;
    char line[256];
    while (std::fgets(line, sizeof line, status)) {
        unsigned value = 0;
        if (std::sscanf(line, "Umask: %o", &value) == 1) {
            mask = mode_t(value & 0777u);
            break;
        }
    }
    std::fclose(status);
    return mask;
}
}  // namespace

unsigned new_file_mode() { return 0666u & ~unsigned(current_umask()); }

AtomicFileSet::~AtomicFileSet() {
    if (committed_) return;
    for (const Entry& entry : entries_) ::unlink(entry.temporary.c_str());
}

std::string AtomicFileSet::add(const std::string& target) {
    // The extension, case kept: after the last '.' of the last path component.
    const size_t slash = target.find_last_of('/');
    const size_t dot = target.find_last_of('.');
    const std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                                ? std::string()
                                : target.substr(dot);
    const std::string pattern = target + ".tmp-XXXXXX" + ext;
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemps(name.data(), int(ext.size()));
    if (fd < 0) throw Error(ErrorCode::io, "cannot write " + target + ": " + errno_text());
    ::fchmod(fd, mode_t(new_file_mode()));  // mkstemps creates 0600
    ::close(fd);
    entries_.push_back({target, std::string(name.data())});
    return entries_.back().temporary;
}

void AtomicFileSet::commit() {
    if (committed_) throw Error(ErrorCode::io, "AtomicFileSet committed twice");
    // What would make a rename fail is looked for before the first one: a target that is a
    // directory.
    for (const Entry& entry : entries_) {
        struct stat info{};
        if (::stat(entry.target.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
            throw Error(ErrorCode::io, "cannot write " + entry.target + ": it is a directory");
    }
    for (size_t i = 0; i < entries_.size(); ++i) {
        if (::rename(entries_[i].temporary.c_str(), entries_[i].target.c_str()) != 0) {
            const std::string message = "cannot rename " + entries_[i].temporary + " to " +
                                        entries_[i].target + ": " + errno_text();
            // The renamed ones stay (a rename in one directory rarely fails once the
            // temporary exists); the rest are removed by the destructor.
            entries_.erase(entries_.begin(), entries_.begin() + long(i));
            throw Error(ErrorCode::io, message);
        }
    }
    committed_ = true;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    // mkstemp in the target's directory, so that rename() stays on one file system.
    std::vector<char> name(path_.begin(), path_.end());
    const char suffix[] = ".tmp-XXXXXX";
    name.insert(name.end(), suffix, suffix + sizeof(suffix));  // includes the NUL
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw Error(ErrorCode::io, "cannot create " + path_ + ": " + errno_text());
    // mkstemp creates 0600; give the file the permissions a plain fopen would.
    ::fchmod(fd, mode_t(new_file_mode()));
    temp_path_.assign(name.data());
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
        ::close(fd);
        ::unlink(temp_path_.c_str());
        throw Error(ErrorCode::io, "cannot open " + temp_path_ + ": " + errno_text());
    }
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(file_);
    if (!committed_ && !temp_path_.empty()) ::unlink(temp_path_.c_str());
}

void AtomicFile::write(const void* data, size_t size) {
    if (!file_) throw Error(ErrorCode::io, "write to " + path_ + " after commit");
    if (size && std::fwrite(data, 1, size, file_) != size)
        throw Error(ErrorCode::io, "cannot write " + path_ + ": " + errno_text());
}

void AtomicFile::commit() {
    if (!file_) throw Error(ErrorCode::io, "commit of " + path_ + " twice");
    std::FILE* f = file_;
    file_ = nullptr;
    const bool ok = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    const int saved = errno;
    if (std::fclose(f) != 0 || !ok) {
        errno = ok ? errno : saved;
        throw Error(ErrorCode::io, "cannot write " + path_ + ": " + errno_text());
    }
    if (::rename(temp_path_.c_str(), path_.c_str()) != 0)
        throw Error(ErrorCode::io, "cannot rename " + temp_path_ + " to " + path_ + ": " +
                                       errno_text());
    committed_ = true;
}

void write_file_atomically(const std::string& path, const void* data, size_t size) {
    AtomicFile file(path);
    file.write(data, size);
    file.commit();
}

}  // namespace meshcolors
