// Example 01: where mesh colors live, and how many there are.
//
// Mesh colors need no UV mapping: colors sit on the cage itself, on its vertices, on its
// edges and inside its faces, at regular lattice points of each face's own parameter
// domain. This example builds the smallest interesting cage, a 2x2 grid of quads, gives
// every face resolution R = 4, and counts the colors of each kind.
//
// For quads at a uniform resolution R the counts have a closed form:
//   vertex colors  V              (one per vertex)
//   edge colors    E * (R - 1)    (the inner lattice points of each edge, shared by the
//                                  faces on both sides: this is why there are no seams)
//   face colors    F * (R - 1)^2  (the interior lattice points of each quad)
// The program prints both and returns non-zero when they differ.
//
// Build and run:  build/examples/01_layout_counts

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/topology.hpp"

int main() {
    try {
        // 1. The cage: 3x3 vertices numbered row by row,
        //
        //      6---7---8
        //      | 2 | 3 |
        //      3---4---5
        //      | 0 | 1 |
        //      0---1---2
        //
        //    and four quads, each listed counter-clockwise. Only connectivity matters for
        //    the layout; positions would come from a mesh file (meshcolors::io::read_cage).
        const uint32_t num_vertices = 9;
        const std::vector<uint32_t> face_sizes = {4, 4, 4, 4};
        const std::vector<uint32_t> face_vertices = {
            0, 1, 4, 3,  // face 0
            1, 2, 5, 4,  // face 1
            3, 4, 7, 6,  // face 2
            4, 5, 8, 7,  // face 3
        };

        // 2. The topology finds the edges the faces imply (12 here) and gives each one a
        //    canonical direction, from its lower to its higher vertex index: both faces of
        //    an edge read its colors in that one order, which keeps them bit-identical.
        auto topology = std::make_shared<const meshcolors::Topology>(
            meshcolors::Topology::build(num_vertices, face_sizes, face_vertices));

        // 3. The layout numbers every color: vertex colors first, then edge colors edge
        //    after edge, then face interiors face after face. Resolution 4 is a power of
        //    two, as mip-mapping will want later (R = 4, 2, 1).
        const uint32_t resolution = 4;
        const auto layout = meshcolors::ColorLayout::uniform(topology, resolution);

        const uint64_t V = topology->num_vertices();
        const uint64_t E = topology->num_edges();
        const uint64_t F = topology->num_faces();
        const uint64_t R = resolution;
        std::printf("cage: %llu vertices, %llu edges, %llu quads; resolution %llu\n",
                    static_cast<unsigned long long>(V), static_cast<unsigned long long>(E),
                    static_cast<unsigned long long>(F), static_cast<unsigned long long>(R));

        // 4. Counted by the layout versus the closed form.
        const uint64_t expected_vertex = V;
        const uint64_t expected_edge = E * (R - 1);
        const uint64_t expected_face = F * (R - 1) * (R - 1);
        const uint64_t expected_total = expected_vertex + expected_edge + expected_face;
        struct Row {
            const char* kind;
            uint64_t counted;
            uint64_t expected;
        };
        const Row rows[] = {
            {"vertex", layout.num_vertex_colors(), expected_vertex},
            {"edge", layout.num_edge_colors(), expected_edge},
            {"face", layout.num_face_colors(), expected_face},
            {"total", layout.num_colors(), expected_total},
        };
        bool all_match = true;
        for (const Row& row : rows) {
            const bool match = row.counted == row.expected;
            all_match = all_match && match;
            std::printf("  %-6s colors: %4llu  (closed form %4llu)%s\n", row.kind,
                        static_cast<unsigned long long>(row.counted),
                        static_cast<unsigned long long>(row.expected), match ? "" : "  MISMATCH");
        }

        // A 2x2 grid at R = 4 is one 9x9 lattice: (2R + 1)^2 = 81 colors, none duplicated
        // along the inner edges, which a UV-mapped texture of the same faces would need.
        if (!all_match) {
            std::fprintf(stderr, "01_layout_counts: layout counts differ from the closed form\n");
            return 1;
        }
        std::printf("counts match V + E(R-1) + F(R-1)^2 = %llu\n",
                    static_cast<unsigned long long>(expected_total));
        return 0;
    } catch (const meshcolors::Error& e) {
        // Every layer reports bad input with one exception type naming what is at fault.
        std::fprintf(stderr, "01_layout_counts: %s\n", e.what());
        return 1;
    }
}
