// GPU renders: the render mesh drawn with a mesh color texture (every level in its own region
// of one layer of a 2D array texture, a layer per atlas page) or a 2D texture into an offscreen
// framebuffer (RGBA32F color, so that float colors are never clipped; 24-bit depth; RGBA32F IDs),
// read back as floats.

#include "meshcolors/gl/renderer.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "meshcolors/core/error.hpp"
#include "shader_program.hpp"

namespace meshcolors::gl {

namespace {

/// Largest number of atlas levels (the shader's u_level_size array).
constexpr uint32_t kMaxAtlasLevels = 16;
/// Most samples of anisotropic filtering (the shader's loop bound).
constexpr uint32_t kMaxAnisotropy = 16;
/// Most array textures the atlas pages may be spread over (the shader's u_atlas,
/// u_atlas1, ..., u_atlas7).
constexpr uint32_t kMaxAtlasTextures = 8;
/// Rows of a page uploaded per glTextureSubImage3D (upload_atlas).
constexpr uint32_t kUploadRows = 256;

GLint get_integer(GLenum name) {
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

void check_gl(const char* what) {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", unsigned(error));
        throw Error(ErrorCode::backend, std::string("OpenGL error ") + code + " in " + what);
    }
}

/// width x height x channels floats to RGBA (gray for 1 channel, alpha 1 when missing),
/// optionally flipping rows.
std::vector<float> to_rgba(uint32_t width, uint32_t height, uint32_t channels, const float* pixels,
                           bool flip_rows) {
    std::vector<float> rgba(size_t(width) * height * 4);
    for (uint32_t y = 0; y < height; ++y) {
        const uint32_t source_row = flip_rows ? height - 1 - y : y;
        for (uint32_t x = 0; x < width; ++x) {
            const float* in = pixels + (size_t(source_row) * width + x) * channels;
            float* out = rgba.data() + (size_t(y) * width + x) * 4;
            if (channels == 1) {
                out[0] = out[1] = out[2] = in[0];
                out[3] = 1.0f;
            } else {
                for (uint32_t c = 0; c < 4; ++c) {
                    out[c] = c < channels ? in[c] : (c == 3 ? 1.0f : 0.0f);
                }
            }
        }
    }
    return rgba;
}

GLenum internal_format(TexelFormat format) {
    return format == TexelFormat::rgba32f ? GL_RGBA32F : GL_RGBA8;
}

/// The pixel format of `channels` interleaved floats, uploaded as they are (the driver
/// converts them to the texel format): 1 channel as red (swizzled to gray by the caller),
/// 2 as red-green, 3 as RGB, 4 as RGBA; missing components read as 0 and alpha as 1.
GLenum pixel_format(uint32_t channels) {
    return channels == 1 ? GL_RED : channels == 2 ? GL_RG : channels == 3 ? GL_RGB : GL_RGBA;
}

/// Where every atlas level sits in the one 2D texture that holds them all.
struct LevelPlacement {
    uint32_t width = 0, height = 0;  ///< the texture
    std::vector<glm::uvec2> origin;  ///< lower-left texel of each level
};

/// Level 0 at the origin; levels 1.. on shelves beside it, `below` it (shelves as wide as
/// level 0, or level 1 if that is wider) or to its right (the same, transposed).
LevelPlacement place_levels(const std::vector<atlas::AtlasLevel>& levels, bool below) {
    // Along: the shelf direction; across: the stacking direction (x, y when below).
    auto along = [below](const atlas::AtlasLevel& l) { return below ? l.width : l.height; };
    auto across = [below](const atlas::AtlasLevel& l) { return below ? l.height : l.width; };
    uint32_t limit = along(levels[0]);
    if (levels.size() > 1) limit = std::max(limit, along(levels[1]));
    LevelPlacement placement;
    placement.origin.assign(levels.size(), glm::uvec2(0));
    uint32_t shelf_start = across(levels[0]), shelf_depth = 0, position = 0, extent = limit;
    for (size_t l = 1; l < levels.size(); ++l) {
        if (position > 0 && position + along(levels[l]) > limit) {
            shelf_start += shelf_depth;
            shelf_depth = 0;
            position = 0;
        }
        placement.origin[l] =
            below ? glm::uvec2(position, shelf_start) : glm::uvec2(shelf_start, position);
        position += along(levels[l]);
        extent = std::max(extent, position);
        shelf_depth = std::max(shelf_depth, across(levels[l]));
    }
    const uint32_t depth = shelf_start + shelf_depth;
    placement.width = below ? extent : depth;
    placement.height = below ? depth : extent;
    return placement;
}

/// The smaller of the two placements that fits in max_size x max_size texels. Level 1 is
/// about a quarter of level 0, so the texture is about 1.5 x level 0 (the least a rectangle
/// holding level 0 and level 1 beside it can be), of which the levels fill about 4/3.
/// Throws Error(unsupported) when neither fits.
LevelPlacement place_levels(const std::vector<atlas::AtlasLevel>& levels, uint32_t max_size) {
    const LevelPlacement candidates[2] = {place_levels(levels, true), place_levels(levels, false)};
    const LevelPlacement* best = nullptr;
    for (const LevelPlacement& c : candidates) {
        if (c.width > max_size || c.height > max_size) continue;
        if (!best || uint64_t(c.width) * c.height < uint64_t(best->width) * best->height) best = &c;
    }
    if (!best) {
        throw Error(ErrorCode::unsupported,
                    "set_atlas: its " + std::to_string(levels.size()) + " levels need a " +
                        std::to_string(candidates[0].width) + "x" +
                        std::to_string(candidates[0].height) + " or a " +
                        std::to_string(candidates[1].width) + "x" +
                        std::to_string(candidates[1].height) + " texture, beyond the GPU's " +
                        std::to_string(max_size) + " texels");
    }
    return *best;
}

}  // namespace

struct Renderer::Impl {
    std::unique_ptr<Context> context;
    std::unique_ptr<detail::ShaderProgram> mesh_color_program;
    std::unique_ptr<detail::ShaderProgram> anisotropic_program;  // MESHCOLORS_ANISOTROPIC
    std::unique_ptr<detail::ShaderProgram> texture_program;
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
    bool has_mesh = false;
    glm::vec3 box_min{0.0f}, box_max{0.0f};

