#pragma once
// Shared by the fuzz targets of binary readers (mcol_fuzz.cpp, atlas_fuzz.cpp) and their
// seed generators: the small fixed cage they decode against, the decoding of each input
// with its CRC-32 trailer corrected, and random colors for seeds.
//
// The cage (13 vertices, 6 faces, so quads, triangles and N-gons are all covered): a 2x2
// grid of quads on vertices 0..8 (rows 0 1 2 / 3 4 5 / 6 7 8), a triangle on the grid's
// right side (new vertex 9) and a pentagon below the grid's bottom-left quad (new vertices
// 10, 11, 12):
//
//   face 0: 0 1 4 3     face 2: 3 4 7 6     face 4 (triangle): 2 9 5
//   face 1: 1 2 5 4     face 3: 4 5 8 7     face 5 (pentagon): 7 12 11 10 6
//
// tests/core/file_format_test.cpp (FuzzSeedCorpusDecodesForTheFuzzCage) builds the same
// cage and checks that every .mcol seed decodes and re-encodes to the same bytes.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/topology.hpp"

namespace meshcolors::fuzz {

inline const std::shared_ptr<const Topology>& fuzz_cage() {
    static const std::shared_ptr<const Topology> cage = [] {
        const std::vector<uint32_t> sizes = {4, 4, 4, 4, 3, 5};
        const std::vector<uint32_t> corners = {0, 1, 4, 3, 1, 2, 5, 4, 3,  4,  7,  6,
                                               4, 5, 8, 7, 2, 9, 5, 7, 12, 11, 10, 6};
        return std::make_shared<const Topology>(Topology::build(13, sizes, corners));
    }();
    return cage;
}

/// Bit-by-bit CRC-32 (IEEE 802.3), independent of the library's table-driven one.
inline uint32_t bitwise_crc32(const uint8_t* data, size_t size) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) {
        c ^= data[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

/// Calls decode(data, size) on the input, and again on a copy whose last 4 bytes are
/// rewritten to the CRC-32 of everything before them: the checksum rejects almost every
/// mutation, so without the second call the checks behind it would hardly be reached.
template <class Decode>
void decode_as_is_and_with_crc(const uint8_t* data, size_t size, Decode decode) {
    decode(data, size);
    if (size < 4) return;
    std::vector<uint8_t> fixed(data, data + size);
    const uint32_t crc = bitwise_crc32(fixed.data(), size - 4);
    for (int k = 0; k < 4; ++k) fixed[size - 4 + k] = uint8_t(crc >> (8 * k));
    decode(fixed.data(), fixed.size());
}

/// Seeds: mesh colors on `layout` with random values in [0, 1] (k / 999).
inline MeshColors random_seed_colors(ColorLayout layout, uint32_t channels, ColorType type,
                                     std::mt19937& rng) {
    MeshColors colors(std::move(layout), channels, type);
    for (uint64_t i = 0; i < colors.num_colors(); ++i)
        for (uint32_t c = 0; c < channels; ++c)
            colors.colors().set(i, c, float(rng() % 1000) / 999.0f);
    return colors;
}

}  // namespace meshcolors::fuzz
