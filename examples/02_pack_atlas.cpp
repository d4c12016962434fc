// Example 02: mesh colors as GPU textures (a mesh color texture atlas).
//
// A GPU filters ordinary 2D textures. To draw mesh colors at texture speed, pack_atlas
// copies them into one 2D texture per mip level: every triangle pair (or quad) becomes a
// (B+1) x (B+1) block of texels, neighbouring blocks share their common edge's texel
// column (and, in ribbons where the faces form a regular grid, their common texel rows),
// and each render vertex gets a 4D texture coordinate (ts, td) whose texel
// coordinate at mip level l is ts / 2^l + td. This example colors the spot cow (5856
// triangles) with a procedural pattern at resolution R = 8, packs it, prints the
// statistics of every level and writes each level as a PNG.
//
// Build and run:  build/examples/02_pack_atlas [output directory]
// (no argument: a directory under the system's temporary directory).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"

int main(int argc, char** argv) {
    namespace mc = meshcolors;
    try {
        const std::string out_dir =
            argc > 1
                ? argv[1]
                : (std::filesystem::temp_directory_path() / "meshcolors_02_pack_atlas").string();
        std::filesystem::create_directories(out_dir);

        // 1. The cage and a layout of R = 8 on every triangle (vertex, 7 colors per edge, 21
        //    inside each triangle).
        const mc::Cage cage = mc::io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj");
        auto topology = std::make_shared<const mc::Topology>(cage.topology());
        const mc::ColorLayout layout = mc::ColorLayout::uniform(topology, 8);

        // 2. Colors: a smooth pattern of the 3D position of every color's lattice site
        //    (a face point, mapped to the cage: (1-u-v) p0 + u p1 + v p2).
        mc::MeshColors colors(layout, 3, mc::ColorType::u8);
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            const mc::FacePoint fp = layout.site_point(layout.locate(i));
            auto corner = [&](uint32_t k) {
                return cage.positions[topology->face_vertex(fp.face, k)];
            };
            const glm::vec3 p =
                (1.0f - fp.u - fp.v) * corner(0) + fp.u * corner(1) + fp.v * corner(2);
            const float rgb[3] = {0.5f + 0.5f * std::sin(9.0f * p.x),
                                  0.5f + 0.5f * std::sin(9.0f * p.y + 1.0f),
                                  0.5f + 0.5f * std::sin(9.0f * p.z + 2.0f)};
            colors.colors().set_color(i, rgb);
        }

        // 3. Pack. Every level is filled from the mesh colors' own mip-map (filtered on the
        //    mesh, never by shrinking the image, which would mix unrelated faces).
        //    Shelves of at most 1024 texels make a picture that fits a page (GPUs take 4096
        //    or more, the default).
        mc::atlas::AtlasOptions options;
        options.max_width = 1024;
        const mc::atlas::MeshColorAtlas atlas = mc::atlas::pack_atlas(colors, options);
        std::printf("spot cow: %u triangles, %zu blocks, %u strips\n", topology->num_faces(),
                    atlas.blocks.size(), atlas.strips);
        for (uint32_t l = 0; l < atlas.levels.size(); ++l) {
            const mc::atlas::AtlasLevelStats& s = atlas.stats[l];
            std::printf("  level %u: %5u x %-3u texels %7llu  colors %7llu  waste %4.1f%%\n", l,
                        s.width, s.height, static_cast<unsigned long long>(s.texels),
                        static_cast<unsigned long long>(s.unique_colors), 100.0 * s.waste);
            // 4. Images: AtlasLevel rows are bottom-up for OpenGL; files want top-down.
            mc::io::Image image;
            image.width = s.width;
            image.height = s.height;
            image.channels = 3;
            image.pixels = mc::atlas::level_top_down(atlas, l);
            const std::string path = out_dir + "/cow_atlas_level" + std::to_string(l) + ".png";
            mc::io::write_image(path, image);
        }
        std::printf("levels written to %s\n", out_dir.c_str());

        // 5. What a GPU's bilinear filter returns at a face point equals the mesh colors at
        //    every lattice point (and along every edge): check a few lattice points.
        bool ok = atlas.stats[0].waste <= 0.15;
        for (uint32_t f = 0; f < topology->num_faces(); f += 97) {
            const mc::FacePoint p{f, 0, 0.25f, 0.5f};
            float gpu[3], mesh[3];
            mc::atlas::sample_atlas(atlas, p, 0, gpu);
            mc::evaluate(colors, mc::Span<const mc::FacePoint>(&p, 1), mc::Filter::linear, mesh);
            for (int c = 0; c < 3; ++c) ok = ok && std::fabs(gpu[c] - mesh[c]) < 1e-5f;
        }
        if (!ok) {
            std::fprintf(stderr, "02_pack_atlas: the atlas does not reproduce the mesh colors\n");
            return 1;
        }
        return 0;
    } catch (const meshcolors::Error& e) {
        std::fprintf(stderr, "02_pack_atlas: %s\n", e.what());
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {
        std::fprintf(stderr, "02_pack_atlas: %s\n", e.what());
        return 1;
    }
}
