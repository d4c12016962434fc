// unbake and psnr: exact coverage with the fill rule on a regular atlas, gutter dilation,
// determinism, the images of the rasterizer before issue 14's rewrite (every bundled cage
// with UVs), and the bake -> unbake round trip of the spot cow.

#include "meshcolors/bake/unbake.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "test_data.hpp"

namespace meshcolors::bake {
namespace {

using testing::cow;

/// n x n separate quads (no shared vertices), face k = (i, j) mapped to the UV square
/// [i, i+1] x [j, j+1] * width / n, where width is the part of the atlas used.
Cage quad_atlas(uint32_t n, float width) {
    Cage cage;
    cage.name = "quad_atlas";
    for (uint32_t j = 0; j < n; ++j) {
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t base = uint32_t(cage.positions.size());
            const float x0 = float(i) / float(n) * width, x1 = float(i + 1) / float(n) * width;
            const float y0 = float(j) / float(n) * width, y1 = float(j + 1) / float(n) * width;
            const glm::vec2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
            for (const auto& c : corners) {
                cage.positions.push_back(glm::vec3(c, 0.0f));
                cage.uvs.push_back(c);
            }
            cage.face_sizes.push_back(4);
            for (uint32_t k = 0; k < 4; ++k) {
                cage.face_vertices.push_back(base + k);
                cage.uv_indices.push_back(base + k);
            }
        }
    }
    return cage;
}

/// Mesh colors with every vertex of face k at value k + 1 (R = 1: vertex colors only).
MeshColors face_constants(const Cage& cage) {
    auto topology = std::make_shared<const Topology>(cage.topology());
    MeshColors colors(ColorLayout::uniform(topology, 1), 1, ColorType::f32);
    for (uint32_t f = 0; f < cage.num_faces(); ++f)
        for (uint32_t k = 0; k < 4; ++k)
            colors.colors().set(cage.face_vertices[4 * f + k], 0, float(f + 1));
    return colors;
}

/// unbake of face_constants(cage) through the cage's UVs into size x size texels, no gutter.
UnbakeResult unbake_face_constants(const Cage& cage, uint32_t size) {
    const MeshColors colors = face_constants(cage);
    const UvMap uvs = UvMap::from_cage(cage, FaceDivision::natural);
    UnbakeOptions options;
    options.width = options.height = size;
    options.gutter = 0;
    return unbake(colors, uvs, options);
}

TEST(Unbake, RegularAtlasCoversEveryTexelOnce) {
    // 8 x 8 faces over a 64 x 64 image: each face owns exactly its 8 x 8 texels.
    const UnbakeResult r = unbake_face_constants(quad_atlas(8, 1.0f), 64);
    ASSERT_EQ(r.image.width, 64u);
    ASSERT_EQ(r.image.height, 64u);
    ASSERT_EQ(r.image.channels, 1u);
    EXPECT_EQ(r.covered_texels, 64u * 64u);
    for (uint32_t y = 0; y < 64; ++y) {
        for (uint32_t x = 0; x < 64; ++x) {
            // Row y counts from the top; face row j from v = 0 at the bottom.
            const uint32_t face = (7 - y / 8) * 8 + x / 8;
            ASSERT_NEAR(r.image.at(x, y, 0), float(face + 1), 1e-5) << x << ", " << y;
            ASSERT_EQ(r.covered[size_t(y) * 64 + x], 1);
        }
    }
}

/// `cage` with its faces in the opposite order (face k becomes face n - 1 - k).
Cage reverse_faces(const Cage& cage) {
    Cage out = cage;
    out.face_sizes.assign(cage.face_sizes.rbegin(), cage.face_sizes.rend());
    out.face_vertices.clear();
    out.uv_indices.clear();
    size_t end = cage.face_vertices.size();
    for (size_t f = cage.face_sizes.size(); f-- > 0;) {
        const size_t begin = end - cage.face_sizes[f];
        out.face_vertices.insert(out.face_vertices.end(), cage.face_vertices.begin() + begin,
                                 cage.face_vertices.begin() + end);
        out.uv_indices.insert(out.uv_indices.end(), cage.uv_indices.begin() + begin,
                              cage.uv_indices.begin() + end);
        end = begin;
    }
    return out;
}

TEST(Unbake, TexelCentresOnSharedEdgesGoToOneFace) {
    // 3 x 3 faces over 24 x 24 texels, shifted by half a texel: face borders run through
    // texel centres. Every texel is covered, and the top-left rule gives each to one face
    // deterministically (the same answer at 1 thread and at all threads), whatever order
    // the faces are drawn in (a later face does not take a centre on an edge it does not
    // own: the faces also run in the opposite order).
    for (const bool reversed : {false, true}) {
        Cage cage = quad_atlas(3, 1.0f);
        for (auto& uv : cage.uvs) uv += glm::vec2(0.5f / 24.0f);
        if (reversed) cage = reverse_faces(cage);
        const UnbakeResult all = unbake_face_constants(cage, 24);
        UnbakeResult one;
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one = unbake_face_constants(cage, 24);
        }
        EXPECT_EQ(all.image.pixels, one.image.pixels);
        EXPECT_EQ(all.covered, one.covered);
        // The atlas now misses the left column and bottom row's half texels: columns x = 0
        // and rows y = 23 have their centres exactly on the atlas' border edges; the fill
        // rule keeps one of each pair of opposite borders. Exactly: a centre on an edge
        // belongs to the face whose left or top edge (in the image, y down) it is on. So
        // column x = 0 (the atlas' left edge) is covered and row y = 23 (its bottom edge)
        // is not; a centre on a shared vertical border (x = 8, 16) goes to the face on its
        // right, one on a shared horizontal border (y = 15, 7) to the face below it. Face
        // row j (v up) then owns texel rows 15 - 8j .. 22 - 8j.
        EXPECT_EQ(all.covered_texels, 24u * 23u);
        for (uint32_t y = 0; y < 24; ++y)
            for (uint32_t x = 0; x < 24; ++x) {
                ASSERT_EQ(all.covered[size_t(y) * 24 + x], y < 23 ? 1 : 0) << x << ", " << y;
                if (y == 23) continue;
                const uint32_t atlas_face = (22 - y) / 8 * 3 + x / 8;
                const uint32_t face = reversed ? 8 - atlas_face : atlas_face;
                // Four equal vertex colors: exact up to float rounding of the weights.
                ASSERT_NEAR(all.image.at(x, y, 0), float(face + 1), 1e-5)
                    << x << ", " << y << (reversed ? ", faces reversed" : "");
            }
    }
}

