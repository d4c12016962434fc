// Trilinear filtering of mesh color textures picks coarser levels when the model is far:
// a checker drifts away from its level-0 colors as the distance grows, and the GPU agrees
// with a CPU emulation of the same level choice (lambda from the ID pass's neighbours).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "fixtures.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

struct TrilinearNumbers {
    uint64_t pixels = 0;
    double from_level0 = 0.0;     ///< mean |GPU - level-0 evaluation| (max over RGB)
    double from_emulation = 0.0;  ///< mean |GPU - CPU trilinear emulation|
    double mean_lambda = 0.0;
    double far_from_emulation = 0.0;  ///< fraction of pixels off the emulation by > 8/255
};

TrilinearNumbers measure(const testing::Scene& scene, const RenderResult& render) {
    TrilinearNumbers n;
    const RenderImage& id = render.id;
    const uint32_t levels = uint32_t(scene.atlas.levels.size());
    uint64_t far = 0;
    for (uint32_t y = 1; y + 2 < id.height; ++y) {
        for (uint32_t x = 1; x + 2 < id.width; ++x) {
            // The 2x2 quad (x, y)..(x+1, y+1) all interior: the GPU's derivatives there are
            // differences across it.
            if (!testing::interior_pixel(id, x, y) || !testing::interior_pixel(id, x + 1, y + 1))
                continue;
            const FacePoint p = testing::pixel_point(scene, id, x, y);
            const glm::vec2 t = scene.atlas.coordinate(p).ts;
            const glm::vec2 tx =
                scene.atlas.coordinate(testing::pixel_point(scene, id, x + 1, y)).ts;
            const glm::vec2 ty =
                scene.atlas.coordinate(testing::pixel_point(scene, id, x, y + 1)).ts;
            const uint32_t b =
                scene.atlas.blocks[scene.atlas.face_block[p.face] + p.sub].resolution;
            const double coarsest = std::min<double>(levels - 1, std::log2(double(b)));
            double lambda = std::log2(std::max(glm::length(tx - t), glm::length(ty - t)));
            lambda = std::clamp(lambda, 0.0, coarsest);
            const uint32_t l0 = uint32_t(std::floor(lambda));
            const uint32_t l1 = std::min<uint32_t>(l0 + 1, uint32_t(coarsest));
            const double w = lambda - l0;
            float c0[3], c1[3], base[3];
            atlas::sample_atlas(scene.atlas, p, l0, c0);
            atlas::sample_atlas(scene.atlas, p, l1, c1);
            evaluate(scene.colors, Span<const FacePoint>(&p, 1), Filter::linear, base);
            double de = 0.0, d0 = 0.0;
            for (uint32_t c = 0; c < 3; ++c) {
                const double gpu = render.color.at(x, y, c);
                de = std::max(de, std::fabs(gpu - ((1 - w) * c0[c] + w * c1[c])));
                d0 = std::max(d0, std::fabs(gpu - base[c]));
            }
            n.from_emulation += de;
            n.from_level0 += d0;
            n.mean_lambda += lambda;
            far += de > 8.0 / 255;
            ++n.pixels;
        }
    }
    if (n.pixels > 0) {
        n.from_emulation /= double(n.pixels);
        n.from_level0 /= double(n.pixels);
        n.mean_lambda /= double(n.pixels);
        n.far_from_emulation = double(far) / double(n.pixels);
    }
    return n;
}

TEST(Trilinear, FartherUsesCoarserLevelsLikeTheCpuEmulation) {
    testing::Scene scene =
        testing::make_scene(testing::data_path("opensubdiv-shapes/catmark_cube.obj"),
                            subdiv::Scheme::catmark, 32, "checker");
    ASSERT_GE(scene.atlas.levels.size(), 4u);
    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    renderer.set_atlas(scene.atlas, TexelFormat::rgba32f);
    RenderOptions options;
    options.width = options.height = 384;
    options.filter = TextureFilter::trilinear;
    options.id_pass = true;
    double previous_deviation = -1.0, previous_lambda = -1.0;
    for (double distance : {2.0, 5.0, 10.0}) {
        options.view = View{30.0, 25.0, distance};
        const TrilinearNumbers n = measure(scene, renderer.render(options));
        std::printf(
            "[ trilin  ] distance %4.1f: %llu pixels, mean lambda %.2f, mean |GPU - level 0| "
            "%.1f/255, mean |GPU - CPU trilinear| %.2f/255, %.2f%% beyond 8/255\n",
            distance, (unsigned long long)n.pixels, n.mean_lambda, n.from_level0 * 255,
            n.from_emulation * 255, 100.0 * n.far_from_emulation);
        ASSERT_GT(n.pixels, 150u);
        EXPECT_GT(n.mean_lambda, previous_lambda);
        EXPECT_GT(n.from_level0, previous_deviation);
        // The GPU's derivatives come from 2x2 pixel quads, the emulation's from the pixel's
        // own right and lower neighbours: a small mean difference, rare larger ones.
        EXPECT_LT(n.from_emulation, 3.0 / 255);
        EXPECT_LT(n.far_from_emulation, 0.03);
        previous_deviation = n.from_level0;
        previous_lambda = n.mean_lambda;
    }
}

}  // namespace
}  // namespace meshcolors::gl
