// Images through OpenImageIO, which lives in a module loaded on first use
// (io/detail/image_backend.hpp): the size checks here, the rest in src/io/oiio/. Writing
// goes to a temporary file of core's AtomicFileSet beside the target that keeps the target's
// extension (OpenImageIO picks the format by extension), renamed over the target only once
// OpenImageIO has closed it without error.

#include "meshcolors/io/image.hpp"

#include <limits>
#include <string>
#include <vector>

#include "file_contents.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/detail/image_backend.hpp"

namespace meshcolors::io {

namespace {

void check_format(PixelFormat format) {
    if (uint8_t(format) > uint8_t(PixelFormat::f32))
        throw Error(ErrorCode::invalid_argument, "unknown PixelFormat");
}

}  // namespace

Image read_image(const std::string& path) {
    Image image;
    detail::check(detail::image_backend().read_image(path, image));
    return image;
}

void write_image(const std::string& path, const Image& image, PixelFormat format,
                 AtomicFileSet* set) {
    if (image.width == 0 || image.height == 0 || image.channels == 0 ||
        image.width > uint32_t(std::numeric_limits<int>::max()) ||
        image.height > uint32_t(std::numeric_limits<int>::max()) ||
        image.channels > uint32_t(std::numeric_limits<int>::max()))
        throw Error(ErrorCode::invalid_argument,
                    "cannot write image " + path + ": size " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + "x" + std::to_string(image.channels));
    if (image.pixels.size() != uint64_t(image.width) * image.height * image.channels)
        throw Error(ErrorCode::invalid_argument,
                    "cannot write image " + path + ": " + std::to_string(image.pixels.size()) +
                        " samples for " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + "x" + std::to_string(image.channels));

    check_format(format);
    // A temporary beside the target that keeps its extension, renamed once closed (here,
    // or by the caller with the rest of its set).
    AtomicFileSet own;
    AtomicFileSet& files = set != nullptr ? *set : own;
    detail::check(detail::image_backend().write_image(path, detail::lower_extension(path), image,
                                                      format, [&] { return files.add(path); }));
    if (set == nullptr) own.commit();
}

std::vector<uint8_t> encode_image(const std::string& extension, const Image& image,
                                  PixelFormat format, const std::string& name) {
    if (image.width == 0 || image.height == 0 || image.channels == 0 ||
        image.width > uint32_t(std::numeric_limits<int>::max()) ||
        image.height > uint32_t(std::numeric_limits<int>::max()) ||
        image.channels > uint32_t(std::numeric_limits<int>::max()) ||
        image.pixels.size() != uint64_t(image.width) * image.height * image.channels)
        throw Error(ErrorCode::invalid_argument,
                    "cannot encode image " + name + ": size " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + "x" + std::to_string(image.channels) + ", " +
                        std::to_string(image.pixels.size()) + " samples");
    check_format(format);
    std::vector<uint8_t> bytes;
    detail::check(detail::image_backend().encode_image(extension, image, format, name, bytes));
    return bytes;
}

}  // namespace meshcolors::io
