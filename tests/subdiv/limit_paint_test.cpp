// Limit positions of a range of colors (what paint's BlockPointIndex computes on the fly)
// equal the whole-layout color_positions bit for bit, and painting through a
// BlockPointIndex over limit positions equals painting through a PointIndex over them, on
// every bundled cage whose surface builds and the cow.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <glm/common.hpp>
#include <random>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/paint.hpp"
#include "meshcolors/core/point_index.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "meshcolors/subdiv/scheme.hpp"
#include "surface_cases.hpp"
#include "test_data.hpp"

namespace meshcolors::subdiv {
namespace {

using Case = testing::SurfaceCase;

const std::vector<Case>& cases() {
    static const std::vector<Case> all = testing::surface_cases(testing::all_cages());
    return all;
}

TEST(LimitPaint, RangesOfColorPositionsAreTheWholeOnes) {
    std::mt19937 rng(91);
    ASSERT_GT(cases().size(), 10u);
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l = ColorLayout::uniform(c.surface.topology(), 1 + uint32_t(rng() % 4),
                                                   Positioning::quad, c.surface.division());
        const std::vector<glm::vec3> all = c.surface.color_positions(l);
        std::vector<glm::vec3> part(all.size());
        for (uint64_t b = 0; b < all.size();) {
            const uint64_t e = std::min<uint64_t>(all.size(), b + 1 + rng() % 97);
            c.surface.color_positions(l, b, e, part.data() + b);
            b = e;
        }
        ASSERT_EQ(std::memcmp(all.data(), part.data(), all.size() * sizeof(glm::vec3)), 0);
        // Each color's documented position, one evaluate() per color: the limit point of
        // its site on the first face around it (vertex_faces, edge_faces) that is not a hole.
        const Topology& t = l.topology();
        for (uint64_t i = 0; i < all.size(); i += 1 + rng() % 3) {
            const ColorSite site = l.locate(i);
            FacePoint p{kInvalidIndex, 0, 0.0f, 0.0f};
            if (site.kind == SiteKind::vertex) {
                for (const FaceCorner& fc : t.vertex_faces(site.element))
                    if (!c.surface.is_hole(fc.face)) {
                        p = l.corner_point(fc.face, fc.corner);
                        break;
                    }
            } else if (site.kind == SiteKind::edge) {
                for (const FaceCorner& fc : t.edge_faces(site.element))
                    if (!c.surface.is_hole(fc.face)) {
                        p = l.edge_point(fc.face, fc.corner, site.i,
                                         l.edge_resolution(site.element));
                        break;
                    }
            } else if (!c.surface.is_hole(site.element)) {
                p = l.site_point(site);
            }
            if (p.face == kInvalidIndex) continue;  // on holes only: the cage's position
            const glm::vec3 expected(c.surface.evaluate(std::vector<FacePoint>{p})[0].position);
            ASSERT_EQ(std::memcmp(&expected, &all[i], sizeof(glm::vec3)), 0) << "color " << i;
        }
        EXPECT_THROW(c.surface.color_positions(l, 0, all.size() + 1, part.data()), Error);
    }
}

TEST(LimitPaint, BlockIndexPaintsAsThePointIndex) {
    std::mt19937 rng(92);
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const ColorLayout l =
            ColorLayout::uniform(c.surface.topology(), 4, Positioning::quad, c.surface.division());
        const std::vector<glm::vec3> positions = c.surface.color_positions(l);
        const PointIndex points = PointIndex::build(positions);
        BlockPointIndexOptions o;
        o.block_size = 64;
        o.breaks = {l.num_vertex_colors(), l.num_vertex_colors() + l.num_edge_colors()};
        const LimitSurface& s = c.surface;
        const BlockPointIndex blocks = BlockPointIndex::build(
            l.num_colors(),
            [&s, &l](uint64_t b, uint64_t e, glm::vec3* out) { s.color_positions(l, b, e, out); },
            o);
        glm::vec3 lo = positions[0], hi = positions[0];
        for (const auto& p : positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const float size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
        MeshColors by_points(l, 3, ColorType::u8), by_blocks(l, 3, ColorType::u8);
        Brush brush;
        brush.radius = 0.15f * size;
        brush.value = {1.0f, 0.5f, 0.25f};
        const std::vector<glm::vec3> line{positions[rng() % positions.size()],
                                          positions[rng() % positions.size()]};
        const PaintChange a = stroke(by_points, points, line, 0.5f, brush);
        const PaintChange b = stroke(by_blocks, blocks, line, 0.5f, brush);
        ASSERT_EQ(a.colors, b.colors);
        ASSERT_EQ(a.redraw_faces, b.redraw_faces);
        ASSERT_EQ(by_points.colors(), by_blocks.colors());
        EXPECT_FALSE(a.colors.empty());
    }
}

}  // namespace
}  // namespace meshcolors::subdiv
