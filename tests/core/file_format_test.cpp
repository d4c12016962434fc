// The .mcol file format (docs/file-format.md): exact round trips, the byte layout the
// specification promises, and a clean corrupt_file error for every kind of damage.

#include "meshcolors/core/file_format.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;

namespace meshcolors {
namespace {

// ---- offsets of the version 1 header, as docs/file-format.md specifies them -------------
constexpr size_t kOffVersion = 8;
constexpr size_t kOffHeaderSize = 12;
constexpr size_t kOffFingerprint = 16;
constexpr size_t kOffNumVertices = 24;
constexpr size_t kOffNumEdges = 28;
constexpr size_t kOffNumFaces = 32;
constexpr size_t kOffReserved0 = 36;
constexpr size_t kOffNumColors = 40;
constexpr size_t kOffChannels = 48;
constexpr size_t kOffColorType = 52;
constexpr size_t kOffPositioning = 53;
constexpr size_t kOffFlags = 54;
constexpr size_t kOffReserved1 = 56;
constexpr size_t kHeaderSize = 64;

using Bytes = std::vector<uint8_t>;
using TopologyPtr = std::shared_ptr<const Topology>;

// ---- cages ------------------------------------------------------------------------------

TopologyPtr make_topology(uint32_t num_vertices, const std::vector<std::vector<uint32_t>>& faces,
                          const TopologyOptions& options = {}) {
    std::vector<uint32_t> sizes, corners;
    for (const auto& f : faces) {
        sizes.push_back(uint32_t(f.size()));
        corners.insert(corners.end(), f.begin(), f.end());
    }
    return std::make_shared<const Topology>(Topology::build(num_vertices, sizes, corners, options));
}

/// Closed cube of 6 quads (catmark_cube's connectivity): 8 vertices, 12 edges.
TopologyPtr cube() {
    return make_topology(
        8, {{0, 1, 3, 2}, {2, 3, 5, 4}, {4, 5, 7, 6}, {6, 7, 1, 0}, {1, 7, 5, 3}, {6, 0, 2, 4}});
}

/// The same cube with every face starting at another corner: same counts, other cage.
TopologyPtr rotated_cube() {
    return make_topology(
        8, {{1, 3, 2, 0}, {3, 5, 4, 2}, {5, 7, 6, 4}, {7, 1, 0, 6}, {7, 5, 3, 1}, {0, 2, 4, 6}});
}

/// Closed octahedron of 8 triangles.
TopologyPtr octahedron() {
    return make_topology(
        6,
        {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}

/// Closed pentagonal prism: two pentagons and five quads.
TopologyPtr pentagonal_prism() {
    std::vector<std::vector<uint32_t>> faces = {{0, 1, 2, 3, 4}, {9, 8, 7, 6, 5}};
    for (uint32_t i = 0; i < 5; ++i) faces.push_back({i, i + 5, (i + 1) % 5 + 5, (i + 1) % 5});
    return make_topology(10, faces);
}

/// The fuzz target's cage (tests/fuzz/mcol_fuzz.cpp): a 2x2 quad grid, a triangle and a
/// pentagon. Must stay identical to the fuzzer's, so that its seed corpus decodes.
TopologyPtr fuzz_cage() {
    return make_topology(
        13,
        {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}, {4, 5, 8, 7}, {2, 9, 5}, {7, 12, 11, 10, 6}});
}

/// The `v` and `f` lines of an OBJ file (tags, UVs and normals ignored).
TopologyPtr read_obj_topology(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    uint32_t num_vertices = 0;
    std::vector<std::vector<uint32_t>> faces;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            ++num_vertices;
        } else if (tag == "f") {
            std::vector<uint32_t> face;
            std::string token;
            while (s >> token) {
                const long index = std::stol(token.substr(0, token.find('/')));
                face.push_back(uint32_t(index < 0 ? long(num_vertices) + index : index - 1));
            }
            faces.push_back(face);
        }
    }
    TopologyOptions options;
    options.allow_non_manifold_edges = true;
    options.allow_inconsistent_orientation = true;
    return make_topology(num_vertices, faces, options);
}

// ---- mesh colors ------------------------------------------------------------------------

enum class ResolutionMode { uniform, per_face, explicit_edges };

const char* mode_name(ResolutionMode m) {
    switch (m) {
        case ResolutionMode::uniform:
            return "uniform";
        case ResolutionMode::per_face:
            return "per-face";
        case ResolutionMode::explicit_edges:
            return "explicit edges";
    }
    return "?";
}

ColorLayout make_layout(const TopologyPtr& topology, ResolutionMode mode, Positioning positioning,
                        std::mt19937& rng) {
    const uint32_t faces = topology->num_faces();
    if (mode == ResolutionMode::uniform) return ColorLayout::uniform(topology, 3, positioning);
    std::uniform_int_distribution<uint32_t> res(1, 5);
    std::vector<uint32_t> face_res(faces);
    for (auto& r : face_res) r = res(rng);
    if (faces > 1 && face_res[0] == face_res[1]) face_res[1] = face_res[0] % 5 + 1;  // not uniform
    std::vector<uint32_t> edge_res;
    if (mode == ResolutionMode::explicit_edges) {
        const ColorLayout defaults = ColorLayout::build(topology, face_res, {}, positioning);
        edge_res = defaults.edge_resolutions();
        for (size_t e = 0; e < edge_res.size(); e += 2) edge_res[e] = edge_res[e] % 6 + 1;
    }
    return ColorLayout::build(topology, face_res, edge_res, positioning);
}

/// Random bits in every byte (NaN payloads and denormals included: the round trip must
/// keep them exactly).
MeshColors make_colors(ColorLayout layout, uint32_t channels, ColorType type, std::mt19937& rng) {
    MeshColors colors(std::move(layout), channels, type);
    uint8_t* p = colors.colors().data();
    for (size_t i = 0; i < colors.colors().size_bytes(); ++i) p[i] = uint8_t(rng());
    return colors;
}

void expect_same(const MeshColors& expected, const MeshColors& actual) {
    EXPECT_EQ(expected.layout().face_resolutions(), actual.layout().face_resolutions());
    EXPECT_EQ(expected.layout().edge_resolutions(), actual.layout().edge_resolutions());
    EXPECT_EQ(expected.layout().positioning(), actual.layout().positioning());
    EXPECT_EQ(expected.num_colors(), actual.num_colors());
    EXPECT_EQ(expected.channels(), actual.channels());
    EXPECT_EQ(expected.type(), actual.type());
    EXPECT_TRUE(expected.colors() == actual.colors()) << "color bytes differ";
}

/// A small file with every section present: per-face resolutions and explicit edges.
MeshColors small_cube_colors(const TopologyPtr& topology) {
    const std::vector<uint32_t> face_res = {1, 2, 1, 2, 1, 2};
    std::vector<uint32_t> edge_res =
        ColorLayout::build(topology, face_res, {}, Positioning::quad).edge_resolutions();
    edge_res[0] = 3;
    std::mt19937 rng(7);
    return make_colors(ColorLayout::build(topology, face_res, edge_res, Positioning::quad), 1,
                       ColorType::u8, rng);
}

// ---- raw bytes --------------------------------------------------------------------------

uint32_t get_u32(const Bytes& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
           uint32_t(b[at + 3]) << 24;
}
uint64_t get_u64(const Bytes& b, size_t at) {
    return uint64_t(get_u32(b, at)) | uint64_t(get_u32(b, at + 4)) << 32;
}
void put_u32(Bytes& b, size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = uint8_t(v >> (8 * k));
}
void put_u64(Bytes& b, size_t at, uint64_t v) {
    for (int k = 0; k < 8; ++k) b[at + k] = uint8_t(v >> (8 * k));
}

/// Bit-by-bit CRC-32 (IEEE 802.3, reflected), independent of the library's table version.
uint32_t reference_crc32(const uint8_t* data, size_t size) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) {
        c ^= data[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

/// Recomputes the trailing checksum after a deliberate edit (a forged file).
void fix_crc(Bytes& b) { put_u32(b, b.size() - 4, reference_crc32(b.data(), b.size() - 4)); }

const std::string kName = "test.mcol";

/// Decoding `bytes` for `topology` must throw corrupt_file with `words` and the file's name
/// in a one-line message.
void expect_corrupt(const Bytes& bytes, const TopologyPtr& topology, const std::string& words) {
    try {
        decode_mesh_colors(bytes.data(), bytes.size(), topology, kName);
        ADD_FAILURE() << "decoded without error; expected \"" << words << "\"";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.code(), ErrorCode::corrupt_file) << what;
        EXPECT_NE(what.find(words), std::string::npos) << "message: " << what;
        EXPECT_NE(what.find(kName), std::string::npos) << "message: " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "message: " << what;
    }
}

/// Same for the header-only reader.
void expect_info_corrupt(const Bytes& bytes, const std::string& words) {
    try {
        decode_mesh_colors_info(bytes.data(), bytes.size(), kName);
        ADD_FAILURE() << "header decoded without error; expected \"" << words << "\"";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.code(), ErrorCode::corrupt_file) << what;
        EXPECT_NE(what.find(words), std::string::npos) << "message: " << what;
        EXPECT_NE(what.find(kName), std::string::npos) << "message: " << what;
    }
}

