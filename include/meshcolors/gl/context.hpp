#pragma once
/// \file context.hpp
/// A headless OpenGL 4.5 core context through EGL, with no display server and no window:
/// EGL_PLATFORM_SURFACELESS_MESA first (Mesa: llvmpipe or a DRI GPU), then
/// EGL_EXT_platform_device (every EGL device in turn; NVIDIA's driver offers this one),
/// EGL_OPENGL_API, no surface (EGL_KHR_surfaceless_context): rendering goes to
/// framebuffer objects. GL entry points come from GLVND's libOpenGL, which exports every
/// core 4.5 function (GL_GLEXT_PROTOTYPES with GL/glcorearb.h), so no loader is needed.
///
/// Thread safety: a context is current on the thread that created it (or last called
/// make_current); use one Context per thread.

#include <memory>
#include <string>

namespace meshcolors::gl {

/// Which EGL platform a context came from.
enum class EglPlatform { surfaceless_mesa, device };
const char* to_string(EglPlatform platform) noexcept;

/// Which platforms Context::create tries, in this order.
struct ContextOptions {
    bool surfaceless_mesa = true;  ///< EGL_PLATFORM_SURFACELESS_MESA
    bool device = true;            ///< EGL_EXT_platform_device, every device in turn
};

class Context {
  public:
    /// Creates the context and makes it current. Throws Error(unsupported) with what was
    /// tried and the EGL error names (e.g. "EGL_NOT_INITIALIZED") when no platform gives an
    /// OpenGL 4.5 core context. EGL displays are never terminated (another context of the
    /// process may share them); the EGL context is destroyed with its Context.
    static std::unique_ptr<Context> create(const ContextOptions& options = {});

    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    /// Makes the context current on the calling thread. Throws Error(unsupported).
    void make_current();

    EglPlatform platform() const { return platform_; }
    /// GL_RENDERER, GL_VERSION and GL_VENDOR strings ("llvmpipe (LLVM 15.0.6, 256 bits)").
    const std::string& renderer() const { return renderer_; }
    const std::string& version() const { return version_; }
    const std::string& vendor() const { return vendor_; }
    /// One line: "<renderer>, OpenGL <version>, EGL <platform>".
    std::string description() const;

  private:
    Context() = default;
    void* display_ = nullptr;  // EGLDisplay
    void* context_ = nullptr;  // EGLContext
    EglPlatform platform_ = EglPlatform::surfaceless_mesa;
    std::string renderer_, version_, vendor_;
};

/// The name of an EGL error code ("EGL_BAD_ALLOC"), or "EGL error 0x...." for others.
std::string egl_error_name(int code);

}  // namespace meshcolors::gl
