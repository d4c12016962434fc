// Painting through a BlockPointIndex (positions computed on the fly for the blocks a brush
// reaches): the same points as PointIndex's queries over the same positions, and stamps
// and strokes bit-identical to the PointIndex ones, on every bundled cage and the cow, for
// one and two threads.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <glm/common.hpp>
#include <random>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/paint.hpp"
#include "meshcolors/core/point_index.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

/// A BlockPointIndex over the cage positions of `l`, with blocks breaking at the kinds.
BlockPointIndex block_index(const Cage& cage, const ColorLayout& l, uint32_t block_size,
                            uint32_t threads = 0) {
    BlockPointIndexOptions o;
    o.block_size = block_size;
    o.threads = threads;
    o.breaks = {l.num_vertex_colors(), l.num_vertex_colors() + l.num_edge_colors()};
    return BlockPointIndex::build(
        l.num_colors(),
        [&cage, &l](uint64_t b, uint64_t e, glm::vec3* out) {
            color_positions(cage, l, b, e, out);
        },
        o);
}

float extent(const std::vector<glm::vec3>& p) {
    glm::vec3 lo = p[0], hi = p[0];
    for (const auto& q : p) {
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
}

void expect_same_hits(const std::vector<PointHit>& a, const std::vector<PointHit>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(a[k].index, b[k].index);
        ASSERT_EQ(a[k].distance, b[k].distance);  // bit for bit
    }
}

TEST(BlockPointIndex, FindsWhatPointIndexFinds) {
    std::mt19937 rng(81);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l =
            testing::random_layout(c.topology, rng, 6, false, true, Positioning::quad);
        const std::vector<glm::vec3> positions = color_positions(c.cage, l);
        const PointIndex points = PointIndex::build(positions);
        const uint32_t block_size = rng() % 2 ? 16 : 256;
        const BlockPointIndex blocks = block_index(c.cage, l, block_size);
        ASSERT_EQ(blocks.size(), positions.size());
        const float size = extent(positions);
        BlockPointIndex::Cache cache;
        std::vector<PointHit> a, b, d;
        for (int k = 0; k < 40; ++k) {
            const float radius = size * (k % 10 == 0 ? 2.0f : 0.01f + 0.3f * unit(rng));
            const glm::vec3 centre = positions[rng() % positions.size()] +
                                     glm::vec3(unit(rng), unit(rng), unit(rng)) * size * 0.05f;
            points.query(centre, radius, a);
            blocks.query(centre, radius, b);
            blocks.query(centre, radius, d, &cache);  // from the cache, partly
            expect_same_hits(a, b);
            expect_same_hits(a, d);
            EXPECT_EQ(blocks.any_within(centre, radius), points.any_within(centre, radius));
            // Off the surface: far away, nothing.
            const glm::vec3 far = centre + glm::vec3(10.0f * size);
            EXPECT_FALSE(blocks.any_within(far, 0.5f * size));
        }
    }
}

TEST(BlockPointIndex, SameIndexForOneAndTwoThreads) {
    const auto& c = loaded_cages().back();  // the cow
    const ColorLayout l = ColorLayout::uniform(c.topology, 8);
    const BlockPointIndex one = block_index(c.cage, l, 64, 1), two = block_index(c.cage, l, 64, 2);
    EXPECT_EQ(one.blocks(), two.blocks());
    EXPECT_EQ(one.depth(), two.depth());
    const std::vector<glm::vec3> positions = color_positions(c.cage, l);
    std::mt19937 rng(82);
    std::vector<PointHit> a, b;
    for (int k = 0; k < 50; ++k) {
        const glm::vec3 centre = positions[rng() % positions.size()];
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one.query(centre, k % 2 ? 0.1f : 0.6f, a);
        }
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
            two.query(centre, k % 2 ? 0.1f : 0.6f, b);
        }
        expect_same_hits(a, b);
        if (k % 2 == 0) EXPECT_GT(a.size(), 16384u);  // positions computed in parallel
    }
}

