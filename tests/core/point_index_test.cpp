// PointIndex: every radius query returns exactly the points a brute-force scan over every
// point finds, in increasing index order, on the color positions of every bundled cage;
// the same for 1 and 2 threads; and still after move() and remap() (a geometry edit and an
// edit that renumbers, adds and removes colors).

#include "meshcolors/core/point_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/resample.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

/// The brute-force answer: every i with |p_i - c|^2 <= r^2 (in double), increasing.
std::vector<uint64_t> brute_force(const std::vector<glm::vec3>& points, const glm::vec3& c,
                                  float r) {
    std::vector<uint64_t> out;
    const double r2 = double(r) * double(r);
    for (uint64_t i = 0; i < points.size(); ++i) {
        const double dx = double(points[i].x) - c.x, dy = double(points[i].y) - c.y,
                     dz = double(points[i].z) - c.z;
        if (dx * dx + dy * dy + dz * dz <= r2) out.push_back(i);
    }
    return out;
}

std::vector<uint64_t> indices(const std::vector<PointHit>& hits) {
    std::vector<uint64_t> out;
    for (const auto& h : hits) out.push_back(h.index);
    return out;
}

struct Bounds {
    glm::vec3 lo, hi;
    float diagonal() const {
        const glm::vec3 d = hi - lo;
        return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    }
};

Bounds bounds(const std::vector<glm::vec3>& points) {
    Bounds b{points[0], points[0]};
    for (const auto& p : points) {
        b.lo = glm::vec3(std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z));
        b.hi = glm::vec3(std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z));
    }
    return b;
}

/// Queries around random points (color positions, jittered, and anywhere in the box) at
/// radii from 0 to the whole model, each checked against brute force.
void expect_queries_match(const PointIndex& index, const std::vector<glm::vec3>& points,
                          std::mt19937& rng, int queries) {
    ASSERT_EQ(index.size(), points.size());
    const Bounds b = bounds(points);
    const float diag = std::max(b.diagonal(), 1e-3f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<PointHit> hits;
    for (int q = 0; q < queries; ++q) {
        glm::vec3 c;
        switch (q % 3) {
            case 0:
                c = points[rng() % points.size()];
                break;  // exactly on a point
            case 1:
                c = points[rng() % points.size()] +
                    glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f) * diag * 0.05f;
                break;
            default:
                c = b.lo + glm::vec3(unit(rng), unit(rng), unit(rng)) * (b.hi - b.lo);
        }
        const float scales[] = {0.0f, 0.002f, 0.02f, 0.1f, 0.4f, 2.0f};
        const float r = scales[q % 6] * diag * (0.5f + unit(rng));
        index.query(c, r, hits);
        const std::vector<uint64_t> expected = brute_force(points, c, r);
        ASSERT_EQ(indices(hits), expected) << "query " << q << " radius " << r;
        for (const auto& h : hits) {
            ASSERT_EQ(h.distance, std::sqrt(distance_squared(points[h.index], c)));
        }
        ASSERT_EQ(index.any_within(c, r), !expected.empty());
    }
}

TEST(PointIndex, QueriesMatchBruteForceOnEveryCage) {
    std::mt19937 rng(61);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l =
            testing::random_layout(c.topology, rng, 5, false, false, Positioning::quad);
        const std::vector<glm::vec3> points = color_positions(c.cage, l);
        for (uint32_t leaf : {2u, 32u}) {
            PointIndexOptions options;
            options.leaf_size = leaf;
            const PointIndex index = PointIndex::build(points, options);
            expect_queries_match(index, points, rng, 24);
            for (uint64_t i = 0; i < points.size(); i += 7) ASSERT_EQ(index.position(i), points[i]);
        }
    }
}

