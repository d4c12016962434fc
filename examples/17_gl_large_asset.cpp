// Example 17: drawing a large mesh color asset on the GPU: a render mesh coarser than the
// color lattice, and the atlas uploaded one page at a time.
//
// The render mesh of gl::tessellate follows every face's lattice (2 cells per lattice
// cell by default): at a billion colors that is billions of vertices. But a face point's 4D
// texture coordinate is an affine function of its (u, v) on each atlas block, so a grid of
// a few cells per face interpolates the same coordinates and the fragment shader reads the
// same texels; only the geometry becomes coarser (chords of the limit surface).
// TessellationOptions::max_cells caps the cells per face side; max_vertices picks the
// largest cap that keeps the mesh within a vertex budget (what `meshcolors render
// --backend gl` does with 8,388,608 vertices unless --cells says otherwise).
//
// The atlas does not need to exist in memory either: atlas::place_atlas decides where
// every block goes, and Renderer::set_atlas with a page function asks for one band of rows
// of one page of one level at a time (atlas::fill_atlas_rows from that level's mesh
// colors), uploads it into its layer of the GPU's array texture and reuses the buffer. The
// levels' colors come from a MipChain, whose level 0 is the colors themselves (no copy).
//
// The example does both on the Catmull-Clark torus at R = 32 in pages of 256 x 256 texels,
// renders it with the lattice mesh and with the budgeted mesh, and returns non-zero unless
// the coarse mesh keeps the budget and its image matches the lattice mesh's image (mean
// difference below 2/255 where both show the same face).
//
// Build and run:  build/examples/17_gl_large_asset   (needs EGL: Mesa's llvmpipe will do)

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace mc = meshcolors;

int main() {
    try {
        // 1. Colors on the limit surface of the torus: R = 32, the "position" fill (smooth: a pixel
        // that the coarser geometry moves a little
        //    changes little).
        const mc::Cage cage =
            mc::io::read_cage(MESHCOLORS_DATA_DIR "/opensubdiv-shapes/catmark_torus.obj");
        mc::subdiv::SurfaceOptions so;
        so.scheme = mc::subdiv::Scheme::catmark;
        const mc::subdiv::LimitSurface surface = mc::subdiv::LimitSurface::build(cage, so);
        const mc::ColorLayout layout = mc::ColorLayout::uniform(
            surface.topology(), 32, mc::Positioning::quad, surface.division());
        mc::MeshColors colors(layout, 3, mc::ColorType::u8);
        mc::fill(colors, surface.color_positions(layout), mc::builtin_fill("position", cage, 3));

        // 2. The placement only, in pages of at most 256 x 256 level-0 texels.
        mc::atlas::AtlasOptions packing;
        packing.max_width = packing.max_height = 256;
        const mc::atlas::MeshColorAtlas placed = mc::atlas::place_atlas(colors, packing);

        // 3. Two render meshes: the lattice's and one within a budget of 2,000 vertices.
        const mc::gl::RenderMesh lattice = mc::gl::tessellate(cage, layout, &surface, &placed);
        mc::gl::TessellationOptions budget;
        budget.max_vertices = 2000;
        const mc::gl::RenderMeshSize size =
            mc::gl::render_mesh_size(cage, layout, &surface, &placed, budget);
        const mc::gl::RenderMesh coarse =
            mc::gl::tessellate(cage, layout, &surface, &placed, budget);
        std::printf(
            "%llu colors on %u pages; render mesh: %zu vertices on the lattice, %zu "
            "within the budget (%u cells per face side)\n",
            (unsigned long long)colors.num_colors(), placed.pages, lattice.vertices.size(),
            coarse.vertices.size(), size.max_cells);

        // 4. The atlas, band by band, from each level's mesh colors (a MipChain: level 0 is
        //    `colors`, shared, and level l + 1 is downsample() of level l); only one band
        //    of float texels at a time.
        const auto shared = std::make_shared<const mc::MeshColors>(std::move(colors));
        const mc::MipChain chain(shared);
        mc::gl::Renderer renderer;
        renderer.set_atlas(placed, mc::gl::TexelFormat::rgba8,
                           [&](uint32_t level, uint32_t page, uint32_t first_row, uint32_t rows,
                               std::vector<float>& texels) {
                               mc::atlas::fill_atlas_rows(chain[level], placed, level, page,
                                                          first_row, rows, texels);
                           });

        // 5. Both meshes drawn with the same texture; compare where both show one face.
        mc::gl::RenderOptions options;
        options.width = options.height = 256;
        options.filter = mc::TextureFilter::trilinear;
        options.id_pass = true;
        renderer.set_mesh(lattice);
        const mc::gl::RenderResult a = renderer.render(options);
        renderer.set_mesh(coarse);
        const mc::gl::RenderResult b = renderer.render(options);
        double sum = 0.0;
        size_t same = 0;
        for (size_t i = 0; i < a.id.pixels.size(); i += 4) {
            if (a.id.pixels[i] == 0.0f || a.id.pixels[i] != b.id.pixels[i]) continue;
            ++same;
            for (size_t c = 0; c < 3; ++c)
                sum += std::fabs(a.color.pixels[i + c] - b.color.pixels[i + c]) / 3;
        }
        const double mean = same ? sum / double(same) : 1.0;
        std::printf("%zu pixels on the same face in both images, mean difference %.2f/255\n", same,
                    mean * 255.0);
        if (coarse.vertices.size() > budget.max_vertices || same < 1000 || mean > 2.0 / 255.0) {
            std::fprintf(stderr, "the coarse mesh does not draw what the lattice mesh draws\n");
            return 1;
        }
        return 0;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
