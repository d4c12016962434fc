// The OpenGL backend of `meshcolors render`: mesh color textures or a 2D texture drawn
// headless through EGL (the gl layer).

#include "render_gl.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"

namespace meshcolors::cli {

GlRenderOutput render_gl(const GlRenderInput& input) {
    const int sources =
        (input.colors != nullptr) + (input.atlas != nullptr) + (input.texture_pixels != nullptr);
    if (input.cage == nullptr || sources != 1 ||
        (input.atlas != nullptr && input.atlas_layout == nullptr)) {
        throw Error(ErrorCode::internal, "render_gl: a cage and one color source");
    }
    const Cage& cage = *input.cage;
    gl::RenderOptions options;
    options.width = input.width;
    options.height = input.height;
    options.view = View{input.azimuth, input.elevation, input.distance};
    options.filter = input.filter;
    options.anisotropy = input.anisotropy;
    options.shading = input.lit ? gl::Shading::headlight : gl::Shading::unlit;
    options.id_pass = input.id_pass;
    gl::TessellationOptions tessellation;
    tessellation.subdivisions = input.subdivisions;
    tessellation.max_cells = input.max_cells;
    if (input.max_cells == 0) tessellation.max_vertices = kRenderVertexBudget;
    tessellation.progress = input.progress;

    gl::Renderer renderer;  // first: without EGL nothing else is worth doing
    gl::RenderMesh mesh;
    uint64_t triangles = 0;
    if (input.colors != nullptr) {
        // Packed as `pack` packs (pages only above kCommonMaxTextureSize), so that `render
        // --atlas` of its directory draws the same pixels; where the GPU's texture cannot
        // hold that, pages of the largest size it does (a texture array: a layer per page).
        // The texel format follows the data: 8-bit colors in rgba8, float and half colors
        // in rgba32f (rgba8 would clip them to [0, 1] and quantise them).
        const MeshColors& colors = *input.colors;
        const gl::TexelFormat format =
            colors.type() == ColorType::u8 ? gl::TexelFormat::rgba8 : gl::TexelFormat::rgba32f;
        // The placement alone (blocks and level sizes); the texels are filled page by page
        // straight into the GPU's texture below.
        atlas::AtlasOptions packing;
        packing.max_height = kCommonMaxTextureSize;
        // Nearest and bilinear filtering read level 0 alone: the coarser levels would only
        // take memory (a third more texels, and their layout in each layer).
        if (!reads_mip_levels(input.filter)) packing.levels = 1;
        atlas::MeshColorAtlas atlas = atlas::place_atlas(colors, packing);
        uint64_t texture_bytes = 0;
        try {
            texture_bytes = renderer.atlas_texture_bytes(atlas, format);
        } catch (const Error& e) {
            if (e.code() != ErrorCode::unsupported) throw;
            const uint32_t page = renderer.max_atlas_page_size();
            packing.max_width = std::min(packing.max_width, page);
            packing.max_height = page;
            atlas = atlas::MeshColorAtlas();  // the first placement is not needed any more
            atlas = atlas::place_atlas(colors, packing);
            texture_bytes = renderer.atlas_texture_bytes(atlas, format);
        }
        // What the plan holds beyond the colors: the coarser levels' mesh colors (core's
        // MipChain: level 0 is `colors` itself, not a copy; a third of the colors more)
        // with the sums of the first downsample, and the render mesh (its counting pass,
        // once; tessellate below takes the cap it resolved) while they are made and
        // uploaded; then the GPU's copy of the mesh, its textures, the coarser levels and
        // one band of float texels (gl::kAtlasFillRows rows of a page). Every level is
        // made before the textures exist: downsampling beside them would need its sums
        // there too.
        const gl::RenderMeshSize size =
            gl::render_mesh_size(cage, colors.layout(), input.surface, &atlas, tessellation);
        tessellation.max_cells = size.max_cells;
        tessellation.max_vertices = 0;
        const uint64_t gpu_mesh =
            size.vertices * sizeof(gl::RenderVertex) + size.indices * sizeof(uint32_t);
        const bool levels = atlas.levels.size() > 1;
        const uint64_t band_bytes = uint64_t(atlas.width(0)) *
                                    std::min(atlas.height(0), gl::kAtlasFillRows) * atlas.channels *
                                    sizeof(float);
        const uint64_t coarser_bytes = levels ? colors.colors().size_bytes() / 3 : 0;
        check_memory("GL render of " + std::to_string(colors.num_colors()) + " colors (" +
                         std::to_string(size.vertices) + " render vertices, " +
                         format_bytes(texture_bytes) + " of textures in " +
                         std::to_string(atlas.pages) + " pages)",
                     gpu_mesh + std::max(size.bytes() + (levels ? mip_chain_bytes(colors) : 0),
                                         texture_bytes + coarser_bytes + band_bytes));
        // The chain shares `colors` (owned by the caller, alive throughout) as its level 0.
        const MipChain chain = levels ? MipChain(std::shared_ptr<const MeshColors>(
                                                     std::shared_ptr<const MeshColors>(), &colors),
                                                 input.levels_progress)
                                      : MipChain();
        mesh = gl::tessellate(cage, colors.layout(), input.surface, &atlas, tessellation);
        renderer.set_mesh(mesh);
        triangles = mesh.num_triangles();
        mesh = gl::RenderMesh();  // the GPU has its copy
        // Level by level, page by page, band by band.
        uint64_t total = 0, done = 0;
        for (const atlas::AtlasLevelStats& s : atlas.stats) total += s.texels;
        renderer.set_atlas(atlas, format,
                           [&](uint32_t level, uint32_t page, uint32_t first_row, uint32_t rows,
                               std::vector<float>& texels) {
                               if (input.atlas_progress && !input.atlas_progress(done, total))
                                   throw Error(ErrorCode::cancelled, "render cancelled");
                               atlas::fill_atlas_rows(level == 0 ? colors : chain[level], atlas,
                                                      level, page, first_row, rows, texels);
                               done += uint64_t(atlas.width(level)) * rows;
                           });
        if (input.atlas_progress) input.atlas_progress(total, total);
        options.texture = gl::TextureKind::mesh_colors;
    } else if (input.atlas != nullptr) {
        // An atlas from disk: drawn as packed, in the texel format of its level files.
        mesh = gl::tessellate(cage, *input.atlas_layout, input.surface, input.atlas, tessellation);
        renderer.set_atlas(*input.atlas,
                           input.float_texels ? gl::TexelFormat::rgba32f : gl::TexelFormat::rgba8);
        options.texture = gl::TextureKind::mesh_colors;
    } else {
        // The render mesh of a 2D texture: the lattice of resolution 4 on every face.
        const FaceDivision division =
            input.surface ? input.surface->division() : FaceDivision::natural;
        const std::shared_ptr<const Topology> topology =
            input.surface ? input.surface->topology()
                          : std::make_shared<const Topology>(cage.topology());
        const ColorLayout layout = ColorLayout::uniform(topology, 4, Positioning::quad, division);
        mesh = gl::tessellate(cage, layout, input.surface, nullptr, tessellation);
        if (!mesh.has_uvs) {
            throw Error(ErrorCode::invalid_argument,
                        cage.name + " has no UVs: a texture needs a UV-mapped cage");
        }
        // 8-bit textures stay rgba8; any sample that 8 bits cannot hold exactly (float
        // images, values outside [0, 1]) makes the texture rgba32f.
        const size_t samples =
            size_t(input.texture_width) * input.texture_height * input.texture_channels;
        bool eight_bit = true;
        for (size_t i = 0; i < samples && eight_bit; ++i) {
            const float scaled = input.texture_pixels[i] * 255.0f;
            eight_bit =
                scaled >= 0.0f && scaled <= 255.0f && std::abs(scaled - std::round(scaled)) < 1e-3f;
        }
        renderer.set_texture(
            input.texture_width, input.texture_height, input.texture_channels, input.texture_pixels,
            eight_bit ? gl::TexelFormat::rgba8 : gl::TexelFormat::rgba32f, input.texture_wrap);
        options.texture = gl::TextureKind::texture_2d;
    }
    if (input.colors == nullptr) {
        renderer.set_mesh(mesh);
        triangles = mesh.num_triangles();
        mesh = gl::RenderMesh();
    }
    const auto start = std::chrono::steady_clock::now();
    gl::RenderResult result = renderer.render(options);
    GlRenderOutput out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.triangles = uint32_t(triangles);
    out.device = renderer.context().description();
    out.image.width = result.color.width;
    out.image.height = result.color.height;
    out.image.channels = 4;
    out.image.pixels = std::move(result.color.pixels);
    if (input.id_pass) {
        io::Image id;
        id.width = result.id.width;
        id.height = result.id.height;
        id.channels = 5;
        const size_t n = size_t(id.width) * id.height;
        id.pixels.resize(n * 5);
        for (size_t i = 0; i < n; ++i) {
            const float face = result.id.pixels[4 * i];  // face + 1, 0 = background
            id.pixels[5 * i + 0] = face > 0.0f ? face - 1.0f : -1.0f;
            id.pixels[5 * i + 1] = result.id.pixels[4 * i + 1];
            id.pixels[5 * i + 2] = result.id.pixels[4 * i + 2];
            id.pixels[5 * i + 3] = result.id.pixels[4 * i + 3];
            id.pixels[5 * i + 4] = face > 0.0f ? 1.0f : 0.0f;
        }
        out.id_pass = std::move(id);
    }
    return out;
}

}  // namespace meshcolors::cli