TEST(Unbake, CowIsTheSameImageForAnyThreadCount) {
    // Tiles drawn on TBB, the texels' face points evaluated per tile, gutter rows in
    // parallel: the same floats and coverage at 1 and 2 threads, overlapping charts and
    // seams included (the cow's atlas), with and without subdivision.
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    MeshColors colors(ColorLayout::uniform(cow().topology, 6), 3, ColorType::u8);
    for (uint64_t i = 0; i < colors.num_colors(); ++i)
        for (uint32_t c = 0; c < 3; ++c)
            colors.colors().set(i, c, float((i * 7 + c * 13) % 256) / 255.0f);
    // At 2048^2 the image's zeroing (50 MB) takes long enough that, with 2 threads, the
    // first tiles are drawn before it ends and their values are stashed and written later.
    for (const uint32_t size : {320u, 2048u}) {
        UnbakeOptions options;
        options.width = size + 64;
        options.height = size;
        options.gutter = 3;
        UnbakeResult by_thread[2];
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            by_thread[threads - 1] = unbake(colors, uvs, options);
        }
        EXPECT_GT(by_thread[0].covered_texels, uint64_t(size) * size / 4);
        EXPECT_EQ(by_thread[0].covered, by_thread[1].covered) << size;
        EXPECT_TRUE(by_thread[0].image.pixels == by_thread[1].image.pixels) << size;
    }
}

/// FNV-1a over the image's floats and the coverage bytes.
uint64_t fingerprint(const UnbakeResult& r) {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* data, size_t bytes) {
        const auto* p = static_cast<const uint8_t*>(data);
        for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
    };
    mix(r.image.pixels.data(), r.image.pixels.size() * sizeof(float));
    mix(r.covered.data(), r.covered.size());
    return h;
}

/// Colors at R = 4, f32 RGB, each channel a fixed pseudo-random value of its index.
MeshColors numbered_colors(const std::shared_ptr<const Topology>& topology, FaceDivision division) {
    MeshColors colors(ColorLayout::uniform(topology, 4, Positioning::quad, division), 3,
                      ColorType::f32);
    for (uint64_t i = 0; i < colors.num_colors(); ++i)
        for (uint32_t c = 0; c < 3; ++c)
            colors.colors().set(i, c, float((i * 2654435761u + c * 40503u) % 1000) / 999.0f);
    return colors;
}