    std::vector<GLuint> atlas;  // array textures of layers_per_texture pages each
    uint32_t layers_per_texture = 0;
    uint32_t max_layers_per_texture = 0;  // set_max_atlas_layers_per_texture (0: no cap)
    // The programs for several atlas textures (compiled by set_atlas when needed).
    uint32_t multi_textures = 0;
    std::unique_ptr<detail::ShaderProgram> multi_program, multi_anisotropic_program;
    GLuint block_pages = 0;  // SSBO: face_block, then every block's page
    uint32_t atlas_faces = 0, atlas_pages = 0;
    uint32_t atlas_levels = 0;
    float atlas_size[2] = {0.0f, 0.0f};
    float level_origin[2 * kMaxAtlasLevels] = {};
    float level_size[2 * kMaxAtlasLevels] = {};

    GLuint texture = 0;
    float max_anisotropy = 1.0f;  // GL_MAX_TEXTURE_MAX_ANISOTROPY (1: not supported)
    uint32_t fill_rows = 0;       // set_atlas_fill_rows (0: kAtlasFillRows)

    GLuint fbo = 0, color_rb = 0, depth_rb = 0, id_rb = 0;
    uint32_t fbo_width = 0, fbo_height = 0;

    ~Impl() {
        if (!context) return;
        context->make_current();
        glDeleteTextures(GLsizei(atlas.size()), atlas.data());
        glDeleteTextures(1, &texture);
        const GLuint buffers[] = {vbo, ibo, block_pages};
        glDeleteBuffers(3, buffers);
        glDeleteVertexArrays(1, &vao);
        const GLuint renderbuffers[] = {color_rb, depth_rb, id_rb};
        glDeleteRenderbuffers(3, renderbuffers);
        glDeleteFramebuffers(1, &fbo);
        mesh_color_program.reset();
        anisotropic_program.reset();
        multi_program.reset();
        multi_anisotropic_program.reset();
        texture_program.reset();
    }

