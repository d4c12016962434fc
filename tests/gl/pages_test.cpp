// Atlases of several pages on the GPU (one layer of a 2D array texture per page, the page
// looked up by (face, sub) in the fragment shader): packed into small pages, a model renders
// as its single-page atlas does (every pixel within the golden tolerance, nearest, bilinear
// and trilinear) and matches the CPU evaluation at every interior pixel; pages spread over
// several array textures, and pages filled one at a time by a page function, render the
// same pixels as one texture of the packed atlas; the renderer reports the layers it
// uploaded and the context's limits.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "test_data.hpp"

namespace meshcolors::gl {
namespace {

using testing::Scene;

constexpr double kTolerance = 2.0 / 255.0;  // the gpu-vs-cpu tests' golden tolerance

RenderResult draw(const Scene& scene, TextureFilter filter, const View& view, uint32_t size) {
    RenderResult result = testing::render_with_atlas(scene.mesh, scene.atlas, filter, view, size);
    EXPECT_EQ(testing::test_renderer().atlas_texture_layers(), scene.atlas.pages);
    return result;
}

struct Model {
    const char* name;
    const char* file;
    std::optional<subdiv::Scheme> scheme;
    uint32_t resolution;
    /// Triangles pair and twin by the packing, and a pair's interior departs from linear
    /// interpolation by the cell's twist: "position" (linear per face) makes every
    /// packing's texels agree there; quads take "noise".
    const char* fill;
    uint32_t page;  ///< small enough for several pages
    View view;
};

TEST(Pages, SmallPagesRenderAsOnePage) {
    const Model models[] = {
        {"catmark_cube", "opensubdiv-shapes/catmark_cube.obj", subdiv::Scheme::catmark, 8, "noise",
         20, View{}},
        {"catmark_nonquads", "opensubdiv-shapes/catmark_nonquads.obj", subdiv::Scheme::catmark, 8,
         "noise", 24, View{}},
        {"spot_cow", "spot/cow.obj", std::nullopt, 4, "position", 64, View{60.0, 10.0, 1.6}},
    };
    for (const Model& m : models) {
        SCOPED_TRACE(m.name);
        Scene scene =
            testing::make_scene(testing::data_path(m.file), m.scheme, m.resolution, m.fill);
        atlas::AtlasOptions one;
        one.range = atlas::TexelRange::unit;
        atlas::AtlasOptions paged = one;
        paged.max_width = paged.max_height = m.page;
        for (TextureFilter filter :
             {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear}) {
            testing::repack(scene, one);
            ASSERT_EQ(scene.atlas.pages, 1u);
            const RenderResult a = draw(scene, filter, m.view, 256);
            testing::repack(scene, paged);
            ASSERT_GT(scene.atlas.pages, 1u);
            const RenderResult b = draw(scene, filter, m.view, 256);
            // The same geometry (block resolutions decide the render mesh), so the same
            // coverage and IDs; colors within the golden tolerance at every interior pixel
            // (as the golden tests compare: on a face's border a GPU's interpolated
            // coordinate can stray a fraction of a texel beyond its block, where the two
            // packings keep different neighbours).
            ASSERT_EQ(a.color.pixels.size(), b.color.pixels.size());
            EXPECT_EQ(a.id.pixels, b.id.pixels);
            double worst = 0.0;
            uint64_t covered = 0, interior = 0;
            for (uint32_t y = 0; y < a.id.height; ++y)
                for (uint32_t x = 0; x < a.id.width; ++x) {
                    covered += a.id.at(x, y, 0) > 0.0f;
                    if (!testing::interior_pixel(a.id, x, y)) continue;
                    ++interior;
                    for (uint32_t c = 0; c < 4; ++c)
                        worst = std::max(
                            worst, double(std::fabs(a.color.at(x, y, c) - b.color.at(x, y, c))));
                }
            EXPECT_GT(interior, 2000u);
            EXPECT_LE(worst, kTolerance) << "filter " << int(filter) << ": worst " << worst * 255
                                         << "/255 over " << scene.atlas.pages << " pages";
            std::printf(
                "[ pages ] %s filter %d: %u pages of %ux%u, %llu pixels covered, %llu "
                "interior, worst %.2f/255 against one page\n",
                m.name, int(filter), scene.atlas.pages, scene.atlas.width(0), scene.atlas.height(0),
                (unsigned long long)covered, (unsigned long long)interior, worst * 255);
            if (filter != TextureFilter::bilinear) continue;
            // And against the CPU, pixel by pixel, as the single-page golden tests do.
            const auto cmp = testing::compare_with_cpu(scene, b, 0, kTolerance, true);
            EXPECT_GT(cmp.compared, 1000u);
            EXPECT_EQ(cmp.over_tolerance, 0u) << "worst " << cmp.worst_evaluate * 255 << "/255";
            EXPECT_LE(cmp.worst_atlas, kTolerance) << "worst " << cmp.worst_atlas * 255 << "/255";
        }
    }
}

TEST(Pages, SeveralTexturesAndPageByPageFillingRenderTheSame) {
    Scene scene = testing::make_scene(testing::data_path("opensubdiv-shapes/catmark_cube.obj"),
                                      subdiv::Scheme::catmark, 8, "noise");
    atlas::AtlasOptions paged;
    paged.range = atlas::TexelRange::unit;
    paged.max_width = paged.max_height = 12;
    testing::repack(scene, paged);
    ASSERT_GE(scene.atlas.pages, 3u);
    ASSERT_LE(scene.atlas.pages, 16u);
    Renderer& renderer = testing::test_renderer();
    renderer.set_mesh(scene.mesh);
    // The placement alone, filled level by level, page by page (as render_gl does).
    const atlas::MeshColorAtlas placement = atlas::place_atlas(scene.colors, paged);
    const std::vector<MeshColors> chain = build_mip_chain(scene.colors);
    uint32_t asked = 0;
    const AtlasPageFunction fill = [&](uint32_t level, uint32_t page, uint32_t first_row,
                                       uint32_t rows, std::vector<float>& t) {
        ++asked;
        atlas::fill_atlas_rows(chain.at(level), placement, level, page, first_row, rows, t,
                               paged.range);
    };
    // Bands of `rows` rows each: what set_atlas asks for, page by page.
    auto bands = [&](uint32_t rows) {
        uint32_t n = 0;
        for (uint32_t l = 0; l < placement.levels.size(); ++l)
            n += (placement.height(l) + rows - 1) / rows * placement.pages;
        return n;
    };
    for (TextureFilter filter :
         {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear}) {
        for (uint32_t anisotropy : {1u, 4u}) {
            if (anisotropy > 1 && filter != TextureFilter::trilinear) continue;
            SCOPED_TRACE("filter " + std::to_string(int(filter)) + " anisotropy " +
                         std::to_string(anisotropy));
            RenderOptions options;
            options.width = options.height = 192;
            options.filter = filter;
            options.anisotropy = anisotropy;
            options.id_pass = true;
            renderer.set_max_atlas_layers_per_texture(0);
            renderer.set_atlas(scene.atlas, TexelFormat::rgba8);
            ASSERT_EQ(renderer.atlas_textures(), 1u);
            const RenderResult one = renderer.render(options);
            // 1 and 2 pages per texture: as many textures as pages, and half as many.
            for (uint32_t per_texture : {1u, 2u}) {
                renderer.set_max_atlas_layers_per_texture(per_texture);
                renderer.set_atlas(scene.atlas, TexelFormat::rgba8);
                EXPECT_EQ(renderer.atlas_textures(),
                          (scene.atlas.pages + per_texture - 1) / per_texture);
                EXPECT_EQ(renderer.atlas_texture_layers(), scene.atlas.pages);
                const RenderResult several = renderer.render(options);
                EXPECT_EQ(several.color.pixels, one.color.pixels) << per_texture << " per texture";
                EXPECT_EQ(several.id.pixels, one.id.pixels);
            }
            renderer.set_max_atlas_layers_per_texture(0);
            asked = 0;
            renderer.set_atlas(placement, TexelFormat::rgba8, fill);
            EXPECT_EQ(asked, scene.atlas.pages * uint32_t(scene.atlas.levels.size()));
            EXPECT_EQ(renderer.render(options).color.pixels, one.color.pixels) << "page by page";
            // In bands of a few rows (fewer than a block is tall: blocks cross their edges).
            for (uint32_t rows : {1u, 5u}) {
                renderer.set_atlas_fill_rows(rows);
                asked = 0;
                renderer.set_atlas(placement, TexelFormat::rgba8, fill);
                EXPECT_EQ(asked, bands(rows));
                EXPECT_EQ(renderer.render(options).color.pixels, one.color.pixels)
                    << "bands of " << rows << " rows";
            }
            renderer.set_atlas_fill_rows(0);
        }
    }
    // A page function that gives the wrong size is refused.
    EXPECT_THROW(renderer.set_atlas(placement, TexelFormat::rgba8,
                                    [](uint32_t, uint32_t, uint32_t, uint32_t,
                                       std::vector<float>& t) { t.assign(3, 0.0f); }),
                 Error);
    renderer.set_atlas(scene.atlas, TexelFormat::rgba8);
    uint64_t texels = 0;
    const glm::uvec2 size = renderer.atlas_texture_size();
    texels = uint64_t(size.x) * size.y * scene.atlas.pages;
    EXPECT_EQ(renderer.atlas_texture_bytes(scene.atlas, TexelFormat::rgba8), 4 * texels);
    EXPECT_EQ(renderer.atlas_texture_bytes(scene.atlas, TexelFormat::rgba32f), 16 * texels);
}

TEST(Pages, LimitsOfTheContext) {
    Renderer& renderer = testing::test_renderer();
    EXPECT_GE(renderer.max_texture_size(), 2048u);
    EXPECT_GE(renderer.max_texture_layers(), 256u);  // OpenGL 4.5's minimum is 2048
    EXPECT_LT(renderer.max_atlas_page_size(), renderer.max_texture_size());
    EXPECT_GT(renderer.max_atlas_page_size(), renderer.max_texture_size() / 2);
}

}  // namespace
}  // namespace meshcolors::gl
