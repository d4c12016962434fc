// UV seams: a 2D texture's mip levels mix texels across chart borders, so its color jumps
// at UV seams; a mesh color texture has no seams. Measured with measure_edge_jumps on the
// spot cow, rendered far enough away that coarse mip levels are used.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "edge_jumps.hpp"
#include "fixtures.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/image.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

struct SeamNumbers {
    EdgeJumpStats seam, edge, inside;
};

SeamNumbers measure(const RenderResult& render, const testing::Scene& scene) {
    const auto is_seam = uv_seam_classifier(scene.cage, *scene.topology);
    return {
        measure_edge_jumps(render.color, render.id, *scene.topology, PixelPairKind::seam, is_seam),
        measure_edge_jumps(render.color, render.id, *scene.topology, PixelPairKind::edge, is_seam),
        measure_edge_jumps(render.color, render.id, *scene.topology, PixelPairKind::same_face,
                           is_seam)};
}

void print(const char* what, double distance, const SeamNumbers& n) {
    std::printf(
        "[ seams   ] %-12s distance %.1f: seam pairs %llu mean %.2f/255 p99 %.2f/255 | "
        "edge pairs %llu mean %.2f/255 p99 %.2f/255 | inside mean %.2f/255\n",
        what, distance, (unsigned long long)n.seam.pairs, n.seam.mean * 255, n.seam.p99 * 255,
        (unsigned long long)n.edge.pairs, n.edge.mean * 255, n.edge.p99 * 255, n.inside.mean * 255);
}

/// A UV texture of `size`^2 baked from the same function as the mesh colors: every texel
/// inside a UV triangle takes fill(3D point of the cage under it); texels outside every
/// chart are dilated from their neighbours `dilation` times (as texture bakers do) and
/// stay black beyond. The mesh colors and this texture then show the same function.
io::Image bake_uv_texture(const testing::Scene& scene, uint32_t size, int dilation) {
    const Cage& cage = scene.cage;
    const Topology& topology = *scene.topology;
    glm::vec3 lo = cage.positions[0], hi = lo;
    for (const auto& p : cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const FillFunction fn = builtin_fill("position", lo, hi, 3);
    io::Image image;
    image.width = image.height = size;
    image.channels = 3;
    image.pixels.assign(size_t(size) * size * 3, 0.0f);
    std::vector<uint8_t> covered(size_t(size) * size, 0);
    for (uint32_t f = 0; f < topology.num_faces(); ++f) {
        const uint32_t o = topology.face_offset(f);
        glm::vec2 t[3];
        glm::vec3 x[3];
        for (int k = 0; k < 3; ++k) {
            t[k] = cage.uvs[cage.uv_indices[o + k]] * float(size);
            x[k] = cage.positions[topology.face_vertex(f, k)];
        }
        const float area =
            (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
        if (area == 0.0f) continue;
        const int x0 = std::max(0, int(std::floor(std::min({t[0].x, t[1].x, t[2].x}))));
        const int x1 = std::min(int(size) - 1, int(std::ceil(std::max({t[0].x, t[1].x, t[2].x}))));
        const int y0 = std::max(0, int(std::floor(std::min({t[0].y, t[1].y, t[2].y}))));
        const int y1 = std::min(int(size) - 1, int(std::ceil(std::max({t[0].y, t[1].y, t[2].y}))));
        for (int ty = y0; ty <= y1; ++ty) {
            for (int tx = x0; tx <= x1; ++tx) {
                const glm::vec2 c(float(tx) + 0.5f, float(ty) + 0.5f);
                const float b1 =
                    ((c.x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (c.y - t[0].y)) /
                    area;
                const float b2 =
                    ((t[1].x - t[0].x) * (c.y - t[0].y) - (c.x - t[0].x) * (t[1].y - t[0].y)) /
                    area;
                if (b1 < 0.0f || b2 < 0.0f || b1 + b2 > 1.0f) continue;
                const uint32_t row = size - 1 - uint32_t(ty);  // image rows top-down
                fn((1.0f - b1 - b2) * x[0] + b1 * x[1] + b2 * x[2],
                   &image.pixels[(size_t(row) * size + uint32_t(tx)) * 3]);
                covered[size_t(row) * size + uint32_t(tx)] = 1;
            }
        }
    }
    for (int pass = 0; pass < dilation; ++pass) {
        std::vector<uint8_t> next = covered;
        for (uint32_t y = 0; y < size; ++y) {
            for (uint32_t x = 0; x < size; ++x) {
                if (covered[size_t(y) * size + x]) continue;
                float sum[3] = {0, 0, 0};
                int n = 0;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xx = int(x) + dx, yy = int(y) + dy;
                        if (xx < 0 || yy < 0 || xx >= int(size) || yy >= int(size)) continue;
                        if (!covered[size_t(yy) * size + size_t(xx)]) continue;
                        for (int c = 0; c < 3; ++c)
                            sum[c] += image.at(uint32_t(xx), uint32_t(yy), uint32_t(c));
                        ++n;
                    }
                }
                if (n == 0) continue;
                for (int c = 0; c < 3; ++c) image.at(x, y, uint32_t(c)) = sum[c] / float(n);
                next[size_t(y) * size + x] = 1;
            }
        }
        covered.swap(next);
    }
    return image;
}

TEST(Seams, MeshColorTextureHasNoneWhereTheTwoDimensionalTextureJumps) {
    // The same smooth function ("position" fill) as mesh colors and as a 512^2 UV texture
    // of the cow with 2 texels of dilation around its charts.
    testing::Scene scene = testing::make_scene(testing::spot_cow(), std::nullopt, 8, "position");
    const io::Image texture = bake_uv_texture(scene, 512, 2);

    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    renderer.set_atlas(scene.atlas);
    renderer.set_texture(texture.width, texture.height, texture.channels, texture.pixels.data());
    RenderOptions options;
    options.width = options.height = 768;
    options.filter = TextureFilter::trilinear;
    options.id_pass = true;
    for (double distance : {1.6, 4.0}) {
        options.view = View{60.0, 15.0, distance};
        options.texture = TextureKind::texture_2d;
        const SeamNumbers uv = measure(renderer.render(options), scene);
        options.texture = TextureKind::mesh_colors;
        const SeamNumbers mc = measure(renderer.render(options), scene);
        print("2D texture", distance, uv);
        print("mesh colors", distance, mc);
        ASSERT_GT(uv.seam.pairs, 100u);
        ASSERT_GT(mc.seam.pairs, 100u);
        // Mesh colors: across seam edges as smooth as across any other edge.
        EXPECT_LT(mc.seam.mean, 1.5 * mc.edge.mean + 1.0 / 255);
        // The 2D texture: seams jump, clearly more than its ordinary edges.
        EXPECT_GT(uv.seam.mean, 2.0 * uv.edge.mean);
        EXPECT_GT(uv.seam.mean, 2.0 * mc.seam.mean);
    }
}

}  // namespace
}  // namespace meshcolors::gl
