// Headless OpenGL 4.5 core contexts through EGL: surfaceless Mesa, then EGL devices.

#include "meshcolors/gl/context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "meshcolors/core/error.hpp"

namespace meshcolors::gl {

const char* to_string(EglPlatform platform) noexcept {
    switch (platform) {
        case EglPlatform::surfaceless_mesa:
            return "surfaceless (Mesa)";
        case EglPlatform::device:
            return "device";
    }
    return "unknown";
}

std::string egl_error_name(int code) {
    switch (code) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE:
            return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP:
            return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW:
            return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST:
            return "EGL_CONTEXT_LOST";
        default:
            break;
    }
    char text[32];
    std::snprintf(text, sizeof text, "EGL error 0x%04x", unsigned(code));
    return text;
}

namespace {

bool has_extension(const char* list, const char* name) {
    if (list == nullptr) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        const bool starts = p == list || p[-1] == ' ';
        const bool ends = p[n] == '\0' || p[n] == ' ';
        if (starts && ends) return true;
    }
    return false;
}

std::string last_egl_error() { return egl_error_name(eglGetError()); }

/// Tries to get a 4.5 core context on `display`; on failure appends why to `log`.
EGLContext open_context(EGLDisplay display, const std::string& what, std::string& log) {
    auto fail = [&](const std::string& step) {
        log += (log.empty() ? "" : "; ") + what + ": " + step;
        return EGL_NO_CONTEXT;
    };
    if (display == EGL_NO_DISPLAY) return fail("no display (" + last_egl_error() + ")");
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
        return fail("eglInitialize failed (" + last_egl_error() + ")");
    }
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
        return fail("no EGL_KHR_surfaceless_context");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
        return fail("eglBindAPI(EGL_OPENGL_API) failed (" + last_egl_error() + ")");
    }
    // A config that can render OpenGL, or none at all where the display allows it.
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (eglChooseConfig(display, config_attributes, &config, 1, &num_configs) != EGL_TRUE ||
        num_configs == 0) {
        if (!has_extension(extensions, "EGL_KHR_no_config_context") &&
            !has_extension(extensions, "EGL_MESA_configless_context")) {
            return fail("no OpenGL-renderable EGL config");
        }
        config = nullptr;  // EGL_NO_CONFIG_KHR
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         4,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         5,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) {
        return fail("no OpenGL 4.5 core context (" + last_egl_error() + ")");
    }
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
        const std::string error = last_egl_error();
        eglDestroyContext(display, context);
        return fail("eglMakeCurrent without a surface failed (" + error + ")");
    }
    return context;
}

std::string gl_string(GLenum name) {
    const GLubyte* text = glGetString(name);
    return text ? reinterpret_cast<const char*>(text) : "";
}

}  // namespace

std::unique_ptr<Context> Context::create(const ContextOptions& options) {
    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    std::string log;
    const bool platform_base = client_extensions != nullptr && get_platform_display != nullptr &&
                               has_extension(client_extensions, "EGL_EXT_platform_base");
    if (!platform_base) log = "EGL has no EGL_EXT_platform_base (" + last_egl_error() + ")";

    std::unique_ptr<Context> result(new Context());
    auto accept = [&](EGLDisplay display, EGLContext context, EglPlatform platform) {
        result->display_ = display;
        result->context_ = context;
        result->platform_ = platform;
        result->renderer_ = gl_string(GL_RENDERER);
        result->version_ = gl_string(GL_VERSION);
        result->vendor_ = gl_string(GL_VENDOR);
    };

    if (platform_base && options.surfaceless_mesa) {
        if (has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
            EGLDisplay display =
                get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            EGLContext context = open_context(display, "surfaceless", log);
            if (context != EGL_NO_CONTEXT) {
                accept(display, context, EglPlatform::surfaceless_mesa);
                return result;
            }
        } else {
            log += "no EGL_MESA_platform_surfaceless";
        }
    }
    if (platform_base && options.device) {
        auto query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (!has_extension(client_extensions, "EGL_EXT_platform_device") ||
            query_devices == nullptr) {
            log += std::string(log.empty() ? "" : "; ") + "no EGL_EXT_platform_device";
        } else {
            EGLDeviceEXT devices[16];
            EGLint count = 0;
            if (query_devices(16, devices, &count) != EGL_TRUE) {
                log += std::string(log.empty() ? "" : "; ") + "eglQueryDevicesEXT failed (" +
                       last_egl_error() + ")";
                count = 0;
            } else if (count == 0) {
                log += std::string(log.empty() ? "" : "; ") + "no EGL devices";
            }
            for (EGLint i = 0; i < count; ++i) {
                EGLDisplay display =
                    get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                EGLContext context = open_context(display, "EGL device " + std::to_string(i), log);
                if (context != EGL_NO_CONTEXT) {
                    accept(display, context, EglPlatform::device);
                    return result;
                }
            }
        }
    }
    if (log.empty()) log = "no EGL platform enabled in gl::ContextOptions";
    throw Error(ErrorCode::backend,
                "cannot create a headless OpenGL 4.5 core context through EGL: " + log +
                    " (on Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)");
}

Context::~Context() {
    if (context_ != nullptr) {
        if (eglGetCurrentContext() == context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        eglDestroyContext(display_, context_);
    }
}

void Context::make_current() {
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
        throw Error(ErrorCode::backend, "eglMakeCurrent failed (" + last_egl_error() + ")");
    }
}

std::string Context::description() const {
    return renderer_ + ", OpenGL " + version_ + ", EGL " + to_string(platform_);
}

}  // namespace meshcolors::gl