    void ensure_framebuffer(uint32_t width, uint32_t height) {
        if (fbo != 0 && width == fbo_width && height == fbo_height) return;
        const GLint max_size = get_integer(GL_MAX_RENDERBUFFER_SIZE);
        if (width == 0 || height == 0 || width > uint32_t(max_size) ||
            height > uint32_t(max_size)) {
            throw Error(ErrorCode::invalid_argument,
                        "render size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is empty or larger than the GPU's " + std::to_string(max_size));
        }
        if (fbo == 0) {
            glCreateFramebuffers(1, &fbo);
            glCreateRenderbuffers(1, &color_rb);
            glCreateRenderbuffers(1, &depth_rb);
            glCreateRenderbuffers(1, &id_rb);
        }
        glNamedRenderbufferStorage(color_rb, GL_RGBA32F, GLsizei(width), GLsizei(height));
        glNamedRenderbufferStorage(depth_rb, GL_DEPTH_COMPONENT24, GLsizei(width), GLsizei(height));
        glNamedRenderbufferStorage(id_rb, GL_RGBA32F, GLsizei(width), GLsizei(height));
        glNamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
        glNamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, id_rb);
        glNamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            throw Error(ErrorCode::backend,
                        "offscreen framebuffer incomplete (status " + std::to_string(status) + ")");
        }
        check_gl("framebuffer setup");
        fbo_width = width;
        fbo_height = height;
    }

    void draw(const RenderOptions& options) {
        context->make_current();
        if (!has_mesh) throw Error(ErrorCode::invalid_argument, "render: no mesh (set_mesh)");
        const bool mesh_colors = options.texture == TextureKind::mesh_colors;
        if (mesh_colors && atlas.empty()) {
            throw Error(ErrorCode::invalid_argument, "render: no mesh color atlas (set_atlas)");
        }
        if (!mesh_colors && texture == 0) {
            throw Error(ErrorCode::invalid_argument, "render: no 2D texture (set_texture)");
        }
        if (options.anisotropy < 1 || options.anisotropy > kMaxAnisotropy) {
            throw Error(ErrorCode::invalid_argument,
                        "render: anisotropy " + std::to_string(options.anisotropy) +
                            " is not in 1.." + std::to_string(kMaxAnisotropy));
        }
        const Camera camera =
            make_camera(box_min, box_max, options.view, options.width, options.height);
        ensure_framebuffer(options.width, options.height);

        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        const GLenum draw_buffers[] = {
            GL_COLOR_ATTACHMENT0, options.id_pass ? GLenum(GL_COLOR_ATTACHMENT1) : GLenum(GL_NONE)};
        glNamedFramebufferDrawBuffers(fbo, 2, draw_buffers);
        glViewport(0, 0, GLsizei(options.width), GLsizei(options.height));
        glDisable(GL_BLEND);
        glDisable(GL_MULTISAMPLE);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        if (options.cull_back_faces) {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        } else {
            glDisable(GL_CULL_FACE);
        }
        glClearBufferfv(GL_COLOR, 0, glm::value_ptr(options.background));
        if (options.id_pass) {
            const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            glClearBufferfv(GL_COLOR, 1, zero);
        }
        const float depth_one = 1.0f;
        glClearBufferfv(GL_DEPTH, 0, &depth_one);

        const bool anisotropic = reads_mip_levels(options.filter) && options.anisotropy > 1;
        const bool multi = atlas.size() > 1;
        const detail::ShaderProgram& program =
            !mesh_colors  ? *texture_program
            : anisotropic ? *(multi ? multi_anisotropic_program : anisotropic_program)
                          : *(multi ? multi_program : mesh_color_program);
        glUseProgram(program.id());
        glUniformMatrix4fv(program.uniform("u_view"), 1, GL_FALSE,
                           glm::value_ptr(camera.view_matrix));
        glUniformMatrix4fv(program.uniform("u_projection"), 1, GL_FALSE,
                           glm::value_ptr(camera.projection_matrix));
        const glm::vec3 eye(camera.eye);
        glUniform3fv(program.uniform("u_eye"), 1, glm::value_ptr(eye));
        glUniform1i(program.uniform("u_filter"), int(options.filter));
        glUniform1i(program.uniform("u_level"), int(std::min(options.level, 64u)));
        glUniform1i(program.uniform("u_shading"), int(options.shading));
        glUniform1f(program.uniform("u_ambient"), options.ambient);
        glUniform1f(program.uniform("u_diffuse"), options.diffuse);
        if (mesh_colors) {
            for (uint32_t t = 0; t < atlas.size(); ++t) {
                glBindTextureUnit(t, atlas[t]);
                const std::string name = t == 0 ? "u_atlas" : "u_atlas" + std::to_string(t);
                glUniform1i(program.uniform(name.c_str()), GLint(t));
            }
            // The shader's unused samplers on unit 0 (each sampler needs a valid unit).
            for (uint32_t t = uint32_t(atlas.size()); t < multi_textures; ++t)
                glUniform1i(program.uniform(("u_atlas" + std::to_string(t)).c_str()), 0);
            glUniform1ui(program.uniform("u_layers_per_texture"), layers_per_texture);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, block_pages);
            glUniform1ui(program.uniform("u_num_faces"), atlas_faces);
            glUniform2fv(program.uniform("u_atlas_size"), 1, atlas_size);
            glUniform2fv(program.uniform("u_level_origin"), GLsizei(kMaxAtlasLevels), level_origin);
            glUniform2fv(program.uniform("u_level_size"), GLsizei(kMaxAtlasLevels), level_size);
            glUniform1i(program.uniform("u_num_levels"), int(atlas_levels));
            glUniform1i(program.uniform("u_anisotropy"), int(options.anisotropy));
        } else {
            glBindTextureUnit(0, texture);
            GLint min_filter = GL_LINEAR_MIPMAP_LINEAR, mag_filter = GL_LINEAR;
            if (options.filter == TextureFilter::nearest) {
                min_filter = GL_NEAREST_MIPMAP_NEAREST;
                mag_filter = GL_NEAREST;
            } else if (options.filter == TextureFilter::bilinear) {
                min_filter = GL_LINEAR_MIPMAP_NEAREST;
            }
            glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, min_filter);
            glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, mag_filter);
            if (max_anisotropy > 1.0f) {
                const float anisotropy = reads_mip_levels(options.filter)
                                             ? std::min(float(options.anisotropy), max_anisotropy)
                                             : 1.0f;
                glTextureParameterf(texture, GL_TEXTURE_MAX_ANISOTROPY, anisotropy);
            }
            glUniform1i(program.uniform("u_texture"), 0);
        }
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
        glBindVertexArray(0);
        check_gl("draw");
    }

    RenderImage read(GLenum attachment, uint32_t width, uint32_t height) {
        RenderImage image;
        image.width = width;
        image.height = height;
        image.channels = 4;
        std::vector<float> bottom_up(size_t(width) * height * 4);
        glNamedFramebufferReadBuffer(fbo, attachment);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, GLsizei(width), GLsizei(height), GL_RGBA, GL_FLOAT, bottom_up.data());
        check_gl("glReadPixels");
        image.pixels.resize(bottom_up.size());
        const size_t row = size_t(width) * 4;
        for (uint32_t y = 0; y < height; ++y) {
            std::memcpy(image.pixels.data() + size_t(y) * row,
                        bottom_up.data() + size_t(height - 1 - y) * row, row * sizeof(float));
        }
        return image;
    }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
    impl_->context = Context::create();
    impl_->mesh_color_program =
        std::make_unique<detail::ShaderProgram>("render_mesh.vert", "mesh_color_texture.frag");
    impl_->anisotropic_program = std::make_unique<detail::ShaderProgram>(
        "render_mesh.vert", "mesh_color_texture.frag", "#define MESHCOLORS_ANISOTROPIC 1\n");
    impl_->texture_program =
        std::make_unique<detail::ShaderProgram>("render_mesh.vert", "texture_2d.frag");
    // Anisotropic filtering of 2D textures: core in OpenGL 4.6, an extension before.
    GLint extensions = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
    for (GLint i = 0; i < extensions; ++i) {
        const char* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
        if (name != nullptr && (std::strcmp(name, "GL_EXT_texture_filter_anisotropic") == 0 ||
                                std::strcmp(name, "GL_ARB_texture_filter_anisotropic") == 0)) {
            glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &impl_->max_anisotropy);
            break;
        }
    }
    check_gl("renderer setup");
}