// Fingerprints of the images the rasterizer draws: any change to a texel's float, its
// face point or its coverage shows. They were first those of d3169cb's rasterizer (a box
// test per tessellation triangle); issue 14's strips drew the same bits. Since issue 14's
// fourth round a face whose UV map is affine is drawn as one triangle of its corners (two
// on a parallelogram quad) instead of a tessellation: the 53 cages with such faces got new
// fingerprints (their face points differ in the last bits, and texel centres within the
// corners' rounding of a chart's border may change face; AffineFacesShowTheCagePointAt-
// EveryTexelCentre checks those images against the exact inverse). 200 x 150 texels (no
// multiple of the 32-texel tiles), 3 gutter passes, linear filter; the cow also nearest at
// 700 x 600, by quads and through Loop limit UVs (sub-faces).
TEST(Unbake, SameImagesAsTheBoxRasterizerOnEveryCageWithUvs) {
    const std::map<std::string, uint64_t> expected = {
        {"bilinear_cube", 0x9d60964e87f2768dull},
        {"bilinear_nonplanar", 0xbf4dd58399c94ab1ull},
        {"bilinear_nonquads0", 0x2dbe14a41f2291b4ull},
        {"bilinear_nonquads1", 0xb0d7eee8f358929eull},
        {"catmark_bishop", 0xc1d83fbdaae83419ull},
        {"catmark_car", 0xcb590176a8582e93ull},
        {"catmark_cube", 0x9d60964e87f2768dull},
        {"catmark_cube_corner0", 0x9d60964e87f2768dull},
        {"catmark_cube_corner1", 0x9d60964e87f2768dull},
        {"catmark_cube_corner2", 0x9d60964e87f2768dull},
        {"catmark_cube_corner3", 0x9d60964e87f2768dull},
        {"catmark_cube_corner4", 0x9d60964e87f2768dull},
        {"catmark_cube_creases0", 0x9d60964e87f2768dull},
        {"catmark_cube_creases1", 0x9d60964e87f2768dull},
        {"catmark_cube_creases2", 0x9d60964e87f2768dull},
        {"catmark_cubes_infsharp", 0x9e5b8adf9a32ea32ull},
        {"catmark_cubes_semisharp", 0x9e5b8adf9a32ea32ull},
        {"catmark_dart_edgecorner", 0xb9dd61af5dda634eull},
        {"catmark_dart_edgeonly", 0xb9dd61af5dda634eull},
        {"catmark_edgecorner", 0x86cff3414538a6bbull},
        {"catmark_edgenone", 0xdba11529366362ebull},
        {"catmark_edgeonly", 0xc10bac8cf35f244dull},
        {"catmark_fan", 0x5c887a8ac31c1eecull},
        {"catmark_flap", 0x2d264c3ecd060175ull},
        {"catmark_flap2", 0x0f9bad4cee8ff436ull},
        {"catmark_fvar_bound0", 0x595702313e42d71bull},
        {"catmark_fvar_bound1", 0xd98dc808844081c2ull},
        {"catmark_fvar_bound2", 0xea82d87e22290717ull},
        {"catmark_fvar_bound3", 0x1ea74a0d3d829987ull},
        {"catmark_fvar_bound4", 0x7528ddc90fd8958full},
        {"catmark_fvar_project0", 0x66fb5a3884544327ull},
        {"catmark_gregory_test0", 0x22c2af67a3940fedull},
        {"catmark_gregory_test1", 0xc5b81b96ff027b44ull},
        {"catmark_gregory_test2", 0x3d5bd10f12bf9f2eull},
        {"catmark_gregory_test3", 0xcbf43275576f9a88ull},
        {"catmark_gregory_test4", 0x9cde2a10450960d2ull},
        {"catmark_gregory_test6", 0x2c70203504df121cull},
        {"catmark_gregory_test7", 0x2c70203504df121cull},
        {"catmark_gregory_test8", 0x9a4fa7bbbe6e51a5ull},
        {"catmark_helmet", 0x053d3d70f0a93428ull},
        {"catmark_hole_test1", 0x9d60964e87f2768dull},
        {"catmark_hole_test2", 0xe024ee670e1dfbcaull},
        {"catmark_hole_test3", 0x1fc83474ece0aa31ull},
        {"catmark_inf_crease0", 0xd98dc808844081c2ull},
        {"catmark_nonman_bareverts", 0x6a060720e86194e5ull},
        {"catmark_nonman_verts", 0xf19659f6bf5389fdull},
        {"catmark_nonquads", 0x6a460572d18ecb29ull},
        {"catmark_pawn", 0xde8c0b6cc76834faull},
        {"catmark_pyramid", 0xd28b369ef12016f1ull},
        {"catmark_pyramid_creases0", 0x0f4038883d226dd8ull},
        {"catmark_pyramid_creases1", 0x0f4038883d226dd8ull},
        {"catmark_quadstrips", 0x95a39a0eaa49ac4dull},
        {"catmark_rook", 0xe1c1109ff7a5c726ull},
        {"catmark_single_crease", 0x85e9dd86a2251301ull},
        {"catmark_smoothtris0", 0x9a1ae67664a0e3e0ull},
        {"catmark_smoothtris1", 0x9a1ae67664a0e3e0ull},
        {"catmark_square_hedit0", 0xb82fbba99c704ffaull},
        {"catmark_square_hedit1", 0xb82fbba99c704ffaull},
        {"catmark_square_hedit2", 0xb82fbba99c704ffaull},
        {"catmark_square_hedit3", 0xb82fbba99c704ffaull},
        {"catmark_square_hedit4", 0xb82fbba99c704ffaull},
        {"catmark_tent", 0x7372682f7062f082ull},
        {"catmark_tent_creases0", 0x7372682f7062f082ull},
        {"catmark_tent_creases1", 0x7372682f7062f082ull},
        {"catmark_toroidal_tet", 0xe4367ceb46f35e84ull},
        {"catmark_torus", 0x7c835d29e6f93d8dull},
        {"catmark_torus_creases0", 0x49324b2df5fa915eull},
        {"catmark_val2_back2back", 0x8289ddbf7248eaa2ull},
        {"catmark_val2_foldover", 0xd53461b8fa2ae8faull},
        {"catmark_val2_nonman", 0x659cee090b97c38dull},
        {"catmark_xord_boundary", 0x59faa0d9be4d077bull},
        {"catmark_xord_interior", 0xc7b7068fe5eb7347ull},
        {"loop_cube", 0xebd09c43d784994eull},
        {"loop_cube_asymmetric", 0x6bd97f7cbf37fe09ull},
        {"loop_cube_creases0", 0x6bd97f7cbf37fe09ull},
        {"loop_cube_creases1", 0x6bd97f7cbf37fe09ull},
        {"loop_cubes_infsharp", 0x7b3e716242c3a3cdull},
        {"loop_cubes_semisharp", 0x7b3e716242c3a3cdull},
        {"loop_fvar_bound0", 0x828778c38f86e071ull},
        {"loop_fvar_bound1", 0x1c805adad1218d04ull},
        {"loop_fvar_bound2", 0x7bbeb0cbd664c3ddull},
        {"loop_fvar_bound3", 0x61518d4f411e0f8dull},
        {"loop_icos_infsharp", 0xddc75387794d5f43ull},
        {"loop_icos_semisharp", 0xddc75387794d5f43ull},
        {"loop_icosahedron", 0x8c5d76c5eeca6f7dull},
        {"loop_nonman_verts", 0x27480906bdebd2adull},
        {"loop_saddle_edgecorner", 0x76d0a77ccbf28cc3ull},
        {"loop_saddle_edgeonly", 0x76d0a77ccbf28cc3ull},
        {"loop_tetrahedron", 0x0f0cf3f6f1e7070eull},
        {"loop_toroidal_tet", 0x79d206510f3901f1ull},
        {"loop_triangle_edgecorner", 0x787a60c6b8968a0eull},
        {"loop_triangle_edgenone", 0xda6692c6c5dd434dull},
        {"loop_triangle_edgeonly", 0x31af8daed66cc1c0ull},
        {"loop_val2_interior", 0x6e3d52b9bbab70e9ull},
        {"loop_xord_boundary", 0xba99addf84601f79ull},
        {"loop_xord_interior", 0x77c388d7ebae56eaull},
        {"cow", 0x200ab3628e1d77f1ull},
        {"cow nearest", 0xeb6237c9b2e1b221ull},
        {"cow quads", 0x6fa920f0e68fcf42ull},
        {"cow loop", 0xd77d063bc2915ff4ull},
    };
    struct Case {
        std::string name;
        std::shared_ptr<const Topology> topology;
        FaceDivision division;
        UvMap uvs;
        UnbakeOptions options;
    };
    std::vector<Case> cases;
    UnbakeOptions small;
    small.width = 200;
    small.height = 150;
    small.gutter = 3;
    for (const std::string& path : testing::all_cages()) {
        testing::BakeCage c;
        try {
            c = testing::load_bake_cage(path);
        } catch (const Error&) {
            continue;  // degenerate faces that no layout accepts
        }
        if (!c.cage.has_uvs()) continue;
        try {
            cases.push_back({testing::shape_name(path), c.topology, FaceDivision::natural,
                             UvMap::from_cage(c.cage, FaceDivision::natural), small});
        } catch (const Error&) {
            continue;  // UV polygons of zero area, which from_cage refuses
        }
    }
    UnbakeOptions large = small;
    large.width = 700;
    large.height = 600;
    large.filter = Filter::nearest;
    cases.push_back({"cow nearest", cow().topology, FaceDivision::natural,
                     UvMap::from_cage(cow().cage, FaceDivision::natural), large});
    cases.push_back({"cow quads", cow().topology, FaceDivision::quads,
                     UvMap::from_cage(cow().cage, FaceDivision::quads), small});
    subdiv::SurfaceOptions loop;
    loop.scheme = subdiv::Scheme::loop;
    const subdiv::LimitSurface surface = subdiv::LimitSurface::build(cow().cage, loop);
    cases.push_back({"cow loop", cow().topology, surface.division(),
                     UvMap::from_surface(cow().cage, surface), small});
    ASSERT_GT(cases.size(), 10u);
    std::string missing;
    for (const Case& c : cases) {
        const MeshColors colors = numbered_colors(c.topology, c.division);
        uint64_t by_threads[2];
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            by_threads[threads - 1] = fingerprint(unbake(colors, c.uvs, c.options));
        }
        EXPECT_EQ(by_threads[0], by_threads[1]) << c.name << ": 1 and 2 threads differ";
        char line[128];
        std::snprintf(line, sizeof line, "        {\"%s\", 0x%016llxull},\n", c.name.c_str(),
                      static_cast<unsigned long long>(by_threads[0]));
        const auto it = expected.find(c.name);
        if (it == expected.end())
            missing += line;
        else
            EXPECT_EQ(it->second, by_threads[0]) << c.name << " draws another image";
    }
    EXPECT_TRUE(missing.empty()) << "no fingerprint for:\n" << missing;
}

