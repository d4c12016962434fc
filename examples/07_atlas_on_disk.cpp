// Example 07: a mesh color texture as a file that another program can draw.
//
// pack_atlas gives a MeshColorAtlas in memory; write_atlas_directory turns it into a
// directory that carries everything needed to draw it (docs/atlas.md, "On disk"):
//   atlas.mca         block table, layout, scheme, texel format, corner coordinates
//   cage.obj          the cage the colors live on
//   level<N>.png|exr  one ordinary 2D texture per mip level
// This is what `meshcolors pack` writes and `meshcolors render --atlas DIR` draws.
//
// The example packs the spot cow's procedural colors (R = 8, 8-bit), writes the directory,
// then plays the other program: it reads the directory back (read_atlas_directory: no
// .mcol, no repacking) and looks colors up the way any renderer would, from the corner
// coordinates of each face interpolated over the face (barycentric on triangles) and a
// bilinear fetch of the level-0 texture with the GL rule (texel centres at i + 1/2). At
// every lattice point that reproduces the mesh colors' own evaluation within 8-bit
// rounding; it returns non-zero when it does not.
//
// Build and run:  build/examples/07_atlas_on_disk [output directory]
// (no argument: a directory under the system's temporary directory).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace mc = meshcolors;

namespace {

// The GL bilinear rule on one level: texel-space position (x, y), texel centres at
// (i + 1/2, j + 1/2), clamped to the edge, row 0 at the bottom.
void bilinear(const mc::atlas::AtlasLevel& level, uint32_t channels, float x, float y, float* out) {
    const float fx = x - 0.5f, fy = y - 0.5f;
    const float x0 = std::floor(fx), y0 = std::floor(fy);
    const float ax = fx - x0, ay = fy - y0;
    auto texel = [&](float tx, float ty, uint32_t c) {
        const uint32_t ix = uint32_t(std::clamp(tx, 0.0f, float(level.width - 1)));
        const uint32_t iy = uint32_t(std::clamp(ty, 0.0f, float(level.height - 1)));
        return level.texels[(size_t(iy) * level.width + ix) * channels + c];
    };
    for (uint32_t c = 0; c < channels; ++c)
        out[c] = (1 - ax) * (1 - ay) * texel(x0, y0, c) + ax * (1 - ay) * texel(x0 + 1, y0, c) +
                 (1 - ax) * ay * texel(x0, y0 + 1, c) + ax * ay * texel(x0 + 1, y0 + 1, c);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string dir =
            argc > 1 ? argv[1]
                     : (std::filesystem::temp_directory_path() / "meshcolors_07_atlas").string();
        std::filesystem::create_directories(dir);

        // 1. Colors on the cow: a smooth pattern of each lattice site's cage position.
        const mc::Cage cage = mc::io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj");
        auto topology = std::make_shared<const mc::Topology>(cage.topology());
        const mc::ColorLayout layout = mc::ColorLayout::uniform(topology, 8);
        mc::MeshColors colors(layout, 3, mc::ColorType::u8);
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            const glm::vec3 p =
                mc::cage_position(cage, layout, layout.site_point(layout.locate(i)));
            const float rgb[3] = {0.5f + 0.5f * std::sin(9.0f * p.x),
                                  0.5f + 0.5f * std::sin(9.0f * p.y + 1.0f),
                                  0.5f + 0.5f * std::sin(9.0f * p.z + 2.0f)};
            colors.colors().set_color(i, rgb);
        }

        // 2. Pack and describe. The description records what drawing needs besides the
        //    texels: the layout, the scheme (here Loop: the cow is all triangles), and the
        //    texel format, which follows the data (8-bit colors: 8-bit PNG levels).
        const mc::atlas::AtlasOptions options;
        const mc::atlas::MeshColorAtlas packed = mc::atlas::pack_atlas(colors, options);
        mc::atlas::AtlasDescription description =
            mc::atlas::describe_atlas(packed, colors, options, mc::atlas::LevelFormat::u8);
        description.scheme = "loop";

        // 3. Write every file as one set: all of them appear, or (on an error) none.
        {
            mc::AtomicFileSet files;
            mc::atlas::write_atlas_directory(dir, cage, description, files);
            files.commit();
        }
        std::printf("wrote %s: %zu levels, level 0 %ux%u, %zu blocks\n", dir.c_str(),
                    packed.levels.size(), packed.width(0), packed.height(0), packed.blocks.size());

        // 4. The other program: everything from the directory alone.
        const mc::atlas::AtlasDirectory back = mc::atlas::read_atlas_directory(dir);
        const mc::atlas::MeshColorAtlas& atlas = back.description.atlas;
        std::printf("read back: %u faces, scheme %s, %u channels\n", back.topology->num_faces(),
                    back.description.scheme.c_str(), atlas.channels);

        // 5. Look colors up as a renderer does. A triangle's corner coordinates (corner k at
        //    face point (0,0), (1,0), (0,1)) are interpolated barycentrically; at level 0 the
        //    texel position is ts + td. Compare with the mesh colors at every lattice point
        //    of every 50th face: 8-bit levels are within half a step (0.5/255) of them.
        float worst = 0.0f;
        for (uint32_t f = 0; f < back.topology->num_faces(); f += 50) {
            mc::atlas::TexCoord4 corner[3];
            const mc::FacePoint corners[3] = {{f, 0, 0, 0}, {f, 0, 1, 0}, {f, 0, 0, 1}};
            for (int k = 0; k < 3; ++k) corner[k] = atlas.coordinate(corners[k]);
            const uint32_t R = back.layout.face_resolution(f);
            for (uint32_t j = 0; j <= R; ++j) {
                for (uint32_t i = 0; i + j <= R; ++i) {
                    const float u = float(i) / float(R), v = float(j) / float(R);
                    const glm::vec2 t = (1 - u - v) * (corner[0].ts + corner[0].td) +
                                        u * (corner[1].ts + corner[1].td) +
                                        v * (corner[2].ts + corner[2].td);
                    float fetched[3], mesh[3];
                    bilinear(atlas.levels[0], atlas.channels, t.x, t.y, fetched);
                    const mc::FacePoint p{f, 0, u, v};
                    mc::evaluate(colors, mc::Span<const mc::FacePoint>(&p, 1), mc::Filter::linear,
                                 mesh);
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(worst, std::fabs(fetched[c] - mesh[c]));
                }
            }
        }
        std::printf("largest difference at lattice points: %.6f (8-bit half step %.6f)\n", worst,
                    0.5f / 255.0f);
        if (worst > 0.5f / 255.0f + 1e-5f) {
            std::fprintf(stderr,
                         "07_atlas_on_disk: the atlas read back does not reproduce the "
                         "mesh colors\n");
            return 1;
        }
        return 0;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "07_atlas_on_disk: %s\n", e.what());
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {
        std::fprintf(stderr, "07_atlas_on_disk: %s\n", e.what());
        return 1;
    }
}
