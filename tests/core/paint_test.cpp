// Painting: a stamp changes exactly the colors within its radius (brute force over every
// color position) by the documented formula, for every falloff and blend mode and storage
// type, and leaves every other color bit-identical; the reported elements are the owners
// and the faces that read them; undo restores bit for bit; strokes stamp at the spacing.

#include "meshcolors/core/paint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

const Falloff kFalloffs[] = {Falloff::constant, Falloff::smooth};
const BlendMode kBlends[] = {BlendMode::replace, BlendMode::add, BlendMode::multiply,
                             BlendMode::max};

bool same_bytes(const MeshColors& a, const MeshColors& b, uint64_t i) {
    const size_t n = a.colors().bytes_per_color();
    return std::memcmp(a.colors().data() + i * n, b.colors().data() + i * n, n) == 0;
}

/// The stamp's effect computed here from the documented formula, without paint.cpp.
MeshColors expected_stamp(const MeshColors& before, const std::vector<glm::vec3>& positions,
                          const glm::vec3& c, const Brush& brush, std::vector<uint64_t>& within) {
    MeshColors out = before;
    within.clear();
    for (uint64_t i = 0; i < positions.size(); ++i) {
        const double dx = double(positions[i].x) - c.x, dy = double(positions[i].y) - c.y,
                     dz = double(positions[i].z) - c.z;
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (!(d2 <= double(brush.radius) * brush.radius)) continue;
        within.push_back(i);
        const double s = std::sqrt(d2) / brush.radius;
        const double f = brush.falloff == Falloff::constant ? 1.0 : 1.0 - s * s * (3.0 - 2.0 * s);
        const float w = float(brush.opacity * f);
        for (uint32_t ch = 0; ch < before.channels(); ++ch) {
            const float old = before.colors().get(i, ch), v = brush.value[ch];
            const float b = brush.blend == BlendMode::replace    ? v
                            : brush.blend == BlendMode::add      ? old + v
                            : brush.blend == BlendMode::multiply ? old * v
                                                                 : std::max(old, v);
            out.colors().set(i, ch, (1.0f - w) * old + w * b);
        }
    }
    return out;
}

/// The faces that read at least one color of `set`, found face by face.
std::vector<uint32_t> faces_reading(const ColorLayout& l, const std::vector<uint64_t>& set) {
    std::vector<uint8_t> in(l.num_colors(), 0);
    for (uint64_t i : set) in[i] = 1;
    const Topology& t = l.topology();
    std::vector<uint32_t> out;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        bool reads = false;
        for (uint32_t k = 0; k < t.face_size(f) && !reads; ++k) {
            const uint32_t e = t.face_edge(f, k);
            reads = in[l.vertex_color_index(t.face_vertex(f, k))];
            for (uint32_t m = 0; m + 1 < l.edge_resolution(e) && !reads; ++m) {
                reads = in[l.edge_color_index(e, m)];
            }
        }
        for (uint64_t j = 0; j < l.face_color_count(f) && !reads; ++j) {
            reads = in[l.face_color_offset(f) + j];
        }
        if (reads) out.push_back(f);
    }
    return out;
}