std::string read_file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_file_text(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}
std::vector<std::string> directory_entries(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// ---- round trips ------------------------------------------------------------------------

TEST(FileFormat, RoundTripsEveryTypeChannelCountPositioningAndResolutionMode) {
    const std::vector<std::pair<std::string, TopologyPtr>> cages = {{"cube", cube()},
                                                                    {"octahedron", octahedron()},
                                                                    {"prism", pentagonal_prism()},
                                                                    {"fuzz cage", fuzz_cage()}};
    std::mt19937 rng(1);
    int cases = 0;
    for (const auto& [cage_name, topology] : cages) {
        for (ColorType type : {ColorType::u8, ColorType::f16, ColorType::f32}) {
            for (uint32_t channels : {1u, 3u, 4u, 7u}) {
                for (Positioning pos : {Positioning::quad, Positioning::triangle_pair}) {
                    for (ResolutionMode mode : {ResolutionMode::uniform, ResolutionMode::per_face,
                                                ResolutionMode::explicit_edges}) {
                        SCOPED_TRACE(cage_name + " " + to_string(type) + " " +
                                     std::to_string(channels) + " channels, " + to_string(pos) +
                                     ", " + mode_name(mode));
                        const MeshColors colors =
                            make_colors(make_layout(topology, mode, pos, rng), channels, type, rng);
                        const Bytes bytes = encode_mesh_colors(colors);
                        const MeshColors back =
                            decode_mesh_colors(bytes.data(), bytes.size(), topology, kName);
                        expect_same(colors, back);
                        EXPECT_EQ(&back.topology(), topology.get());
                        // Re-encoding gives the same bytes: the encoding is canonical.
                        EXPECT_EQ(encode_mesh_colors(back), bytes);

                        const MeshColorsFileInfo info =
                            decode_mesh_colors_info(bytes.data(), bytes.size(), kName);
                        EXPECT_EQ(info.version, 1u);
                        EXPECT_EQ(info.topology_fingerprint, topology->fingerprint());
                        EXPECT_EQ(info.num_vertices, topology->num_vertices());
                        EXPECT_EQ(info.num_edges, topology->num_edges());
                        EXPECT_EQ(info.num_faces, topology->num_faces());
                        EXPECT_EQ(info.num_colors, colors.num_colors());
                        EXPECT_EQ(info.channels, channels);
                        EXPECT_EQ(info.type, type);
                        EXPECT_EQ(info.positioning, pos);
                        ++cases;
                    }
                }
            }
        }
    }
    EXPECT_EQ(cases, 4 * 3 * 4 * 2 * 3);
}

TEST(FileFormat, RoundTripsOnEveryOpenSubdivShape) {
    std::mt19937 rng(2);
    int shapes = 0;
    for (const std::string& path : testing::opensubdiv_shapes()) {
        SCOPED_TRACE(testing::shape_name(path));
        TopologyPtr topology;
        try {
            topology = read_obj_topology(path);
        } catch (const Error&) {
            continue;  // a cage the topology rejects even with every option on
        }
        const ResolutionMode mode =
            shapes % 3 == 0
                ? ResolutionMode::uniform
                : (shapes % 3 == 1 ? ResolutionMode::per_face : ResolutionMode::explicit_edges);
        const Positioning pos = shapes % 2 ? Positioning::triangle_pair : Positioning::quad;
        const ColorType type = ColorType(uint8_t(shapes % 3));
        const MeshColors colors =
            make_colors(make_layout(topology, mode, pos, rng), 1 + shapes % 4, type, rng);
        const Bytes bytes = encode_mesh_colors(colors);
        expect_same(colors, decode_mesh_colors(bytes.data(), bytes.size(), topology, kName));
        ++shapes;
    }
    EXPECT_GE(shapes, 100);
}

TEST(FileFormat, OmitsDefaultEdgesAndStoresUniformFacesOnce) {
    const TopologyPtr topology = cube();
    std::mt19937 rng(3);
    // Uniform, default edges: header, one face resolution, colors, checksum.
    const MeshColors uniform =
        make_colors(ColorLayout::uniform(topology, 4), 3, ColorType::f32, rng);
    Bytes bytes = encode_mesh_colors(uniform);
    EXPECT_EQ(bytes[kOffFlags], 0x03);
    EXPECT_EQ(bytes.size(), kHeaderSize + 4 + uniform.colors().size_bytes() + 4);
    EXPECT_EQ(get_u32(bytes, kHeaderSize), 4u);

    // Per-face resolutions, default edges.
    const std::vector<uint32_t> face_res = {1, 2, 4, 2, 1, 8};
    const MeshColors per_face =
        make_colors(ColorLayout::build(topology, face_res), 1, ColorType::u8, rng);
    bytes = encode_mesh_colors(per_face);
    EXPECT_EQ(bytes[kOffFlags], 0x01);
    EXPECT_EQ(bytes.size(), kHeaderSize + 4 * 6 + per_face.colors().size_bytes() + 4);
    for (uint32_t f = 0; f < 6; ++f) EXPECT_EQ(get_u32(bytes, kHeaderSize + 4 * f), face_res[f]);

    // Uniform faces, explicit edges.
    std::vector<uint32_t> edge_res(topology->num_edges(), 2);
    edge_res[5] = 7;
    const MeshColors explicit_edges =
        make_colors(ColorLayout::build(topology, std::vector<uint32_t>(6, 2), edge_res), 1,
                    ColorType::f16, rng);
    bytes = encode_mesh_colors(explicit_edges);
    EXPECT_EQ(bytes[kOffFlags], 0x02);
    EXPECT_EQ(bytes.size(), kHeaderSize + 4 + 4 * 12 + explicit_edges.colors().size_bytes() + 4);
    for (uint32_t e = 0; e < 12; ++e)
        EXPECT_EQ(get_u32(bytes, kHeaderSize + 4 + 4 * e), edge_res[e]);
    expect_same(explicit_edges, decode_mesh_colors(bytes.data(), bytes.size(), topology, kName));
}

TEST(FileFormat, HeaderAndColorsAreLittleEndianAtTheSpecifiedOffsets) {
    const TopologyPtr topology = cube();
    MeshColors colors(ColorLayout::uniform(topology, 2, Positioning::triangle_pair), 3,
                      ColorType::f32);
    colors.colors().set(0, 0, 1.0f);   // 0x3F800000
    colors.colors().set(0, 1, -2.0f);  // 0xC0000000
    colors.colors().set(25, 2, 0.5f);  // last value: 0x3F000000
    const Bytes b = encode_mesh_colors(colors);

    // 8 vertex, 12 edge and 6 face colors.
    ASSERT_EQ(b.size(), 64u + 4u + 26u * 3u * 4u + 4u);
    EXPECT_EQ(std::memcmp(b.data(), "MCOLORS\0", 8), 0);
    EXPECT_EQ(get_u32(b, kOffVersion), 1u);
    EXPECT_EQ(get_u32(b, kOffHeaderSize), 64u);
    EXPECT_EQ(get_u64(b, kOffFingerprint), topology->fingerprint());
    EXPECT_EQ(b[kOffFingerprint], uint8_t(topology->fingerprint()));  // low byte first
    EXPECT_EQ(get_u32(b, kOffNumVertices), 8u);
    EXPECT_EQ(get_u32(b, kOffNumEdges), 12u);
    EXPECT_EQ(get_u32(b, kOffNumFaces), 6u);
    EXPECT_EQ(get_u32(b, kOffReserved0), 0u);
    EXPECT_EQ(get_u64(b, kOffNumColors), 26u);
    EXPECT_EQ(get_u32(b, kOffChannels), 3u);
    EXPECT_EQ(b[kOffColorType], 2);    // f32
    EXPECT_EQ(b[kOffPositioning], 1);  // triangle_pair
    EXPECT_EQ(b[kOffFlags], 3);
    EXPECT_EQ(b[kOffFlags + 1], 0);
    EXPECT_EQ(get_u64(b, kOffReserved1), 0u);
    EXPECT_EQ(get_u32(b, 64), 2u);  // the uniform face resolution
    const Bytes first = {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0};
    EXPECT_TRUE(std::equal(first.begin(), first.end(), b.begin() + 68));
    EXPECT_EQ(get_u32(b, b.size() - 8), 0x3F000000u);
    EXPECT_EQ(get_u32(b, b.size() - 4), reference_crc32(b.data(), b.size() - 4));

    // Half floats: 1.0 is 0x3C00, stored 00 3C.
    MeshColors halves(ColorLayout::uniform(topology, 1), 1, ColorType::f16);
    halves.colors().set(0, 0, 1.0f);
    const Bytes h = encode_mesh_colors(halves);
    EXPECT_EQ(h[68], 0x00);
    EXPECT_EQ(h[69], 0x3C);
    EXPECT_EQ(h[kOffColorType], 1);
}

TEST(FileFormat, ChecksumIsZlibCrc32) {
    // The reference implementation against the standard check value...
    const char* check = "123456789";
    EXPECT_EQ(reference_crc32(reinterpret_cast<const uint8_t*>(check), 9), 0xCBF43926u);
    // ...and the library's trailer against the reference, on files of many sizes.
    std::mt19937 rng(4);
    const TopologyPtr topology = fuzz_cage();
    for (uint32_t r = 1; r <= 6; ++r) {
        const Bytes b = encode_mesh_colors(
            make_colors(ColorLayout::uniform(topology, r), r, ColorType::u8, rng));
        EXPECT_EQ(get_u32(b, b.size() - 4), reference_crc32(b.data(), b.size() - 4));
    }
}

// ---- damage -----------------------------------------------------------------------------

TEST(FileFormat, RejectsEveryTruncation) {
    const TopologyPtr topology = cube();
    const Bytes bytes = encode_mesh_colors(small_cube_colors(topology));
    ASSERT_GT(bytes.size(), kHeaderSize + 4 * 6 + 4 * 12);  // every section is present
    for (size_t n = 0; n < bytes.size(); ++n) {
        SCOPED_TRACE("prefix of " + std::to_string(n) + " bytes");
        const Bytes prefix(bytes.begin(), bytes.begin() + n);
        const std::string words = n < kHeaderSize + 4 ? "too short" : "truncated";
        expect_corrupt(prefix, topology, words);
        expect_info_corrupt(prefix, words);
    }
    // An empty buffer without data at all.
    EXPECT_THROW(decode_mesh_colors_info(nullptr, 0, kName), Error);
}

TEST(FileFormat, RejectsEverySingleBitFlip) {
    const TopologyPtr topology = cube();
    const Bytes bytes = encode_mesh_colors(small_cube_colors(topology));
    ASSERT_LT(bytes.size(), 400u);
    int flips = 0;
    for (size_t i = 0; i < bytes.size(); ++i) {
        for (int bit = 0; bit < 8; ++bit) {
            SCOPED_TRACE("byte " + std::to_string(i) + " bit " + std::to_string(bit));
            Bytes damaged = bytes;
            damaged[i] = uint8_t(damaged[i] ^ (1u << bit));
            // Whatever check fires first (a header field, a size, the checksum), it must be a
            // clean corrupt_file error.
            expect_corrupt(damaged, topology, kName);
            expect_info_corrupt(damaged, kName);
            ++flips;
        }
    }
    EXPECT_EQ(flips, int(bytes.size() * 8));
}

TEST(FileFormat, ReportsWhichHeaderFieldIsWrong) {
    const TopologyPtr topology = cube();
    const Bytes good = encode_mesh_colors(small_cube_colors(topology));
    ASSERT_NO_THROW(decode_mesh_colors(good.data(), good.size(), topology, kName));

    struct Case {
        const char* what;
        size_t offset;
        int width;  // 1, 4 or 8 bytes
        uint64_t value;
        const char* words;
    };
    const Case cases[] = {
        {"version", kOffVersion, 4, 2, "unsupported format version 2"},
        {"version 0", kOffVersion, 4, 0, "unsupported format version 0"},
        {"header size", kOffHeaderSize, 4, 60, "header size 60"},
        {"reserved 0", kOffReserved0, 4, 1, "reserved"},
        {"reserved 1", kOffReserved1 + 7, 1, 0x80, "reserved"},
        {"color type", kOffColorType, 1, 3, "unknown color type 3"},
        {"positioning", kOffPositioning, 1, 2, "unknown positioning 2"},
        {"flags", kOffFlags, 1, 0x09, "unknown flags 0x0009"},
        {"flags high", kOffFlags + 1, 1, 0x80, "unknown flags 0x8000"},
        {"no channels", kOffChannels, 4, 0, "0 channels, outside [1, 64]"},
        {"65 channels", kOffChannels, 4, 65, "65 channels"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        Bytes b = good;
        if (c.width == 1) b[c.offset] = uint8_t(c.value);
        if (c.width == 4) put_u32(b, c.offset, uint32_t(c.value));
        if (c.width == 8) put_u64(b, c.offset, c.value);
        fix_crc(b);
        expect_corrupt(b, topology, c.words);
        expect_info_corrupt(b, c.words);
    }
}

TEST(FileFormat, RejectsBadMagicChecksumAndTrailingData) {
    const TopologyPtr topology = cube();
    const Bytes good = encode_mesh_colors(small_cube_colors(topology));

    Bytes magic = good;
    magic[3] = 'X';
    expect_corrupt(magic, topology, "bad magic");
    const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    expect_corrupt(Bytes(text.begin(), text.end()), topology, "bad magic");

    Bytes checksum = good;
    checksum[kHeaderSize + 30] ^= 0x10;  // a color byte
    expect_corrupt(checksum, topology, "checksum");
    Bytes trailer = good;
    trailer.back() ^= 0x01;  // the checksum itself
    expect_corrupt(trailer, topology, "checksum");

    for (size_t extra : {1, 3, 4, 1000}) {
        Bytes trailing = good;
        trailing.resize(good.size() + extra, 0);
        expect_corrupt(trailing, topology, std::to_string(extra) + " bytes of trailing data");
        fix_crc(trailing);  // even a checksum over everything does not make it valid
        expect_corrupt(trailing, topology, "trailing data");
    }
    // Two valid files back to back.
    Bytes twice = good;
    twice.insert(twice.end(), good.begin(), good.end());
    expect_corrupt(twice, topology, "trailing data");
}

TEST(FileFormat, RejectsForgedHugeCountsWithoutAllocating) {
    // Every forged file carries a correct checksum, so only the size checks stand between
    // the header and an allocation. (Run under MESHCOLORS_SANITIZE too: ASan aborts on any
    // attempt to allocate these sizes.)
    const TopologyPtr topology = cube();
    std::mt19937 rng(5);
    const Bytes good =
        encode_mesh_colors(make_colors(ColorLayout::uniform(topology, 2), 1, ColorType::u8, rng));
    ASSERT_EQ(get_u64(good, kOffNumColors), 26u);  // 8 vertex, 12 edge, 6 face colors
    const auto forge = [&](uint64_t colors, uint32_t channels, uint8_t type) {
        Bytes b = good;
        put_u64(b, kOffNumColors, colors);
        put_u32(b, kOffChannels, channels);
        b[kOffColorType] = type;
        fix_crc(b);
        return b;
    };
    // Products that do not fit in 64 bits.
    for (const Bytes& b : {forge(uint64_t(1) << 62, 64, 2), forge(~uint64_t(0), 1, 0),
                           forge(uint64_t(1) << 58, 64, 1)}) {
        expect_corrupt(b, topology, "overflows");
        expect_info_corrupt(b, "overflows");
    }
    // Fits in 64 bits but exceeds the library's limit on colors.
    for (const Bytes& b : {forge(uint64_t(1) << 60, 1, 0), forge(kMaxColors + 1, 1, 0)}) {
        expect_corrupt(b, topology, "more than the limit of 4294967296");
        expect_info_corrupt(b, "more than the limit");
    }
    // Within the limit, but the data is not there.
    for (const Bytes& b :
         {forge(kMaxColors, 64, 2), forge(uint64_t(1) << 31, 4, 2), forge(27, 1, 0)}) {
        expect_corrupt(b, topology, "truncated");
        expect_info_corrupt(b, "truncated");
    }
    // Huge element counts: four billion face resolutions that are not in the file.
    Bytes faces = good;
    put_u32(faces, kOffNumFaces, 0xFFFFFFFFu);
    faces[kOffFlags] = 0x01;  // per-face resolutions
    fix_crc(faces);
    expect_corrupt(faces, topology, "truncated");
    Bytes edges = good;
    put_u32(edges, kOffNumEdges, 0xFFFFFFFFu);
    edges[kOffFlags] = 0x02;  // explicit edges
    fix_crc(edges);
    expect_info_corrupt(edges, "truncated");
    // The uniform flag with no faces to apply to.
    Bytes none = good;
    put_u32(none, kOffNumFaces, 0);
    fix_crc(none);
    expect_info_corrupt(none, "uniform face resolution flag but no faces");
}

TEST(FileFormat, RejectsColorsOfAnotherCage) {
    const TopologyPtr topology = cube();
    const Bytes bytes = encode_mesh_colors(small_cube_colors(topology));

    // Same counts, other connectivity: only the fingerprint tells.
    const TopologyPtr other = rotated_cube();
    ASSERT_NE(other->fingerprint(), topology->fingerprint());
    expect_corrupt(bytes, other, "colors were made for another cage (fingerprint 0x");

    // Other counts.
    expect_corrupt(bytes, octahedron(),
                   "is for a cage with 8 vertices, 12 edges, 6 faces; this cage has 6 vertices, "
                   "12 edges, 8 faces");
    // A forged count, checksum fixed: the header reader accepts it, the cage does not.
    Bytes forged = bytes;
    put_u32(forged, kOffNumVertices, 9);
    fix_crc(forged);
    EXPECT_EQ(decode_mesh_colors_info(forged.data(), forged.size(), kName).num_vertices, 9u);
    expect_corrupt(forged, topology, "is for a cage with 9 vertices, 12 edges, 6 faces");
    Bytes fingerprint = bytes;
    fingerprint[kOffFingerprint + 3] ^= 0x40;
    fix_crc(fingerprint);
    expect_corrupt(fingerprint, topology, "another cage");

    EXPECT_THROW(
        {
            try {
                decode_mesh_colors(bytes.data(), bytes.size(), nullptr, kName);
            } catch (const Error& e) {
                EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
                throw;
            }
        },
        Error);
}

TEST(FileFormat, RejectsResolutionsOutOfRangeNamingTheElement) {
    const TopologyPtr topology = cube();
    const Bytes good = encode_mesh_colors(small_cube_colors(topology));
    const size_t faces_at = kHeaderSize, edges_at = kHeaderSize + 4 * 6;

    Bytes b = good;
    put_u32(b, faces_at + 4 * 2, 0);
    fix_crc(b);
    expect_corrupt(b, topology, "face 2 resolution 0, outside [1, 8192]");
    put_u32(b, faces_at + 4 * 2, 8193);
    fix_crc(b);
    expect_corrupt(b, topology, "face 2 resolution 8193, outside [1, 8192]");
    b = good;
    put_u32(b, edges_at + 4 * 11, 0);
    fix_crc(b);
    expect_corrupt(b, topology, "edge 11 resolution 0");
    put_u32(b, edges_at + 4 * 11, 0x80000000u);
    fix_crc(b);
    expect_corrupt(b, topology, "edge 11 resolution 2147483648");

    // In range, but then the layout holds another number of colors than the header says.
    b = good;
    put_u32(b, faces_at + 4 * 0, 3);  // face 0: 1 -> 3 adds four interior colors
    fix_crc(b);
    expect_corrupt(b, topology, "colors, but its header says");
    b = good;
    put_u32(b, edges_at, 1);  // edge 0: 3 -> 1 removes two edge colors
    fix_crc(b);
    expect_corrupt(b, topology, "colors, but its header says");

    // A uniform file whose resolution is out of range names face 0.
    std::mt19937 rng(6);
    Bytes uniform =
        encode_mesh_colors(make_colors(ColorLayout::uniform(topology, 1), 1, ColorType::u8, rng));
    put_u32(uniform, kHeaderSize, 0);
    fix_crc(uniform);
    expect_corrupt(uniform, topology, "face 0 resolution 0");
    // In range, but another number of colors than the header says (a uniform file is read
    // through ColorLayout::uniform, without per-face arrays: the count is checked there too).
    for (uint32_t r : {2u, 3u}) {
        put_u32(uniform, kHeaderSize, r);
        fix_crc(uniform);
        expect_corrupt(uniform, topology, "colors, but its header says");
    }
}

TEST(FileFormat, RefusesToEncodeWithoutALayout) {
    EXPECT_THROW(encode_mesh_colors(MeshColors()), Error);
}

// ---- files ------------------------------------------------------------------------------

TEST(FileFormatFiles, WritesAndReadsBack) {
    const std::string dir = testing::scratch_dir("FileFormatFiles.WritesAndReadsBack");
    const std::string path = dir + "/colors.mcol";
    const TopologyPtr topology = pentagonal_prism();
    std::mt19937 rng(8);
    const MeshColors colors = make_colors(
        make_layout(topology, ResolutionMode::explicit_edges, Positioning::triangle_pair, rng), 4,
        ColorType::f16, rng);
    write_mesh_colors(path, colors);
    EXPECT_EQ(directory_entries(dir), std::vector<std::string>{"colors.mcol"});  // no temp file
    expect_same(colors, read_mesh_colors(path, topology));
    const MeshColorsFileInfo info = read_mesh_colors_info(path);
    EXPECT_EQ(info.num_colors, colors.num_colors());
    EXPECT_EQ(info.channels, 4u);
    EXPECT_EQ(info.type, ColorType::f16);
    EXPECT_EQ(info.positioning, Positioning::triangle_pair);
    const std::string text = read_file_text(path);
    EXPECT_EQ(Bytes(text.begin(), text.end()), encode_mesh_colors(colors));

    // Overwriting replaces the file completely.
    const MeshColors smaller =
        make_colors(ColorLayout::uniform(topology, 1), 1, ColorType::u8, rng);
    write_mesh_colors(path, smaller);
    expect_same(smaller, read_mesh_colors(path, topology));
    EXPECT_EQ(directory_entries(dir), std::vector<std::string>{"colors.mcol"});
}

TEST(FileFormatFiles, ReadErrorsNameThePath) {
    const std::string dir = testing::scratch_dir("FileFormatFiles.ReadErrorsNameThePath");
    const TopologyPtr topology = cube();
    const std::string missing = dir + "/missing.mcol";
    try {
        read_mesh_colors(missing, topology);
        ADD_FAILURE() << "read a missing file";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::io);
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
    }
    try {
        read_mesh_colors_info(dir);  // a directory
        ADD_FAILURE() << "read a directory";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::io) << e.what();
    }

    const std::string bad = dir + "/bad.mcol";
    Bytes bytes = encode_mesh_colors(small_cube_colors(topology));
    bytes.resize(bytes.size() - 1);
    write_file_text(bad, std::string(bytes.begin(), bytes.end()));
    try {
        read_mesh_colors(bad, topology);
        ADD_FAILURE() << "read a truncated file";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::corrupt_file);
        EXPECT_NE(std::string(e.what()).find("file " + bad + " is truncated"), std::string::npos)
            << e.what();
    }
}

