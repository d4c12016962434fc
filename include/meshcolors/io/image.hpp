#pragma once
/// \file image.hpp
/// Images through OpenImageIO: float pixels in memory, 8-bit or float on disk.

#include <cstdint>
#include <string>
#include <vector>

#include "meshcolors/core/atomic_file.hpp"

namespace meshcolors::io {

/// A float image, rows top to bottom, channels interleaved.
struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t channels = 0;
    std::vector<float> pixels;  ///< width * height * channels

    float& at(uint32_t x, uint32_t y, uint32_t c) {
        return pixels[(size_t(y) * width + x) * channels + c];
    }
    float at(uint32_t x, uint32_t y, uint32_t c) const {
        return pixels[(size_t(y) * width + x) * channels + c];
    }
};

/// On-disk sample type for write_image.
enum class PixelFormat : uint8_t { u8, u16, f16, f32 };

/// Reads any format OpenImageIO knows, converted to float. Samples are returned as stored
/// (alpha is not premultiplied). Throws Error(io) naming the file when it cannot be
/// opened, Error(unsupported) when it opens but is no image OpenImageIO reads.
Image read_image(const std::string& path);
/// Writes atomically (temporary file + rename); the format follows the extension. Samples
/// are stored as given (colour is not divided by alpha). With `set`, the file is one of a
/// set: it is written to a temporary of `set` and appears at `path` only when the caller
/// commits the set (core/atomic_file.hpp). Messages name `path`.
/// Throws Error(io) or Error(unsupported) (e.g. float pixels into a PNG, 5 channels into
/// a format that holds 4).
void write_image(const std::string& path, const Image& image, PixelFormat format = PixelFormat::u8,
                 AtomicFileSet* set = nullptr);
/// The bytes of `image` as a file of the format `extension` names (".png"), in memory: for
/// containers that embed images (a glTF .glb). Same checks and errors as write_image, with
/// `name` in the messages.
std::vector<uint8_t> encode_image(const std::string& extension, const Image& image,
                                  PixelFormat format = PixelFormat::u8,
                                  const std::string& name = "<memory>");

}  // namespace meshcolors::io
