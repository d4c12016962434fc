// 2D textures on the GPU read outside [0, 1]^2 as their wrap mode says (core wrap.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {


TEST(Wrap, TheModeDecidesWhatFiltersReadAcrossTheBorder) {
    // An 8^2 texture, black on the left half and white on the right: repeat puts the
    // white right border next to the black left one, clamp and mirror do not (the first
    // tap outside reads the border texel itself). Pixels of the cow whose UVs lie within
    // half a texel of the left or right border read different colors under repeat; the
    // same mode twice gives the same image.
    constexpr uint32_t kSize = 8;
    std::vector<float> pixels(kSize * kSize * 3);
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x)
            for (uint32_t c = 0; c < 3; ++c)
                pixels[(y * kSize + x) * 3 + c] = x < kSize / 2 ? 0.0f : 1.0f;
    testing::Scene scene = testing::make_scene(testing::spot_cow(), std::nullopt, 2, "noise");
    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    RenderOptions options;
    options.width = options.height = 128;
    options.texture = TextureKind::texture_2d;
    options.filter = TextureFilter::bilinear;
    std::vector<RenderImage> images;
    for (WrapMode wrap : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror, WrapMode::repeat}) {
        renderer.set_texture(kSize, kSize, 3, pixels.data(), TexelFormat::rgba32f, wrap);
        images.push_back(renderer.render(options).color);
    }
    auto differing = [&](size_t a, size_t b) {
        uint64_t n = 0;
        for (uint32_t y = 0; y < images[a].height; ++y)
            for (uint32_t x = 0; x < images[a].width; ++x)
                n += std::fabs(images[a].at(x, y, 0) - images[b].at(x, y, 0)) > 2.0f / 255;
        return n;
    };
    std::printf("pixels differing: repeat/clamp %llu, repeat/mirror %llu\n",
                (unsigned long long)differing(0, 1), (unsigned long long)differing(0, 2));
    EXPECT_GT(differing(0, 1), 20u);
    EXPECT_GT(differing(0, 2), 20u);
    EXPECT_EQ(differing(0, 3), 0u);
}

}  // namespace
}  // namespace meshcolors::gl