TEST(FileFormatFiles, WriteIntoMissingDirectoryThrowsAndLeavesNothing) {
    const std::string dir = testing::scratch_dir("FileFormatFiles.WriteIntoMissingDirectory");
    const std::string path = dir + "/no/such/dir/colors.mcol";
    try {
        write_mesh_colors(path, small_cube_colors(cube()));
        ADD_FAILURE() << "wrote into a missing directory";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::io);
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(directory_entries(dir).empty());
}

TEST(FileFormatFiles, FailedWriteLeavesTheOldFileUntouched) {
    const std::string dir = testing::scratch_dir("FileFormatFiles.FailedWrite");
    const std::string path = dir + "/colors.mcol";
    write_file_text(path, "old content");
    // An encode failure happens before the file is opened.
    EXPECT_THROW(write_mesh_colors(path, MeshColors()), Error);
    EXPECT_EQ(read_file_text(path), "old content");
    EXPECT_EQ(directory_entries(dir), std::vector<std::string>{"colors.mcol"});
    // A write abandoned before commit (what an exception between write and commit does).
    {
        AtomicFile file(path);
        const Bytes bytes = encode_mesh_colors(small_cube_colors(cube()));
        file.write(bytes.data(), bytes.size());
        EXPECT_TRUE(fs::exists(file.temporary_path()));
        EXPECT_EQ(read_file_text(path), "old content");
    }
    EXPECT_EQ(read_file_text(path), "old content");
    EXPECT_EQ(directory_entries(dir), std::vector<std::string>{"colors.mcol"});
}