Renderer::~Renderer() = default;

const Context& Renderer::context() const { return *impl_->context; }

float Renderer::max_texture_anisotropy() const { return impl_->max_anisotropy; }

glm::uvec2 Renderer::atlas_texture_size() const {
    return glm::uvec2(uint32_t(impl_->atlas_size[0]), uint32_t(impl_->atlas_size[1]));
}

uint32_t Renderer::atlas_texture_layers() const { return impl_->atlas_pages; }

uint32_t Renderer::max_texture_size() const {
    impl_->context->make_current();
    return uint32_t(get_integer(GL_MAX_TEXTURE_SIZE));
}

uint32_t Renderer::max_texture_layers() const {
    impl_->context->make_current();
    return uint32_t(get_integer(GL_MAX_ARRAY_TEXTURE_LAYERS));
}

uint32_t Renderer::max_atlas_page_size() const {
    // place_levels puts levels 1.. beside level 0: about 1.5 x its side (level 1 is half
    // of level 0 plus a texel per shelf and strip piece; a quarter leaves room for those).
    return max_texture_size() / 8 * 5;
}

void Renderer::set_mesh(const RenderMesh& mesh) {
    Impl& m = *impl_;
    m.context->make_current();
    if (mesh.indices.size() > size_t(0x7fffffff)) {
        throw Error(ErrorCode::invalid_argument, "render mesh too large for one draw call");
    }
    if (m.vao == 0) {
        glCreateVertexArrays(1, &m.vao);
        glCreateBuffers(1, &m.vbo);
        glCreateBuffers(1, &m.ibo);
        glVertexArrayVertexBuffer(m.vao, 0, m.vbo, 0, sizeof(RenderVertex));
        glVertexArrayElementBuffer(m.vao, m.ibo);
        struct Attribute {
            GLuint location;
            GLint size;
            size_t offset;
            bool integer;
        };
        const Attribute attributes[] = {
            {0, 3, offsetof(RenderVertex, position), false},
            {1, 3, offsetof(RenderVertex, normal), false},
            {2, 2, offsetof(RenderVertex, ts), false},
            {3, 2, offsetof(RenderVertex, td), false},
            {4, 2, offsetof(RenderVertex, uv), false},
            {5, 2, offsetof(RenderVertex, face_uv), false},
            {6, 2, offsetof(RenderVertex, face), true},  // face, sub: adjacent uint32s
            {7, 1, offsetof(RenderVertex, max_level), false},
            {8, 2, offsetof(RenderVertex, block_origin), false},
            {9, 1, offsetof(RenderVertex, block_resolution), false},
            {10, 1, offsetof(RenderVertex, open_sides), false},
            {11, 1, offsetof(RenderVertex, lone_triangle), false},
        };
        static_assert(offsetof(RenderVertex, sub) == offsetof(RenderVertex, face) + 4,
                      "face and sub must be adjacent for the uvec2 attribute");
        for (const Attribute& a : attributes) {
            glEnableVertexArrayAttrib(m.vao, a.location);
            if (a.integer) {
                glVertexArrayAttribIFormat(m.vao, a.location, a.size, GL_UNSIGNED_INT,
                                           GLuint(a.offset));
            } else {
                glVertexArrayAttribFormat(m.vao, a.location, a.size, GL_FLOAT, GL_FALSE,
                                          GLuint(a.offset));
            }
            glVertexArrayAttribBinding(m.vao, a.location, 0);
        }
    }
    glNamedBufferData(m.vbo, GLsizeiptr(mesh.vertices.size() * sizeof(RenderVertex)),
                      mesh.vertices.data(), GL_STATIC_DRAW);
    glNamedBufferData(m.ibo, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                      mesh.indices.data(), GL_STATIC_DRAW);
    check_gl("set_mesh");
    m.index_count = GLsizei(mesh.indices.size());
    m.box_min = mesh.box_min;
    m.box_max = mesh.box_max;
    m.has_mesh = true;
}