TEST(BlockPointIndex, HoldsFarLessThanThePositions) {
    const auto& c = loaded_cages().back();
    const ColorLayout l = ColorLayout::uniform(c.topology, 16);
    const BlockPointIndex index = block_index(c.cage, l, 256);
    EXPECT_LT(index.memory_bytes(), l.num_colors() * sizeof(glm::vec3) / 16);
    EXPECT_LE(index.memory_bytes(), BlockPointIndex::memory_estimate(l.num_colors(), 256));
}

TEST(BlockPointIndex, BadInputIsRefused) {
    const auto positions = [](uint64_t b, uint64_t e, glm::vec3* out) {
        for (uint64_t i = b; i < e; ++i)
            out[i - b] = glm::vec3(float(i), 0.0f, i == 700 ? NAN : 0.0f);
    };
    try {
        (void)BlockPointIndex::build(1000, positions);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("point 700 "), std::string::npos) << e.what();
    }
    BlockPointIndexOptions o;
    o.block_size = 8;
    EXPECT_THROW((void)BlockPointIndex::build(10, positions, o), Error);
    o.block_size = 16;
    o.breaks = {11};
    EXPECT_THROW((void)BlockPointIndex::build(10, positions, o), Error);
    EXPECT_THROW((void)BlockPointIndex::build(10, PositionRange{}), Error);
}

TEST(BlockPaint, StampsAndStrokesAreThoseOfPointIndex) {
    std::mt19937 rng(83);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const ColorType types[] = {ColorType::u8, ColorType::f16, ColorType::f32};
    int cage_number = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l =
            testing::random_layout(c.topology, rng, 5, false, true, Positioning::quad);
        const MeshColors original = testing::random_colors(l, 3, types[cage_number++ % 3], rng);
        const std::vector<glm::vec3> positions = color_positions(c.cage, l);
        const PointIndex points = PointIndex::build(positions);
        const BlockPointIndex blocks = block_index(c.cage, l, 32);
        const float size = extent(positions);
        MeshColors by_points = original, by_blocks = original;
        for (int k = 0; k < 6; ++k) {
            Brush brush;
            brush.falloff = k % 2 ? Falloff::smooth : Falloff::constant;
            brush.blend = BlendMode(k % 4);
            brush.radius = size * (0.03f + 0.2f * unit(rng));
            brush.opacity = unit(rng);
            brush.value = {unit(rng), unit(rng), unit(rng)};
            PaintChange a, b;
            if (k % 3 == 0) {
                const glm::vec3 centre = positions[rng() % positions.size()];
                a = stamp(by_points, points, centre, brush);
                b = stamp(by_blocks, blocks, centre, brush);
            } else {
                const std::vector<glm::vec3> line{positions[rng() % positions.size()],
                                                  positions[rng() % positions.size()]};
                a = stroke(by_points, points, line, 0.3f, brush);
                b = stroke(by_blocks, blocks, line, 0.3f, brush);
            }
            ASSERT_EQ(a.colors, b.colors);
            ASSERT_EQ(a.vertices, b.vertices);
            ASSERT_EQ(a.edges, b.edges);
            ASSERT_EQ(a.faces, b.faces);
            ASSERT_EQ(a.redraw_faces, b.redraw_faces);
            ASSERT_EQ(a.stamps, b.stamps);
            ASSERT_EQ(a.undo.bytes, b.undo.bytes);
            ASSERT_EQ(by_points.colors(), by_blocks.colors());
        }
        // A mismatched index is refused before anything changes.
        const ColorLayout other = ColorLayout::uniform(c.topology, 1);
        const BlockPointIndex wrong = block_index(c.cage, other, 16);
        Brush brush;
        brush.value = {1.0f, 1.0f, 1.0f};
        if (other.num_colors() != l.num_colors()) {
            EXPECT_THROW((void)stamp(by_blocks, wrong, positions[0], brush), Error);
            EXPECT_EQ(by_points.colors(), by_blocks.colors());
        }
    }
}

}  // namespace
}  // namespace meshcolors