/// Mesh colors at R = 1 (vertex colors only), f32: each vertex's color is its position, so a
/// texel shows the cage point (barycentric on a triangle, bilinear on a quad) of its face point.
MeshColors positions_as_colors(const Cage& cage, const std::shared_ptr<const Topology>& topology) {
    MeshColors colors(ColorLayout::uniform(topology, 1, Positioning::quad), 3, ColorType::f32);
    for (uint32_t v = 0; v < uint32_t(cage.positions.size()); ++v)
        for (uint32_t c = 0; c < 3; ++c) colors.colors().set(v, c, cage.positions[v][c]);
    return colors;
}

// Faces whose UV map is affine (UvMap::is_affine: the triangles, and the quads whose UVs are
// parallelograms) are drawn as their exact UV triangles: every texel centre inside one is
// covered, and every covered texel shows the cage point whose UV is the texel centre. The
// expected point comes from the inverse of the corners' affine map in double, per face
// (independent of the rasterizer); the tolerance is what 0.01 texel moves the point on that
// face (the rasterizer rounds the corners to 1/256 texel) plus float rounding. Texel
// centres within 0.01 texel of a face's edge are not asked about, nor texels a non-affine
// face may reach. Every bundled cage with UVs and the cow, 200 x 150 texels, no gutter.
TEST(Unbake, AffineFacesShowTheCagePointAtEveryTexelCentre) {
    constexpr uint32_t W = 200, H = 150;
    constexpr double kMargin = 0.01;  // texels
    uint64_t checked_texels = 0, strict_texels = 0, cages_with_affine = 0;
    std::vector<std::pair<std::string, testing::BakeCage>> cages;
    for (const std::string& path : testing::all_cages()) {
        try {
            testing::BakeCage c = testing::load_bake_cage(path);
            if (c.cage.has_uvs()) cages.emplace_back(testing::shape_name(path), std::move(c));
        } catch (const Error&) {
        }
    }
    cages.emplace_back("cow", cow());
    for (const auto& [name, c] : cages) {
        std::optional<UvMap> uvs;
        try {
            uvs.emplace(UvMap::from_cage(c.cage, FaceDivision::natural));
        } catch (const Error&) {
            continue;  // UV polygons of zero area
        }
        const MeshColors colors = positions_as_colors(c.cage, c.topology);
        UnbakeOptions options;
        options.width = W;
        options.height = H;
        options.gutter = 0;
        const UnbakeResult r = unbake(colors, *uvs, options);
        std::vector<uint8_t> strict(W * H, 0), near_other(W * H, 0), matched(W * H, 0);
        bool any_affine = false;
        uint32_t corner = 0;
        for (uint32_t f = 0; f < c.cage.num_faces(); corner += c.cage.face_sizes[f], ++f) {
            const uint32_t n = c.cage.face_sizes[f];
            std::vector<glm::dvec2> t(n);  // corners in texels (y down)
            std::vector<glm::dvec3> P(n);
            glm::dvec2 lo(INFINITY), hi(-INFINITY);
            for (uint32_t k = 0; k < n; ++k) {
                const glm::dvec2 uv(c.cage.uvs[c.cage.uv_indices[corner + k]]);
                t[k] = {uv.x * W, (1.0 - uv.y) * H};
                P[k] = glm::dvec3(c.cage.positions[c.cage.face_vertices[corner + k]]);
                lo = glm::min(lo, t[k]);
                hi = glm::max(hi, t[k]);
            }
            const int x0 = std::max(0, int(std::floor(lo.x)) - 1);
            const int x1 = std::min(int(W) - 1, int(std::ceil(hi.x)) + 1);
            const int y0 = std::max(0, int(std::floor(lo.y)) - 1);
            const int y1 = std::min(int(H) - 1, int(std::ceil(hi.y)) + 1);
            const bool affine = (n == 3 || n == 4) && uvs->is_affine(f, 0);
            if (!affine) {
                for (int y = y0; y <= y1; ++y)
                    for (int x = x0; x <= x1; ++x) near_other[size_t(y) * W + x] = 1;
                continue;
            }
            any_affine = true;
            // The affine map's inverse: texel = t0 + e1 u + e2 v (e2 from corner n - 1).
            const glm::dvec2 e1 = t[1] - t[0], e2 = t[n - 1] - t[0];
            const double det = e1.x * e2.y - e1.y * e2.x;
            double area = 0.0;  // twice the signed area: orientation of the polygon
            for (uint32_t k = 0; k < n; ++k) {
                const glm::dvec2 a = t[k], b = t[(k + 1) % n];
                area += a.x * b.y - b.x * a.y;
            }
            // The point moves by |J| per texel, J = dP / d(texel).
            const glm::dvec3 dPu = P[1] - P[0], dPv = P[n - 1] - P[0];
            const glm::dvec3 dx = (dPu * e2.y - dPv * e1.y) / det;
            const glm::dvec3 dy = (dPv * e1.x - dPu * e2.x) / det;
            double scale = 0.0;
            for (const auto& p : P) scale = std::max(scale, glm::length(p));
            const double tolerance =
                (glm::length(dx) + glm::length(dy)) * kMargin + 1e-5 * (scale + 1.0);
            for (int y = y0; y <= y1; ++y) {
                for (int x = x0; x <= x1; ++x) {
                    const glm::dvec2 q(x + 0.5, y + 0.5);
                    double inside = INFINITY;  // distance inside the polygon's nearest edge
                    for (uint32_t k = 0; k < n; ++k) {
                        const glm::dvec2 a = t[k], b = t[(k + 1) % n];
                        const double cross = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
                        inside = std::min(inside, (area > 0 ? cross : -cross) / glm::length(b - a));
                    }
                    const size_t at = size_t(y) * W + x;
                    if (inside > kMargin) strict[at] = 1;
                    if (inside < -kMargin || !r.covered[at]) continue;
                    const glm::dvec2 d = q - t[0];
                    const double u = (d.x * e2.y - d.y * e2.x) / det;
                    const double v = (e1.x * d.y - e1.y * d.x) / det;
                    const glm::dvec3 expected =
                        n == 3 ? P[0] * (1.0 - u - v) + P[1] * u + P[2] * v
                               : P[0] * ((1.0 - u) * (1.0 - v)) + P[1] * (u * (1.0 - v)) +
                                     P[2] * (u * v) + P[3] * ((1.0 - u) * v);
                    double error = 0.0;
                    for (uint32_t ch = 0; ch < 3; ++ch)
                        error =
                            std::max(error, std::abs(double(r.image.at(x, y, ch)) - expected[ch]));
                    if (error <= tolerance) matched[at] = 1;
                }
            }
        }
        if (!any_affine) continue;
        ++cages_with_affine;
        for (uint32_t y = 0; y < H; ++y) {
            for (uint32_t x = 0; x < W; ++x) {
                const size_t at = size_t(y) * W + x;
                if (strict[at]) {
                    ++strict_texels;
                    ASSERT_TRUE(r.covered[at]) << name << ": texel " << x << ", " << y
                                               << " lies inside a face but is not covered";
                }
                if (!r.covered[at] || near_other[at]) continue;
                ++checked_texels;
                ASSERT_TRUE(matched[at])
                    << name << ": texel " << x << ", " << y << " shows (" << r.image.at(x, y, 0)
                    << ", " << r.image.at(x, y, 1) << ", " << r.image.at(x, y, 2)
                    << "), not the point of a face whose UVs hold its centre";
            }
        }
    }
    EXPECT_GT(cages_with_affine, 40u);
    EXPECT_GT(checked_texels, 300000u);
    EXPECT_GT(strict_texels, 300000u);
}

