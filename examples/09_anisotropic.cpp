// Example 09: anisotropic filtering of a mesh color texture at a grazing view.
//
// Seen at a grazing angle, a pixel's footprint on the surface is a long thin ellipse.
// Trilinear filtering picks one mip level from the footprint's longer axis, so it blurs
// along the shorter one too. Anisotropic filtering takes several trilinear samples along
// the longer axis, each at the level of the shorter one. With mesh color textures the
// samples use the 4D texture coordinates (level l: ts / 2^l + td) and stay on the pixel's own
// face, so the filtering stays seam-free.
//
// This example colors a flat 8 x 8 quad floor (data/plane/bilinear_plane.obj) with fine
// stripes at resolution 32, renders one grazing view with OpenGL (headless EGL) twice,
// trilinear and anisotropic with 8 samples, and compares both with an Embree reference
// that averages 8 x 8 rays per pixel (what the footprint really covers). It prints the
// PSNR of each and writes the three images as PNGs; it fails unless anisotropic is closer.
//
// Build and run:  build/examples/09_anisotropic [output directory]
// (no argument: a directory under the system's temporary directory).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/bake/unbake.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/rt/render.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace mc = meshcolors;

int main(int argc, char** argv) {
    try {
        const std::string out_dir =
            argc > 1
                ? argv[1]
                : (std::filesystem::temp_directory_path() / "meshcolors_09_anisotropic").string();
        std::filesystem::create_directories(out_dir);

        // 1. The floor, its (flat) bilinear limit surface, and R = 32 on every quad.
        const mc::Cage cage = mc::io::read_cage(MESHCOLORS_DATA_DIR "/plane/bilinear_plane.obj");
        mc::subdiv::SurfaceOptions surface_options;
        surface_options.scheme = mc::subdiv::Scheme::bilinear;
        const mc::subdiv::LimitSurface surface =
            mc::subdiv::LimitSurface::build(cage, surface_options);
        const mc::ColorLayout layout =
            mc::ColorLayout::uniform(surface.topology(), 32, mc::Positioning::quad,
                                     surface.division());

        // 2. Stripes of about 10 periods across the floor: smooth on the lattice, far finer
        //    than a pixel near the horizon.
        auto colors = std::make_shared<mc::MeshColors>(layout, 3, mc::ColorType::u8);
        mc::fill(*colors, surface.color_positions(layout), [](const glm::vec3& p, float* out) {
            const float a = std::sin(31.0f * p.x), b = std::sin(29.0f * p.z);
            out[0] = 0.5f + 0.4f * a;
            out[1] = 0.5f + 0.4f * b;
            out[2] = 0.5f + 0.2f * a * b;
        });

        // 3. Pack into a mesh color texture (every mip level) and tessellate the render
        //    mesh, whose vertices carry the 4D coordinates.
        const mc::atlas::MeshColorAtlas atlas = mc::atlas::pack_atlas(*colors);
        mc::gl::Renderer renderer;
        renderer.set_mesh(mc::gl::tessellate(cage, layout, &surface, &atlas));
        renderer.set_atlas(atlas);

        // 4. One grazing view, unlit, trilinear and then anisotropic (8 samples).
        const uint32_t width = 320, height = 240;
        const mc::View view{20.0, 7.0, 1.1};
        mc::gl::RenderOptions options;
        options.width = width;
        options.height = height;
        options.view = view;
        options.filter = mc::TextureFilter::trilinear;
        options.id_pass = true;
        const mc::gl::RenderResult trilinear = renderer.render(options);
        options.anisotropy = 8;
        const mc::gl::RenderResult anisotropic = renderer.render(options);

        // 5. The reference: Embree, the same view, 8 x 8 rays per pixel, the level-0 mesh
        //    colors evaluated at every hit (bilinear), no lighting.
        mc::rt::RenderOptions ro;
        ro.width = width;
        ro.height = height;
        ro.view = view;
        ro.filter = mc::TextureFilter::bilinear;
        ro.lighting = mc::rt::Lighting{1.0f, 0.0f};
        ro.samples_per_axis = 8;
        const mc::rt::RenderResult reference = mc::rt::render(
            mc::rt::Scene::build(cage, surface), mc::rt::ColorSource::from_mesh_colors(colors), ro);

        // 6. PSNR over the pixels the floor covers entirely (GL: a face in the ID pass;
        //    Embree: all 64 rays hit).
        std::vector<uint8_t> covered(size_t(width) * height);
        for (size_t i = 0; i < covered.size(); ++i)
            covered[i] = trilinear.id.pixels[4 * i] > 0.0f && reference.rgba[4 * i + 3] >= 1.0f;
        const mc::io::Image ref{width, height, 4, reference.rgba};
        const mc::io::Image tri{width, height, 4, trilinear.color.pixels};
        const mc::io::Image aniso{width, height, 4, anisotropic.color.pixels};
        const double db_trilinear = mc::bake::psnr(tri, ref, covered, 3);     // RGB
        const double db_anisotropic = mc::bake::psnr(aniso, ref, covered, 3);
        std::printf("renderer: %s (hardware anisotropy for 2D textures: up to %.0f)\n",
                    renderer.context().description().c_str(), renderer.max_texture_anisotropy());
        std::printf("PSNR against the 64-ray reference: trilinear %.2f dB, anisotropic:8 %.2f dB\n",
                    db_trilinear, db_anisotropic);

        mc::io::write_image(out_dir + "/trilinear.png", tri);  // RGBA: the background transparent
        mc::io::write_image(out_dir + "/anisotropic.png", aniso);
        mc::io::write_image(out_dir + "/reference.png", ref);
        std::printf("wrote trilinear.png, anisotropic.png and reference.png in %s\n",
                    out_dir.c_str());
        return db_anisotropic > db_trilinear ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "09_anisotropic: %s\n", e.what());
        return 1;
    }
}