void Renderer::set_atlas(const atlas::MeshColorAtlas& atlas, TexelFormat format) {
    for (uint32_t l = 0; l < atlas.levels.size(); ++l) {
        if (atlas.levels[l].width == 0 || atlas.levels[l].height == 0 ||
            atlas.levels[l].texels.size() != atlas.page_values(l) * atlas.pages) {
            throw Error(ErrorCode::invalid_argument,
                        "set_atlas: level " + std::to_string(l) + " has a bad size");
        }
    }
    upload_atlas(
        atlas, format,
        [&](uint32_t level, uint32_t page, uint32_t first_row, uint32_t, std::vector<float>&) {
            return atlas.page_texels(level, page) +
                   size_t(first_row) * atlas.levels[level].width * atlas.channels;
        });
}

void Renderer::set_atlas(const atlas::MeshColorAtlas& placement, TexelFormat format,
                         const AtlasPageFunction& fill) {
    upload_atlas(
        placement, format,
        [&](uint32_t level, uint32_t page, uint32_t first_row, uint32_t rows,
            std::vector<float>& buffer) {
            fill(level, page, first_row, rows, buffer);
            const size_t values = size_t(placement.levels[level].width) * rows * placement.channels;
            if (buffer.size() != values) {
                throw Error(ErrorCode::invalid_argument,
                            "set_atlas: rows " + std::to_string(first_row) + " to " +
                                std::to_string(first_row + rows) + " of page " +
                                std::to_string(page) + " of level " + std::to_string(level) +
                                " have " + std::to_string(buffer.size()) + " values, not " +
                                std::to_string(values));
            }
            return static_cast<const float*>(buffer.data());
        });
}