TEST(Unbake, GutterFillsTheGivenNumberOfTexels) {
    // The atlas covers the left half (32 of 64 columns, all rows... of the bottom half).
    const Cage cage = quad_atlas(4, 0.5f);
    const MeshColors colors = face_constants(cage);
    const UvMap uvs = UvMap::from_cage(cage, FaceDivision::natural);
    UnbakeOptions options;
    options.width = options.height = 64;
    options.gutter = 3;
    const UnbakeResult r = unbake(colors, uvs, options);
    EXPECT_EQ(r.covered_texels, 32u * 32u);
    // Covered: x < 32, y >= 32. Gutter: 3 more columns and rows; beyond it, zero.
    for (uint32_t y = 0; y < 64; ++y) {
        for (uint32_t x = 0; x < 64; ++x) {
            const bool covered = x < 32 && y >= 32;
            ASSERT_EQ(r.covered[size_t(y) * 64 + x], covered ? 1 : 0);
            const uint32_t dx = x < 32 ? 0 : x - 31, dy = y >= 32 ? 0 : 32 - y;
            const float value = r.image.at(x, y, 0);
            if (!covered && std::max(dx, dy) <= 3) {
                ASSERT_GT(value, 0.0f) << x << ", " << y;
            } else if (!covered) {
                ASSERT_EQ(value, 0.0f) << x << ", " << y;
            }
        }
    }
    // Straight out of the middle of a face's side (faces are 8 texels tall: y = 40 .. 47),
    // the gutter repeats that face's value.
    EXPECT_NEAR(r.image.at(33, 44, 0), r.image.at(31, 44, 0), 1e-5);
    EXPECT_NEAR(r.image.at(34, 44, 0), r.image.at(31, 44, 0), 1e-5);
}

