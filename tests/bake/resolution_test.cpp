// match_texel_density: powers of two following the texture's texel density, clamped, and
// halved to fit a color budget.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fixtures.hpp"
#include "meshcolors/bake/bake.hpp"
#include "meshcolors/core/error.hpp"
#include "test_data.hpp"

namespace meshcolors::bake {
namespace {

using testing::cow;

bool is_pow2(uint32_t r) { return r != 0 && (r & (r - 1)) == 0; }

uint64_t count(const testing::BakeCage& c, const std::vector<uint32_t>& res,
               FaceDivision division = FaceDivision::natural) {
    return ColorLayout::build(c.topology, res, {}, Positioning::quad, division).num_colors();
}

TEST(MatchTexelDensity, KnownFaces) {
    // A quad covering a quarter of the atlas' width and height of a 1024^2 texture covers
    // 256^2 texels: R = 256. The triangle over half of it has 256^2 / 2 texels: R = 256 too.
    // A pentagon is split into 5 sub-faces: R = 2 sqrt(A / 5).
    Cage cage;
    cage.name = "known";
    cage.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0},    {0, 1, 0}, {2, 0, 0},
                      {3, 0, 0}, {3, 1, 0}, {2.5f, 2, 0}, {2, 1, 0}};
    cage.face_sizes = {4, 3, 5};
    cage.face_vertices = {0, 1, 2, 3, 1, 4, 2, 4, 5, 6, 7, 8};
    cage.uvs = {{0, 0},         {0.25f, 0},       {0.25f, 0.25f}, {0, 0.25f},
                {0.5f, 0},      {0.75f, 0},       {0.5f, 0.25f},  {0.5f, 0.5f},
                {0.625f, 0.5f}, {0.625f, 0.625f}, {0.5f, 0.625f}, {0.55f, 0.55f}};
    cage.uv_indices = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 10};
    const Topology topology = cage.topology();
    const auto res = match_texel_density(cage, topology, FaceDivision::natural, 1024, 1024);
    EXPECT_EQ(res[0], 256u);
    EXPECT_EQ(res[1], 256u);
    // Pentagon: area of its UV polygon (shoelace) * 1024^2 / 5 per sub-face.
    double twice = 0.0;
    for (int k = 0; k < 5; ++k) {
        const glm::vec2 a = cage.uvs[cage.uv_indices[7 + k]],
                        b = cage.uvs[cage.uv_indices[7 + (k + 1) % 5]];
        twice += double(a.x) * b.y - double(b.x) * a.y;
    }
    const double r = 2.0 * std::sqrt(std::abs(twice) / 2.0 * 1024.0 * 1024.0 / 5.0);
    EXPECT_EQ(res[2], 1u << uint32_t(std::lround(std::log2(r))));
    // Under quads division the triangle is divided into 3 sub-faces: 2 sqrt(A / 3).
    const auto quads = match_texel_density(cage, topology, FaceDivision::quads, 1024, 1024);
    EXPECT_EQ(quads[0], 256u);
    EXPECT_EQ(quads[1], 1u << uint32_t(std::lround(std::log2(2.0 * std::sqrt(32768.0 / 3.0)))));
    // Non-square textures: the texel count is what matters.
    EXPECT_EQ(match_texel_density(cage, topology, FaceDivision::natural, 4096, 256)[0], 256u);
}

TEST(MatchTexelDensity, PowersOfTwoMonotoneInTextureSize) {
    std::vector<uint32_t> previous;
    for (uint32_t size : {64u, 128u, 256u, 512u, 1024u, 2048u, 4096u}) {
        ResolutionOptions options;
        options.max_resolution = 64;
        const auto res = match_texel_density(cow().cage, *cow().topology, FaceDivision::natural,
                                             size, size, options);
        ASSERT_EQ(res.size(), cow().cage.num_faces());
        for (size_t f = 0; f < res.size(); ++f) {
            ASSERT_TRUE(is_pow2(res[f])) << "face " << f << ": " << res[f];
            ASSERT_GE(res[f], 1u);
            ASSERT_LE(res[f], 64u);
            if (!previous.empty()) {
                ASSERT_GE(res[f], previous[f]) << "face " << f << " at " << size;
                // Doubling the texture's side doubles sqrt(texels): exactly one step up.
                if (previous[f] > 1 && previous[f] < 64) ASSERT_EQ(res[f], 2 * previous[f]);
            }
        }
        previous = res;
    }
}

