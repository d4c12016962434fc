// Reference renders: images, ID passes, filters and the texture comparison path.

#include "meshcolors/rt/render.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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
    o.filter = TextureFilter::nearest;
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

// Pixel values of channel 0 at the pixels whose ray hits, and their variance.
double hit_variance(const rt::RenderResult& r) {
    double sum = 0.0, sum2 = 0.0;
    uint64_t n = 0;
    for (size_t i = 0; i + 3 < r.rgba.size(); i += 4) {
        if (r.rgba[i + 3] != 1.0f) continue;
        sum += r.rgba[i];
        sum2 += double(r.rgba[i]) * r.rgba[i];
        ++n;
    }
    return n > 1 ? (sum2 - sum * sum / double(n)) / double(n - 1) : 0.0;
}

TEST(RenderTest, TrilinearBlendsCoarserLevelsFarAway) {
    // A tiny image of R = 16 noise: each pixel covers several lattice intervals, so
    // trilinear reads the coarser, box-filtered levels and the image loses the contrast
    // that bilinear (level 0 at one point per pixel) aliases into it.
    const auto s = shape("catmark_torus");
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const auto source = rt::ColorSource::from_mesh_colors(testing::noise_colors(*s, 16));
    EXPECT_TRUE(source.has_mip_chain());
    EXPECT_EQ(source.num_levels(), 5u);
    rt::RenderOptions o;
    o.width = o.height = 32;  // tiny image: many lattice intervals per pixel
    o.lighting.ambient = 1.0f;  // albedo only
    o.lighting.diffuse = 0.0f;
    const rt::RenderResult bi = rt::render(scene, source, o);
    o.filter = TextureFilter::trilinear;
    const rt::RenderResult tri = rt::render(scene, source, o);
    ASSERT_EQ(bi.hits, tri.hits);
    const double vb = hit_variance(bi), vt = hit_variance(tri);
    std::printf("variance over the hits: bilinear %.4g, trilinear %.4g\n", vb, vt);
    EXPECT_LT(vt, 0.7 * vb);
}

TEST(RenderTest, TextureShadingThroughUvs) {
    // Albedo only: every hit pixel is the texture sampled at the limit UV of its hit point
    // (the ID pass names it), with the filter asked for.
    const auto s = shape("catmark_righthanded");
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const auto texture = testing::noise_texture(*s, 64);
    const auto source = rt::ColorSource::from_texture(texture, *s->surface);
    rt::RenderOptions o;
    o.width = o.height = 48;
    o.id_pass = true;
    o.lighting.ambient = 1.0f;
    o.lighting.diffuse = 0.0f;
    for (auto f : {TextureFilter::nearest, TextureFilter::bilinear}) {
        o.filter = f;
        const rt::RenderResult r = rt::render(scene, source, o);
        EXPECT_GT(r.hits, 100u);
        uint64_t checked = 0;
        for (size_t i = 0; i < size_t(48) * 48; ++i) {
            if (!r.id.hit[i]) continue;
            const FacePoint p{r.id.face[i], r.id.sub[i], r.id.u[i], r.id.v[i]};
            glm::dvec2 uv;
            s->surface->evaluate_uv({&p, 1}, &uv);
            const float expected = texture->sample_channel(uv, f, 0.0, 0);
            ASSERT_FLOAT_EQ(r.rgba[4 * i], expected) << "pixel " << i;
            ASSERT_FLOAT_EQ(r.rgba[4 * i + 1], expected) << "pixel " << i;
            ++checked;
        }
        EXPECT_EQ(checked, r.hits);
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
    o.filter = TextureFilter::trilinear;
    EXPECT_THROW(rt::render(scene, rt::ColorSource::from_mesh_colors(odd_colors), o), Error);
    o.width = 0;
    EXPECT_THROW(rt::render(scene, rt::ColorSource::constant({1, 1, 1}), o), Error);
    // A cancelled render is an error of its own kind.
    o.width = 64;
    o.filter = TextureFilter::bilinear;
    o.progress = [](uint64_t, uint64_t) { return false; };
    try {
        rt::render(scene, rt::ColorSource::constant({1, 1, 1}), o);
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled) << e.what();
    }
}

