// Evaluation's fast paths and batch orders: every point of a batch gives the same bytes as
// the general path (color_weights, then the weighted sum in weight order), over every
// bundled cage, uniform and mixed layouts, every color type and positioning, random,
// lattice and border points, in every batch order. And the layout fact the fast paths
// rest on: ColorLayout::uniform_lattice_resolution().

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

// The general path, spelled out: color_weights, then sum weight * color in weight order,
// each channel read through ColorBuffer::get.
std::vector<float> general_path(const MeshColors& mc, const std::vector<FacePoint>& pts,
                                Filter filter) {
    const uint32_t channels = mc.channels();
    std::vector<float> out(pts.size() * channels);
    ColorWeights w;
    for (size_t i = 0; i < pts.size(); ++i) {
        color_weights(mc.layout(), pts[i], filter, w);
        float* o = out.data() + i * channels;
        for (uint32_t c = 0; c < channels; ++c) o[c] = 0.0f;
        for (uint32_t k = 0; k < w.count; ++k)
            for (uint32_t c = 0; c < channels; ++c)
                o[c] += w.weight[k] * mc.colors().get(w.index[k], c);
    }
    return out;
}

// Colors over a wide range (signs, magnitudes, -0, infinity for the float types), so that
// a difference in the order or the grouping of the weighted sum shows in the bytes.
MeshColors wide_colors(const ColorLayout& l, uint32_t channels, ColorType type, std::mt19937& rng) {
    MeshColors mc(l, channels, type);
    std::uniform_real_distribution<float> d(-3.0f, 3.0f);
    for (uint64_t i = 0; i < mc.num_colors(); ++i)
        for (uint32_t c = 0; c < channels; ++c) {
            float x = d(rng);
            if (rng() % 97 == 0) x = -0.0f;
            if (rng() % 89 == 0) x = x * 1e30f;
            if (type != ColorType::u8 && rng() % 499 == 0) x = 1.0f / 0.0f;
            mc.colors().set(i, c, x);
        }
    return mc;
}

