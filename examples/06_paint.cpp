// Example 06: painting on the surface, and undoing it.
//
// Mesh colors need no UV mapping, so painting needs none either: a brush is a point in 3D
// and a radius, and it changes the colors whose positions on the surface lie within that
// radius. This example paints the spot cow's Loop limit surface:
//   1. every color's position on the limit surface (one per color, in index order);
//   2. a spatial index over those positions, built once;
//   3. a stamp, then a stroke along three surface points, with different brushes;
//   4. what each reports (colors reached, faces to redraw), checked against a scan of
//      every color position;
//   5. undo, which restores the colors bit for bit.
// It returns non-zero when any of those checks fails.
//
// Build and run:  build/examples/06_paint

#include <cstdio>
#include <cstring>
#include <memory>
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
        // 1. The cage, mesh colors at resolution 8 (light grey, u8 RGB) and the limit
        //    position of every color. Loop divides no triangle, so the layout uses the
        //    surface's own face division.
        const Cage cage = io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        subdiv::SurfaceOptions surface_options;
        surface_options.scheme = subdiv::Scheme::loop;
        const subdiv::LimitSurface surface = subdiv::LimitSurface::build(cage, surface_options);
        const ColorLayout layout =
            ColorLayout::uniform(surface.topology(), 8, Positioning::quad, surface.division());
        MeshColors colors(layout, 3, ColorType::u8);
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            const float grey[3] = {0.8f, 0.8f, 0.8f};
            colors.colors().set_color(i, grey);
        }
        const std::vector<glm::vec3> positions = surface.color_positions(layout);

        // 2. The index: built once (in parallel, the same tree for any thread count). It
        //    answers "which colors lie within r of this point" in increasing index order.
        const PointIndex index = PointIndex::build(positions);
        std::printf("%llu colors indexed (tree depth %u, %.1f MiB)\n",
                    static_cast<unsigned long long>(index.size()), index.depth(),
                    double(index.memory_bytes()) / (1024.0 * 1024.0));

        const MeshColors before = colors;

        // 3a. A stamp: a red dot of radius 0.05 with a smooth falloff, centred on the limit
        //     position of color 1000 (any surface point would do: a DCC takes it from a
        //     ray hit).
        Brush red;
        red.radius = 0.05f;
        red.falloff = Falloff::smooth;
        red.value = {0.9f, 0.1f, 0.1f};
        const PaintChange dot = stamp(colors, index, positions[1000], red);

        // 3b. A stroke: a blue line through three surface points, stamped every
        //     0.25 x radius, blended with `max` at half opacity.
        Brush blue;
        blue.radius = 0.03f;
        blue.blend = BlendMode::max;
        blue.opacity = 0.5f;
        blue.value = {0.1f, 0.2f, 1.0f};
        const std::vector<glm::vec3> line = {positions[20000], positions[20400], positions[21000]};
        const PaintChange stroke_change = stroke(colors, index, line, 0.25f, blue);

        std::printf("stamp: %zu colors reached, %zu faces to redraw\n", dot.colors.size(),
                    dot.redraw_faces.size());
        std::printf("stroke: %llu stamps, %zu colors reached, %zu faces to redraw\n",
                    static_cast<unsigned long long>(stroke_change.stamps),
                    stroke_change.colors.size(), stroke_change.redraw_faces.size());

        // 4. The stamp reached exactly the colors within its radius: count them by a scan.
        size_t within = 0;
        for (const glm::vec3& p : positions)
            within += within_radius(p, positions[1000], red.radius);
        bool ok = within == dot.colors.size() && within > 0 && stroke_change.stamps > 1;
        // ... and changed nothing else (the stroke's colors aside).
        std::vector<char> touched(colors.num_colors(), 0);
        for (uint64_t i : dot.colors) touched[i] = 1;
        for (uint64_t i : stroke_change.colors) touched[i] = 1;
        const size_t bytes = colors.colors().bytes_per_color();
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            if (!touched[i] && std::memcmp(colors.colors().data() + i * bytes,
                                           before.colors().data() + i * bytes, bytes) != 0) {
                ok = false;
            }
        }

        // 5. Undo, newest first: every byte is back.
        undo(colors, stroke_change.undo);
        undo(colors, dot.undo);
        const bool restored = colors.colors() == before.colors();
        std::printf("%zu colors within the stamp's radius by a scan; undo restores: %s\n", within,
                    restored ? "yes" : "NO");
        return ok && restored ? 0 : 1;
    } catch (const meshcolors::Error& e) {
        std::fprintf(stderr, "06_paint: %s\n", e.what());
        return 1;
    }
}
