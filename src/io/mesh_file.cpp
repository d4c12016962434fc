// read_cage's dispatch on the file extension, and the file helpers the io layer shares.

#include "meshcolors/io/mesh_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <string>

#include "file_contents.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/cad.hpp"

namespace meshcolors::io {

namespace detail {

namespace {

[[noreturn]] void fail_read(const std::string& path, int error) {
    throw Error(ErrorCode::io, "cannot read " + path + ": " + std::strerror(error));
}

/// Closes a file descriptor on every path out of read_file_contents.
struct FileDescriptor {
    int fd;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::string read_file_contents(const std::string& path) {
    FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) fail_read(path, errno);
    struct stat info {};
    if (::fstat(file.fd, &info) != 0) fail_read(path, errno);
    if (S_ISDIR(info.st_mode)) fail_read(path, EISDIR);

    std::string contents;
    constexpr size_t kChunk = size_t(1) << 16;
    // A regular file's size is a hint (it may change while we read); pipes report 0. Room
    // for one more chunk: the read that finds the end must not grow (double) the string.
    if (S_ISREG(info.st_mode) && info.st_size > 0) contents.reserve(size_t(info.st_size) + kChunk);
    size_t used = 0;
    for (;;) {
        if (contents.size() < used + kChunk) contents.resize(used + kChunk);
        const ssize_t n = ::read(file.fd, &contents[used], kChunk);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail_read(path, errno);
        }
        if (n == 0) break;
        used += size_t(n);
    }
    contents.resize(used);
    return contents;
}

std::string lower_extension(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
    std::string ext = path.substr(dot);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace detail

Cage read_cage(const std::string& path, const CageReadOptions& options) {
    const std::string ext = detail::lower_extension(path);
    if (ext == ".obj") return read_obj(path, options);
    if (ext == ".ply" || ext == ".off") {
        Cage cage = read_openmesh(path);
        if (cage.face_sizes.empty())
            throw Error(ErrorCode::parse, path + ": a cage needs faces, and this file has none");
        return cage;
    }
    if (cad_format(path) != CadFormat::none) {
#if MESHCOLORS_HAVE_CAD
        CadReadOptions cad;
        cad.warn = options.warn;
        return read_cad(path, cad);
#else
        throw Error(
            ErrorCode::unsupported,
            path + ": STEP/IGES needs meshcolors built with the cad component (OpenCASCADE)");
#endif
    }
    throw Error(ErrorCode::unsupported, "cannot read " + path + ": unknown cage file extension '" +
                                            ext +
                                            "' (expected .obj, .ply, .off, .step, .stp, "
                                            ".iges or .igs)");
}

}  // namespace meshcolors::io