// Random points in every face and sub-face, every lattice point, points on and next to
// the borders (0, 1, u + v = 1, one float step inside).
std::vector<FacePoint> test_points(const ColorLayout& l, std::mt19937& rng) {
    std::vector<FacePoint> pts;
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    const float in = 1.0f - 0x1p-24f;
    const float edge_values[] = {0.0f, 1e-7f, 0.5f, in, 1.0f};
    for (uint32_t f = 0; f < l.topology().num_faces(); ++f) {
        const bool tri = l.face_shape(f) == FaceShape::triangle;
        for (uint32_t sub = 0; sub < l.num_subfaces(f); ++sub) {
            auto add = [&](float u, float v) {
                if (tri && u + v > 1.0f) {
                    const float s = u + v;
                    u /= s;
                    v /= s;
                    if (u + v > 1.0f) v = 1.0f - u;
                }
                pts.push_back({f, sub, u, v});
            };
            for (int k = 0; k < 6; ++k) add(d(rng), d(rng));
            const uint32_t L = l.lattice_resolution(f);
            for (uint32_t j = 0; j <= L; ++j)
                for (uint32_t i = 0; i <= L; ++i)
                    if (!tri || i + j <= L) add(float(i) / float(L), float(j) / float(L));
            for (float a : edge_values) {
                add(a, d(rng));
                add(d(rng), a);
                if (tri) add(a, 1.0f - a);
            }
        }
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    return pts;
}

void expect_same_bytes(const std::vector<float>& want, const std::vector<float>& got,
                       const std::vector<FacePoint>& pts, uint32_t channels, const char* what) {
    ASSERT_EQ(want.size(), got.size());
    for (size_t i = 0; i < pts.size(); ++i)
        ASSERT_EQ(std::memcmp(&want[i * channels], &got[i * channels], channels * sizeof(float)), 0)
            << what << ": point " << i << " (face " << pts[i].face << ", sub " << pts[i].sub
            << ", u " << pts[i].u << ", v " << pts[i].v << "): " << want[i * channels]
            << " from the general path, " << got[i * channels] << " from evaluate";
}

// The fast path against the general path, bit for bit, on every bundled cage: uniform
// layouts (every cell fast) and mixed ones (interior cells fast), both positionings and
// divisions, u8 / f16 / f32, 1 to 5 channels, both filters, every batch order. Uniform
// layouts of quads and of triangles (loop_* shapes, triangulated cages, the cow) take the
// one-pass kernels; both are counted.
TEST(EvaluateFast, SameBytesAsTheGeneralPathOnEveryCage) {
    std::mt19937 rng(2026);
    uint64_t points = 0, uniform_layouts = 0, uniform_quads = 0, uniform_triangles = 0;
    const uint32_t resolutions[] = {1, 2, 3, 4, 5, 8};
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        for (int trial = 0; trial < 6; ++trial) {
            const Positioning pos = trial % 2 ? Positioning::triangle_pair : Positioning::quad;
            const FaceDivision div = (trial / 2) % 2 ? FaceDivision::quads : FaceDivision::natural;
            const ColorLayout l =
                trial < 4 ? ColorLayout::uniform(c.topology, resolutions[rng() % 6], pos, div)
                          : testing::random_layout(c.topology, rng, 9, false, trial == 5, pos, div);
            if (l.uniform_lattice_resolution() != 0) {
                ++uniform_layouts;
                if (l.face_shape(0) == FaceShape::quad) ++uniform_quads;  // one-pass kernels
                if (l.face_shape(0) == FaceShape::triangle) ++uniform_triangles;
            }
            const std::vector<FacePoint> pts = test_points(l, rng);
            // The same points in face order (runs of points on one face, as dense batches
            // of a renderer or an unbake come): per-run state must not leak between faces.
            std::vector<size_t> perm(pts.size());
            for (size_t i = 0; i < perm.size(); ++i) perm[i] = i;
            std::stable_sort(perm.begin(), perm.end(),
                             [&](size_t a, size_t b) { return pts[a].face < pts[b].face; });
            std::vector<FacePoint> sorted(pts.size());
            for (size_t i = 0; i < perm.size(); ++i) sorted[i] = pts[perm[i]];
            for (ColorType type : {ColorType::u8, ColorType::f16, ColorType::f32}) {
                const uint32_t channel_counts[] = {1, 2, 3, 3, 4, 5};
                const uint32_t channels = channel_counts[rng() % 6];
                const MeshColors mc = wide_colors(l, channels, type, rng);
                for (Filter filter : {Filter::linear, Filter::nearest}) {
                    SCOPED_TRACE(std::string(to_string(filter)) + ", " + to_string(pos) + ", " +
                                 to_string(div) + ", " + to_string(type) + ", R " +
                                 std::to_string(l.uniform_lattice_resolution()));
                    const std::vector<float> want = general_path(mc, pts, filter);
                    for (BatchOrder order :
                         {BatchOrder::automatic, BatchOrder::as_given, BatchOrder::by_face}) {
                        expect_same_bytes(want, evaluate(mc, pts, filter, order), pts, channels,
                                          to_string(order));
                        if (HasFatalFailure()) return;
                    }
                    std::vector<float> want_sorted(want.size());
                    for (size_t i = 0; i < perm.size(); ++i)
                        std::memcpy(&want_sorted[i * channels], &want[perm[i] * channels],
                                    channels * sizeof(float));
                    for (BatchOrder order : {BatchOrder::automatic, BatchOrder::as_given}) {
                        expect_same_bytes(want_sorted, evaluate(mc, sorted, filter, order), sorted,
                                          channels,
                                          (std::string("face order, ") + to_string(order)).c_str());
                        if (HasFatalFailure()) return;
                    }
                    points += pts.size();
                }
            }
        }
    }
    EXPECT_GT(uniform_layouts, 200u);
    EXPECT_GT(uniform_quads, 50u);
    EXPECT_GT(uniform_triangles, 50u);  // 66
    EXPECT_GT(points, 1000000u);
}

