#pragma once
/// \file renderer.hpp
/// GPU renders of a render mesh with a mesh color texture (a MeshColorAtlas) or an
/// ordinary 2D texture, offscreen into an RGBA8 color buffer, a depth buffer and an
/// optional RGBA32F ID buffer, read back into float images.
///
/// Mesh color textures: every atlas level sits in its own region of one 2D texture (one
/// layer of a 2D array texture per atlas page, every layer with the same regions; the
/// shader reads the fragment's page from a table by (face, sub), docs/rendering.md), as
/// large as the level (level 0 at the origin, levels 1.. on shelves beside it: about 1.5 x
/// level 0 in all, of which the levels fill about 4/3), sampled at (ts / 2^l + td) with the
/// coordinate clamped to level l's own texel centres, moved by the level's origin and
/// normalised by the texture size (docs/design.md section 9: sampler arrays indexed by a
/// non-constant index return wrong texels on llvmpipe, so there are none). Trilinear picks
/// lambda = log2(max(|dFdx(ts)|, |dFdy(ts)|)), clamped to [0, min(levels - 1, log2 B)],
/// and blends levels floor(lambda) and floor(lambda) + 1. Anisotropic (trilinear with
/// RenderOptions::anisotropy N > 1) follows EXT_texture_filter_anisotropic with the 4D
/// coordinates: n = min(ceil(P_max / P_min), N) trilinear samples spread over the
/// footprint's major axis, each at lambda = log2(P_max / n), the samples clamped to the
/// fragment's own block except where the neighbouring face continues it in the atlas
/// (RenderVertex::open_sides), so that no sample reads an unrelated face. Ordinary 2D
/// textures use the hardware's own mip-maps (glGenerateMipmap), GL_LINEAR_MIPMAP_LINEAR and
/// GL_TEXTURE_MAX_ANISOTROPY.
///
/// Lighting (Shading::headlight) is the rt layer's (rt/shading.hpp): a headlight, Lambert,
/// two-sided, color * (ambient + diffuse * |n . l|), l the direction from the surface
/// point to the eye, ambient 0.2 and diffuse 0.8 by default. The ID pass
/// writes, per pixel, (face + 1, sub, u, v) as floats (0 = background; face ids are exact
/// below 2^24).

#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/texture_filter.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/gl/camera.hpp"
#include "meshcolors/gl/context.hpp"
#include "meshcolors/gl/tessellation.hpp"

namespace meshcolors::gl {

/// Which texture colors the mesh.
enum class TextureKind : uint8_t {
    mesh_colors = 0,  ///< the atlas given to Renderer::set_atlas
    texture_2d = 1,   ///< the image given to Renderer::set_texture, through vertex UVs
};

enum class Shading : uint8_t {
    unlit = 0,      ///< the texture's color as it is
    headlight = 1,  ///< Lambert from a light at the eye, plus ambient (file comment)
};

/// How textures are stored on the GPU.
enum class TexelFormat : uint8_t {
    rgba8 = 0,    ///< 8 bits per channel (as textures usually are)
    rgba32f = 1,  ///< float (exact for any colors)
};

struct RenderOptions {
    uint32_t width = 512, height = 512;  ///< image size in pixels
    View view;                           ///< camera (camera.hpp); default frames the model
    TextureFilter filter = TextureFilter::trilinear;
    /// With trilinear: at most this many samples along the pixel footprint's major axis
    /// (1 to 16; 1: isotropic trilinear). Mesh color textures take them in the shader with
    /// the 4D coordinates (file comment); 2D textures get GL_TEXTURE_MAX_ANISOTROPY, at
    /// most Renderer::max_texture_anisotropy().
    uint32_t anisotropy = 1;
    /// Level used by nearest and bilinear (clamped to each block's coarsest level).
    uint32_t level = 0;
    glm::vec4 background{0.0f, 0.0f, 0.0f, 0.0f};  ///< RGBA of uncovered pixels
    TextureKind texture = TextureKind::mesh_colors;
    Shading shading = Shading::unlit;
    float ambient = 0.2f;  ///< headlight: light everywhere (as rt::Lighting)
    float diffuse = 0.8f;  ///< headlight: weight of the Lambert term
    bool id_pass = false;  ///< also return the ID image
    bool cull_back_faces = false;
};

/// A float image, rows top-down (pixel (0, 0) top-left), channels interleaved: the same
/// layout as io's meshcolors::io::Image (the gl layer does not depend on io).
struct RenderImage {
    uint32_t width = 0, height = 0, channels = 0;
    std::vector<float> pixels;  ///< width * height * channels
    float at(uint32_t x, uint32_t y, uint32_t c) const {
        return pixels[(size_t(y) * width + x) * channels + c];
    }
};

/// Fills `texels` with rows [first_row, first_row + rows) of page `page` of level `level`
/// of a placed atlas: width(level) * rows * channels floats, rows bottom-up, as
/// atlas::fill_atlas_rows writes them (it may resize `texels`; the buffer is reused from
/// call to call).
using AtlasPageFunction = std::function<void(uint32_t level, uint32_t page, uint32_t first_row,
                                             uint32_t rows, std::vector<float>& texels)>;

/// Rows of a page that Renderer::set_atlas asks an AtlasPageFunction for at once (the last
/// band of a page may have fewer), unless set_atlas_fill_rows says otherwise: 2048 rows of
/// a 16384-texel-wide RGB page are 384 MiB of floats, a page 1.5 GiB.
constexpr uint32_t kAtlasFillRows = 2048;

/// What a render returns: 4-channel images.
struct RenderResult {
    RenderImage color;  ///< RGBA in [0, 1] (8-bit precision)
    RenderImage id;     ///< (face + 1, sub, u, v); empty unless RenderOptions::id_pass
};

/// Owns a GL context (current on the creating thread), the shader programs and the
/// uploaded mesh and textures. Not thread-safe; one renderer per thread.
class Renderer {
  public:
    /// Creates its own context (Context::create). Throws Error(unsupported).
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const Context& context() const;
    /// The hardware's largest anisotropy for 2D textures (GL_MAX_TEXTURE_MAX_ANISOTROPY of
    /// GL_EXT/ARB_texture_filter_anisotropic), 1 when the driver has neither.
    float max_texture_anisotropy() const;
    /// Size in texels of the 2D texture (each layer) holding every level of the last
    /// set_atlas (0, 0 before one).
    glm::uvec2 atlas_texture_size() const;
    /// Layers (atlas pages) of the last set_atlas (0 before one).
    uint32_t atlas_texture_layers() const;
    /// GL_MAX_TEXTURE_SIZE and GL_MAX_ARRAY_TEXTURE_LAYERS of the context.
    uint32_t max_texture_size() const;
    uint32_t max_texture_layers() const;
    /// Largest page size (AtlasOptions::max_width and max_height) whose levels set_atlas can
    /// place in one texture layer: 5/8 of max_texture_size (levels 1.. sit beside level 0).
    uint32_t max_atlas_page_size() const;

