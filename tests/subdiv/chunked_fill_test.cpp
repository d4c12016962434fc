// The limit surface's colors chunk by chunk: LimitSurface::color_positions over ranges and
// LimitSurface::fill give the same bytes as the all-at-once path they replace (every
// color's face point located, the live ones evaluated in one batch, kept here as the
// reference), for 1 and 2 threads, on every bundled shape whose surface builds; and a
// layout of the other face division is accepted exactly where the two are one lattice.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "surface_cases.hpp"
#include "test_data.hpp"

namespace meshcolors::subdiv {
namespace {

using Shape = testing::SurfaceCase;

const std::vector<Shape>& shapes() {
    static const std::vector<Shape> all = testing::surface_cases(testing::opensubdiv_shapes());
    return all;
}

/// What LimitSurface::color_positions computed before it worked chunk by chunk: every
/// color's point on a non-hole face (the lowest-index one), all of them evaluated at once;
/// colors only on holes at their cage site, unused vertices at their vertex.
std::vector<glm::vec3> all_at_once(const Cage& cage, const LimitSurface& s, const ColorLayout& l) {
    const Topology& t = l.topology();
    std::vector<FacePoint> live;
    std::vector<size_t> where;
    std::vector<glm::vec3> out(l.num_colors());
    for (uint64_t i = 0; i < l.num_colors(); ++i) {
        const ColorSite site = l.locate(i);
        FacePoint p{kInvalidIndex, 0, 0.0f, 0.0f};
        if (site.kind == SiteKind::vertex) {
            for (const FaceCorner& fc : t.vertex_faces(site.element))
                if (!s.is_hole(fc.face)) {
                    p = l.corner_point(fc.face, fc.corner);
                    break;
                }
        } else if (site.kind == SiteKind::edge) {
            for (const FaceCorner& fc : t.edge_faces(site.element))
                if (!s.is_hole(fc.face)) {
                    p = l.edge_point(fc.face, fc.corner, site.i, l.edge_resolution(site.element));
                    break;
                }
        } else if (!s.is_hole(site.element)) {
            p = l.site_point(site);
        }
        if (p.face != kInvalidIndex) {
            live.push_back(p);
            where.push_back(i);
            continue;
        }
        p = l.site_point(site);
        out[i] = p.face == kInvalidIndex ? cage.positions[i] : cage_position(cage, l, p);
    }
    const std::vector<LimitPoint> limit = s.evaluate(live);
    for (size_t k = 0; k < live.size(); ++k) out[where[k]] = glm::vec3(limit[k].position);
    return out;
}

template <typename Fn>
auto with_threads(size_t threads, Fn&& fn) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return fn();
}

bool same_bytes(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}

TEST(ChunkedFill, PositionsAndFillAreTheAllAtOnceBytes) {
    ASSERT_GT(shapes().size(), 80u);
    std::mt19937 rng(5);
    for (const Shape& shape : shapes()) {
        SCOPED_TRACE(shape.name);
        const LimitSurface& s = shape.surface;
        // A uniform layout and one of random face and edge resolutions.
        for (int trial = 0; trial < 2; ++trial) {
            const std::shared_ptr<const Topology>& t = s.topology();
            std::vector<uint32_t> res(t->num_faces(), 6);
            if (trial == 1)
                for (uint32_t& r : res) r = 1 + uint32_t(rng() % 9);
            const ColorLayout l = ColorLayout::build(t, res, {}, Positioning::quad, s.division());
            const std::vector<glm::vec3> reference = all_at_once(shape.cage, s, l);
            for (size_t threads : {1, 2}) {
                const auto p = with_threads(threads, [&] { return s.color_positions(l); });
                ASSERT_TRUE(same_bytes(p, reference)) << threads << " threads";
            }
            // Ranges of any size give the same positions.
            std::vector<glm::vec3> pieces(l.num_colors());
            for (uint64_t begin = 0, step = 1; begin < l.num_colors();
                 begin += step, step = step * 3 + 1) {
                const uint64_t end = std::min<uint64_t>(l.num_colors(), begin + step);
                s.color_positions(l, begin, end, pieces.data() + begin);
            }
            ASSERT_TRUE(same_bytes(pieces, reference));

            // The chunked fill writes what the fill from all positions at once writes.
            const FillFunction fn = builtin_fill("noise", shape.cage, 3);
            MeshColors expected(l, 3, ColorType::u8);
            fill(expected, reference, fn);
            for (size_t threads : {1, 2}) {
                MeshColors got(l, 3, ColorType::u8);
                testing::ProgressRecord record;
                with_threads(threads, [&] {
                    s.fill(got, fn, record.callback());
                    return 0;
                });
                ASSERT_EQ(std::memcmp(got.colors().data(), expected.colors().data(),
                                      expected.colors().size_bytes()),
                          0)
                    << threads << " threads";
                EXPECT_EQ(record.last, l.num_colors());
                EXPECT_TRUE(record.increasing);
            }
        }
    }
}

TEST(ChunkedFill, RangesOutsideTheLayoutAreRefused) {
    const Shape& shape = shapes().front();
    const ColorLayout l = ColorLayout::uniform(shape.surface.topology(), 2, Positioning::quad,
                                               shape.surface.division());
    std::vector<glm::vec3> out(4);
    EXPECT_THROW(shape.surface.color_positions(l, 3, 2, out.data()), Error);
    EXPECT_THROW(shape.surface.color_positions(l, 0, l.num_colors() + 1, out.data()), Error);
}

// Colors of the other division: the same positions on a cage without triangles (the two
// layouts are one lattice), refused with the division in the message on one with a
// triangle.
TEST(ChunkedFill, TheOtherDivisionFitsExactlyWhereItIsTheSameLattice) {
    uint32_t accepted = 0, refused = 0;
    for (const Shape& shape : shapes()) {
        SCOPED_TRACE(shape.name);
        const LimitSurface& s = shape.surface;
        const FaceDivision own = s.division();
        const FaceDivision other =
            own == FaceDivision::quads ? FaceDivision::natural : FaceDivision::quads;
        const ColorLayout mine = ColorLayout::uniform(s.topology(), 3, Positioning::quad, own);
        const ColorLayout theirs = ColorLayout::uniform(s.topology(), 3, Positioning::quad, other);
        if (divisions_agree(*s.topology(), own, other)) {
            ++accepted;
            ASSERT_TRUE(same_bytes(s.color_positions(theirs), s.color_positions(mine)));
            MeshColors a(mine, 1, ColorType::f32), b(theirs, 1, ColorType::f32);
            const FillFunction fn = builtin_fill("linear", shape.cage, 1);
            s.fill(a, fn);
            s.fill(b, fn);
            ASSERT_EQ(std::memcmp(a.colors().data(), b.colors().data(), a.colors().size_bytes()),
                      0);
            continue;
        }
        ++refused;
        MeshColors b(theirs, 1, ColorType::f32);
        try {
            s.fill(b, builtin_fill("linear", shape.cage, 1));
            ADD_FAILURE() << "accepted";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(std::string("divides faces as '") + to_string(other) + "'"),
                      std::string::npos)
                << m;
            EXPECT_NE(m.find(std::string("needs '") + to_string(own) + "'"), std::string::npos)
                << m;
        }
        EXPECT_THROW(s.color_positions(theirs), Error);
    }
    EXPECT_GT(accepted, 50u);
    EXPECT_GT(refused, 10u);
}

}  // namespace
}  // namespace meshcolors::subdiv
