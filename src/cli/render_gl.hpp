#pragma once
/// \file render_gl.hpp
/// The OpenGL backend of `meshcolors render --backend gl` (render.cpp's backend table calls
/// render_gl with what it loaded). Private to the cli target.

#include <cstdint>
#include <optional>
#include <string>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/core/texture_filter.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::cli {

/// GL_MAX_TEXTURE_SIZE of most GPUs: the page height `pack`, `export` and `render` pack
/// with unless --page-size says otherwise (atlas::AtlasOptions::max_height), so that only
/// an atlas higher than that gets pages.
constexpr uint32_t kCommonMaxTextureSize = 16384;

/// The render mesh's vertex budget (gl::TessellationOptions::max_vertices) unless
/// --cells sets the cells per face side: 2^23, about 8 vertices per pixel of a 1024 x 1024
/// image. A mesh of more draws no more texels (the 4D coordinates are affine on each block)
/// and only costs memory: the billion colors' 1M-quad torus at 2 cells per lattice cell
/// would need 4.4 billion vertices (docs/rendering.md, "The render mesh").
constexpr uint64_t kRenderVertexBudget = uint64_t(1) << 23;

/// What the gl backend draws. Exactly one of `colors`, `atlas` and `texture_pixels` is set.
struct GlRenderInput {
    const Cage* cage = nullptr;
    const subdiv::LimitSurface* surface = nullptr;  ///< null: the cage polygons
    const MeshColors* colors = nullptr;             ///< packed (default options) and drawn
    /// A packed atlas as it is (render --atlas: read from disk), on `atlas_layout`, its
    /// levels uploaded as rgba32f when `float_texels`, else rgba8.
    const atlas::MeshColorAtlas* atlas = nullptr;
    const ColorLayout* atlas_layout = nullptr;
    bool float_texels = false;
    /// A 2D texture (rows top-down, v = 0 at the bottom), drawn through the cage's UVs.
    uint32_t texture_width = 0, texture_height = 0, texture_channels = 0;
    const float* texture_pixels = nullptr;
    WrapMode texture_wrap = WrapMode::repeat;  ///< the 2D texture outside [0, 1]^2
    uint32_t width = 512, height = 512;
    double azimuth = 30.0, elevation = 20.0, distance = 0.0;  ///< rt/camera.hpp's View
    TextureFilter filter = TextureFilter::bilinear;
    uint32_t anisotropy = 1;  ///< gl::RenderOptions::anisotropy (with trilinear)
    bool lit = true;  ///< the rt layer's headlight (else unlit texture colors)
    bool id_pass = false;
    uint32_t subdivisions = 2;  ///< render-mesh cells per lattice cell
    /// At most this many render-mesh cells along each face side (--cells); 0: the vertex
    /// budget kRenderVertexBudget picks the cap where the mesh would exceed it.
    uint32_t max_cells = 0;
    ProgressFunction progress;  ///< the render mesh's tessellation (gl::TessellationOptions)
    /// Filling and uploading the atlas pages of `colors` (texels done of all levels).
    ProgressFunction atlas_progress;
    /// Making the coarser mip levels of `colors` (MipChain's; trilinear filtering only).
    ProgressFunction levels_progress;
};

struct GlRenderOutput {
    io::Image image;  ///< RGBA, transparent background
    /// The rt backend's format: 5 floats (face or -1, sub, u, v, hit mask).
    std::optional<io::Image> id_pass;
    double seconds = 0.0;  ///< the draw and read-back
    uint32_t triangles = 0;
    std::string device;  ///< GL renderer, version, EGL platform
};

/// Packs the colors (or uploads the texture), tessellates and draws headless through EGL.
/// Colors are placed as `pack` places them (pages above kCommonMaxTextureSize), and
/// into pages of gl::Renderer::max_atlas_page_size where the GPU cannot hold that, one
/// texture array layer each; the mesh is made and uploaded first, then every page of
/// every level is filled and uploaded on its own (gl::Renderer::set_atlas with a page
/// function), so that the peak beyond the colors is the GPU's mesh and textures, one page
/// of float texels and the coarser levels' colors. Throws Error(unsupported) before
/// allocating when that does not fit (core/memory.hpp).
/// Throws Error(unsupported) when no EGL/OpenGL 4.5 context can be created, Error for bad
/// input (a cage without UVs for a texture, non-power-of-two resolutions).
GlRenderOutput render_gl(const GlRenderInput& input);

}  // namespace meshcolors::cli
