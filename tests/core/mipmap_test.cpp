// Mip-maps of mesh colors: level structure, constants stay constant on every cage, linear
// functions stay linear on flat cages, and every level is itself continuous.

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

TEST(Mipmap, LevelsHalveResolutionDownToOne) {
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const MeshColors base(ColorLayout::uniform(c.topology, 8), 1, ColorType::f32);
        const auto chain = build_mip_chain(base);
        ASSERT_EQ(chain.size(), 4u);
        for (size_t l = 0; l < chain.size(); ++l) {
            for (uint32_t r : chain[l].layout().face_resolutions()) EXPECT_EQ(r, 8u >> l);
            for (uint32_t r : chain[l].layout().edge_resolutions()) EXPECT_EQ(r, 8u >> l);
        }
        EXPECT_EQ(chain.back().layout().num_edge_colors(), 0u);
    }
}

TEST(Mipmap, ConstantsStayConstantOnEveryCage) {
    std::mt19937 rng(17);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const auto layout = testing::random_layout(c.topology, rng, 16, true, false, Positioning::quad,
                                                   rng() % 2 ? FaceDivision::quads : FaceDivision::natural);
        MeshColors base(layout, 2, ColorType::f32);
        for (uint64_t i = 0; i < base.num_colors(); ++i) {
            base.colors().set(i, 0, 0.625f);
            base.colors().set(i, 1, -3.0f);
        }
        const auto chain = build_mip_chain(base);
        for (size_t l = 1; l < chain.size(); ++l)
            for (uint64_t i = 0; i < chain[l].num_colors(); ++i) {
                ASSERT_NEAR(chain[l].colors().get(i, 0), 0.625f, 1e-6f) << "level " << l << " color " << i;
                ASSERT_NEAR(chain[l].colors().get(i, 1), -3.0f, 1e-5f) << "level " << l << " color " << i;
            }
    }
}

Cage flat_quad_grid(uint32_t N) {
    Cage g;
    for (uint32_t y = 0; y <= N; ++y)
        for (uint32_t x = 0; x <= N; ++x) g.positions.push_back({float(x), float(y), 0.0f});
    for (uint32_t y = 0; y < N; ++y)
        for (uint32_t x = 0; x < N; ++x) {
            const uint32_t a = y * (N + 1) + x;
            g.face_sizes.push_back(4);
            for (uint32_t v : {a, a + 1, a + N + 2, a + N + 1}) g.face_vertices.push_back(v);
        }
    return g;
}

// Triangulated grid, every square split along the same diagonal: one affine lattice.
Cage flat_tri_grid(uint32_t N) {
    Cage g;
    for (uint32_t y = 0; y <= N; ++y)
        for (uint32_t x = 0; x <= N; ++x) g.positions.push_back({float(x), float(y), 0.0f});
    for (uint32_t y = 0; y < N; ++y)
        for (uint32_t x = 0; x < N; ++x) {
            const uint32_t a = y * (N + 1) + x, b = a + 1, c = a + N + 2, d = a + N + 1;
            const uint32_t tris[2][3] = {{a, b, c}, {a, c, d}};
            for (const auto& tri : tris) {
                g.face_sizes.push_back(3);
                for (uint32_t v : tri) g.face_vertices.push_back(v);
            }
        }
    return g;
}

TEST(Mipmap, LinearFunctionsStayLinearOnFlatCages) {
    for (const Cage& grid : {flat_quad_grid(4), flat_tri_grid(4)}) {
        auto topo = std::make_shared<const Topology>(grid.topology());
        for (Positioning pos : {Positioning::quad, Positioning::triangle_pair}) {
            const auto f = [](const glm::vec3& p) { return 0.25f + 0.1f * p.x + 0.05f * p.y; };
            MeshColors base(ColorLayout::uniform(topo, 16, pos), 1, ColorType::f32);
            fill(base, color_positions(grid, base.layout()),
                 [&](const glm::vec3& p, float* out) { out[0] = f(p); });
            const auto chain = build_mip_chain(base);
            ASSERT_EQ(chain.size(), 5u);
            for (size_t l = 1; l < chain.size(); ++l) {
                const auto positions = color_positions(grid, chain[l].layout());
                for (uint64_t i = 0; i < chain[l].num_colors(); ++i)
                    ASSERT_NEAR(chain[l].colors().get(i, 0), f(positions[i]), 2e-6f)
                        << "level " << l << " color " << i << " site kind "
                        << int(chain[l].layout().locate(i).kind);
            }
        }
    }
}

