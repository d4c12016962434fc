// The OpenImageIO module (libmeshcolors_oiio.so, io/detail/image_backend.hpp): io's image
// reading and writing and bake's TextureSystem lookups, loaded by io on first use. It links
// OpenImageIO and TBB, no meshcolors library, and reports failures as Outcomes.
//
// Writing goes to a temporary file beside the target that keeps the target's extension
// (OpenImageIO picks the format by extension; core's AtomicFileSet), renamed over the
// target by io only once OpenImageIO has closed it without error.

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <sys/stat.h>
#include <tbb/enumerable_thread_specific.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "meshcolors/io/detail/image_backend.hpp"

namespace meshcolors::io::detail {

namespace {

/// OpenImageIO's message on one line, or `fallback` when it left none.
std::string one_line(std::string message, const char* fallback) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
    for (char& c : message)
        if (c == '\n') c = ' ';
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
    return OIIO::TypeDesc::UNKNOWN;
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

/// A private TextureSystem (its own ImageCache): no state shared with other callers, and
/// a texture rewritten between two bakes is read afresh.
struct TextureSystemDeleter {
    void operator()(OIIO::TextureSystem* ts) const { OIIO::TextureSystem::destroy(ts, true); }
};
using TextureSystemPtr = std::unique_ptr<OIIO::TextureSystem, TextureSystemDeleter>;

/// One OpenImageIO Perthread per worker thread, created on first use and destroyed before
/// the TextureSystem (declare it after the TextureSystemPtr): the cache's tiles held by
/// per-thread micro-caches are then released while the cache is still whole. (Leaving
/// them to get_perthread_info()'s thread-specific storage tripped OpenImageIO 2.4's
/// "m_mem_used >= 0" assertion on teardown now and then.)
class PerthreadPool {
  public:
    explicit PerthreadPool(OIIO::TextureSystem& ts) : ts_(ts), infos_(nullptr) {}
    ~PerthreadPool() {
        for (OIIO::TextureSystem::Perthread* info : infos_)
            if (info) ts_.destroy_thread_info(info);
    }
    PerthreadPool(const PerthreadPool&) = delete;
    PerthreadPool& operator=(const PerthreadPool&) = delete;
    /// The calling thread's Perthread.
    OIIO::TextureSystem::Perthread* local() {
        OIIO::TextureSystem::Perthread*& info = infos_.local();
        if (!info) info = ts_.create_thread_info();
        return info;
    }

  private:
    OIIO::TextureSystem& ts_;
    tbb::enumerable_thread_specific<OIIO::TextureSystem::Perthread*> infos_;
};

class OiioTexture final : public Texture {
  public:
    OiioTexture(TextureSystemPtr ts, OIIO::TextureSystem::TextureHandle* handle, WrapMode wrap)
        : ts_(std::move(ts)), handle_(handle), threads_(*ts_) {
        // OpenImageIO's names: periodic = repeat, clamp = clamp to the border texels (not
        // "black", which reads zero outside), mirror = mirror.
        options_.swrap = options_.twrap = wrap == WrapMode::clamp    ? OIIO::Tex::Wrap::Clamp
                                          : wrap == WrapMode::mirror ? OIIO::Tex::Wrap::Mirror
                                                                     : OIIO::Tex::Wrap::Periodic;
        options_.firstchannel = 0;
        for (int k = 0; k < OIIO::Tex::BatchWidth; ++k) {
            options_.sblur[k] = options_.tblur[k] = options_.rblur[k] = 0.0f;
            options_.swidth[k] = options_.twidth[k] = options_.rwidth[k] = 1.0f;
        }
    }

    /// Batches of Tex::BatchWidth lanes, one texture() call each.
    bool look_up(size_t n, const float* st, int channels, float* values) override {
        constexpr int W = OIIO::Tex::BatchWidth;
        OIIO::TextureSystem::Perthread* thread = threads_.local();
        alignas(OIIO::Tex::BatchAlign) float s[W], t[W], dsdx[W], dtdx[W], dsdy[W], dtdy[W];
        std::vector<float>& result = results_.local();
        result.resize(size_t(channels) * W);
        OIIO::TextureOptBatch options = options_;
        for (size_t b = 0; b < n; b += W) {
            const int lanes = int(std::min<size_t>(W, n - b));
            for (int k = 0; k < lanes; ++k) {
                const float* p = st + 6 * (b + size_t(k));
                s[k] = p[0];
                t[k] = p[1];
                dsdx[k] = p[2];
                dtdx[k] = p[3];
                dsdy[k] = p[4];
                dtdy[k] = p[5];
            }
            const OIIO::Tex::RunMask mask =
                lanes == W ? OIIO::Tex::RunMaskOn : (OIIO::Tex::RunMask(1) << lanes) - 1;
            if (!ts_->texture(handle_, thread, options, mask, s, t, dsdx, dtdx, dsdy, dtdy,
                              channels, result.data()))
                return false;
            for (int k = 0; k < lanes; ++k)  // SOA lanes back to point-major values
                for (int c = 0; c < channels; ++c)
                    values[(b + size_t(k)) * size_t(channels) + size_t(c)] = result[c * W + k];
        }
        return true;
    }

