// A render mesh coarser than the color lattice (TessellationOptions::max_cells) draws the
// same texels: the 4D coordinates are affine on each block, so a grid of a few cells per
// face interpolates them as the lattice's grid does. Checked on quads (Catmull-Clark), on
// triangles (Loop, the spot cow on its cage) and on divided faces, with 1 and 2 cells per
// face side: every interior pixel of the coarse render matches the CPU evaluation at its
// own face point (the golden tolerance). Its image matches the lattice mesh's image within
// a stated tolerance where the coarse triangles follow the surface: exactly on planar
// cage polygons (the cow), and within the chords' deviation on a torus of many small faces
// under Catmull-Clark (what the coarse mesh is for: many faces, each a few pixels). On a
// cage of a few large faces (the cube, 32 torus faces) 1 or 2 cells per face are visibly
// faceted; only the texel check applies there.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "../../bench/bench_torus.hpp"
#include "fixtures.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

using testing::Scene;

constexpr double kTolerance = 2.0 / 255.0;  // the gpu-vs-cpu tests' golden tolerance
/// The coarse image against the lattice mesh's: at most this fraction of the pixels
/// covered by either differ in coverage or face, and the mean color difference over the
/// pixels interior to the same face in both is at most kMeanTolerance (the pixels there
/// see the same face a fraction of a texel apart where the chords leave the surface).
struct ImageTolerance {
    double coverage;  ///< fraction of the covered pixels
    double mean;      ///< mean |difference| per channel
};

RenderResult draw(const RenderMesh& mesh, const atlas::MeshColorAtlas& atlas, const View& view) {
    return testing::render_with_atlas(mesh, atlas, TextureFilter::bilinear, view, 256);
}

struct Model {
    const char* name;
    const char* file;
    std::optional<subdiv::Scheme> scheme;
    uint32_t resolution;
    const char* fill;  // "position" on triangles (see gpu_vs_cpu_test.cpp), else "noise"
    View view;
    std::optional<ImageTolerance> against_lattice;  ///< with 2 cells per face side
};

TEST(CoarseMesh, DrawsTheTexelsOfTheLatticeMesh) {
    const Model models[] = {
        {"catmark_torus", "opensubdiv-shapes/catmark_torus.obj", subdiv::Scheme::catmark, 16,
         "noise", View{30.0, 35.0, 0.0}, std::nullopt},
        {"catmark_nonquads", "opensubdiv-shapes/catmark_nonquads.obj", subdiv::Scheme::catmark, 8,
         "noise", View{}, std::nullopt},
        {"loop_cube", "opensubdiv-shapes/loop_cube.obj", subdiv::Scheme::loop, 8, "position",
         View{}, std::nullopt},
        {"spot_cow", "spot/cow.obj", std::nullopt, 4, "position", View{60.0, 10.0, 1.6},
         ImageTolerance{0.002, 0.1 / 255.0}},
        {"torus 64x32", nullptr, subdiv::Scheme::catmark, 8, "noise", View{30.0, 35.0, 0.0},
         ImageTolerance{0.015, 0.5 / 255.0}},
    };
    for (const Model& m : models) {
        SCOPED_TRACE(m.name);
        // No file: 64 x 32 torus quads, each face some 8 pixels across at 256^2.
        Scene scene = testing::make_scene(
            m.file ? io::read_cage(testing::data_path(m.file)) : bench::torus_cage(64, 32),
            m.scheme, m.resolution, m.fill);
        atlas::AtlasOptions unit;
        unit.range = atlas::TexelRange::unit;
        testing::repack(scene, unit);
        const RenderResult fine = draw(scene.mesh, scene.atlas, m.view);
        for (uint32_t cells : {1u, 2u}) {
            SCOPED_TRACE(std::to_string(cells) + " cells per face side");
            TessellationOptions options;
            options.max_cells = cells;
            const RenderMesh coarse =
                tessellate(scene.cage, scene.colors.layout(),
                           scene.surface ? &*scene.surface : nullptr, &scene.atlas, options);
            ASSERT_LT(coarse.vertices.size(), scene.mesh.vertices.size());
            const RenderResult image = draw(coarse, scene.atlas, m.view);
            // Every interior pixel: the texels of its own face point.
            const auto cmp = testing::compare_with_cpu(scene, image, 0, kTolerance, true);
            EXPECT_GT(cmp.compared, 1000u);
            EXPECT_EQ(cmp.over_tolerance, 0u) << "worst " << cmp.worst_evaluate * 255 << "/255";
            EXPECT_LE(cmp.worst_atlas, kTolerance) << "worst " << cmp.worst_atlas * 255 << "/255";
            // Against the lattice mesh's image.
            uint64_t covered = 0, differ = 0, same_face = 0;
            double sum = 0.0;
            for (uint32_t y = 0; y < fine.id.height; ++y)
                for (uint32_t x = 0; x < fine.id.width; ++x) {
                    const float a = fine.id.at(x, y, 0), b = image.id.at(x, y, 0);
                    if (a == 0.0f && b == 0.0f) continue;
                    ++covered;
                    if (a != b || fine.id.at(x, y, 1) != image.id.at(x, y, 1)) {
                        ++differ;
                        continue;
                    }
                    if (!testing::interior_pixel(fine.id, x, y) ||
                        !testing::interior_pixel(image.id, x, y))
                        continue;
                    ++same_face;
                    for (uint32_t c = 0; c < 3; ++c)
                        sum += std::fabs(fine.color.at(x, y, c) - image.color.at(x, y, c)) / 3.0;
                }
            const double mean = same_face ? sum / double(same_face) : 1.0;
            EXPECT_GT(same_face, 1000u);
            if (m.against_lattice && cells == 2) {
                EXPECT_LE(double(differ), m.against_lattice->coverage * double(covered));
                EXPECT_LE(mean, m.against_lattice->mean) << "mean " << mean * 255 << "/255";
            }
            std::printf(
                "[ coarse ] %s, %u cells: %zu vertices (lattice %zu), %llu of %llu covered "
                "pixels differ in coverage or face, mean |difference| %.2f/255 over %llu, "
                "worst %.2f/255 against evaluate\n",
                m.name, cells, coarse.vertices.size(), scene.mesh.vertices.size(),
                (unsigned long long)differ, (unsigned long long)covered, mean * 255,
                (unsigned long long)same_face, cmp.worst_evaluate * 255);
        }
    }
}

}  // namespace
}  // namespace meshcolors::gl