TEST(Unbake, ProgressAndCancellation) {
    const MeshColors colors = face_constants(quad_atlas(4, 1.0f));
    const UvMap uvs = UvMap::from_cage(quad_atlas(4, 1.0f), FaceDivision::natural);
    UnbakeOptions options;
    options.width = options.height = 1024;  // 32 x 32 tiles: several batches
    options.gutter = 2;
    uint64_t last = 0, total_seen = 0;
    options.progress = [&](uint64_t done, uint64_t total) {
        EXPECT_GT(done, last);
        last = done;
        total_seen = total;
        return true;
    };
    unbake(colors, uvs, options);
    EXPECT_EQ(last, total_seen);
    options.progress = [](uint64_t, uint64_t) { return false; };
    EXPECT_THROW(unbake(colors, uvs, options), Error);
}

TEST(Unbake, RejectsBadSizesAndOtherCages) {
    const MeshColors colors = face_constants(quad_atlas(2, 1.0f));
    UnbakeOptions options;
    options.width = 0;
    EXPECT_THROW(
        unbake(colors, UvMap::from_cage(quad_atlas(2, 1.0f), FaceDivision::natural), options),
        Error);
    options.width = 16;
    EXPECT_THROW(
        unbake(colors, UvMap::from_cage(quad_atlas(3, 1.0f), FaceDivision::natural), options),
        Error);
    // A UV map of the other face division: the same lattice on this all-quad cage
    // (divisions_agree), so the same image; another lattice on the cow's triangles.
    const UnbakeResult natural =
        unbake(colors, UvMap::from_cage(quad_atlas(2, 1.0f), FaceDivision::natural), options);
    const UnbakeResult quads =
        unbake(colors, UvMap::from_cage(quad_atlas(2, 1.0f), FaceDivision::quads), options);
    EXPECT_EQ(natural.image.pixels, quads.image.pixels);
    const MeshColors cow_colors(ColorLayout::uniform(cow().topology, 2), 3, ColorType::u8);
    EXPECT_THROW(unbake(cow_colors, UvMap::from_cage(cow().cage, FaceDivision::quads), options),
                 Error);
}