    std::string error() override { return one_line(ts_->geterror(), "texture lookup failed"); }

  private:
    TextureSystemPtr ts_;
    OIIO::TextureSystem::TextureHandle* handle_;
    OIIO::TextureOptBatch options_;  // the per-lane fields: no blur, unit widths
    PerthreadPool threads_;          // after ts_: destroyed first
    tbb::enumerable_thread_specific<std::vector<float>> results_;
};

class OiioBackend final : public ImageBackend {
  public:
    Outcome read_image(const std::string& path, Image& image) override {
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
            return Outcome::failure(
                readable ? ErrorCode::unsupported : ErrorCode::io,
                "cannot read image " + path + ": " + one_line(OIIO::geterror(), "unknown error"));
        }
        const OIIO::ImageSpec& spec = input->spec();
        if (spec.deep) {
            input->close();
            return Outcome::failure(ErrorCode::unsupported,
                                    "cannot read image " + path + ": deep images");
        }
        if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1) {
            input->close();
            return Outcome::failure(
                ErrorCode::unsupported,
                "cannot read image " + path + ": " + std::to_string(spec.width) + "x" +
                    std::to_string(spec.height) + "x" + std::to_string(spec.depth) + " pixels, " +
                    std::to_string(spec.nchannels) + " channels");
        }
        image.width = static_cast<uint32_t>(spec.width);
        image.height = static_cast<uint32_t>(spec.height);
        image.channels = static_cast<uint32_t>(spec.nchannels);
        const uint64_t samples = uint64_t(image.width) * image.height * image.channels;
        if (samples > std::numeric_limits<size_t>::max() / sizeof(float)) {
            input->close();
            return Outcome::failure(ErrorCode::unsupported,
                                    "cannot read image " + path + ": too large");
        }
        image.pixels.resize(size_t(samples));
        if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT,
                               image.pixels.data())) {
            const std::string message = one_line(input->geterror(), "read failed");
            input->close();
            return Outcome::failure(ErrorCode::io, "cannot read image " + path + ": " + message);
        }
        input->close();
        return {};
    }

    Outcome write_image(const std::string& path, const std::string& extension, const Image& image,
                        PixelFormat format,
                        const std::function<std::string()>& temp_path) override {
        // create() only chooses the plugin by extension; it opens nothing.
        OIIO::ImageOutput::unique_ptr output;
        if (!extension.empty()) output = OIIO::ImageOutput::create(path);
        if (!output) {
            const std::string message = one_line(OIIO::geterror(), "no image format has it");
            return Outcome::failure(
                ErrorCode::unsupported,
                "cannot write image " + path + ": extension '" + extension + "': " + message);
        }
        const OIIO::TypeDesc type = type_of(format);
        OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type);
        // Store the samples as given: formats with unassociated alpha (PNG) must not divide
        // colour by alpha on the way out.
        spec.attribute("oiio:UnassociatedAlpha", 1);

        if (image.channels > 4 && !output->supports("nchannels"))
            return Outcome::failure(
                ErrorCode::unsupported,
                "cannot write image " + path + ": " + std::string(output->format_name()) +
                    " files hold at most 4 channels, not " + std::to_string(image.channels));
        const std::string temp = temp_path();
        if (!output->open(temp, spec))
            return Outcome::failure(ErrorCode::io, "cannot write image " + path + ": " +
                                                       one_line(output->geterror(), "open failed"));
        if (output->spec().format != type) {
            // The plugin substituted a type it can store (float into PNG becomes 16-bit).
            const std::string stored = output->spec().format.c_str();
            // Finish the file before throwing it away: closing an empty one makes some format
            // libraries (libpng) complain on stderr.
            output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
            output->close();
            (void)output->geterror();
            return Outcome::failure(ErrorCode::unsupported,
                                    "cannot write image " + path + ": " +
                                        std::string(output->format_name()) + " files cannot hold " +
                                        name_of(format) + " pixels (it would store " + stored +
                                        ")");
        }
        if (!output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data())) {
            const std::string message = one_line(output->geterror(), "write failed");
            output->close();
            return Outcome::failure(ErrorCode::io, "cannot write image " + path + ": " + message);
        }
        if (!output->close())
            return Outcome::failure(
                ErrorCode::io,
                "cannot write image " + path + ": " + one_line(output->geterror(), "close failed"));
        return {};
    }

    Outcome encode_image(const std::string& extension, const Image& image, PixelFormat format,
                         const std::string& name, std::vector<uint8_t>& bytes) override {
        OIIO::ImageOutput::unique_ptr output = OIIO::ImageOutput::create("image" + extension);
        if (!output || !output->supports("ioproxy")) {
            const std::string message = one_line(OIIO::geterror(), "no in-memory writer has it");
            return Outcome::failure(
                ErrorCode::unsupported,
                "cannot encode image " + name + ": extension '" + extension + "': " + message);
        }
        const OIIO::TypeDesc type = type_of(format);
        OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type);
        spec.attribute("oiio:UnassociatedAlpha", 1);  // as write_image: samples as given
        if (image.channels > 4 && !output->supports("nchannels"))
            return Outcome::failure(
                ErrorCode::unsupported,
                "cannot encode image " + name + ": " + std::string(output->format_name()) +
                    " files hold at most 4 channels, not " + std::to_string(image.channels));
        OIIO::Filesystem::IOVecOutput proxy(bytes);
        output->set_ioproxy(&proxy);
        if (!output->open("image" + extension, spec))
            return Outcome::failure(ErrorCode::io, "cannot encode image " + name + ": " +
                                                       one_line(output->geterror(), "open failed"));
        const bool stored = output->spec().format == type;
        const bool written = output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
        const bool closed = output->close();
        const std::string message = one_line(output->geterror(), "write failed");
        if (!stored)
            return Outcome::failure(ErrorCode::unsupported, "cannot encode image " + name + ": " +
                                                                std::string(output->format_name()) +
                                                                " files cannot hold " +
                                                                name_of(format) + " pixels");
        if (!written || !closed)
            return Outcome::failure(ErrorCode::io, "cannot encode image " + name + ": " + message);
        return {};
    }

    Outcome texture_info(const std::string& path, TextureFileInfo& info) override {
        auto input = OIIO::ImageInput::open(path);
        // A file that opens but is no image is bad input (exit 2), a file that cannot be
        // opened an I/O failure (exit 4).
        if (!input)
            return Outcome::failure(
                std::ifstream(path) ? ErrorCode::unsupported : ErrorCode::io,
                "cannot read texture " + path + ": " + one_line(OIIO::geterror(), "unknown error"));
        const OIIO::ImageSpec& spec = input->spec();
        info.width = uint32_t(std::max(spec.width, 0));
        info.height = uint32_t(std::max(spec.height, 0));
        info.channels = uint32_t(std::max(spec.nchannels, 0));
        info.bytes = uint64_t(spec.image_bytes(true));
        input->close();
        return {};
    }

    Outcome open_texture(const std::string& path, WrapMode wrap,
                         std::unique_ptr<Texture>& texture) override {
        TextureSystemPtr ts(OIIO::TextureSystem::create(false));
        // Plain PNGs have no mip-maps: let the cache build them; keep untiled files as one
        // tile (formats such as PNG cannot read tiles at random).
        ts->attribute("automip", 1);
        ts->attribute("autotile", 0);
        ts->attribute("max_memory_MB", 2048.0f);
        const OIIO::ustring name(path);
        OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(name);
        if (!handle || !ts->good(handle))
            return Outcome::failure(ErrorCode::io, "cannot read texture " + path + ": " +
                                                       one_line(ts->geterror(), "unknown error"));
        texture = std::make_unique<OiioTexture>(std::move(ts), handle, wrap);
        return {};
    }
};

}  // namespace

}  // namespace meshcolors::io::detail

extern "C" __attribute__((visibility("default"))) meshcolors::io::detail::ImageBackend*
meshcolors_oiio_backend() {
    return new meshcolors::io::detail::OiioBackend();
}