TEST(Paint, StampChangesExactlyTheColorsWithinItsRadius) {
    std::mt19937 rng(71);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const ColorType types[] = {ColorType::u8, ColorType::f16, ColorType::f32};
    int cage_number = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorType type = types[cage_number++ % 3];
        const ColorLayout l =
            testing::random_layout(c.topology, rng, 6, false, true, Positioning::quad);
        const MeshColors before = testing::random_colors(l, 3, type, rng);
        const std::vector<glm::vec3> positions = color_positions(c.cage, l);
        const PointIndex index = PointIndex::build(positions);
        glm::vec3 lo = positions[0], hi = positions[0];
        for (const auto& p : positions) {
            lo = glm::vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
            hi = glm::vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
        }
        const float size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
        for (Falloff falloff : kFalloffs) {
            for (BlendMode blend : kBlends) {
                Brush brush;
                brush.falloff = falloff;
                brush.blend = blend;
                brush.radius = size * (0.05f + 0.3f * unit(rng));
                brush.opacity = unit(rng) < 0.3f ? 1.0f : unit(rng);
                brush.value = {unit(rng), unit(rng), 1.5f * unit(rng)};
                const glm::vec3 centre = positions[rng() % positions.size()] +
                                         glm::vec3(unit(rng), unit(rng), unit(rng)) * size * 0.02f;
                MeshColors painted = before;
                const PaintChange change = stamp(painted, index, centre, brush);
                std::vector<uint64_t> within;
                const MeshColors expected =
                    expected_stamp(before, positions, centre, brush, within);
                ASSERT_EQ(change.colors, within) << to_string(falloff) << " " << to_string(blend);
                ASSERT_EQ(painted.colors(), expected.colors())
                    << to_string(falloff) << " " << to_string(blend);
                // Every color outside the radius keeps its bytes (implied above; said here).
                std::vector<uint8_t> inside(before.num_colors(), 0);
                for (uint64_t i : within) inside[i] = 1;
                for (uint64_t i = 0; i < before.num_colors(); ++i) {
                    if (!inside[i]) ASSERT_TRUE(same_bytes(before, painted, i)) << "color " << i;
                }
                // The owners and the faces to redraw.
                std::vector<uint32_t> vertices, edges, faces;
                for (uint64_t i : within) {
                    const ColorSite s = l.locate(i);
                    auto& list = s.kind == SiteKind::vertex ? vertices
                                 : s.kind == SiteKind::edge ? edges
                                                            : faces;
                    if (list.empty() || list.back() != s.element) list.push_back(s.element);
                }
                for (auto* list : {&vertices, &edges, &faces}) {
                    std::sort(list->begin(), list->end());
                    list->erase(std::unique(list->begin(), list->end()), list->end());
                }
                EXPECT_EQ(change.vertices, vertices);
                EXPECT_EQ(change.edges, edges);
                EXPECT_EQ(change.faces, faces);
                EXPECT_EQ(change.redraw_faces, faces_reading(l, within));
                EXPECT_EQ(change.stamps, 1u);
                undo(painted, change.undo);
                ASSERT_EQ(painted.colors(), before.colors());
            }
        }
    }
}

TEST(Paint, ConstantReplaceAtFullOpacityWritesTheValue) {
    std::mt19937 rng(72);
    const auto& c = loaded_cages().front();
    const ColorLayout l = ColorLayout::uniform(c.topology, 4);
    MeshColors colors = testing::random_colors(l, 2, ColorType::f32, rng);
    const auto positions = color_positions(c.cage, l);
    const PointIndex index = PointIndex::build(positions);
    Brush brush;
    brush.falloff = Falloff::constant;
    brush.value = {0.25f, 0.75f};
    brush.radius = 0.5f;
    const PaintChange change = stamp(colors, index, positions[0], brush);
    ASSERT_FALSE(change.colors.empty());
    for (uint64_t i : change.colors) {
        EXPECT_EQ(colors.colors().get(i, 0), 0.25f);
        EXPECT_EQ(colors.colors().get(i, 1), 0.75f);
    }
    // Smooth falloff: nothing changes at the rim, the centre gets the value.
    brush.falloff = Falloff::smooth;
    EXPECT_EQ(brush_weight(brush, 0.0), 1.0f);
    EXPECT_EQ(brush_weight(brush, 0.5), 0.0f);
    EXPECT_EQ(brush_weight(brush, 0.6), 0.0f);
    EXPECT_GT(brush_weight(brush, 0.25), 0.0f);
}

