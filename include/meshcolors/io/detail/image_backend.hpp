#pragma once
/// \file image_backend.hpp
/// The OpenImageIO backend behind io's image functions and bake's texture lookups: a
/// module (libmeshcolors_oiio.so) that io loads on first use, so that a program that
/// reads no image never loads OpenImageIO and the ~260 libraries it pulls in.
///
/// The module links no meshcolors library and throws nothing across the boundary: every
/// call reports an Outcome, which the caller turns into an Error.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/io/image.hpp"

namespace meshcolors::io::detail {

/// Success, or the ErrorCode and whole message of the Error the caller throws.
struct Outcome {
    bool ok = true;
    ErrorCode code = ErrorCode::io;
    std::string message;

    static Outcome failure(ErrorCode code, std::string message) {
        return Outcome{false, code, std::move(message)};
    }
};

/// The size of a texture file.
struct TextureFileInfo {
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t channels = 0;
    uint64_t bytes = 0;  ///< the file's pixels in memory, in their own type
};

/// One opened texture (a private OpenImageIO TextureSystem with one handle).
class Texture {
  public:
    virtual ~Texture() = default;
    /// Filtered lookups of n points: st[6 p .. 6 p + 6) = s, t, ds/dx, dt/dx, ds/dy, dt/dy
    /// (OpenImageIO's convention: t runs down the image) into values[p * channels + c].
    /// Safe to call from several threads at once. Returns false when a lookup fails;
    /// error() then says why, on one line.
    virtual bool look_up(size_t n, const float* st, int channels, float* values) = 0;
    virtual std::string error() = 0;
};

/// Everything that calls OpenImageIO. Messages are the ones io and bake throw.
class ImageBackend {
  public:
    virtual ~ImageBackend() = default;
    /// io::read_image.
    virtual Outcome read_image(const std::string& path, Image& image) = 0;
    /// io::write_image after its size checks; `extension` is path's, lower case, for the
    /// messages. `temp_path()` gives the temporary to write (called once, only when the
    /// format can take the image).
    virtual Outcome write_image(const std::string& path, const std::string& extension,
                                const Image& image, PixelFormat format,
                                const std::function<std::string()>& temp_path) = 0;
    /// io::encode_image after its size checks.
    virtual Outcome encode_image(const std::string& extension, const Image& image,
                                 PixelFormat format, const std::string& name,
                                 std::vector<uint8_t>& bytes) = 0;
    /// bake::texture_info.
    virtual Outcome texture_info(const std::string& path, TextureFileInfo& info) = 0;
    /// Opens `path` for bake_texture's lookups with `wrap` on both axes.
    virtual Outcome open_texture(const std::string& path, WrapMode wrap,
                                 std::unique_ptr<Texture>& texture) = 0;
};

/// The module's one exported function: a new backend, owned by the caller.
using ImageBackendFactory = ImageBackend* (*)();
inline constexpr const char* kImageBackendFactory = "meshcolors_oiio_backend";
/// The environment variable that names the module file to load instead of the usual places.
inline constexpr const char* kImageBackendEnv = "MESHCOLORS_OIIO_MODULE";

/// The backend, loaded on the first call (thread-safe). Looks for the module at
/// $MESHCOLORS_OIIO_MODULE, beside the binary or library holding io, in the install's
/// lib/meshcolors and in the build tree. Throws Error(unsupported) naming the paths tried
/// and the loader's message when none loads.
ImageBackend& image_backend();
/// Throws the Error a failed Outcome describes; nothing when it succeeded.
void check(const Outcome& outcome);

}  // namespace meshcolors::io::detail
