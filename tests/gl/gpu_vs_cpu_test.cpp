// GPU renders of mesh color textures against the CPU evaluation of the mesh colors at each
// pixel's face point (from the ID pass). Pixels whose 3x3 neighbourhood touches another
// face, sub-face or the background are left out: there the pixel's color and its ID come
// from different triangles (silhouette and edge aliasing), not from a filtering error.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/resample.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

using testing::Scene;

constexpr double kTolerance = 2.0 / 255.0;

struct Case {
    std::string name;
    std::string file;
    std::optional<subdiv::Scheme> scheme;
    uint32_t resolution;
    /// "noise" for quad lattices. Triangle blocks are filtered bilinearly by the GPU where
    /// the mesh colors interpolate linearly per lattice triangle: the two agree on edges
    /// and for locally linear colors, so cages with triangles use "position" (linear on
    /// each face), checked on every pixel, paired and lone triangles included;
    /// sample_atlas (the GPU's emulation) is checked with "noise" for all.
    std::string fill;
    View view;
    uint32_t size;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

void expect_matches_cpu(Scene& scene, const std::string& what, TexelFormat format,
                        View view = View{}, uint32_t size = 200, bool check_evaluate = true) {
    // 8-bit textures need every texel in [0, 1] (TexelRange::unit); float textures hold
    // the exact interpolated texels (TexelRange::unbounded).
    atlas::AtlasOptions atlas_options;
    atlas_options.range =
        format == TexelFormat::rgba8 ? atlas::TexelRange::unit : atlas::TexelRange::unbounded;
    // The layout depends on the range (a lone triangle's diagonal): tessellate again.
    testing::repack(scene, atlas_options);
    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    renderer.set_atlas(scene.atlas, format);
    RenderOptions options;
    options.width = options.height = size;
    options.view = view;
    options.filter = TextureFilter::bilinear;
    options.id_pass = true;
    const RenderResult render = renderer.render(options);
    const auto cmp =
        testing::compare_with_cpu(scene, render, 0, kTolerance, format == TexelFormat::rgba8);
    SCOPED_TRACE(what + (format == TexelFormat::rgba8 ? " rgba8" : " rgba32f"));
    EXPECT_GT(cmp.compared, 1000u) << "too few interior pixels to mean anything";
    if (check_evaluate)
        EXPECT_EQ(cmp.over_tolerance, 0u)
            << "worst |GPU - evaluate| = " << cmp.worst_evaluate * 255 << "/255";
    EXPECT_LE(cmp.worst_atlas, kTolerance)
        << "worst |GPU - sample_atlas| = " << cmp.worst_atlas * 255 << "/255";
    std::printf(
        "[ gpu-cpu ] %s: %llu pixels compared, worst %.2f/255 (evaluate), %.2f/255 "
        "(sample_atlas); against evaluate: %llu pixels on paired triangles, worst %.2f/255, "
        "%llu on shifted lone triangles, worst %.2f/255\n",
        what.c_str(), (unsigned long long)cmp.compared, cmp.worst_evaluate * 255,
        cmp.worst_atlas * 255, (unsigned long long)cmp.paired_triangle_pixels,
        cmp.worst_paired_evaluate * 255, (unsigned long long)cmp.shifted_triangle_pixels,
        cmp.worst_shifted_evaluate * 255);
}

class GpuVsCpu : public ::testing::TestWithParam<Case> {};

TEST_P(GpuVsCpu, BilinearMatchesEvaluation) {
    const Case& c = GetParam();
    Scene scene = testing::make_scene(testing::data_path(c.file), c.scheme, c.resolution, c.fill);
    for (TexelFormat format : {TexelFormat::rgba8, TexelFormat::rgba32f}) {
        expect_matches_cpu(scene, c.name + " (" + c.fill + ")", format, c.view, c.size);
    }
    if (c.fill != "noise") {
        Scene noisy =
            testing::make_scene(testing::data_path(c.file), c.scheme, c.resolution, "noise");
        expect_matches_cpu(noisy, c.name + " (noise, against sample_atlas)", TexelFormat::rgba32f,
                           c.view, c.size, false);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Cages, GpuVsCpu,
    ::testing::Values(Case{"quads_catmark_cube", "opensubdiv-shapes/catmark_cube.obj",
                           subdiv::Scheme::catmark, 8, "noise", View{}, 200},
                      Case{"triangles_spot_cow", "spot/cow.obj", std::nullopt, 4, "position",
                           View{60.0, 10.0, 1.6}, 512},
                      Case{"triangles_loop_cow", "spot/cow.obj", subdiv::Scheme::loop, 4,
                           "position", View{60.0, 10.0, 1.6}, 512},
                      Case{"ngons_catmark_nonquads", "opensubdiv-shapes/catmark_nonquads.obj",
                           subdiv::Scheme::catmark, 8, "noise", View{}, 256},
                      Case{"ngons_bilinear_nonquads1_cage",
                           "opensubdiv-shapes/bilinear_nonquads1.obj", std::nullopt, 8, "position",
                           View{}, 256}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

TEST(GpuVsCpu, NonUniformResolutions) {
    Scene scene = testing::make_scene(testing::data_path("opensubdiv-shapes/catmark_cube.obj"),
                                      subdiv::Scheme::catmark, 4, "noise");
    scene.colors = set_face_resolution(scene.colors, 0, 16);
    scene.colors = set_face_resolution(scene.colors, 2, 1);
    scene.colors = set_face_resolution(scene.colors, 4, 8);
    testing::repack(scene);
    for (TexelFormat format : {TexelFormat::rgba8, TexelFormat::rgba32f}) {
        expect_matches_cpu(scene, "non-uniform catmark_cube", format, View{30.0, 35.0, 0.0});
        expect_matches_cpu(scene, "non-uniform catmark_cube (back)", format,
                           View{210.0, -35.0, 0.0});
    }
}

TEST(GpuVsCpu, TwoDimensionalTextureMatchesBilinearLookup) {
    // The 2D path: the cow's own texture at level 0 against a CPU bilinear lookup at the
    // pixel's UV (the cage's UVs interpolated at the ID pass's face point).
    const Cage cage = io::read_cage(testing::spot_cow());
    const Topology topology = cage.topology();
    const io::Image texture = io::read_image(testing::data_path("spot/cow_texture.png"));
    Scene scene = testing::make_scene(testing::spot_cow(), std::nullopt, 2, "noise");
    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    renderer.set_texture(texture.width, texture.height, texture.channels, texture.pixels.data(),
                         TexelFormat::rgba32f);
    RenderOptions options;
    options.width = options.height = 256;
    options.view.distance = 1.4;  // close: magnified, level 0
    options.texture = TextureKind::texture_2d;
    options.filter = TextureFilter::bilinear;
    options.id_pass = true;
    const RenderResult render = renderer.render(options);
    uint64_t compared = 0, over = 0;
    double worst = 0.0;
    auto texel = [&](int x, int y, uint32_t c) {  // y counted from the bottom, repeat wrap
        x = ((x % int(texture.width)) + int(texture.width)) % int(texture.width);
        y = ((y % int(texture.height)) + int(texture.height)) % int(texture.height);
        return texture.at(uint32_t(x), texture.height - 1 - uint32_t(y), c);
    };
    for (uint32_t y = 0; y < render.id.height; ++y) {
        for (uint32_t x = 0; x < render.id.width; ++x) {
            if (!testing::interior_pixel(render.id, x, y)) continue;
            const FacePoint p = testing::pixel_point(scene, render.id, x, y);
            const uint32_t o = topology.face_offset(p.face);
            const glm::vec2 uv = (1.0f - p.u - p.v) * cage.uvs[cage.uv_indices[o]] +
                                 p.u * cage.uvs[cage.uv_indices[o + 1]] +
                                 p.v * cage.uvs[cage.uv_indices[o + 2]];
            const double tx = double(uv.x) * texture.width - 0.5;
            const double ty = double(uv.y) * texture.height - 0.5;
            const int x0 = int(std::floor(tx)), y0 = int(std::floor(ty));
            const double fx = tx - x0, fy = ty - y0;
            double diff = 0.0;
            for (uint32_t c = 0; c < 3; ++c) {
                const double expected =
                    (1 - fy) * ((1 - fx) * texel(x0, y0, c) + fx * texel(x0 + 1, y0, c)) +
                    fy * ((1 - fx) * texel(x0, y0 + 1, c) + fx * texel(x0 + 1, y0 + 1, c));
                diff = std::max(diff, std::fabs(render.color.at(x, y, c) - expected));
            }
            worst = std::max(worst, diff);
            over += diff > kTolerance;
            ++compared;
        }
    }
    EXPECT_GT(compared, 5000u);
    EXPECT_EQ(over, 0u) << "worst " << worst * 255 << "/255";
}

}  // namespace
}  // namespace meshcolors::gl