TEST(Psnr, KnownValues) {
    io::Image a, b;
    a.width = b.width = 4;
    a.height = b.height = 2;
    a.channels = 3;
    b.channels = 4;  // compares min(3, 4) channels
    a.pixels.assign(4 * 2 * 3, 0.5f);
    b.pixels.assign(4 * 2 * 4, 0.5f);
    EXPECT_EQ(psnr(a, b), std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < 8; ++i) b.pixels[i * 4 + 0] = 0.6f;  // one channel of three off by 0.1
    EXPECT_NEAR(psnr(a, b), 10.0 * std::log10(3.0 / 0.01), 1e-4);
    // The mask keeps only texel 0 ... and clamping to [0, 1] applies.
    std::vector<uint8_t> mask(8, 0);
    mask[0] = 1;
    b.pixels[4 * 1 + 1] = 5.0f;  // texel 1, masked out
    EXPECT_NEAR(psnr(a, b, mask), 10.0 * std::log10(3.0 / 0.01), 1e-4);
    mask[1] = 1;
    // texel 1: channel 0 off by 0.1, channel 1 clamped to 1 (off by 0.5).
    const double mse = (0.01 + 0.01 + 0.25) / 6.0;
    EXPECT_NEAR(psnr(a, b, mask), 10.0 * std::log10(1.0 / mse), 1e-4);
    EXPECT_THROW(psnr(a, b, std::vector<uint8_t>(8, 0)), Error);
    b.width = 2;
    EXPECT_THROW(psnr(a, b), Error);
}

