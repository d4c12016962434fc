// unbake and psnr: exact coverage with the fill rule on a regular atlas, gutter dilation,
// determinism, and the bake -> unbake round trip of the spot cow.

#include "meshcolors/bake/unbake.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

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

TEST(Unbake, RegularAtlasCoversEveryTexelOnce) {
    // 8 x 8 faces over a 64 x 64 image: each face owns exactly its 8 x 8 texels.
    const Cage cage = quad_atlas(8, 1.0f);
    const MeshColors colors = face_constants(cage);
    const UvMap uvs = UvMap::from_cage(cage, FaceDivision::natural);
    UnbakeOptions options;
    options.width = options.height = 64;
    options.gutter = 0;
    const UnbakeResult r = unbake(colors, uvs, options);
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

TEST(Unbake, TexelCentresOnSharedEdgesGoToOneFace) {
    // 3 x 3 faces over 24 x 24 texels, shifted by half a texel: face borders run through
    // texel centres. Every texel is covered, and the top-left rule gives each to one face
    // deterministically (the same answer at 1 thread and at all threads).
    Cage cage = quad_atlas(3, 1.0f);
    for (auto& uv : cage.uvs) uv += glm::vec2(0.5f / 24.0f);
    const MeshColors colors = face_constants(cage);
    const UvMap uvs = UvMap::from_cage(cage, FaceDivision::natural);
    UnbakeOptions options;
    options.width = options.height = 24;
    options.gutter = 0;
    const UnbakeResult all = unbake(colors, uvs, options);
    UnbakeResult one;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = unbake(colors, uvs, options);
    }
    EXPECT_EQ(all.image.pixels, one.image.pixels);
    EXPECT_EQ(all.covered, one.covered);
    // The atlas now misses the left column and bottom row's half texels: columns x = 0 and
    // rows y = 23 have their centres exactly on the atlas' border edges; the fill rule keeps
    // one of each pair of opposite borders.
    uint64_t covered = all.covered_texels;
    EXPECT_GE(covered, 23u * 23u);
    EXPECT_LE(covered, 24u * 24u);
    for (uint32_t y = 0; y < 24; ++y)
        for (uint32_t x = 0; x < 24; ++x)
            if (all.covered[size_t(y) * 24 + x]) {
                const float value = all.image.at(x, y, 0);
                // Four equal vertex colors: exact up to float rounding of the weights.
                ASSERT_NEAR(value, std::round(value), 1e-5) << "a blend at " << x << ", " << y;
                ASSERT_GE(value, 1.0f - 1e-5f);
                ASSERT_LE(value, 9.0f + 1e-5f);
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
    UnbakeOptions options;
    options.width = 384;
    options.height = 320;
    options.gutter = 3;
    UnbakeResult by_thread[2];
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        by_thread[threads - 1] = unbake(colors, uvs, options);
    }
    EXPECT_GT(by_thread[0].covered_texels, 384u * 320u / 4);
    EXPECT_EQ(by_thread[0].covered, by_thread[1].covered);
    EXPECT_TRUE(by_thread[0].image.pixels == by_thread[1].image.pixels);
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
