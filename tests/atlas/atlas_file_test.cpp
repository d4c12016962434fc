// The atlas on disk (atlas_file.hpp, docs/atlas.md "On disk"): pack -> write -> read gives
// the same structures on every bundled cage (every field of every block, level and
// statistic; the layout; the texels: exact for float levels, rounded to 8 bits for PNG
// ones), float atlases keep values outside [0, 1], hostile and truncated files are
// errors naming what is wrong, and levels are built bit-identically on 1 and 2 threads.

#include "meshcolors/atlas/atlas_file.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {
namespace {

namespace fs = std::filesystem;

/// A packed atlas of random colors with what it takes to write it.
struct Packed {
    Cage cage;
    MeshColors colors;
    atlas::AtlasOptions options;
    atlas::MeshColorAtlas atlas;
    atlas::AtlasDescription description;
};

Packed pack_random(const std::string& path, std::mt19937& rng, ColorType type, uint32_t channels,
                   Positioning positioning, FaceDivision division, float lo = 0.0f,
                   float hi = 1.0f) {
    Packed p;
    p.cage = io::read_cage(path);
    auto topology = std::make_shared<const Topology>(p.cage.topology());
    // Random power-of-two face and edge resolutions 1..4: non-uniform blocks everywhere.
    std::uniform_int_distribution<uint32_t> d(0, 2);
    std::vector<uint32_t> face(topology->num_faces()), edge(topology->num_edges());
    for (auto& r : face) r = 1u << d(rng);
    for (auto& r : edge) r = 1u << d(rng);
    p.colors = random_mesh_colors(ColorLayout::build(topology, face, edge, positioning, division),
                                  channels, type, rng, lo, hi);
    p.atlas = atlas::pack_atlas(p.colors, p.options);
    p.description = atlas::describe_atlas(
        p.atlas, p.colors, p.options,
        type == ColorType::u8 ? atlas::LevelFormat::u8 : atlas::LevelFormat::f32);
    p.description.scheme = division == FaceDivision::quads ? "catmark" : "loop";
    return p;
}

void write_dir(const std::string& dir, const Packed& p) {
    fs::create_directories(dir);
    AtomicFileSet files;
    atlas::write_atlas_directory(dir, p.cage, p.description, files);
    files.commit();
}

void expect_same_blocks(const atlas::MeshColorAtlas& a, const atlas::MeshColorAtlas& b) {
    ASSERT_EQ(a.blocks.size(), b.blocks.size());
    for (size_t j = 0; j < a.blocks.size(); ++j) {
        const atlas::AtlasBlock &x = a.blocks[j], &y = b.blocks[j];
        EXPECT_TRUE(x.face == y.face && x.sub == y.sub && x.shape == y.shape &&
                    x.resolution == y.resolution && x.origin_s == y.origin_s &&
                    x.origin_d == y.origin_d && x.transpose == y.transpose &&
                    x.mirror_x == y.mirror_x && x.mirror_y == y.mirror_y &&
                    x.partner == y.partner && x.twin == y.twin && x.half == y.half &&
                    x.corners == y.corners && x.page == y.page)
            << "block " << j;
    }
    EXPECT_EQ(a.pages, b.pages);
    EXPECT_EQ(a.face_block, b.face_block);
    EXPECT_EQ(a.channels, b.channels);
    EXPECT_EQ(a.strips, b.strips);
    ASSERT_EQ(a.stats.size(), b.stats.size());
    ASSERT_EQ(a.levels.size(), b.levels.size());
    for (size_t l = 0; l < a.stats.size(); ++l) {
        EXPECT_EQ(a.levels[l].width, b.levels[l].width);
        EXPECT_EQ(a.levels[l].height, b.levels[l].height);
        EXPECT_EQ(a.stats[l].width, b.stats[l].width);
        EXPECT_EQ(a.stats[l].height, b.stats[l].height);
        EXPECT_EQ(a.stats[l].texels, b.stats[l].texels);
        EXPECT_EQ(a.stats[l].unique_colors, b.stats[l].unique_colors);
        EXPECT_EQ(a.stats[l].waste, b.stats[l].waste);
    }
}

/// The 8-bit value a texel is stored as (io writes round-to-nearest, clamped; reading
/// gives k * (1/255), which may differ from the texel by an ulp, never by a step).
long eight_bit(float v) { return std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f); }

