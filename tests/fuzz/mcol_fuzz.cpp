// libFuzzer target for the .mcol reader (docs/file-format.md).
//
// Every input is decoded twice: header only (decode_mesh_colors_info) and in full
// (decode_mesh_colors) against one small fixed cage. Bad input must end in
// meshcolors::Error; anything else (a crash, a sanitizer report, another exception, an
// allocation larger than the input justifies) is a bug. An input that decodes must
// survive a round trip: encode it and decode it again to the same mesh colors. Each input
// is also decoded with its checksum corrected, so that mutations reach the checks behind
// the CRC. Run it with a small -malloc_limit_mb (e.g. 64) to catch allocations that a
// forged header asks for.
//
// The cage is fuzz_support.hpp's (13 vertices, 6 faces: quads, a triangle and a pentagon).
//
// Seeds (tests/fuzz/corpus/mcol/*.mcol) were written by this very file, compiled as a
// program instead of a fuzz target:
//
//   clang++ -std=c++17 -DMCOL_FUZZ_WRITE_SEEDS -Iinclude tests/fuzz/mcol_fuzz.cpp \
//       <build>/src/core/libmeshcolors_core.a -o /tmp/mcol_seeds
//   /tmp/mcol_seeds tests/fuzz/corpus/mcol
//
// They are deterministic (a fixed std::mt19937 seed) and each is smaller than 4 KB.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "fuzz_support.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"

namespace {

using meshcolors::fuzz::fuzz_cage;

bool same(const meshcolors::MeshColors& a, const meshcolors::MeshColors& b) {
    return a.layout().face_resolutions() == b.layout().face_resolutions() &&
           a.layout().edge_resolutions() == b.layout().edge_resolutions() &&
           a.layout().positioning() == b.layout().positioning() && a.colors() == b.colors();
}

/// Decodes one input in full; a valid one must round-trip exactly.
void decode_and_round_trip(const uint8_t* data, size_t size) {
    meshcolors::MeshColors colors;
    try {
        colors = meshcolors::decode_mesh_colors(data, size, fuzz_cage(), "fuzz input");
    } catch (const meshcolors::Error&) {
        return;
    }
    // Valid input: neither of these may throw, and the round trip must be exact.
    const std::vector<uint8_t> bytes = meshcolors::encode_mesh_colors(colors);
    const meshcolors::MeshColors again =
        meshcolors::decode_mesh_colors(bytes.data(), bytes.size(), fuzz_cage(), "re-encoded");
    if (!same(colors, again)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        (void)meshcolors::decode_mesh_colors_info(data, size, "fuzz input");
    } catch (const meshcolors::Error&) {
    }
    meshcolors::fuzz::decode_as_is_and_with_crc(data, size, decode_and_round_trip);
    return 0;
}

#ifdef MCOL_FUZZ_WRITE_SEEDS
// The seed generator (see the top of the file). Not part of the fuzz target.
#include <random>
#include <string>

#include "meshcolors/core/atomic_file.hpp"

int main(int argc, char** argv) {
    using namespace meshcolors;
    if (argc != 2) return 2;
    const std::string dir = argv[1];
    std::mt19937 rng(20240601);
    const auto write = [&](const std::string& name, ColorLayout layout, uint32_t channels,
                           ColorType type) {
        write_mesh_colors(dir + "/" + name,
                          fuzz::random_seed_colors(std::move(layout), channels, type, rng));
    };
    const auto& cage = fuzz_cage();
    // Uniform faces, default edges: header, one resolution, colors.
    write("uniform_r1_u8x1.mcol", ColorLayout::uniform(cage, 1), 1, ColorType::u8);
    write("uniform_r2_f16x3_pairs.mcol", ColorLayout::uniform(cage, 2, Positioning::triangle_pair),
          3, ColorType::f16);
    // Per-face resolutions, default edges.
    const std::vector<uint32_t> face_res = {1, 2, 4, 2, 3, 4};
    write("per_face_f32x1.mcol", ColorLayout::build(cage, face_res), 1, ColorType::f32);
    write("per_face_u8x4.mcol", ColorLayout::build(cage, face_res), 4, ColorType::u8);
    // Explicit edge resolutions: every section present.
    std::vector<uint32_t> edge_res = ColorLayout::build(cage, face_res).edge_resolutions();
    for (size_t e = 0; e < edge_res.size(); e += 3) edge_res[e] = edge_res[e] % 4 + 1;
    write("explicit_edges_f16x2_pairs.mcol",
          ColorLayout::build(cage, face_res, edge_res, Positioning::triangle_pair), 2,
          ColorType::f16);
    return 0;
}
#endif