TEST(Paint, UndoRestoresBitForBitInReverseOrder) {
    std::mt19937 rng(73);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l =
            testing::random_layout(c.topology, rng, 5, false, false, Positioning::quad);
        const MeshColors original = testing::random_colors(l, 1, ColorType::u8, rng);
        const auto positions = color_positions(c.cage, l);
        const PointIndex index = PointIndex::build(positions);
        MeshColors colors = original;
        std::vector<UndoRecord> records;
        for (int k = 0; k < 6; ++k) {
            Brush brush;
            brush.radius = 0.3f + unit(rng);
            brush.blend = kBlends[k % 4];
            brush.falloff = kFalloffs[k % 2];
            brush.opacity = unit(rng);
            brush.value = {unit(rng)};
            if (k % 2 == 0) {
                records.push_back(
                    stamp(colors, index, positions[rng() % positions.size()], brush).undo);
            } else {
                const std::vector<glm::vec3> line{positions[rng() % positions.size()],
                                                  positions[rng() % positions.size()]};
                records.push_back(stroke(colors, index, line, 0.3f, brush).undo);
            }
        }
        for (auto it = records.rbegin(); it != records.rend(); ++it) undo(colors, *it);
        ASSERT_EQ(colors.colors(), original.colors());
    }
}

TEST(Paint, StrokeStampsAtTheSpacingAlongThePolyline) {
    const std::vector<glm::vec3> line{glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 2, 0),
                                      glm::vec3(1, 2, 0), glm::vec3(1, 2, 0.35f)};
    const double length = 1.0 + 2.0 + 0.35;
    for (float radius : {0.1f, 0.37f, 2.0f}) {
        for (float spacing : {0.25f, 0.5f, 1.0f, 3.0f}) {
            const auto centres = stroke_centres(line, radius, spacing);
            const double h = double(radius) * spacing;
            const size_t regular = size_t(std::floor(length / h + 1e-9)) + 1;
            const bool end_extra = length - double(regular - 1) * h > 1e-6 * h;
            ASSERT_EQ(centres.size(), regular + (end_extra ? 1 : 0)) << radius << " " << spacing;
            EXPECT_EQ(centres.front(), line.front());
            EXPECT_EQ(centres.back(), line.back());
            // Arc length of every centre along the polyline: k * h (the end point aside).
            for (size_t k = 0; k < regular; ++k) {
                const glm::vec3 p = centres[k];
                double arc = -1.0;
                double start = 0.0;
                for (size_t s = 1; s < line.size() && arc < 0.0; ++s) {
                    const glm::vec3 a = line[s - 1], b = line[s];
                    const double seg = std::sqrt(distance_squared(a, b));
                    if (seg == 0.0) continue;
                    const double t = std::sqrt(distance_squared(p, a)) / seg;
                    const glm::vec3 q = a + (b - a) * float(t);
                    if (t <= 1.0 + 1e-6 && distance_squared(p, q) < 1e-10) arc = start + t * seg;
                    start += seg;
                }
                ASSERT_GE(arc, 0.0) << "centre " << k << " is not on the polyline";
                EXPECT_NEAR(arc, double(k) * h, 1e-5) << "centre " << k;
            }
        }
    }
    EXPECT_EQ(stroke_centres(std::vector<glm::vec3>{glm::vec3(1.0f)}, 1.0f, 0.5f).size(), 1u);
    EXPECT_THROW(stroke_centres(std::vector<glm::vec3>{}, 1.0f, 0.5f), Error);
    EXPECT_THROW(stroke_centres(line, 1.0f, 0.0f), Error);
    EXPECT_THROW(stroke_centres(line, 1e-9f, 1e-9f), Error);  // too many stamps
}