void Renderer::set_max_atlas_layers_per_texture(uint32_t layers) {
    impl_->max_layers_per_texture = layers;
}

void Renderer::set_atlas_fill_rows(uint32_t rows) { impl_->fill_rows = rows; }

uint64_t Renderer::atlas_texture_bytes(const atlas::MeshColorAtlas& atlas,
                                       TexelFormat format) const {
    if (atlas.levels.empty()) return 0;
    const LevelPlacement placement = place_levels(atlas.levels, max_texture_size());
    return uint64_t(placement.width) * placement.height * atlas.pages *
           (format == TexelFormat::rgba32f ? 16 : 4);
}

uint32_t Renderer::atlas_textures() const { return uint32_t(impl_->atlas.size()); }

void Renderer::upload_atlas(const atlas::MeshColorAtlas& atlas, TexelFormat format,
                            const PageSource& page_source) {
    Impl& m = *impl_;
    m.context->make_current();
    const uint32_t levels = static_cast<uint32_t>(atlas.levels.size());
    if (levels == 0 || atlas.channels == 0 || atlas.channels > 4) {
        throw Error(ErrorCode::invalid_argument, "set_atlas: the atlas has no levels");
    }
    if (levels > kMaxAtlasLevels) {
        throw Error(ErrorCode::invalid_argument, "set_atlas: " + std::to_string(levels) +
                                                     " levels, at most " +
                                                     std::to_string(kMaxAtlasLevels));
    }
    const uint32_t pages = atlas.pages;
    for (uint32_t l = 0; l < levels; ++l) {
        if (atlas.levels[l].width == 0 || atlas.levels[l].height == 0) {
            throw Error(ErrorCode::invalid_argument,
                        "set_atlas: level " + std::to_string(l) + " has a bad size");
        }
    }
    const uint32_t max_layers = uint32_t(get_integer(GL_MAX_ARRAY_TEXTURE_LAYERS));
    if (pages == 0 || pages > max_layers * kMaxAtlasTextures) {
        throw Error(ErrorCode::unsupported,
                    "set_atlas: " + std::to_string(pages) + " pages, beyond " +
                        std::to_string(kMaxAtlasTextures) + " textures of the GPU's " +
                        std::to_string(max_layers) +
                        " texture array layers (GL_MAX_ARRAY_TEXTURE_LAYERS)");
    }
    if (atlas.face_block.empty() ||
        atlas.blocks.size() > size_t(0x7fffffff) - atlas.face_block.size()) {
        throw Error(ErrorCode::invalid_argument, "set_atlas: the atlas has no blocks");
    }
    const LevelPlacement placement =
        place_levels(atlas.levels, uint32_t(get_integer(GL_MAX_TEXTURE_SIZE)));
    glDeleteTextures(GLsizei(m.atlas.size()), m.atlas.data());
    m.atlas.clear();
    m.atlas_pages = 0;
    check_gl("set_atlas (before)");

    // The array textures: all pages in one where the driver allocates it; otherwise half as
    // many layers per texture until one does (llvmpipe refuses a texture beyond 2 GiB with
    // GL_OUT_OF_MEMORY; no query names that limit).
    uint32_t per_texture = std::min(pages, max_layers);
    if (m.max_layers_per_texture != 0)
        per_texture = std::min(per_texture, m.max_layers_per_texture);
    auto create = [&](uint32_t layers) {
        GLuint texture = 0;
        glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture);
        glTextureStorage3D(texture, 1, internal_format(format), GLsizei(placement.width),
                           GLsizei(placement.height), GLsizei(layers));
        const GLenum error = glGetError();
        if (error == GL_NO_ERROR) return texture;
        glDeleteTextures(1, &texture);
        if (error != GL_OUT_OF_MEMORY) check_gl("set_atlas (texture storage)");
        return GLuint(0);
    };
    const std::string what = std::to_string(pages) + " pages of " +
                             std::to_string(placement.width) + "x" +
                             std::to_string(placement.height) + " texels";
    for (;;) {
        const uint32_t textures = (pages + per_texture - 1) / per_texture;
        if (textures <= kMaxAtlasTextures) {
            const GLuint texture = create(per_texture);
            if (texture != 0) {
                m.atlas.push_back(texture);
                break;
            }
        }
        if (per_texture == 1 || textures > kMaxAtlasTextures) {
            throw Error(ErrorCode::unsupported,
                        "set_atlas: the GPU cannot allocate " + what + " in at most " +
                            std::to_string(kMaxAtlasTextures) + " textures (GL_OUT_OF_MEMORY)");
        }
        per_texture = (per_texture + 1) / 2;
    }
    const uint32_t textures = (pages + per_texture - 1) / per_texture;
    while (m.atlas.size() < textures) {
        const uint32_t layers =
            std::min(per_texture, pages - uint32_t(m.atlas.size()) * per_texture);
        const GLuint texture = create(layers);
        if (texture == 0) {
            glDeleteTextures(GLsizei(m.atlas.size()), m.atlas.data());
            m.atlas.clear();
            throw Error(ErrorCode::unsupported, "set_atlas: the GPU ran out of memory for " + what +
                                                    " in " + std::to_string(textures) +
                                                    " textures (GL_OUT_OF_MEMORY)");
        }
        m.atlas.push_back(texture);
    }
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (const GLuint texture : m.atlas) {
        glClearTexImage(texture, 0, GL_RGBA, GL_FLOAT, zero);
        glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        if (atlas.channels == 1) {  // gray: red into green and blue too
            glTextureParameteri(texture, GL_TEXTURE_SWIZZLE_G, GL_RED);
            glTextureParameteri(texture, GL_TEXTURE_SWIZZLE_B, GL_RED);
        }
    }
    if (textures > 1 && m.multi_textures != kMaxAtlasTextures) {
        const std::string defines =
            "#define MESHCOLORS_ATLAS_TEXTURES " + std::to_string(kMaxAtlasTextures) + "\n";
        m.multi_program = std::make_unique<detail::ShaderProgram>(
            "render_mesh.vert", "mesh_color_texture.frag", defines);
        m.multi_anisotropic_program =
            std::make_unique<detail::ShaderProgram>("render_mesh.vert", "mesh_color_texture.frag",
                                                    "#define MESHCOLORS_ANISOTROPIC 1\n" + defines);
        m.multi_textures = kMaxAtlasTextures;
    }

    // One band of rows of one page of one level at a time, as the source gives it (floats,
    // converted to the texel format by the driver): only that band is held besides the
    // GPU's copy.
    const uint32_t fill_rows = m.fill_rows != 0 ? m.fill_rows : kAtlasFillRows;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    std::fill(std::begin(m.level_size), std::end(m.level_size), 1.0f);
    std::fill(std::begin(m.level_origin), std::end(m.level_origin), 0.0f);
    std::vector<float> buffer;
    for (uint32_t l = 0; l < levels; ++l) {
        const atlas::AtlasLevel& level = atlas.levels[l];
        for (uint32_t p = 0; p < pages; ++p) {
            for (uint32_t band = 0; band < level.height; band += fill_rows) {
                const uint32_t band_rows = std::min(fill_rows, level.height - band);
                const float* texels = page_source(l, p, band, band_rows, buffer);
                // In smaller bands again: Mesa converts a float upload through a temporary
                // texture of the upload's size (16 bytes per texel), so a whole band would
                // need 4/3 of its floats again.
                for (uint32_t row = 0; row < band_rows; row += kUploadRows) {
                    const uint32_t rows = std::min(kUploadRows, band_rows - row);
                    glTextureSubImage3D(m.atlas[p / per_texture], 0, GLint(placement.origin[l].x),
                                        GLint(placement.origin[l].y + band + row),
                                        GLint(p % per_texture), GLsizei(level.width), GLsizei(rows),
                                        1, pixel_format(atlas.channels), GL_FLOAT,
                                        texels + size_t(row) * level.width * atlas.channels);
                }
            }
            check_gl("set_atlas (page upload)");
        }
        m.level_origin[2 * l] = float(placement.origin[l].x);
        m.level_origin[2 * l + 1] = float(placement.origin[l].y);
        m.level_size[2 * l] = float(level.width);
        m.level_size[2 * l + 1] = float(level.height);
    }
    buffer = std::vector<float>();
    // The page of each fragment's block, by (face, sub): face_block, then the pages.
    std::vector<uint32_t> table(atlas.face_block);
    table.reserve(atlas.face_block.size() + atlas.blocks.size());
    for (const atlas::AtlasBlock& b : atlas.blocks) table.push_back(b.page);
    if (m.block_pages == 0) glCreateBuffers(1, &m.block_pages);
    glNamedBufferData(m.block_pages, GLsizeiptr(table.size() * sizeof(uint32_t)), table.data(),
                      GL_STATIC_DRAW);
    check_gl("set_atlas");
    m.layers_per_texture = per_texture;
    m.atlas_faces = uint32_t(atlas.face_block.size());
    m.atlas_pages = pages;
    m.atlas_levels = levels;
    m.atlas_size[0] = float(placement.width);
    m.atlas_size[1] = float(placement.height);
}

