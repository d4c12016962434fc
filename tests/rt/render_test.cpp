// Reference renders: images, ID passes, filters and the texture comparison path.

#include "meshcolors/rt/render.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

std::unique_ptr<testing::LoadedSurface> shape(const std::string& name) {
    return testing::load_surface(testing::data_path("opensubdiv-shapes/" + name + ".obj"));
}

TEST(RenderTest, IdPassMatchesTheImageAndTheColors) {
    const auto s = shape("catmark_torus");
    const auto colors = testing::noise_colors(*s, 8);
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    rt::RenderOptions o;
    o.width = 96;
    o.height = 64;
    o.id_pass = true;
    o.filter = rt::ShadingFilter::nearest;
    o.lighting.ambient = 1.0f;  // albedo only
    o.lighting.diffuse = 0.0f;
    const rt::RenderResult r = rt::render(scene, rt::ColorSource::from_mesh_colors(colors), o);
    ASSERT_EQ(r.rgba.size(), size_t(96) * 64 * 4);
    EXPECT_GT(r.hits, 500u);
    EXPECT_LT(r.hits, r.rays);
    uint64_t checked = 0;
    for (size_t i = 0; i < size_t(96) * 64; ++i) {
        EXPECT_EQ(r.id.hit[i] != 0, r.rgba[4 * i + 3] == 1.0f);
        if (!r.id.hit[i]) continue;
        const FacePoint p{r.id.face[i], r.id.sub[i], r.id.u[i], r.id.v[i]};
        const float expected = evaluate(*colors, std::vector<FacePoint>{p}, Filter::nearest)[0];
        EXPECT_FLOAT_EQ(r.rgba[4 * i], expected);
        ++checked;
    }
    EXPECT_EQ(checked, r.hits);
}

TEST(RenderTest, TrilinearBlendsCoarserLevelsFarAway) {
    const auto s = shape("catmark_torus");
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const auto source = rt::ColorSource::from_mesh_colors(testing::noise_colors(*s, 16));
    EXPECT_TRUE(source.has_mip_chain());
    EXPECT_EQ(source.num_levels(), 5u);
    rt::RenderOptions o;
    o.width = o.height = 32;  // tiny image: many lattice intervals per pixel
    const rt::RenderResult bi = rt::render(scene, source, o);
    o.filter = rt::ShadingFilter::trilinear;
    const rt::RenderResult tri = rt::render(scene, source, o);
    double diff = 0.0;
    for (size_t i = 0; i < bi.rgba.size(); ++i) diff += std::abs(bi.rgba[i] - tri.rgba[i]);
    EXPECT_GT(diff, 0.1);
}

TEST(RenderTest, TextureShadingThroughUvs) {
    const auto s = shape("catmark_righthanded");
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const auto source = rt::ColorSource::from_texture(testing::noise_texture(*s, 64), *s->surface);
    rt::RenderOptions o;
    o.width = o.height = 48;
    for (auto f :
         {rt::ShadingFilter::nearest, rt::ShadingFilter::bilinear, rt::ShadingFilter::trilinear}) {
        o.filter = f;
        const rt::RenderResult r = rt::render(scene, source, o);
        EXPECT_GT(r.hits, 100u);
    }
}

TEST(RenderTest, DisplacedRendersAndErrors) {
    const auto s = shape("catmark_cube");
    rt::SceneOptions so;
    so.displacement = std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_mesh_colors(testing::noise_colors(*s, 8)));
    so.displacement_scale = 0.1;
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, so);
    EXPECT_TRUE(scene.is_displaced());
    rt::RenderOptions o;
    o.width = o.height = 32;
    EXPECT_GT(rt::render(scene, rt::ColorSource::constant({1, 1, 1}), o).hits, 100u);
    // Trilinear needs power-of-two resolutions.
    const ColorLayout odd =
        ColorLayout::uniform(s->surface->topology(), 3, Positioning::quad, s->surface->division());
    const auto odd_colors = std::make_shared<const MeshColors>(odd, 3, ColorType::u8);
    o.filter = rt::ShadingFilter::trilinear;
    EXPECT_THROW(rt::render(scene, rt::ColorSource::from_mesh_colors(odd_colors), o), Error);
    o.width = 0;
    EXPECT_THROW(rt::render(scene, rt::ColorSource::constant({1, 1, 1}), o), Error);
    // A cancelled render is an error of its own kind.
    o.width = 64;
    o.filter = rt::ShadingFilter::bilinear;
    o.progress = [](double) { return false; };
    try {
        rt::render(scene, rt::ColorSource::constant({1, 1, 1}), o);
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled) << e.what();
    }
}

}  // namespace
}  // namespace meshcolors