// Uniform layouts of quads and of triangles check each point in the pass that evaluates it
// (and plan or prefetch points they have not checked yet): whatever the order and the
// filter, the error names the first invalid point in input order and says what is wrong
// with it, on every all-quad and all-triangle cage (a triangle's u + v beyond 1 + 1e-6
// too).
TEST(EvaluateFast, OnePassValidationNamesTheFirstInvalidPoint) {
    const float nan = std::nanf("");
    const std::vector<std::pair<FacePoint, std::string>> cases = {
        {{0xffffffffu, 0, 0.1f, 0.1f}, "face is out of range"},
        {{0, 1, 0.1f, 0.1f}, "sub-face is out of range"},
        {{0, 0, nan, 0.1f}, "finite"},
        {{0, 0, 0.1f, -INFINITY}, "finite"},
        {{0, 0, -0.5f, 0.1f}, "[0, 1]"},
        {{0, 0, 0.5f, 1.5f}, "[0, 1]"},
        {{0, 0, 0.7f, 0.7f}, "u + v must be at most 1"},
        {{0, 0, 0.5f, 0.500003f}, "u + v must be at most 1"},
    };
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    size_t quad_cages = 0, triangle_cages = 0;
    for (const auto& c : loaded_cages()) {
        const ColorLayout l = ColorLayout::uniform(c.topology, 1 + rng() % 5);
        if (l.uniform_lattice_resolution() == 0) continue;
        const bool tri = l.face_shape(0) == FaceShape::triangle;
        SCOPED_TRACE(c.name);
        ++(tri ? triangle_cages : quad_cages);
        const MeshColors mc(l, 3, ColorType::u8);
        const uint32_t F = c.topology->num_faces();
        for (const auto& [bad, expect] : cases) {
            if (!tri && bad.u + bad.v > 1.0f && bad.u <= 1.0f && bad.v <= 1.0f) continue;  // valid
            std::vector<FacePoint> pts(3000);
            for (auto& p : pts) {
                p = {uint32_t(rng() % F), 0, d(rng), d(rng)};
                if (tri && p.u + p.v > 1.0f) p = {p.face, 0, 1.0f - p.u, 1.0f - p.v};
            }
            const size_t first = 1000 + rng() % 1000;
            pts[first] = bad;
            pts[first + 1 + rng() % 500] = {F, 0, 0.5f, 0.5f};  // a later invalid point
            for (Filter filter : {Filter::linear, Filter::nearest})
                for (BatchOrder order :
                     {BatchOrder::automatic, BatchOrder::as_given, BatchOrder::by_face}) {
                    const std::string where =
                        std::string(to_string(filter)) + ", " + to_string(order);
                    std::vector<float> out(pts.size() * 3);
                    try {
                        evaluate(mc, pts, filter, out.data(), 0, order);
                        ADD_FAILURE() << expect << ", " << where;
                    } catch (const Error& e) {
                        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
                        const std::string what = e.what();
                        EXPECT_NE(what.find(expect), std::string::npos) << where << ": " << what;
                        EXPECT_NE(what.find("point " + std::to_string(first) + " ("),
                                  std::string::npos)
                            << where << ": " << what;
                    }
                }
        }
    }
    EXPECT_GT(quad_cages, 10u);
    EXPECT_GT(triangle_cages, 10u);
}

