// Example 16: filling mesh colors on a limit surface, chunk by chunk, and the two face
// divisions that are one lattice on a cage without triangles.
//
// Mesh colors made on a cage's own polygons divide faces 'natural'ly (triangles and quads
// kept, N-gons divided); the Catmull-Clark surface divides 'quads' (every non-quad,
// triangles too). The two differ only on triangles: on a cage of quads (and N-gons) they
// are the same lattice, byte for byte, and divisions_agree() says so, so such colors fit
// the limit surface as they are. A cage with a triangle needs colors of the scheme's own
// division.
//
// LimitSurface::fill sets every color from a function of its limit position, computing
// the positions chunk by chunk (never an array of them): what `meshcolors new --scheme`
// does, so that a fill costs only the colors, even at a billion of them. It writes the
// same bytes as filling from color_positions(), the positions all at once.
//
// This example fills OpenSubdiv's catmark_torus (all quads) at R = 16 both ways, on a
// layout of each division, and returns non-zero when any of the four differs, or when
// the triangle cage catmark_nonquads accepts 'natural' colors on its Catmull-Clark
// surface.
//
// Build and run:  build/examples/16_limit_fill

#include <cstdio>
#include <cstring>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

int main() {
    namespace mc = meshcolors;
    try {
        const std::string shapes = std::string(MESHCOLORS_DATA_DIR) + "/opensubdiv-shapes/";
        // 1. The cage and its Catmull-Clark limit surface.
        const mc::Cage torus = mc::io::read_cage(shapes + "catmark_torus.obj");
        const mc::subdiv::LimitSurface surface = mc::subdiv::LimitSurface::build(torus);
        const mc::Topology& topology = *surface.topology();
        const bool agree =
            mc::divisions_agree(topology, mc::FaceDivision::natural, mc::FaceDivision::quads);
        std::printf("%s: %u faces, natural and quads divisions %s\n", torus.name.c_str(),
                    topology.num_faces(), agree ? "agree (no triangles)" : "differ");

        // 2. u8 RGB colors at R = 16 in both divisions, each filled from a noise function of
        //    the limit position, chunk by chunk and from all positions at once.
        const mc::FillFunction noise = mc::builtin_fill("noise", torus, 3);
        mc::MeshColors reference;
        bool same = agree;
        for (mc::FaceDivision division : {mc::FaceDivision::quads, mc::FaceDivision::natural}) {
            const mc::ColorLayout layout =
                mc::ColorLayout::uniform(surface.topology(), 16, mc::Positioning::quad, division);
            mc::MeshColors chunked(layout, 3, mc::ColorType::u8);
            surface.fill(chunked, noise);  // positions chunk by chunk
            mc::MeshColors at_once(layout, 3, mc::ColorType::u8);
            mc::fill(at_once, surface.color_positions(layout), noise);  // 12 bytes per color
            if (reference.num_colors() == 0) reference = chunked;
            for (const mc::MeshColors* c : {&chunked, &at_once})
                same = same && c->colors().size_bytes() == reference.colors().size_bytes() &&
                       std::memcmp(c->colors().data(), reference.colors().data(),
                                   reference.colors().size_bytes()) == 0;
            std::printf("  %s layout: %llu colors, chunked and all-at-once fills %s\n",
                        mc::to_string(division),
                        static_cast<unsigned long long>(layout.num_colors()),
                        same ? "the same bytes so far" : "DIFFER");
        }

        // 3. A cage with triangles: natural colors do not fit its Catmull-Clark surface.
        const mc::Cage nonquads = mc::io::read_cage(shapes + "catmark_nonquads.obj");
        const mc::subdiv::LimitSurface other = mc::subdiv::LimitSurface::build(nonquads);
        mc::MeshColors natural(mc::ColorLayout::uniform(other.topology(), 4), 3, mc::ColorType::u8);
        bool refused = false;
        try {
            other.fill(natural, mc::builtin_fill("noise", nonquads, 3));
        } catch (const mc::Error& e) {
            refused = true;
            std::printf("%s: refused as expected: %s\n", nonquads.name.c_str(), e.what());
        }
        return same && refused ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "16_limit_fill: %s\n", e.what());
        return 1;
    }
}
