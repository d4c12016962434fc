// Images through OpenImageIO. Writing goes to a temporary file beside the target that keeps
// the target's extension (OpenImageIO picks the format by extension; core's AtomicFileSet),
// renamed over the target only once OpenImageIO has closed it without error.

#include "meshcolors/io/image.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "file_contents.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"

namespace meshcolors::io {

namespace {

/// OpenImageIO's message, or a fallback when it left none.
std::string oiio_message(std::string message, const char* fallback) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
    for (char& c : message) {
        if (c == '\n') c = ' ';  // keep it one line
    }
    return message.empty() ? std::string(fallback) : message;
}

OIIO::TypeDesc type_of(PixelFormat format) {
    switch (format) {
        case PixelFormat::u8:
            return OIIO::TypeDesc::UINT8;
        case PixelFormat::u16:
            return OIIO::TypeDesc::UINT16;
        case PixelFormat::f16:
            return OIIO::TypeDesc::HALF;
        case PixelFormat::f32:
            return OIIO::TypeDesc::FLOAT;
    }
    throw Error(ErrorCode::invalid_argument, "unknown PixelFormat");
}

const char* name_of(PixelFormat format) {
    switch (format) {
        case PixelFormat::u8:
            return "8-bit";
        case PixelFormat::u16:
            return "16-bit";
        case PixelFormat::f16:
            return "half-float";
        case PixelFormat::f32:
            return "float";
    }
    return "?";
}

}  // namespace

Image read_image(const std::string& path) {
    // Samples come back as stored: no premultiplication by alpha (these are data).
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto input = OIIO::ImageInput::open(path, &config);
    if (!input) {
        // A file that opens but is no image OpenImageIO knows is bad input, not an I/O
        // failure.
        struct stat info{};
        const bool readable = ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
                              ::access(path.c_str(), R_OK) == 0;
        throw Error(
            readable ? ErrorCode::unsupported : ErrorCode::io,
            "cannot read image " + path + ": " + oiio_message(OIIO::geterror(), "unknown error"));
    }
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.deep) {
        input->close();
        throw Error(ErrorCode::unsupported, "cannot read image " + path + ": deep images");
    }
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1) {
        input->close();
        throw Error(ErrorCode::unsupported,
                    "cannot read image " + path + ": " + std::to_string(spec.width) + "x" +
                        std::to_string(spec.height) + "x" + std::to_string(spec.depth) +
                        " pixels, " + std::to_string(spec.nchannels) + " channels");
    }
    Image image;
    image.width = static_cast<uint32_t>(spec.width);
    image.height = static_cast<uint32_t>(spec.height);
    image.channels = static_cast<uint32_t>(spec.nchannels);
    const uint64_t samples = uint64_t(image.width) * image.height * image.channels;
    if (samples > std::numeric_limits<size_t>::max() / sizeof(float)) {
        input->close();
        throw Error(ErrorCode::unsupported, "cannot read image " + path + ": too large");
    }
    image.pixels.resize(size_t(samples));
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
        const std::string message = oiio_message(input->geterror(), "read failed");
        input->close();
        throw Error(ErrorCode::io, "cannot read image " + path + ": " + message);
    }
    input->close();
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

    const std::string ext = detail::lower_extension(path);
    // create() only chooses the plugin by extension; it opens nothing.
    OIIO::ImageOutput::unique_ptr output;
    if (!ext.empty()) output = OIIO::ImageOutput::create(path);
    if (!output) {
        const std::string message = oiio_message(OIIO::geterror(), "no image format has it");
        throw Error(ErrorCode::unsupported,
                    "cannot write image " + path + ": extension '" + ext + "': " + message);
    }
    const OIIO::TypeDesc type = type_of(format);
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type);
    // Store the samples as given: formats with unassociated alpha (PNG) must not divide
    // colour by alpha on the way out.
    spec.attribute("oiio:UnassociatedAlpha", 1);

    if (image.channels > 4 && !output->supports("nchannels"))
        throw Error(ErrorCode::unsupported,
                    "cannot write image " + path + ": " + std::string(output->format_name()) +
                        " files hold at most 4 channels, not " + std::to_string(image.channels));
    // A temporary beside the target that keeps its extension, renamed once closed (here,
    // or by the caller with the rest of its set).
    AtomicFileSet own;
    AtomicFileSet& files = set != nullptr ? *set : own;
    const std::string temp = files.add(path);
    if (!output->open(temp, spec))
        throw Error(ErrorCode::io, "cannot write image " + path + ": " +
                                       oiio_message(output->geterror(), "open failed"));
    if (output->spec().format != type) {
        // The plugin substituted a type it can store (float into PNG becomes 16-bit).
        const std::string stored = output->spec().format.c_str();
        // Finish the file before throwing it away: closing an empty one makes some format
        // libraries (libpng) complain on stderr.
        output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
        output->close();
        (void)output->geterror();
        throw Error(ErrorCode::unsupported, "cannot write image " + path + ": " +
                                                std::string(output->format_name()) +
                                                " files cannot hold " + name_of(format) +
                                                " pixels (it would store " + stored + ")");
    }
    if (!output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data())) {
        const std::string message = oiio_message(output->geterror(), "write failed");
        output->close();
        throw Error(ErrorCode::io, "cannot write image " + path + ": " + message);
    }
    if (!output->close())
        throw Error(ErrorCode::io, "cannot write image " + path + ": " +
                                       oiio_message(output->geterror(), "close failed"));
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
    OIIO::ImageOutput::unique_ptr output = OIIO::ImageOutput::create("image" + extension);
    if (!output || !output->supports("ioproxy")) {
        const std::string message = oiio_message(OIIO::geterror(), "no in-memory writer has it");
        throw Error(ErrorCode::unsupported,
                    "cannot encode image " + name + ": extension '" + extension + "': " + message);
    }
    const OIIO::TypeDesc type = type_of(format);
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // as write_image: samples as given
    if (image.channels > 4 && !output->supports("nchannels"))
        throw Error(ErrorCode::unsupported,
                    "cannot encode image " + name + ": " + std::string(output->format_name()) +
                        " files hold at most 4 channels, not " + std::to_string(image.channels));
    std::vector<uint8_t> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    output->set_ioproxy(&proxy);
    if (!output->open("image" + extension, spec))
        throw Error(ErrorCode::io, "cannot encode image " + name + ": " +
                                       oiio_message(output->geterror(), "open failed"));
    const bool stored = output->spec().format == type;
    const bool written = output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    const bool closed = output->close();
    const std::string message = oiio_message(output->geterror(), "write failed");
    if (!stored)
        throw Error(ErrorCode::unsupported,
                    "cannot encode image " + name + ": " + std::string(output->format_name()) +
                        " files cannot hold " + name_of(format) + " pixels");
    if (!written || !closed)
        throw Error(ErrorCode::io, "cannot encode image " + name + ": " + message);
    return bytes;
}

}  // namespace meshcolors::io
