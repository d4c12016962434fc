// Example 08: mesh colors as an ordinary textured asset (OBJ + MTL + PNG, glTF binary).
//
// A mesh color texture is an ordinary 2D texture. Give every face corner the texture
// coordinate of its block's corner on the level-0 atlas, and any renderer that interpolates
// corner UVs over a face (bilinear on quads, barycentric on triangles) and samples the
// texture bilinearly shows the mesh colors, with no plugin. This example colors the cube
// (Catmull-Clark: 6 quads) at R = 8, exports it to OBJ and .glb, reads the OBJ back with a
// few lines of its own, and checks at many face points that "UV lookup in the PNG" equals
// the mesh colors' own evaluation within 8-bit rounding.
//
// Build and run:  build/examples/08_export [output directory]
// (no argument: a directory under the system's temporary directory).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/exchange/export.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

int main(int argc, char** argv) {
    namespace mc = meshcolors;
    try {
        const std::string dir =
            argc > 1 ? argv[1]
                     : (std::filesystem::temp_directory_path() / "meshcolors_08_export").string();
        std::filesystem::create_directories(dir);

        // 1. Mesh colors: the cube at R = 8, colored by position (8-bit colors).
        const mc::Cage cage =
            mc::io::read_cage(MESHCOLORS_DATA_DIR "/opensubdiv-shapes/catmark_cube.obj");
        const mc::subdiv::LimitSurface surface = mc::subdiv::LimitSurface::build(cage);
        const mc::ColorLayout layout = mc::ColorLayout::uniform(
            surface.topology(), 8, mc::Positioning::quad, surface.division());
        mc::MeshColors colors(layout, 3, mc::ColorType::u8);
        mc::fill(colors, mc::color_positions(cage, layout),
                 mc::builtin_fill("position", glm::vec3(-0.5f), glm::vec3(0.5f), 3));

        // 2. Pack the mesh color texture. 8-bit textures need TexelRange::unit (the
        //    default for u8 colors; float colors in [0, 1] must ask for it).
        mc::atlas::AtlasOptions packing;
        packing.range = mc::atlas::TexelRange::unit;
        const mc::atlas::MeshColorAtlas atlas = mc::atlas::pack_atlas(colors, packing);

        // 3. Export: cube.obj + cube.mtl + cube.png (one set), and cube.glb with every
        //    mip level (TEXCOORD_1 = t_delta for shaders, docs/atlas.md "Exporting").
        const std::string obj = dir + "/cube.obj";
        mc::exchange::export_obj(obj, cage, colors, atlas);
        mc::exchange::ExportOptions all;
        all.all_levels = true;
        const mc::exchange::ExportResult glb =
            mc::exchange::export_glb(dir + "/cube.glb", cage, colors, &surface, atlas, all);
        std::printf("wrote %s (+ .mtl, .png) and %s: %llu vertices, %llu triangles, %u levels\n",
                    obj.c_str(), glb.files[0].c_str(), (unsigned long long)glb.vertices,
                    (unsigned long long)glb.faces, glb.levels);

        // 4. What another tool does: read the `vt`s of each face, interpolate them
        //    bilinearly, sample the PNG bilinearly (texel centres at (i + 1/2) / W, v = 0 at
        //    the bottom row).
        std::vector<glm::vec2> vt;
        std::vector<std::vector<int>> face_vt;
        std::ifstream in(obj);
        for (std::string line; std::getline(in, line);) {
            std::istringstream s(line);
            std::string key;
            s >> key;
            if (key == "vt") {
                glm::vec2 t;
                s >> t.x >> t.y;
                vt.push_back(t);
            } else if (key == "f") {
                face_vt.emplace_back();
                for (std::string corner; s >> corner;)
                    face_vt.back().push_back(std::stoi(corner.substr(corner.find('/') + 1)) - 1);
            }
        }
        const mc::io::Image png = mc::io::read_image(dir + "/cube.png");
        auto texel = [&](int x, int y, int c) {  // y from the bottom row
            x = std::max(0, std::min(x, int(png.width) - 1));
            y = std::max(0, std::min(y, int(png.height) - 1));
            return png.at(uint32_t(x), png.height - 1 - uint32_t(y), uint32_t(c));
        };
        float worst = 0.0f;
        for (uint32_t f = 0; f < face_vt.size(); ++f)
            for (int i = 0; i <= 10; ++i)
                for (int j = 0; j <= 10; ++j) {
                    const float u = float(i) / 10.0f, v = float(j) / 10.0f;
                    const auto& c = face_vt[f];
                    const glm::vec2 uv = (1 - u) * (1 - v) * vt[size_t(c[0])] +
                                         u * (1 - v) * vt[size_t(c[1])] + u * v * vt[size_t(c[2])] +
                                         (1 - u) * v * vt[size_t(c[3])];
                    const float x = uv.x * float(png.width) - 0.5f,
                                y = uv.y * float(png.height) - 0.5f;
                    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
                    const float fx = x - float(x0), fy = y - float(y0);
                    const mc::FacePoint p{f, 0, u, v};
                    const std::vector<float> want =
                        mc::evaluate(colors, mc::Span<const mc::FacePoint>(&p, 1));
                    for (int ch = 0; ch < 3; ++ch) {
                        const float b =
                            texel(x0, y0, ch) + fx * (texel(x0 + 1, y0, ch) - texel(x0, y0, ch));
                        const float t = texel(x0, y0 + 1, ch) +
                                        fx * (texel(x0 + 1, y0 + 1, ch) - texel(x0, y0 + 1, ch));
                        worst = std::max(worst, std::fabs(b + fy * (t - b) - want[size_t(ch)]));
                    }
                }
        std::printf(
            "largest difference between the OBJ's texture lookup and the mesh colors "
            "over %zu faces x 121 points: %.2f/255\n",
            face_vt.size(), double(worst) * 255.0);
        return worst <= 1.0f / 255.0f ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "08_export: %s\n", e.what());
        return 1;
    }
}