    /// Uploads the mesh (replacing the previous one).
    void set_mesh(const RenderMesh& mesh);
    /// Uploads every atlas level into its region of one 2D texture, page p into layer p of a
    /// 2D array texture (one page: one layer). Where the driver cannot allocate one texture
    /// of every page (llvmpipe: at most 2 GiB per texture), the pages go into up to 8 array
    /// textures of equal layer counts, halved until the driver allocates them (the shader
    /// picks the fragment's texture by its page). Colors of 1 channel become gray, 3
    /// channels get alpha 1; the floats are uploaded page by page as they are and stored in
    /// `format` by the driver. Throws invalid_argument for an empty atlas or more than 16
    /// levels, Error(unsupported) when it exceeds the GPU's texture limits (size, layers, or
    /// memory: GL_OUT_OF_MEMORY; pack with pages of at most max_atlas_page_size()).
    void set_atlas(const atlas::MeshColorAtlas& atlas, TexelFormat format = TexelFormat::rgba8);
    /// The same for a placed atlas (atlas::place_atlas: the levels' texels may be empty):
    /// `fill` gives a band of rows (kAtlasFillRows, or set_atlas_fill_rows) of one page of
    /// one level at a time, level by level, page by page, band by band, each uploaded
    /// before the next is asked for, so that only one band of float texels is held besides
    /// the GPU's copy. Throws invalid_argument when a band has the wrong size.
    void set_atlas(const atlas::MeshColorAtlas& placement, TexelFormat format,
                   const AtlasPageFunction& fill);
    /// Bytes the GPU's textures of set_atlas(atlas, format) hold: every page a layer of the
    /// size the levels need (about 1.5 x level 0, see the file comment), 4 bytes per texel
    /// in rgba8 (llvmpipe stores rgb8 in 4 bytes too), 16 in rgba32f. Throws
    /// Error(unsupported) as set_atlas does when the levels do not fit in one layer.
    uint64_t atlas_texture_bytes(const atlas::MeshColorAtlas& atlas, TexelFormat format) const;
    /// Array textures the last set_atlas spread its pages over (0 before one).
    uint32_t atlas_textures() const;
    /// At most this many pages per atlas texture from the next set_atlas on (0, the
    /// default: as many as the driver allocates): to test several textures on small atlases.
    void set_max_atlas_layers_per_texture(uint32_t layers);
    /// Rows per band that set_atlas(placement, format, fill) asks for from the next one on
    /// (0, the default: kAtlasFillRows): to test bands on small atlases.
    void set_atlas_fill_rows(uint32_t rows);
    /// Uploads a 2D texture of width x height x channels (1 to 4) floats, rows top-down as
    /// io's read_image gives them (v = 0 is the bottom row, as in OBJ files), and builds
    /// its mip-maps. `wrap` is what it reads outside [0, 1]^2 (core wrap.hpp: GL_REPEAT,
    /// GL_CLAMP_TO_EDGE or GL_MIRRORED_REPEAT). Throws invalid_argument for a bad size.
    void set_texture(uint32_t width, uint32_t height, uint32_t channels, const float* pixels,
                     TexelFormat format = TexelFormat::rgba8, WrapMode wrap = WrapMode::repeat);

    /// Renders and reads back. Throws invalid_argument for an anisotropy outside 1..16, when
    /// the mesh or the texture the options ask for is missing, or for an image size beyond
    /// the GPU's limits.
    RenderResult render(const RenderOptions& options);
    /// Draws without reading back and waits for the GPU (glFinish): for benchmarks.
    void draw(const RenderOptions& options);

  private:
    /// Returns rows [first_row, first_row + rows) of page `page` of level `level` (`buffer`:
    /// storage it may fill and point into).
    using PageSource = std::function<const float*(uint32_t level, uint32_t page, uint32_t first_row,
                                                  uint32_t rows, std::vector<float>& buffer)>;
    void upload_atlas(const atlas::MeshColorAtlas& atlas, TexelFormat format,
                      const PageSource& page_source);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace meshcolors::gl
