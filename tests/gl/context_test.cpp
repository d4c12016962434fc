// EGL contexts without a display server, and the embedded shaders.

#include "meshcolors/gl/context.hpp"

#include <gtest/gtest.h>

#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/gl/shader.hpp"

namespace meshcolors::gl {
namespace {

TEST(GlContext, SurfacelessGivesOpenGl45Core) {
    // No skip: a machine without EGL/Mesa must fail here, with EGL's own error names.
    std::unique_ptr<Context> context;
    ASSERT_NO_THROW(context = Context::create()) << "install libegl-mesa0 libgl1-mesa-dri";
    EXPECT_FALSE(context->renderer().empty());
    EXPECT_EQ(context->version().rfind("4.5", 0), 0u) << context->version();
    EXPECT_NE(context->description().find(context->renderer()), std::string::npos);
}

TEST(GlContext, DevicePlatformAloneWorksToo) {
    // The EGL_EXT_platform_device path (NVIDIA's headless path; Mesa offers a software
    // device), forced by turning the surfaceless platform off.
    ContextOptions options;
    options.surfaceless_mesa = false;
    std::unique_ptr<Context> context;
    ASSERT_NO_THROW(context = Context::create(options));
    EXPECT_EQ(context->platform(), EglPlatform::device);
    EXPECT_EQ(context->version().rfind("4.5", 0), 0u) << context->version();
}

TEST(GlContext, NoPlatformIsAClearBackendError) {
    ContextOptions options;
    options.surfaceless_mesa = false;
    options.device = false;
    try {
        Context::create(options);
        FAIL() << "expected Error(backend)";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::backend);
        EXPECT_NE(std::string(e.what()).find("EGL"), std::string::npos) << e.what();
    }
}

TEST(GlContext, EglErrorNames) {
    EXPECT_EQ(egl_error_name(0x3001), "EGL_NOT_INITIALIZED");
    EXPECT_EQ(egl_error_name(0x3003), "EGL_BAD_ALLOC");
    EXPECT_EQ(egl_error_name(0x1234), "EGL error 0x1234");
}

TEST(Shaders, EmbeddedFromShadersDirectory) {
    const auto names = shader_names();
    for (const char* name : {"render_mesh.vert", "mesh_color_texture.frag", "texture_2d.frag"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
        EXPECT_EQ(std::string(shader_source(name)).rfind("#version 450 core", 0), 0u) << name;
    }
    EXPECT_THROW(shader_source("missing.frag"), Error);
}

TEST(Shaders, NoSamplerArrays) {
    // docs/design.md section 9: sampler arrays indexed by a variable return wrong texels on
    // llvmpipe; the mesh color shader keeps every level in its region of one texture layer
    // (one 2D array texture, a layer per atlas page, which llvmpipe samples correctly).
    const std::string text = shader_source("mesh_color_texture.frag");
    EXPECT_NE(text.find("uniform sampler2DArray u_atlas;"), std::string::npos);
    EXPECT_EQ(text.find("sampler2D level["), std::string::npos);
    EXPECT_EQ(text.find("sampler2D u_atlas["), std::string::npos);
    EXPECT_EQ(text.find("sampler2DArray u_atlas["), std::string::npos);
}

}  // namespace
}  // namespace meshcolors::gl