TEST(MatchTexelDensity, CowAtItsTextureSize) {
    // The cow's 5856 triangles cover about 49% of its 1024^2 texture: ~88 texels each,
    // R = sqrt(2 * 88) ~ 13, so mostly 8 and 16.
    const auto res =
        match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 1024, 1024);
    const uint64_t colors = count(cow(), res);
    std::printf("cow at 1024^2: %llu colors\n", static_cast<unsigned long long>(colors));
    EXPECT_GT(colors, 1024u * 1024u * 49 / 100 / 2);
    EXPECT_LT(colors, 1024u * 1024u * 49 / 100 * 2);
    const size_t mid =
        size_t(std::count(res.begin(), res.end(), 8u) + std::count(res.begin(), res.end(), 16u));
    EXPECT_GT(mid, res.size() / 2);
}

TEST(MatchTexelDensity, RespectsTheBudget) {
    const auto unbounded =
        match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 2048, 2048);
    const uint64_t unconstrained = count(cow(), unbounded);
    const uint32_t largest = *std::max_element(unbounded.begin(), unbounded.end());
    // Just under: only the largest faces are halved, once.
    ResolutionOptions options;
    options.budget_colors = unconstrained - 1;
    const auto tight = match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 2048,
                                           2048, options);
    EXPECT_LE(count(cow(), tight), options.budget_colors);
    for (size_t f = 0; f < unbounded.size(); ++f)
        ASSERT_EQ(tight[f], unbounded[f] == largest ? largest / 2 : unbounded[f]) << "face " << f;
    // Far under: every result fits, all powers of two.
    for (uint64_t budget : {unconstrained / 3, unconstrained / 20, uint64_t(20000)}) {
        options.budget_colors = budget;
        const auto res = match_texel_density(cow().cage, *cow().topology, FaceDivision::natural,
                                             2048, 2048, options);
        EXPECT_LE(count(cow(), res), budget);
        EXPECT_TRUE(std::all_of(res.begin(), res.end(), is_pow2));
    }
    // Resolution 1 on triangles is vertex colors only (no edge or face colors)...
    const uint64_t minimum = cow().topology->num_vertices();
    options.budget_colors = minimum;
    const auto ones = match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 2048,
                                          2048, options);
    EXPECT_TRUE(std::all_of(ones.begin(), ones.end(), [](uint32_t r) { return r == 1; }));
    // ... and less than that is an error naming the budget.
    options.budget_colors = minimum - 1;
    try {
        match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 2048, 2048,
                            options);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find(std::to_string(minimum - 1)), std::string::npos)
            << e.what();
    }
}

TEST(MatchTexelDensity, MaxResolutionIsAPowerOfTwoCap) {
    ResolutionOptions options;
    options.max_resolution = 12;  // not a power of two: the cap is 8
    const auto res = match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 8192,
                                         8192, options);
    EXPECT_TRUE(
        std::all_of(res.begin(), res.end(), [](uint32_t r) { return r <= 8 && is_pow2(r); }));
    // At 8192^2 the cow's faces ask for ~100: nearly all are capped.
    EXPECT_GT(std::count(res.begin(), res.end(), 8u), std::ptrdiff_t(res.size() * 9 / 10));
    options.max_resolution = 0;
    EXPECT_THROW(
        match_texel_density(cow().cage, *cow().topology, FaceDivision::natural, 64, 64, options),
        Error);
}

TEST(MatchTexelDensity, NeedsUvs) {
    Cage cage = cow().cage;
    cage.uv_indices.clear();
    EXPECT_THROW(match_texel_density(cage, *cow().topology, FaceDivision::natural, 64, 64), Error);
}

TEST(ResolutionsForTexture, TheTexelRuleOnASelection) {
    // Every face of a selection gets what texel matching gives it on the whole cage (no
    // budget), in the selection's order.
    const auto& c = cow();
    for (uint32_t size : {64u, 1024u, 4096u}) {
        const auto all =
            match_texel_density(c.cage, *c.topology, FaceDivision::natural, size, size);
        std::vector<uint32_t> faces;
        for (uint32_t f = c.cage.num_faces(); f-- > 0;)
            if (f % 5 == 2) faces.push_back(f);
        const auto some =
            resolutions_for_texture(c.cage, *c.topology, FaceDivision::natural, faces, size, size);
        ASSERT_EQ(some.size(), faces.size());
        for (size_t i = 0; i < faces.size(); ++i) ASSERT_EQ(some[i], all[faces[i]]) << faces[i];
    }
    const std::vector<uint32_t> bad = {c.cage.num_faces()};
    try {
        (void)resolutions_for_texture(c.cage, *c.topology, FaceDivision::natural, bad, 64, 64);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("face " + std::to_string(c.cage.num_faces())),
                  std::string::npos);
    }
}

}  // namespace
}  // namespace meshcolors::bake
