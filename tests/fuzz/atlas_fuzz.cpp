// libFuzzer target for the atlas description reader (DIR/atlas.mca, docs/atlas.md "On disk").
//
// Every input is decoded (decode_atlas_description) and, when that succeeds, checked
// against one small fixed cage (atlas_layout). Bad input must end in meshcolors::Error;
// anything else (a crash, a sanitizer report, another exception, an allocation larger than
// the input justifies) is a bug. An input that decodes must re-encode to the same bytes
// (every field is serialised, nothing is lost or invented). Each input is also decoded with
// its checksum corrected, so that mutations reach the checks behind the CRC.
//
// The cage is fuzz_support.hpp's (13 vertices, 6 faces: quads, a triangle and a pentagon).
//
// Seeds (tests/fuzz/corpus/atlas/*.mca) were written by this very file, compiled as a
// program instead of a fuzz target:
//
//   clang++ -std=c++17 -DATLAS_FUZZ_WRITE_SEEDS -Iinclude tests/fuzz/atlas_fuzz.cpp \
//       <build>/src/atlas/libmeshcolors_atlas.a <build>/src/io/libmeshcolors_io.a \
//       <build>/src/core/libmeshcolors_core.a -lOpenImageIO -lOpenImageIO_Util \
//       -lOpenMeshCore -ltbb -o /tmp/atlas_seeds
//   /tmp/atlas_seeds tests/fuzz/corpus/atlas

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "fuzz_support.hpp"
#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/error.hpp"

namespace {

using meshcolors::fuzz::fuzz_cage;

void decode_and_round_trip(const uint8_t* data, size_t size) {
    meshcolors::atlas::AtlasDescription d;
    try {
        d = meshcolors::atlas::decode_atlas_description(data, size, "fuzz input");
    } catch (const meshcolors::Error&) {
        return;
    }
    const std::vector<uint8_t> bytes = meshcolors::atlas::encode_atlas_description(d);
    if (bytes.size() != size || !std::equal(bytes.begin(), bytes.end(), data)) std::abort();
    try {
        (void)meshcolors::atlas::atlas_layout(d, fuzz_cage(), "fuzz input");
    } catch (const meshcolors::Error&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    meshcolors::fuzz::decode_as_is_and_with_crc(data, size, decode_and_round_trip);
    return 0;
}

#ifdef ATLAS_FUZZ_WRITE_SEEDS
// The seed generator (see the top of the file). Not part of the fuzz target.
#include <random>
#include <string>

#include "meshcolors/core/atomic_file.hpp"

int main(int argc, char** argv) {
    using namespace meshcolors;
    if (argc != 2) return 2;
    const std::string dir = argv[1];
    std::mt19937 rng(20261216);
    const auto write = [&](const std::string& name, ColorLayout layout, uint32_t channels,
                           ColorType type) {
        const MeshColors colors = fuzz::random_seed_colors(std::move(layout), channels, type, rng);
        const atlas::AtlasOptions options;
        const atlas::MeshColorAtlas packed = atlas::pack_atlas(colors, options);
        atlas::AtlasDescription d = atlas::describe_atlas(
            packed, colors, options,
            type == ColorType::u8 ? atlas::LevelFormat::u8 : atlas::LevelFormat::f32);
        d.scheme = colors.layout().division() == FaceDivision::quads ? "catmark" : "loop";
        const std::vector<uint8_t> bytes = atlas::encode_atlas_description(d);
        write_file_atomically(dir + "/" + name, bytes.data(), bytes.size());
    };
    const auto& cage = fuzz_cage();
    write("uniform_r1_u8x3.mca", ColorLayout::uniform(cage, 1), 3, ColorType::u8);
    write("uniform_r4_f32x1_quads.mca",
          ColorLayout::uniform(cage, 4, Positioning::quad, FaceDivision::quads), 1, ColorType::f32);
    const std::vector<uint32_t> face_res = {1, 2, 4, 2, 2, 4};
    write("per_face_f16x4.mca", ColorLayout::build(cage, face_res), 4, ColorType::f16);
    std::vector<uint32_t> edge_res = ColorLayout::build(cage, face_res).edge_resolutions();
    for (size_t e = 0; e < edge_res.size(); e += 3) edge_res[e] = 4;
    write("explicit_edges_u8x1_pairs.mca",
          ColorLayout::build(cage, face_res, edge_res, Positioning::triangle_pair), 1,
          ColorType::u8);
    return 0;
}
#endif