TEST(PointIndex, EmptySingleAndDuplicatePoints) {
    const PointIndex empty = PointIndex::build(std::vector<glm::vec3>{});
    EXPECT_EQ(empty.size(), 0u);
    EXPECT_TRUE(empty.query(glm::vec3(0.0f), 1e30f).empty());
    // Many copies of a few points: the median splits break ties by index.
    std::vector<glm::vec3> points(5000, glm::vec3(1.0f, 2.0f, 3.0f));
    for (size_t i = 0; i < points.size(); i += 3) points[i] = glm::vec3(1.0f, 2.0f, 4.0f);
    std::mt19937 rng(62);
    for (uint32_t leaf : {2u, 7u, 1024u}) {
        PointIndexOptions options;
        options.leaf_size = leaf;
        const PointIndex index = PointIndex::build(points, options);
        expect_queries_match(index, points, rng, 30);
        EXPECT_EQ(index.query(glm::vec3(1.0f, 2.0f, 3.0f), 0.0f).size(), 5000u - 1667u);
    }
    const PointIndex one = PointIndex::build(std::vector<glm::vec3>{glm::vec3(0.5f)});
    EXPECT_EQ(indices(one.query(glm::vec3(0.5f), 0.0f)), std::vector<uint64_t>{0});
    EXPECT_TRUE(one.query(glm::vec3(0.5f), -1.0f).empty());
    EXPECT_TRUE(one.query(glm::vec3(0.5f), std::nanf("")).empty());
}

TEST(PointIndex, SameTreeAndAnswersForOneAndTwoThreads) {
    std::mt19937 rng(63);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<glm::vec3> points(300000);
    for (auto& p : points) {  // a sphere's surface, some points repeated
        p = glm::vec3(unit(rng), unit(rng), unit(rng));
        const float n = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) + 1e-6f;
        p /= n;
    }
    for (size_t i = 0; i < points.size(); i += 101) points[i] = points[i / 2];
    PointIndexOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const PointIndex a = PointIndex::build(points, one);
    const PointIndex b = PointIndex::build(points, two);
    EXPECT_EQ(a.depth(), b.depth());
    EXPECT_EQ(a.memory_bytes(), b.memory_bytes());
    std::vector<PointHit> ha, hb;
    for (int q = 0; q < 200; ++q) {
        const glm::vec3 c = points[rng() % points.size()];
        const float r = 0.01f + 0.1f * std::abs(unit(rng));
        a.query(c, r, ha);
        b.query(c, r, hb);
        ASSERT_EQ(indices(ha), indices(hb));
        ASSERT_EQ(indices(ha), brute_force(points, c, r));
    }
}

TEST(PointIndex, MoveFollowsAGeometryEdit) {
    // A geometry edit: some cage vertices move, so the colors of the faces around them move.
    std::mt19937 rng(64);
    for (const auto* c : testing::strict_cages()) {
        if (c->cage.num_vertices() < 4) continue;
        SCOPED_TRACE(c->name);
        const ColorLayout l = ColorLayout::uniform(c->topology, 4);
        const std::vector<glm::vec3> before = color_positions(c->cage, l);
        PointIndex index = PointIndex::build(before);
        Cage moved = c->cage;
        const Bounds b = bounds(before);
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = uint32_t(rng() % moved.num_vertices());
            moved.positions[v] += glm::vec3(0.3f, -0.2f, 0.5f) * b.diagonal();
        }
        const std::vector<glm::vec3> after = color_positions(moved, l);
        std::vector<uint64_t> changed;
        std::vector<glm::vec3> where;
        for (uint64_t i = 0; i < after.size(); ++i) {
            if (after[i] != before[i]) {
                changed.push_back(i);
                where.push_back(after[i]);
            }
        }
        index.move(changed, where);
        expect_queries_match(index, after, rng, 12);
        for (uint64_t i : changed) ASSERT_EQ(index.position(i), after[i]);
    }
}

/// The color map of a layout change on the same topology: a color whose site still
/// exists in `to` maps to it unless its element is `face` (resampled: removed and added).
std::vector<uint64_t> color_map(const ColorLayout& from, const ColorLayout& to, uint32_t face) {
    std::vector<uint64_t> map(from.num_colors(), kNoPoint);
    for (uint64_t i = 0; i < from.num_colors(); ++i) {
        const ColorSite s = from.locate(i);
        if (s.kind == SiteKind::face && s.element == face) continue;
        map[i] = to.index_of(s);
    }
    return map;
}

