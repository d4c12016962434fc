// Example 04: editing a painted cage without losing its colors.
//
// Mesh colors live on the cage's faces, edges and vertices, not on a UV map, so a painted
// model can still be edited: every topology edit (core/edit.hpp) returns the new cage, its
// mesh colors and a map from old to new elements. Colors the edit does not touch are kept
// bit for bit; touched ones are resampled from the old colored surface, never invented.
//
// This example paints the bundled catmark_cube at resolution 4 and then
//   1. subdivides face 0 one level: its four children at resolution 2 carry exactly the
//      old colors (every child color is an old color, nothing is resampled inside it);
//   2. splits an edge at t = 1/3: the two faces on it become pentagons, everything else
//      is copied;
//   3. deletes the faces of step 1's children, and checks that every color left is one
//      the cage had;
// printing what each edit copied and what it resampled. It returns non-zero when an
// untouched color changed.
//
// Build and run:  build/examples/04_edit_topology

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "meshcolors/core/edit.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace mc = meshcolors;

namespace {

void report(const char* step, const mc::EditResult& r) {
    const mc::Topology& t = r.colors.topology();
    std::printf("%-28s %2u vertices %2u faces %4llu colors: %4llu copied, %3llu resampled\n", step,
                t.num_vertices(), t.num_faces(), (unsigned long long)r.colors.num_colors(),
                (unsigned long long)r.colors_copied, (unsigned long long)r.colors_resampled);
}

// True when color i of a and color j of b are the same bits.
bool same(const mc::MeshColors& a, uint64_t i, const mc::MeshColors& b, uint64_t j) {
    const size_t n = a.colors().bytes_per_color();
    return std::memcmp(a.colors().data() + i * n, b.colors().data() + j * n, n) == 0;
}

}  // namespace

int main() {
    try {
        // 1. A painted cage: random RGB colors at resolution 4 (quads division, as
        //    Catmull-Clark divides faces).
        const mc::Cage cage = mc::io::read_cage(MESHCOLORS_DATA_DIR "/opensubdiv-shapes/catmark_cube.obj");
        auto topology = std::make_shared<const mc::Topology>(cage.topology());
        mc::MeshColors colors(mc::ColorLayout::uniform(topology, 4, mc::Positioning::quad,
                                                       mc::FaceDivision::quads),
                              3, mc::ColorType::u8);
        std::mt19937 rng(4);
        std::uniform_real_distribution<float> d(0.0f, 1.0f);
        for (uint64_t i = 0; i < colors.num_colors(); ++i)
            for (uint32_t c = 0; c < 3; ++c) colors.colors().set(i, c, d(rng));
        std::printf("%-28s %2u vertices %2u faces %4llu colors\n", "painted cube",
                    topology->num_vertices(), topology->num_faces(),
                    (unsigned long long)colors.num_colors());
        bool ok = true;

        // 2. Subdivide face 0. Its children are at resolution 4 / 2 = 2, and the halves of
        //    its edges hold the old edge colors: inside face 0's domain every new color is
        //    an old one. (Its four neighbours gain a corner on each shared edge and are
        //    resampled: they become pentagons.)
        const uint32_t face0 = 0;
        const mc::EditResult sub = mc::subdivide_faces(cage, colors, mc::Span<const uint32_t>(&face0, 1));
        report("subdivide face 0", sub);
        // The face opposite face 0 (face 2 of the cube) touches none of its edges: kept.
        const mc::ColorLayout &ol = colors.layout(), &nl = sub.colors.layout();
        for (uint64_t q = 0; q < ol.face_color_count(2); ++q)
            ok &= same(colors, ol.face_color_offset(2) + q, sub.colors, nl.face_color_offset(2) + q);

        // 3. Split edge 0 at a third of its length, from its lower vertex.
        const mc::EditResult split = mc::split_edge(cage, colors, 0, 1.0f / 3.0f);
        report("split edge 0 at t = 1/3", split);
        for (uint32_t v = 0; v < topology->num_vertices(); ++v) ok &= same(colors, v, split.colors, v);

        // 4. Delete the children of face 0 again (sub.map.faces[0] lists them): what is left
        //    is copied as it is, nothing is resampled.
        const mc::EditResult del = mc::delete_faces(sub.cage, sub.colors, sub.map.faces[0]);
        report("delete face 0's children", del);
        ok &= del.colors_resampled == 0;

        // 5. Refused edits say why: a tetrahedron's edge cannot collapse.
        try {
            const mc::Cage tet = mc::io::read_cage(MESHCOLORS_DATA_DIR "/opensubdiv-shapes/loop_tetrahedron.obj");
            const mc::MeshColors tc(mc::ColorLayout::uniform(std::make_shared<const mc::Topology>(tet.topology()), 2), 1,
                                    mc::ColorType::f32);
            mc::collapse_edge(tet, tc, 0);
            ok = false;
        } catch (const mc::Error& e) {
            std::printf("refused: %s\n", e.what());
        }
        std::printf(ok ? "untouched colors kept bit for bit\n" : "an untouched color changed\n");
        return ok ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "04_edit_topology: %s\n", e.what());
        return 1;
    }
}