TEST(AtlasFile, RoundTripOnEveryCage) {
    std::mt19937 rng(12);
    const std::string root = scratch_dir("AtlasFile.RoundTripOnEveryCage");
    const ColorType types[3] = {ColorType::u8, ColorType::f16, ColorType::f32};
    const uint32_t channel_counts[3] = {3, 1, 4};
    int cages = 0, n = 0;
    for (const std::string& path : all_cages()) {
        try {
            (void)io::read_cage(path).topology();
        } catch (const Error&) {
            continue;  // non-manifold or inconsistent: the strict topology rejects it
        }
        const std::string name = shape_name(path);
        const ColorType type = types[n % 3];
        const Positioning positioning = n % 2 ? Positioning::triangle_pair : Positioning::quad;
        const FaceDivision division = n % 4 < 2 ? FaceDivision::natural : FaceDivision::quads;
        ++n;
        Packed p;
        try {
            p = pack_random(path, rng, type, channel_counts[n % 3], positioning, division);
        } catch (const Error& e) {
            ADD_FAILURE() << name << ": " << e.what();
            continue;
        }
        const std::string dir = root + "/" + name;
        write_dir(dir, p);
        const atlas::AtlasDirectory back = atlas::read_atlas_directory(dir);
        SCOPED_TRACE(name);
        // The description, byte for byte: every field survives (encode of the decoded).
        const std::vector<uint8_t> bytes = read_whole_file(dir + "/atlas.mca");
        EXPECT_EQ(atlas::encode_atlas_description(back.description), bytes);
        expect_same_blocks(p.atlas, back.description.atlas);
        EXPECT_EQ(back.description.scheme, p.description.scheme);
        EXPECT_EQ(back.description.type, type);
        EXPECT_EQ(back.layout.face_resolutions(), p.colors.layout().face_resolutions());
        EXPECT_EQ(back.layout.edge_resolutions(), p.colors.layout().edge_resolutions());
        EXPECT_EQ(back.layout.positioning(), positioning);
        EXPECT_EQ(back.layout.division(), division);
        EXPECT_EQ(back.topology->fingerprint(), p.colors.layout().topology().fingerprint());
        EXPECT_EQ(io::format_obj(back.cage), io::format_obj(p.cage));
        // The texels: float levels exactly, 8-bit ones as 8 bits hold them.
        for (size_t l = 0; l < p.atlas.levels.size(); ++l) {
            const std::vector<float>& want = p.atlas.levels[l].texels;
            const std::vector<float>& got = back.description.atlas.levels[l].texels;
            ASSERT_EQ(want.size(), got.size()) << "level " << l;
            size_t differ = 0;
            for (size_t i = 0; i < want.size(); ++i)
                differ += type == ColorType::u8 ? eight_bit(got[i]) != eight_bit(want[i])
                                                : got[i] != want[i];
            EXPECT_EQ(differ, 0u) << "level " << l;
        }
        ++cages;
    }
    EXPECT_GT(cages, 100);
}

TEST(AtlasFile, FloatAtlasesAreNotClipped) {
    std::mt19937 rng(3);
    Packed p = pack_random(spot_cow(), rng, ColorType::f32, 3, Positioning::quad,
                           FaceDivision::natural, -2.0f, 3.0f);
    EXPECT_EQ(p.description.format, atlas::LevelFormat::f32);
    EXPECT_EQ(p.description.range, atlas::TexelRange::unbounded);
    const std::string dir = scratch_dir("AtlasFile.FloatAtlasesAreNotClipped");
    write_dir(dir, p);
    EXPECT_TRUE(fs::exists(dir + "/level0.exr"));
    const atlas::AtlasDirectory back = atlas::read_atlas_directory(dir);
    size_t below = 0, above = 0;
    for (size_t l = 0; l < p.atlas.levels.size(); ++l) {
        const std::vector<float>& got = back.description.atlas.levels[l].texels;
        EXPECT_EQ(got, p.atlas.levels[l].texels) << "level " << l;
        for (float v : got) {
            below += v < 0.0f;
            above += v > 1.0f;
        }
    }
    EXPECT_GT(below, 1000u);
    EXPECT_GT(above, 1000u);
    // An 8-bit level format cannot describe float colors: the description refuses it.
    p.description.format = atlas::LevelFormat::u8;
    const std::vector<uint8_t> bytes = atlas::encode_atlas_description(p.description);
    EXPECT_THROW(atlas::decode_atlas_description(bytes.data(), bytes.size()), Error);
}

