// Example 19: painting models whose color positions do not fit in memory.
//
// A PointIndex (example 06) holds every color's position and a tree over them: about 36
// bytes per color, 38.7 GB for a billion colors. A BlockPointIndex holds no position: it
// boxes blocks of 256 consecutive colors (a layout numbers each face's colors, each edge's
// and neighbouring vertices' consecutively, so a block is a small patch of surface) and
// computes the positions of the blocks a brush reaches when it reaches them. This example
// paints the spot cow's Loop limit surface at resolution 16:
//   1. a BlockPointIndex over the limit positions, computed range by range
//      (LimitSurface::color_positions(layout, begin, end, out)), never all at once;
//   2. a stamp and a stroke through it;
//   3. the same through a PointIndex over every position: the same colors changed to the
//      same bytes, at a hundredth of the index memory.
// It returns non-zero when the two differ.
//
// Build and run:  build/examples/19_paint_at_scale

#include <cstdio>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/paint.hpp"
#include "meshcolors/core/point_index.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

int main() {
    using namespace meshcolors;
    try {
        const Cage cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        subdiv::SurfaceOptions surface_options;
        surface_options.scheme = subdiv::Scheme::loop;
        const subdiv::LimitSurface surface = subdiv::LimitSurface::build(cage, surface_options);
        const ColorLayout layout =
            ColorLayout::uniform(surface.topology(), 16, Positioning::quad, surface.division());

        // 1. The index: positions come from a callback over ranges of color indices.
        BlockPointIndexOptions options;
        options.breaks = {layout.num_vertex_colors(),  // no block spans two kinds
                          layout.num_vertex_colors() + layout.num_edge_colors()};
        const BlockPointIndex blocks = BlockPointIndex::build(
            layout.num_colors(),
            [&](uint64_t begin, uint64_t end, glm::vec3* out) {
                surface.color_positions(layout, begin, end, out);
            },
            options);
        std::printf("%llu colors in %llu blocks: the index holds %.2f MiB (%.2f bytes per color)\n",
                    (unsigned long long)layout.num_colors(), (unsigned long long)blocks.blocks(),
                    double(blocks.memory_bytes()) / (1 << 20),
                    double(blocks.memory_bytes()) / double(layout.num_colors()));

        // 2. A stamp at one color's position and a stroke between two others (points on
        //    the surface).
        std::vector<glm::vec3> site(3);
        surface.color_positions(layout, 1000, 1001, &site[0]);
        surface.color_positions(layout, 50000, 50001, &site[1]);
        surface.color_positions(layout, 52000, 52001, &site[2]);
        Brush brush;
        brush.radius = 0.05f;
        brush.value = {0.9f, 0.1f, 0.1f};
        MeshColors by_blocks(layout, 3, ColorType::u8);
        const PaintChange stamped = stamp(by_blocks, blocks, site[0], brush);
        brush.falloff = Falloff::constant;
        brush.value = {0.1f, 0.3f, 0.9f};
        const std::vector<glm::vec3> line{site[1], site[2]};
        const PaintChange stroked = stroke(by_blocks, blocks, line, 0.5f, brush);
        std::printf("stamp: %zu colors, %zu faces to redraw; stroke: %llu stamps, %zu colors\n",
                    stamped.colors.size(), stamped.redraw_faces.size(),
                    (unsigned long long)stroked.stamps, stroked.colors.size());

        // 3. The same through a PointIndex over every position.
        const std::vector<glm::vec3> positions = surface.color_positions(layout);
        const PointIndex points = PointIndex::build(positions);
        MeshColors by_points(layout, 3, ColorType::u8);
        brush.falloff = Falloff::smooth;
        brush.value = {0.9f, 0.1f, 0.1f};
        const PaintChange a = stamp(by_points, points, site[0], brush);
        brush.falloff = Falloff::constant;
        brush.value = {0.1f, 0.3f, 0.9f};
        const PaintChange b = stroke(by_points, points, line, 0.5f, brush);
        const size_t point_bytes = points.memory_bytes() + positions.size() * sizeof(glm::vec3);
        std::printf("PointIndex: %.2f MiB with its positions, %.0fx the BlockPointIndex\n",
                    double(point_bytes) / (1 << 20),
                    double(point_bytes) / double(blocks.memory_bytes()));
        const bool same = a.colors == stamped.colors && b.colors == stroked.colors &&
                          by_points.colors() == by_blocks.colors();
        std::printf("the same colors changed to the same bytes: %s\n", same ? "yes" : "NO");
        return same && !stamped.colors.empty() && !stroked.colors.empty() ? 0 : 1;
    } catch (const Error& e) {
        std::fprintf(stderr, "19_paint_at_scale: %s\n", e.what());
        return 1;
    }
}