void Renderer::set_texture(uint32_t width, uint32_t height, uint32_t channels, const float* pixels,
                           TexelFormat format, WrapMode wrap) {
    Impl& m = *impl_;
    m.context->make_current();
    const GLint max_size = get_integer(GL_MAX_TEXTURE_SIZE);
    if (width == 0 || height == 0 || channels == 0 || channels > 4 || pixels == nullptr) {
        throw Error(ErrorCode::invalid_argument,
                    "set_texture: " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                        std::to_string(channels) + " is not a 1- to 4-channel image");
    }
    if (width > uint32_t(max_size) || height > uint32_t(max_size)) {
        throw Error(ErrorCode::unsupported,
                    "set_texture: larger than the GPU's " + std::to_string(max_size) + " texels");
    }
    uint32_t levels = 1;
    while ((std::max(width, height) >> levels) > 0) ++levels;
    if (m.texture != 0) glDeleteTextures(1, &m.texture);
    glCreateTextures(GL_TEXTURE_2D, 1, &m.texture);
    glTextureStorage2D(m.texture, GLsizei(levels), internal_format(format), GLsizei(width),
                       GLsizei(height));
    const std::vector<float> rgba = to_rgba(width, height, channels, pixels, true);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m.texture, 0, 0, 0, GLsizei(width), GLsizei(height), GL_RGBA, GL_FLOAT,
                        rgba.data());
    glGenerateTextureMipmap(m.texture);
    const GLint gl_wrap = wrap == WrapMode::clamp    ? GL_CLAMP_TO_EDGE
                          : wrap == WrapMode::mirror ? GL_MIRRORED_REPEAT
                                                     : GL_REPEAT;
    glTextureParameteri(m.texture, GL_TEXTURE_WRAP_S, gl_wrap);
    glTextureParameteri(m.texture, GL_TEXTURE_WRAP_T, gl_wrap);
    check_gl("set_texture");
}

RenderResult Renderer::render(const RenderOptions& options) {
    impl_->draw(options);
    RenderResult result;
    result.color = impl_->read(GL_COLOR_ATTACHMENT0, options.width, options.height);
    if (options.id_pass) {
        result.id = impl_->read(GL_COLOR_ATTACHMENT1, options.width, options.height);
    }
    return result;
}

void Renderer::draw(const RenderOptions& options) {
    impl_->draw(options);
    glFinish();
}

}  // namespace meshcolors::gl