TEST(Paint, StrokeIsItsStampsInOrder) {
    std::mt19937 rng(74);
    for (const auto* c : testing::strict_cages()) {
        SCOPED_TRACE(c->name);
        const ColorLayout l = ColorLayout::uniform(c->topology, 4);
        const MeshColors original = testing::random_colors(l, 3, ColorType::f16, rng);
        const auto positions = color_positions(c->cage, l);
        const PointIndex index = PointIndex::build(positions);
        Brush brush;
        brush.radius = 0.2f;
        brush.opacity = 0.6f;
        brush.blend = BlendMode::add;
        brush.value = {0.1f, 0.2f, 0.3f};
        const std::vector<glm::vec3> line{positions[rng() % positions.size()],
                                          positions[rng() % positions.size()],
                                          positions[rng() % positions.size()]};
        MeshColors by_stroke = original;
        const PaintChange change = stroke(by_stroke, index, line, 0.4f, brush);
        MeshColors by_stamps = original;
        std::vector<uint64_t> reached;
        for (const glm::vec3& centre : stroke_centres(line, brush.radius, 0.4f)) {
            const PaintChange one = stamp(by_stamps, index, centre, brush);
            reached.insert(reached.end(), one.colors.begin(), one.colors.end());
        }
        std::sort(reached.begin(), reached.end());
        reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
        ASSERT_EQ(by_stroke.colors(), by_stamps.colors());
        EXPECT_EQ(change.colors, reached);
        EXPECT_EQ(change.stamps, stroke_centres(line, brush.radius, 0.4f).size());
        undo(by_stroke, change.undo);
        ASSERT_EQ(by_stroke.colors(), original.colors());
    }
}

TEST(Paint, SameResultForOneAndTwoThreads) {
    std::mt19937 rng(75);
    const auto& c = loaded_cages().back();  // the cow
    const ColorLayout l = ColorLayout::uniform(c.topology, 8);
    const MeshColors original = testing::random_colors(l, 3, ColorType::u8, rng);
    const auto positions = color_positions(c.cage, l);
    PointIndexOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const PointIndex a = PointIndex::build(positions, one), b = PointIndex::build(positions, two);
    MeshColors pa = original, pb = original;
    Brush brush;
    brush.radius = 0.08f;
    brush.value = {1.0f, 0.0f, 0.0f};
    for (int k = 0; k < 20; ++k) {
        const glm::vec3 centre = positions[rng() % positions.size()];
        const PaintChange ca = stamp(pa, a, centre, brush), cb = stamp(pb, b, centre, brush);
        ASSERT_EQ(ca.colors, cb.colors);
        ASSERT_EQ(ca.redraw_faces, cb.redraw_faces);
    }
    EXPECT_EQ(pa.colors(), pb.colors());
}

TEST(Paint, BadBrushesAreRefusedAndChangeNothing) {
    std::mt19937 rng(76);
    const auto& c = loaded_cages().front();
    const ColorLayout l = ColorLayout::uniform(c.topology, 2);
    const MeshColors original = testing::random_colors(l, 3, ColorType::f32, rng);
    MeshColors colors = original;
    const auto positions = color_positions(c.cage, l);
    const PointIndex index = PointIndex::build(positions);
    Brush good;
    good.value = {1.0f, 1.0f, 1.0f};
    auto refused = [&](Brush brush, glm::vec3 centre) {
        EXPECT_THROW(stamp(colors, index, centre, brush), Error);
        EXPECT_EQ(colors.colors(), original.colors());
    };
    Brush b = good;
    b.value = {1.0f};
    refused(b, positions[0]);
    b = good;
    b.radius = 0.0f;
    refused(b, positions[0]);
    b.radius = std::nanf("");
    refused(b, positions[0]);
    b = good;
    b.opacity = 1.5f;
    refused(b, positions[0]);
    b = good;
    b.value[1] = std::nanf("");
    refused(b, positions[0]);
    refused(good, glm::vec3(std::nanf(""), 0.0f, 0.0f));
    const PointIndex other = PointIndex::build(std::vector<glm::vec3>(3, glm::vec3(0.0f)));
    EXPECT_THROW(stamp(colors, other, positions[0], good), Error);
    // Off the surface: an empty change, nothing written.
    const PaintChange none = stamp(colors, index, glm::vec3(1e6f), good);
    EXPECT_TRUE(none.colors.empty());
    EXPECT_EQ(colors.colors(), original.colors());
    // An undo record of other colors is refused.
    UndoRecord record = none.undo;
    record.channels = 1;
    EXPECT_THROW(undo(colors, record), Error);
}

}  // namespace
}  // namespace meshcolors