TEST(PointIndex, RemapFollowsAnEditThatRenumbersColors) {
    // set_face_resolution renumbers every color after the face's and replaces the face's
    // own colors: an edit-like change, through the real layout code.
    std::mt19937 rng(65);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l = ColorLayout::uniform(c.topology, 4);
        const MeshColors mc = testing::random_colors(l, 1, ColorType::f32, rng);
        PointIndex index = PointIndex::build(color_positions(c.cage, l));
        ColorLayout current = l;
        MeshColors colors = mc;
        for (uint32_t step = 0; step < 3; ++step) {
            const uint32_t f = uint32_t(rng() % c.topology->num_faces());
            const uint32_t r = 1 + uint32_t(rng() % 9);
            MeshColors next = set_face_resolution(colors, f, r);
            const std::vector<uint64_t> map = color_map(colors.layout(), next.layout(), f);
            const std::vector<glm::vec3> positions = color_positions(c.cage, next.layout());
            index.remap(map, positions);
            ASSERT_EQ(index.size(), positions.size());
            expect_queries_match(index, positions, rng, 9);
            colors = std::move(next);
        }
        EXPECT_LE(index.pending_points(), std::max<uint64_t>(4096, index.size() / 16));
    }
}

TEST(PointIndex, RemapRebuildsWhenMostPointsChange) {
    std::mt19937 rng(66);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<glm::vec3> points(20000);
    for (auto& p : points) p = glm::vec3(unit(rng), unit(rng), 0.0f);
    PointIndex index = PointIndex::build(points);
    // Remove every other point (renumbered densely) and add 10000 new ones.
    std::vector<uint64_t> map(points.size(), kNoPoint);
    std::vector<glm::vec3> next;
    for (uint64_t i = 0; i < points.size(); i += 2) {
        map[i] = next.size();
        next.push_back(points[i]);
    }
    for (int k = 0; k < 10000; ++k)
        next.push_back(glm::vec3(unit(rng), unit(rng), 0.5f * unit(rng)));
    index.remap(map, next);
    EXPECT_EQ(index.pending_points(), 0u);  // too many added: rebuilt
    expect_queries_match(index, next, rng, 60);
    // A small addition waits in the pending list and is found all the same.
    std::vector<uint64_t> identity(next.size());
    for (uint64_t i = 0; i < identity.size(); ++i) identity[i] = i;
    std::vector<glm::vec3> more = next;
    for (int k = 0; k < 100; ++k) more.push_back(glm::vec3(unit(rng), unit(rng), 1.0f));
    index.remap(identity, more);
    EXPECT_EQ(index.pending_points(), 100u);
    expect_queries_match(index, more, rng, 60);
}

TEST(PointIndex, BadInputIsRefusedAndChangesNothing) {
    std::vector<glm::vec3> points(100, glm::vec3(0.0f));
    for (size_t i = 0; i < points.size(); ++i) points[i].x = float(i);
    points[42].y = std::nanf("");
    try {
        PointIndex::build(points);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("point 42"), std::string::npos) << e.what();
    }
    points[42].y = 0.0f;
    PointIndexOptions bad_leaf;
    bad_leaf.leaf_size = 1;
    EXPECT_THROW(PointIndex::build(points, bad_leaf), Error);
    PointIndex index = PointIndex::build(points);
    std::vector<uint64_t> map(points.size());
    for (uint64_t i = 0; i < map.size(); ++i) map[i] = i;
    map[7] = 3;  // two old points onto one new
    EXPECT_THROW(index.remap(map, points), Error);
    map[7] = 100;  // out of range
    EXPECT_THROW(index.remap(map, points), Error);
    EXPECT_THROW(index.remap(std::vector<uint64_t>(5, 0), points), Error);
    const std::vector<uint64_t> which{5, 500};
    const std::vector<glm::vec3> where{glm::vec3(9.0f), glm::vec3(9.0f)};
    EXPECT_THROW(index.move(which, where), Error);
    std::mt19937 rng(67);
    expect_queries_match(index, points, rng, 30);  // unchanged by the refused calls
    EXPECT_THROW(index.position(100), Error);
}

}  // namespace
}  // namespace meshcolors