// Nearest and bilinear read level 0 only (reads_mip_levels): a source without the mip
// chain (what `render` asks for unless the filter reads levels, so a billion colors need
// no coarser levels) renders the same bytes, and a filter that reads levels refuses it.
TEST(RenderTest, WithoutTheMipChainNearestAndBilinearAreTheSame) {
    const auto s = shape("catmark_torus");
    const auto colors = testing::noise_colors(*s, 8);
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const rt::ColorSource with = rt::ColorSource::from_mesh_colors(colors);
    const rt::ColorSource without = rt::ColorSource::from_mesh_colors(colors, false);
    EXPECT_TRUE(with.has_mip_chain());
    EXPECT_FALSE(without.has_mip_chain());
    EXPECT_EQ(without.num_levels(), 1u);
    EXPECT_EQ(&with.mip_chain()[0], colors.get());  // level 0 shared, not copied
    for (TextureFilter filter :
         {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear}) {
        rt::RenderOptions o;
        o.width = 48;
        o.height = 32;
        o.filter = filter;
        if (reads_mip_levels(filter)) {
            EXPECT_THROW(rt::render(scene, without, o), Error) << int(filter);
            continue;
        }
        const rt::RenderResult a = rt::render(scene, with, o), b = rt::render(scene, without, o);
        EXPECT_GT(a.hits, 100u);
        EXPECT_EQ(a.rgba, b.rgba) << int(filter);
    }
}

// Supersampling (samples_per_axis S): every pixel is the mean of its S x S sub-pixel rays,
// so each pixel equals the mean of the S x S block of a one-ray render S times larger
// (the same rays), silhouette pixels get partial coverage, and the image is the same for
// 1 and 2 threads.
TEST(RenderTest, SupersampledPixelsAverageTheirSubPixelRays) {
    const auto s = shape("catmark_torus");
    const auto colors = testing::noise_colors(*s, 8);
    const rt::Scene scene = rt::Scene::build(s->cage, *s->surface, {});
    const rt::ColorSource source = rt::ColorSource::from_mesh_colors(colors);
    constexpr uint32_t S = 4, W = 48, H = 32;
    rt::RenderOptions o;
    o.width = W;
    o.height = H;
    o.samples_per_axis = S;
    o.id_pass = true;
    const rt::RenderResult r = rt::render(scene, source, o);
    EXPECT_EQ(r.rays, uint64_t(W) * H * S * S);
    rt::RenderOptions big = o;
    big.width = W * S;
    big.height = H * S;
    big.samples_per_axis = 1;
    const rt::RenderResult one = rt::render(scene, source, big);
    uint64_t partial = 0;
    double worst = 0.0;
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x)
            for (uint32_t c = 0; c < 4; ++c) {
                double mean = 0.0;
                for (uint32_t j = 0; j < S; ++j)
                    for (uint32_t i = 0; i < S; ++i)
                        mean += one.rgba[(size_t(y * S + j) * W * S + x * S + i) * 4 + c];
                mean /= S * S;
                const float value = r.rgba[(size_t(y) * W + x) * 4 + c];
                worst = std::max(worst, std::fabs(mean - value));
                if (c == 3 && value > 0.0f && value < 1.0f) ++partial;
            }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(partial, 20u);
    {
        tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(rt::render(scene, source, o).rgba, r.rgba);
    }
    {
        tbb::global_control two_threads(tbb::global_control::max_allowed_parallelism, 2);
        EXPECT_EQ(rt::render(scene, source, o).rgba, r.rgba);
    }
    o.samples_per_axis = 0;
    EXPECT_THROW(rt::render(scene, source, o), Error);
}

}  // namespace
}  // namespace meshcolors