TEST(AtlasFile, LevelsAreBitIdenticalOnOneAndTwoThreads) {
    for (const char* name : {"cow", "catmark_car", "loop_triangle_edgeonly", "catmark_pole8"}) {
        const AtlasCage& c = atlas_cage(name);
        if (!c.topology) continue;
        std::mt19937 rng(5);
        const FaceDivision division = std::string(name).rfind("catmark", 0) == 0
                                          ? FaceDivision::quads
                                          : FaceDivision::natural;
        const MeshColors colors =
            random_mesh_colors(ColorLayout::uniform(c.topology, 8, Positioning::quad, division), 3,
                               ColorType::u8, rng);
        atlas::MeshColorAtlas one, two;
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            one = atlas::pack_atlas(colors);
        }
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
            two = atlas::pack_atlas(colors);
        }
        ASSERT_EQ(one.levels.size(), two.levels.size()) << name;
        for (size_t l = 0; l < one.levels.size(); ++l) {
            ASSERT_EQ(one.levels[l].texels.size(), two.levels[l].texels.size());
            EXPECT_EQ(std::memcmp(one.levels[l].texels.data(), two.levels[l].texels.data(),
                                  one.levels[l].texels.size() * sizeof(float)),
                      0)
                << name << " level " << l;
        }
    }
}

// ---- hostile files ----------------------------------------------------------------------

/// The bytes with their trailing CRC-32 recomputed (so that checks behind it are reached).
std::vector<uint8_t> with_crc(std::vector<uint8_t> bytes) {
    const uint32_t crc = crc32(bytes.data(), bytes.size() - 4);
    for (int k = 0; k < 4; ++k) bytes[bytes.size() - 4 + k] = uint8_t(crc >> (8 * k));
    return bytes;
}

std::string decode_error(const std::vector<uint8_t>& bytes) {
    try {
        atlas::decode_atlas_description(bytes.data(), bytes.size(), "x.mca");
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::corrupt_file) << e.what();
        return e.what();
    }
    return "";
}

Packed small_packed() {
    std::mt19937 rng(9);
    return pack_random(data_path("opensubdiv-shapes/catmark_car.obj"), rng, ColorType::u8, 3,
                       Positioning::quad, FaceDivision::quads);
}

TEST(AtlasFile, TruncatedAndCorruptedDescriptionsAreErrors) {
    const Packed p = small_packed();
    const std::vector<uint8_t> bytes = atlas::encode_atlas_description(p.description);
    // Every prefix: an error, never a crash or a read past the end.
    for (size_t n = 0; n < bytes.size(); n += std::max<size_t>(1, bytes.size() / 997)) {
        const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + n);
        EXPECT_NE(decode_error(cut), "") << n << " bytes";
    }
    // A flipped byte: the checksum catches it...
    std::vector<uint8_t> flipped = bytes;
    flipped[200] ^= 0x10;
    EXPECT_NE(decode_error(flipped).find("checksum"), std::string::npos);
    // ...and behind a corrected checksum every byte is either caught or harmless (then the
    // description re-encodes to the same bytes).
    std::mt19937 rng(1);
    for (int trial = 0; trial < 3000; ++trial) {
        std::vector<uint8_t> b = bytes;
        b[rng() % (b.size() - 4)] ^= uint8_t(1u << (rng() % 8));
        b = with_crc(b);
        try {
            const atlas::AtlasDescription d =
                atlas::decode_atlas_description(b.data(), b.size(), "x.mca");
            EXPECT_EQ(atlas::encode_atlas_description(d), b);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::corrupt_file);
        }
    }
}

