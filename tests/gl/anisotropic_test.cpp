// Anisotropic filtering of mesh color textures at a grazing view, against an Embree
// reference supersampled 64 times per pixel (8 x 8 rays, level-0 bilinear mesh colors: what
// the pixel's footprint really averages): anisotropic samples along the footprint's major
// axis come closer to it (PSNR) than isotropic trilinear, which blurs along the minor axis
// too; and the samples stay on their own face, so colors do not jump across face borders
// more than inside faces. Planar cages (quads under the bilinear scheme, triangles under
// Loop), so the view really grazes; a smooth pattern, so that any jump at an edge is the
// filter's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "edge_jumps.hpp"
#include "fixtures.hpp"
#include "meshcolors/bake/unbake.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/rt/render.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/rt/shading.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

constexpr uint32_t kWidth = 160, kHeight = 120;
const View kGrazing{20.0, 7.0, 1.1};  // low over the plane: footprints 5-30x longer than wide

/// data/plane/bilinear_plane.obj (8 x 8 quads on y = 0), or each of its quads split into
/// two triangles (UVs too).
Cage plane(bool triangles) {
    Cage quads = io::read_cage(testing::data_path("plane/bilinear_plane.obj"));
    if (!triangles) return quads;
    Cage cage = quads;
    cage.name = "plane_triangles";
    cage.face_sizes.clear();
    cage.face_vertices.clear();
    for (size_t f = 0; f < quads.face_sizes.size(); ++f) {
        const uint32_t* q = &quads.face_vertices[4 * f];
        cage.face_sizes.insert(cage.face_sizes.end(), {3, 3});
        cage.face_vertices.insert(cage.face_vertices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    }
    cage.uv_indices.clear();
    for (size_t f = 0; f < quads.face_sizes.size() && quads.has_uvs(); ++f) {
        const uint32_t* q = &quads.uv_indices[4 * f];
        cage.uv_indices.insert(cage.uv_indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    }
    return cage;
}

/// Smooth stripes in x and z, about 10 periods across the plane: well resolved by the
/// lattice (R = 32: 25 lattice intervals a period), far finer than a pixel near the horizon.
void stripes(const glm::vec3& p, float* out) {
    const float a = std::sin(31.0f * p.x), b = std::sin(29.0f * p.z);
    out[0] = 0.5f + 0.4f * a;
    out[1] = 0.5f + 0.4f * b;
    out[2] = 0.5f + 0.2f * a * b;
}

testing::Scene plane_scene(bool triangles) {
    testing::Scene scene;
    scene.cage = plane(triangles);
    subdiv::SurfaceOptions options;
    options.scheme = triangles ? subdiv::Scheme::loop : subdiv::Scheme::bilinear;
    scene.surface.emplace(subdiv::LimitSurface::build(scene.cage, options));
    scene.topology = scene.surface->topology();
    const ColorLayout layout = ColorLayout::uniform(scene.topology, 32, Positioning::quad,
                                                    subdiv::face_division(options.scheme));
    scene.colors = MeshColors(layout, 3, ColorType::u8);
    fill(scene.colors, scene.surface->color_positions(layout), stripes);
    testing::repack(scene);
    return scene;
}

/// PSNR (bake::psnr) of `image` against `reference` over the pixels both cover entirely
/// (the GL ID pass names a face, every reference sample hit), RGB.
double psnr(const RenderImage& image, const RenderImage& id, const rt::RenderResult& reference,
            uint64_t* pixels) {
    std::vector<uint8_t> mask(size_t(image.width) * image.height);
    for (size_t i = 0; i < mask.size(); ++i)
        mask[i] = id.pixels[4 * i] > 0.0f && reference.rgba[4 * i + 3] >= 1.0f;
    *pixels = uint64_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
    const io::Image gl{image.width, image.height, 4, image.pixels};
    const io::Image ref{reference.width, reference.height, 4, reference.rgba};
    return bake::psnr(gl, ref, mask, 3);
}

/// The lower half of an image's rows (the near half of the floor).
RenderImage near_half(const RenderImage& image) {
    RenderImage half = image;
    half.height = image.height / 2;
    const size_t row = size_t(image.width) * image.channels;
    half.pixels.assign(image.pixels.end() - std::ptrdiff_t(half.height * row), image.pixels.end());
    return half;
}

class Anisotropic : public ::testing::TestWithParam<bool> {};

TEST_P(Anisotropic, CloserToTheSupersampledReferenceThanTrilinearAndSeamFree) {
    const bool triangles = GetParam();
    const testing::Scene scene = plane_scene(triangles);

    const rt::Scene rt_scene = rt::Scene::build(scene.cage, *scene.surface, {});
    rt::RenderOptions ro;
    ro.width = kWidth;
    ro.height = kHeight;
    ro.view = kGrazing;
    ro.filter = TextureFilter::bilinear;  // level 0: the colors themselves
    ro.lighting = rt::Lighting{1.0f, 0.0f};
    ro.samples_per_axis = 8;
    const rt::RenderResult reference = rt::render(
        rt_scene, rt::ColorSource::from_mesh_colors(std::make_shared<MeshColors>(scene.colors)),
        ro);

    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    renderer.set_atlas(scene.atlas, TexelFormat::rgba8);
    RenderOptions options;
    options.width = kWidth;
    options.height = kHeight;
    options.view = kGrazing;
    options.filter = TextureFilter::trilinear;
    options.id_pass = true;
    // The seam metric (edge_jumps.hpp) along the projected cage edges, and inside faces for
    // comparison, on the near half of the image: towards the horizon pixels cover many
    // texels, the stripes alias and neighbouring pixels jump anyway (in the reference too).
    // Compared with the same pairs of the reference image, which evaluates the
    // (continuous) mesh colors themselves.
    const auto no_seams = [](uint32_t, uint32_t) { return false; };
    const RenderResult trilinear = renderer.render(options);
    const RenderImage id = near_half(trilinear.id);  // the same pixels in every render
    RenderImage reference_image;
    reference_image.width = kWidth;
    reference_image.height = kHeight;
    reference_image.channels = 4;
    reference_image.pixels = reference.rgba;
    reference_image = near_half(reference_image);
    const EdgeJumpStats reference_edge =
        measure_edge_jumps(reference_image, id, *scene.topology, PixelPairKind::edge, no_seams);
    const EdgeJumpStats reference_inside = measure_edge_jumps(reference_image, id, *scene.topology,
                                                              PixelPairKind::same_face, no_seams);
    std::printf(
        "[ aniso   ] %s reference: edge pairs %llu mean %.2f/255 p99 %.2f/255 | inside "
        "mean %.2f/255 p99 %.2f/255\n",
        scene.cage.name.c_str(), (unsigned long long)reference_edge.pairs,
        reference_edge.mean * 255, reference_edge.p99 * 255, reference_inside.mean * 255,
        reference_inside.p99 * 255);
    ASSERT_GT(reference_edge.pairs, 200u);
    double trilinear_psnr = 0.0;
    for (uint32_t anisotropy : {1u, 4u, 16u}) {
        options.anisotropy = anisotropy;
        const RenderResult render = anisotropy == 1 ? trilinear : renderer.render(options);
        uint64_t pixels = 0;
        const double db = psnr(render.color, render.id, reference, &pixels);
        const RenderImage near = near_half(render.color);
        const EdgeJumpStats edge =
            measure_edge_jumps(near, id, *scene.topology, PixelPairKind::edge, no_seams);
        const EdgeJumpStats inside =
            measure_edge_jumps(near, id, *scene.topology, PixelPairKind::same_face, no_seams);
        std::printf(
            "[ aniso   ] %s anisotropy %2u: PSNR %.2f dB over %llu pixels | edge mean %.2f/255 "
            "p99 %.2f/255 | inside mean %.2f/255 p99 %.2f/255\n",
            scene.cage.name.c_str(), anisotropy, db, (unsigned long long)pixels, edge.mean * 255,
            edge.p99 * 255, inside.mean * 255, inside.p99 * 255);
        ASSERT_GT(pixels, kWidth * kHeight / 4);
        if (anisotropy == 1) {
            trilinear_psnr = db;
            continue;
        }
        // Samples along the footprint: far closer to the reference than trilinear (about
        // 15-20 dB here; samples that stray into other faces' blocks lose 5 dB or more).
        EXPECT_GT(db, trilinear_psnr + 12.0) << "anisotropy " << anisotropy;
        // No seam: across face borders the color jumps no more than the reference's does,
        // (which has no seams), as inside faces.
        EXPECT_LT(edge.mean, 1.2 * reference_edge.mean + 1.0 / 255) << "anisotropy " << anisotropy;
        EXPECT_LT(edge.p99, 1.2 * reference_edge.p99 + 2.0 / 255) << "anisotropy " << anisotropy;
        EXPECT_LT(inside.mean, 1.2 * reference_inside.mean + 1.0 / 255)
            << "anisotropy " << anisotropy;
    }
}

INSTANTIATE_TEST_SUITE_P(Planes, Anisotropic, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                             return info.param ? "triangles_loop" : "quads_bilinear";
                         });

// Every level in one 2D texture barely larger than the levels themselves (about 4/3 of
// level 0): levels 1.. beside level 0, never the L full-size layers of a texture array.
TEST(AtlasStorage, EveryLevelInOneTextureBarelyLargerThanTheLevels) {
    Renderer& renderer = testing::test_renderer();
    for (const char* name : {"opensubdiv-shapes/catmark_cube.obj", "spot/cow.obj",
                             "opensubdiv-shapes/catmark_nonquads.obj"}) {
        const testing::Scene scene =
            testing::make_scene(testing::data_path(name), std::nullopt, 16, "noise");
        renderer.set_atlas(scene.atlas);
        const glm::uvec2 size = renderer.atlas_texture_size();
        uint64_t level_texels = 0;
        for (const atlas::AtlasLevel& level : scene.atlas.levels)
            level_texels += uint64_t(level.width) * level.height;
        const double level0 =
            double(scene.atlas.levels[0].width) * double(scene.atlas.levels[0].height);
        const double texels = double(size.x) * double(size.y);
        std::printf(
            "[ storage ] %s: %zu levels, %ux%u level 0, texture %ux%u = %.3f x level 0, "
            "levels %.3f x level 0\n",
            name, scene.atlas.levels.size(), scene.atlas.levels[0].width,
            scene.atlas.levels[0].height, size.x, size.y, texels / level0,
            double(level_texels) / level0);
        EXPECT_GE(scene.atlas.levels.size(), 4u) << name;
        EXPECT_GE(texels, double(level_texels)) << name;
        EXPECT_LE(texels, 1.2 * double(level_texels)) << name;
    }
}

}  // namespace
}  // namespace meshcolors::gl