TEST(Mipmap, FiltersInsteadOfSubsampling) {
    // A checkerboard at the finest lattice averages out one level down (a subsampler would
    // keep the extreme values).
    const Cage grid = flat_quad_grid(2);
    auto topo = std::make_shared<const Topology>(grid.topology());
    MeshColors base(ColorLayout::uniform(topo, 8), 1, ColorType::f32);
    const auto positions = color_positions(grid, base.layout());
    fill(base, positions, [](const glm::vec3& p, float* out) {
        const int i = int(std::lround(p.x * 8)), j = int(std::lround(p.y * 8));
        out[0] = (i + j) % 2 ? 1.0f : 0.0f;
    });
    const MeshColors level1 = downsample(base);
    for (uint64_t i = 0; i < level1.layout().num_face_colors(); ++i) {
        const uint64_t idx = level1.layout().num_vertex_colors() + level1.layout().num_edge_colors() + i;
        EXPECT_NEAR(level1.colors().get(idx, 0), 0.5f, 0.01f);  // tent over a checker: 1/2
    }
}

TEST(Mipmap, NonPowerOfTwoIsAClearError) {
    const Cage grid = flat_quad_grid(2);
    auto topo = std::make_shared<const Topology>(grid.topology());
    const MeshColors mc(ColorLayout::build(topo, std::vector<uint32_t>{4, 4, 6, 4}), 1, ColorType::f32);
    try {
        (void)downsample(mc);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("face 2 has resolution 6"), std::string::npos) << e.what();
    }
    const MeshColors ones(ColorLayout::uniform(topo, 1), 1, ColorType::f32);
    EXPECT_THROW(downsample(ones), Error);
    EXPECT_EQ(build_mip_chain(ones).size(), 1u);
}

// MipChain is build_mip_chain without the copy of level 0: level 0 is the very colors it
// was given (the same object: no copy), and every coarser level is the same bytes as
// build_mip_chain's, on every bundled cage, for u8 and f32 colors and random layouts.
TEST(Mipmap, MipChainSharesLevelZeroAndHasTheSameLevels) {
    std::mt19937 rng(31);
    size_t cages = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const auto layout =
            testing::random_layout(c.topology, rng, 8, true, false, Positioning::quad,
                                   rng() % 2 ? FaceDivision::quads : FaceDivision::natural);
        const ColorType type = rng() % 2 ? ColorType::u8 : ColorType::f32;
        const auto base =
            std::make_shared<const MeshColors>(testing::random_colors(layout, 3, type, rng));
        const MipChain chain(base);
        const std::vector<MeshColors> copied = build_mip_chain(*base);
        ASSERT_EQ(chain.size(), copied.size());
        EXPECT_EQ(&chain[0], base.get());
        EXPECT_EQ(chain.base(), base);
        uint64_t coarser = 0;
        for (size_t l = 0; l < chain.size(); ++l) {
            const ColorBuffer& a = chain[l].colors();
            const ColorBuffer& b = copied[l].colors();
            EXPECT_EQ(chain[l].layout().face_resolutions(), copied[l].layout().face_resolutions());
            ASSERT_EQ(a.size_bytes(), b.size_bytes()) << "level " << l;
            EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0) << "level " << l;
            if (l > 0) coarser += b.size_bytes();
        }
        EXPECT_EQ(chain.coarser_bytes(), coarser);
        // What MipChain's memory check counts covers the coarser levels it keeps.
        EXPECT_GE(mip_chain_bytes(*base), coarser);
        ++cages;
    }
    EXPECT_GT(cages, 50u);
    EXPECT_EQ(MipChain().size(), 0u);
    EXPECT_THROW(MipChain(nullptr), Error);
}

// MipChain's progress counts the finer levels' colors, rising to its total after the last
// level; a false return stops it with Error(cancelled).
TEST(Mipmap, MipChainReportsProgressAndCancels) {
    const auto& c = loaded_cages().front();
    const auto base =
        std::make_shared<const MeshColors>(ColorLayout::uniform(c.topology, 8), 1, ColorType::f32);
    std::vector<std::pair<uint64_t, uint64_t>> calls;
    const MipChain chain(base, [&](uint64_t done, uint64_t total) {
        calls.emplace_back(done, total);
        return true;
    });
    ASSERT_EQ(chain.size(), 4u);
    ASSERT_EQ(calls.size(), 4u);  // before the first level, then after each
    const uint64_t total = base->num_colors() + chain[1].num_colors() + chain[2].num_colors();
    EXPECT_EQ(calls.front(), std::make_pair(uint64_t(0), total));
    EXPECT_EQ(calls.back(), std::make_pair(total, total));
    for (size_t i = 1; i < calls.size(); ++i) EXPECT_GT(calls[i].first, calls[i - 1].first);
    try {
        MipChain(base, [](uint64_t done, uint64_t) { return done == 0; });
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
    }
}

}  // namespace
}  // namespace meshcolors