// A batch grouped by face (BatchOrder::by_face) on a cage whose colors are beyond a core's
// caches (a 256 x 256 quad torus at R = 8: 12.6 MB of u8 RGB colors; more than one chunk
// of 2^20 points), in random order and with a strided output: the same bytes as the
// general path, and nothing written between the strided results; the other orders too. Both
// positionings, and the torus with every quad split in two triangles (12.6 MB too: UniformTriangles
// prefetches there).
TEST(EvaluateFast, GroupedBatchesOnALargeCage) {
    constexpr uint32_t n = 256;
    std::vector<uint32_t> sizes(n * n, 4), verts, tri_sizes(2 * n * n, 3), tri_verts;
    auto id = [](uint32_t x, uint32_t y) { return (y % n) * n + (x % n); };
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            for (uint32_t v : {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)})
                verts.push_back(v);
            for (uint32_t v : {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y), id(x + 1, y + 1),
                               id(x, y + 1)})
                tri_verts.push_back(v);
        }
    const auto t = std::make_shared<const Topology>(Topology::build(n * n, sizes, verts));
    const auto tris =
        std::make_shared<const Topology>(Topology::build(n * n, tri_sizes, tri_verts));
    std::mt19937 rng(14);
    for (int trial = 0; trial < 3; ++trial) {
        const bool tri = trial == 2;
        const Positioning pos = trial == 1 ? Positioning::triangle_pair : Positioning::quad;
        MeshColors mc(ColorLayout::uniform(tri ? tris : t, 8, pos), 3, ColorType::u8);
        ASSERT_EQ(mc.layout().uniform_lattice_resolution(), 8u);
        for (size_t i = 0; i < mc.colors().size_bytes(); ++i)
            mc.colors().data()[i] = uint8_t(rng());
        ASSERT_GT(mc.colors().size_bytes(), size_t(4) << 20);
        std::uniform_real_distribution<float> d(0.0f, 1.0f);
        std::vector<FacePoint> pts((1 << 20) + 4099);  // two chunks of BatchOrder::by_face
        const uint32_t F = mc.layout().topology().num_faces();
        for (auto& p : pts) {
            p = {uint32_t(rng() % F), 0, d(rng), d(rng)};
            if (tri && p.u + p.v > 1.0f) p = {p.face, 0, 1.0f - p.u, 1.0f - p.v};
        }
        for (Filter filter : {Filter::linear, Filter::nearest}) {
            const std::vector<float> want = general_path(mc, pts, filter);
            const size_t stride = 5;
            std::vector<float> out(pts.size() * stride, 7.0f);
            evaluate(mc, pts, filter, out.data(), stride, BatchOrder::by_face);
            std::vector<float> got(pts.size() * 3);
            for (size_t i = 0; i < pts.size(); ++i) {
                std::memcpy(&got[i * 3], &out[i * stride], 3 * sizeof(float));
                ASSERT_EQ(out[i * stride + 3], 7.0f);
                ASSERT_EQ(out[i * stride + 4], 7.0f);
            }
            expect_same_bytes(want, got, pts, 3, "by face, strided");
            expect_same_bytes(want, evaluate(mc, pts, filter, BatchOrder::as_given), pts, 3,
                              "as-given");
            expect_same_bytes(want, evaluate(mc, pts, filter), pts, 3, "automatic");
        }
    }
}

// uniform_lattice_resolution() against its definition, and the offsets it promises.
TEST(EvaluateFast, UniformResolutionMatchesItsDefinition) {
    std::mt19937 rng(5);
    size_t uniform = 0, not_uniform = 0;
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        for (int trial = 0; trial < 4; ++trial) {
            const FaceDivision div = trial % 2 ? FaceDivision::quads : FaceDivision::natural;
            const ColorLayout l =
                trial < 2 ? ColorLayout::uniform(c.topology, 1 + rng() % 6, Positioning::quad, div)
                          : testing::random_layout(c.topology, rng, 3, false, trial == 3,
                                                   Positioning::quad, div);
            bool expected = t.num_degenerate_edges() == 0;
            const uint32_t R = l.face_resolution(0);
            for (uint32_t f = 0; f < t.num_faces(); ++f)
                expected = expected && l.face_resolution(f) == R &&
                           l.face_shape(f) == l.face_shape(0) &&
                           l.face_shape(f) != FaceShape::divided;
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                expected = expected && l.edge_resolution(e) == R;
            ASSERT_EQ(l.uniform_lattice_resolution(), expected ? R : 0u);
            if (!expected) {
                ++not_uniform;
                continue;
            }
            ++uniform;
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                ASSERT_EQ(l.edge_color_offset(e), t.num_vertices() + uint64_t(e) * (R - 1));
            for (uint32_t f = 0; f < t.num_faces(); ++f)
                ASSERT_EQ(l.face_color_offset(f),
                          l.face_color_offset(0) + uint64_t(f) * l.face_color_count(0));
        }
    }
    EXPECT_GT(uniform, 50u);
    EXPECT_GT(not_uniform, 50u);
}

}  // namespace
}  // namespace meshcolors