TEST(AtlasFile, ForgedFieldsAreNamed) {
    const Packed p = small_packed();
    auto forged = [&](auto change) {
        atlas::AtlasDescription d = p.description;
        change(d);
        return decode_error(atlas::encode_atlas_description(d));
    };
    // Fields the encoder refuses (a block its face cannot look up) are forged in the bytes.
    const atlas::AtlasDescription& d0 = p.description;
    const size_t blocks_at = 104 + 4 * (d0.face_resolutions.size() + d0.edge_resolutions.size()) +
                             40 * d0.atlas.levels.size();
    auto patched = [&](size_t at, uint32_t value) {
        std::vector<uint8_t> b = atlas::encode_atlas_description(d0);
        for (int k = 0; k < 4; ++k) b[at + k] = uint8_t(value >> (8 * k));
        return decode_error(with_crc(b));
    };
    EXPECT_NE(patched(blocks_at + 3 * 44, 1000000).find("block 3: face 1000000"),
              std::string::npos);
    const size_t face_block_at = blocks_at + 44 * d0.atlas.blocks.size();
    EXPECT_NE(patched(face_block_at + 4 * 4, 0).find("face 4"), std::string::npos);
    EXPECT_THROW(forged([](auto& d) { d.atlas.face_block[4] = 0; }), Error);
    EXPECT_NE(
        forged([](auto& d) { d.atlas.blocks[2].resolution = 3; }).find("block 2: resolution 3"),
        std::string::npos);
    EXPECT_NE(
        forged([](auto& d) { d.atlas.blocks[1].origin_d.x = 1u << 30; }).find("block 1: reaches"),
        std::string::npos);
    EXPECT_NE(forged([](auto& d) { d.atlas.levels[0].width = 0; }).find("level 0"),
              std::string::npos);
    EXPECT_NE(forged([](auto& d) { d.atlas.channels = 0; }).find("channels 0"), std::string::npos);
    EXPECT_NE(forged([](auto& d) { d.scheme = "Loop!"; }).find("scheme name"), std::string::npos);
    // A corner coordinate that is not the block's.
    std::vector<uint8_t> bytes = atlas::encode_atlas_description(p.description);
    bytes[bytes.size() - 8] ^= 1;
    EXPECT_NE(decode_error(with_crc(bytes)).find("corner"), std::string::npos);
    // A count larger than the file: no allocation of it, an error.
    bytes = atlas::encode_atlas_description(p.description);
    for (int k = 0; k < 4; ++k) bytes[48 + k] = 0xff;  // number of blocks
    EXPECT_NE(decode_error(with_crc(bytes)).find("truncated"), std::string::npos);
}

TEST(AtlasFile, DirectoriesThatDoNotFitAreErrors) {
    const Packed p = small_packed();
    const std::string root = scratch_dir("AtlasFile.DirectoriesThatDoNotFitAreErrors");
    auto error_of = [](const std::string& dir) -> std::string {
        try {
            atlas::read_atlas_directory(dir);
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(error_of(root + "/none").find("no such atlas directory"), std::string::npos);
    // Another cage under the same description.
    write_dir(root + "/cage", p);
    io::write_obj(root + "/cage/cage.obj",
                  io::read_cage(data_path("opensubdiv-shapes/catmark_cube.obj")));
    EXPECT_NE(error_of(root + "/cage").find("another cage"), std::string::npos);
    // A level image of another size.
    write_dir(root + "/level", p);
    io::Image small;
    small.width = small.height = 2;
    small.channels = 3;
    small.pixels.assign(12, 0.5f);
    io::write_image(root + "/level/level0.png", small);
    EXPECT_NE(error_of(root + "/level").find("level0.png: 2x2"), std::string::npos);
    // A missing level.
    write_dir(root + "/missing", p);
    fs::remove(root + "/missing/level0.png");
    EXPECT_NE(error_of(root + "/missing").find("level0.png"), std::string::npos);
}

}  // namespace
}  // namespace meshcolors::testing
