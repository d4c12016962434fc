// Example 15: an atlas larger than one texture, in pages (UDIM tiles / a texture array).
//
// A GPU texture has a largest size (GL_MAX_TEXTURE_SIZE: 16384 x 16384 on most hardware).
// A hero asset's mesh color texture can be larger, so AtlasOptions::max_height (with
// max_width) makes the packer open a new page whenever the next shelf of blocks would rise
// above the page: every block lies on one page (AtlasBlock::page), on every mip level, and a
// face point's 4D coordinate names its page too (TexCoord4::page). The GL renderer uploads
// the pages as the layers of one 2D array texture; `meshcolors export` writes them as UDIM
// tiles NAME.1001.png, NAME.1002.png, ... (docs/atlas.md, "Pages").
//
// The example packs the spot cow (R = 8, 8-bit) into pages of 128 x 128 texels the way
// `meshcolors pack --page-size 128` does when memory matters: place_atlas decides where
// every block goes without filling a texel, then each level's pages are filled and written
// one at a time (fill_atlas_page, write_atlas_page), so only one page of texels is held.
// It reads the directory back and checks that looking colors up on the pages gives what
// the single-page atlas gives, and the mesh colors themselves at lattice points; it returns
// non-zero when it does not.
//
// Build and run:  build/examples/15_atlas_pages [output directory]
// (no argument: a directory under the system's temporary directory).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace mc = meshcolors;

int main(int argc, char** argv) {
    try {
        const std::string dir =
            argc > 1 ? argv[1]
                     : (std::filesystem::temp_directory_path() / "meshcolors_15_pages").string();
        std::filesystem::create_directories(dir);

        // 1. Colors on the cow: the built-in "position" fill (each lattice site's cage
        //    position as a color), as `meshcolors new --fill position` makes them.
        const mc::Cage cage = mc::io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj");
        auto topology = std::make_shared<const mc::Topology>(cage.topology());
        const mc::ColorLayout layout = mc::ColorLayout::uniform(topology, 8);
        mc::MeshColors colors(layout, 3, mc::ColorType::u8);
        mc::fill_on_cage(colors, cage, mc::builtin_fill("position", cage, 3));

        // 2. The placement alone, in pages of at most 128 x 128 texels at level 0.
        mc::atlas::AtlasOptions options;
        options.max_width = 128;
        options.max_height = 128;
        const mc::atlas::MeshColorAtlas placed = mc::atlas::place_atlas(colors, options);
        std::printf("%zu blocks on %u pages of %ux%u texels (level 0), %zu levels\n",
                    placed.blocks.size(), placed.pages, placed.width(0), placed.height(0),
                    placed.levels.size());

        // 3. Level by level (each level's mesh colors filtered on the mesh from the level
        //    above), page by page: fill one page, write it, reuse the buffer.
        mc::atlas::AtlasDescription description =
            mc::atlas::describe_atlas(placed, colors, options, mc::atlas::LevelFormat::u8);
        description.scheme = "loop";
        {
            mc::AtomicFileSet files;  // all files appear together, or none
            mc::MeshColors level = colors;
            std::vector<float> page;
            for (uint32_t l = 0; l < placed.levels.size(); ++l) {
                if (l > 0) level = mc::downsample(level);
                for (uint32_t p = 0; p < placed.pages; ++p) {
                    mc::atlas::fill_atlas_page(level, placed, l, p, page);
                    mc::atlas::write_atlas_page(dir, description, l, p, page.data(), files);
                }
            }
            mc::atlas::write_atlas_index(dir, cage, description, files);
            files.commit();
        }
        std::printf(
            "wrote %s: %s ... %s\n", dir.c_str(),
            mc::atlas::level_file_name(0, mc::atlas::LevelFormat::u8, 0, placed.pages).c_str(),
            mc::atlas::level_file_name(0, mc::atlas::LevelFormat::u8, placed.pages - 1,
                                       placed.pages)
                .c_str());

        // 4. Read it back and look colors up on the pages (each point on its own page, as a
        //    texture array's layer), against the single-page atlas and the mesh colors.
        const mc::atlas::AtlasDirectory back = mc::atlas::read_atlas_directory(dir);
        const mc::atlas::MeshColorAtlas& paged = back.description.atlas;
        mc::atlas::AtlasOptions one_page;  // the default: one page
        const mc::atlas::MeshColorAtlas single = mc::atlas::pack_atlas(colors, one_page);
        float worst_single = 0.0f, worst_mesh = 0.0f;
        for (uint32_t f = 0; f < back.topology->num_faces(); f += 25) {
            for (uint32_t j = 0; j <= 8; ++j) {
                for (uint32_t i = 0; i + j <= 8; ++i) {
                    const mc::FacePoint p{f, 0, float(i) / 8.0f, float(j) / 8.0f};
                    float a[3], b[3], mesh[3];
                    mc::atlas::sample_atlas(paged, p, 0, a);
                    mc::atlas::sample_atlas(single, p, 0, b);
                    mc::evaluate(colors, mc::Span<const mc::FacePoint>(&p, 1), mc::Filter::linear,
                                 mesh);
                    for (int c = 0; c < 3; ++c) {
                        worst_single = std::max(worst_single, std::fabs(a[c] - b[c]));
                        worst_mesh = std::max(worst_mesh, std::fabs(a[c] - mesh[c]));
                    }
                }
            }
        }
        // 8-bit PNG pages hold every u8 color exactly (texels are multiples of 1/255).
        std::printf("lattice points: pages vs one page %.6f, pages vs mesh colors %.6f\n",
                    worst_single, worst_mesh);
        if (placed.pages < 2 || worst_single > 1e-5f || worst_mesh > 1e-5f) {
            std::fprintf(stderr, "15_atlas_pages: the pages do not reproduce the mesh colors\n");
            return 1;
        }
        return 0;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "15_atlas_pages: %s\n", e.what());
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {
        std::fprintf(stderr, "15_atlas_pages: %s\n", e.what());
        return 1;
    }
}