// ---- the fuzzer's seed corpus -----------------------------------------------------------

TEST(FileFormatFiles, FuzzSeedCorpusDecodesForTheFuzzCage) {
    const fs::path corpus =
        fs::path(MESHCOLORS_DATA_DIR) / ".." / "tests" / "fuzz" / "corpus" / "mcol";
    ASSERT_TRUE(fs::is_directory(corpus)) << corpus;
    const TopologyPtr topology = fuzz_cage();
    int seeds = 0;
    for (const auto& entry : fs::directory_iterator(corpus)) {
        SCOPED_TRACE(entry.path().string());
        const std::string text = read_file_text(entry.path().string());
        EXPECT_LT(text.size(), 4096u);
        const Bytes bytes(text.begin(), text.end());
        const MeshColors colors = read_mesh_colors(entry.path().string(), topology);
        EXPECT_EQ(encode_mesh_colors(colors), bytes);
        ++seeds;
    }
    EXPECT_GE(seeds, 3);
}

}  // namespace
}  // namespace meshcolors

namespace meshcolors {
namespace {

TEST(FileFormat, RoundTripsTheFaceDivision) {
    // A triangle and a quad: under FaceDivision::quads the triangle holds 3 sub-faces.
    auto topology = std::make_shared<const Topology>(Topology::build(
        5, std::vector<uint32_t>{3, 4}, std::vector<uint32_t>{0, 1, 2, 1, 3, 4, 2}));
    for (FaceDivision d : {FaceDivision::natural, FaceDivision::quads}) {
        MeshColors mc(ColorLayout::uniform(topology, 4, Positioning::quad, d), 1, ColorType::f32);
        for (uint64_t i = 0; i < mc.num_colors(); ++i) mc.colors().set(i, 0, float(i));
        const auto bytes = encode_mesh_colors(mc);
        const MeshColors back = decode_mesh_colors(bytes.data(), bytes.size(), topology);
        EXPECT_EQ(back.layout().division(), d);
        EXPECT_EQ(back.num_colors(), mc.num_colors());
        EXPECT_TRUE(back.colors() == mc.colors());
        EXPECT_EQ(decode_mesh_colors_info(bytes.data(), bytes.size()).division, d);
    }
}

}  // namespace
}  // namespace meshcolors