/// The cow's texture, baked at the resolutions match_texel_density picks for it and
/// unbaked at 1024^2: PSNR over the covered texels.
struct RoundTrip {
    double psnr = 0.0;
    double coverage = 0.0;
};

RoundTrip cow_round_trip(const UvMap& uvs, FaceDivision division, const char* label) {
    const std::string texture = testing::data_path("spot/cow_texture.png");
    const auto res = match_texel_density(cow().cage, *cow().topology, division, 1024, 1024);
    const ColorLayout layout =
        ColorLayout::build(cow().topology, res, {}, Positioning::quad, division);
    BakeOptions bake;
    bake.type = ColorType::f32;
    const MeshColors colors = bake_texture(layout, uvs, texture, bake);
    UnbakeOptions options;
    options.width = options.height = 1024;
    const UnbakeResult r = unbake(colors, uvs, options);
    const io::Image original = io::read_image(texture);
    RoundTrip out;
    out.psnr = psnr(r.image, original, r.covered);
    out.coverage = double(r.covered_texels) / (1024.0 * 1024.0);
    std::printf("cow round trip (%s): %llu colors, PSNR %.2f dB over %.1f%% of the texels\n", label,
                static_cast<unsigned long long>(layout.num_colors()), out.psnr,
                100.0 * out.coverage);
    return out;
}

// Measured (docs/bake.md): 42.10 dB with cage UVs, 42.11 dB with Loop limit UVs, over
// 49.1% / 49.0% of the texels (docs/performance.md: the UV charts cover 49%). The thresholds are
// the measurements minus 0.5 dB; a bake or unbake that is off by one texel (t not flipped,
// texel centres at integers) loses several dB.
TEST(Unbake, CowRoundTripWithCageUvs) {
    const RoundTrip r = cow_round_trip(UvMap::from_cage(cow().cage, FaceDivision::natural),
                                       FaceDivision::natural, "cage UVs");
    EXPECT_GT(r.psnr, 41.6);
    EXPECT_GT(r.coverage, 0.47);
    EXPECT_LT(r.coverage, 0.51);
}

TEST(Unbake, CowRoundTripWithLoopUvs) {
    subdiv::SurfaceOptions options;
    options.scheme = subdiv::Scheme::loop;
    const subdiv::LimitSurface surface = subdiv::LimitSurface::build(cow().cage, options);
    const RoundTrip r =
        cow_round_trip(UvMap::from_surface(cow().cage, surface), surface.division(), "Loop UVs");
    EXPECT_GT(r.psnr, 41.6);
    EXPECT_GT(r.coverage, 0.47);
    EXPECT_LT(r.coverage, 0.51);
}

TEST(Unbake, SmoothTextureRoundTrip) {
    // Bake the smooth function at R = 16 and unbake it. Away from UV seams every covered
    // texel is within the interpolation error of f (lattice steps < 0.001 UV: ~1e-3 for
    // the sine). On seams a vertex or edge color is the mean of both sides' lookups (one
    // color per vertex: bake.hpp's seam rule), so texels next to seams differ by up to
    // half the jump of f across the seam; they are a few percent of the texels.
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 16);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    BakeOptions bake;
    bake.type = ColorType::f32;
    const MeshColors colors = bake_texture(layout, uvs, testing::smooth_texture(), bake);
    UnbakeOptions options;
    options.width = options.height = 512;
    options.gutter = 0;
    const UnbakeResult r = unbake(colors, uvs, options);
    double sum = 0.0;
    uint64_t count = 0, off = 0;
    for (uint32_t y = 0; y < 512; ++y)
        for (uint32_t x = 0; x < 512; ++x)
            for (uint32_t c = 0; r.covered[size_t(y) * 512 + x] && c < 2; ++c) {
                const double e =
                    std::abs(double(r.image.at(x, y, c)) -
                             testing::smooth_function((x + 0.5) / 512, (y + 0.5) / 512, c));
                sum += e;
                ++count;
                if (e > 0.01) ++off;
            }
    ASSERT_GT(count, 0u);
    std::printf(
        "smooth round trip at R = 16: mean texel error %.6f, %.2f%% of texels off by > 0.01\n",
        sum / double(count), 100.0 * double(off) / double(count));
    EXPECT_LT(sum / double(count), 0.002);
    EXPECT_LT(double(off) / double(count), 0.03);
}

}  // namespace
}  // namespace meshcolors::bake
