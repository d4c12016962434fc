// The atlas directory (atlas_file.hpp): DIR/atlas.mca, byte by byte as docs/atlas.md
// ("atlas.mca") specifies it (keep the two in step), the cage as OBJ and one image per level.

#include "meshcolors/atlas/atlas_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "block_geometry.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::atlas {

// Every field of these structs is written below. A field added to one of them changes its
// size and stops the build here until encode, decode, docs/atlas.md and the round trip
// test (tests/atlas/atlas_file_test.cpp) carry it too.
static_assert(sizeof(AtlasBlock) == 52, "AtlasBlock changed: serialise the new field");
static_assert(sizeof(AtlasLevel) == 32, "AtlasLevel changed: serialise the new field");
static_assert(sizeof(AtlasLevelStats) == 32, "AtlasLevelStats changed: serialise the new field");
static_assert(sizeof(MeshColorAtlas) == 112, "MeshColorAtlas changed: serialise the new field");
static_assert(sizeof(TexCoord4) == 20,
              "TexCoord4 changed: the corner table holds 4 floats (the page is the block's)");

namespace {

constexpr char kMagic[8] = {'M', 'C', 'A', 'T', 'L', 'A', 'S', '\0'};
// Version 1: one page. Version 2 (written only for several pages, so that a one-page atlas
// stays byte for byte what version 1 readers read): the header ends with the number of
// pages and every block record with its page.
constexpr uint32_t kVersionOnePage = 1, kVersionPages = 2;
constexpr uint32_t kHeaderSize = 104;  // fixed fields, parameters and the scheme name
constexpr uint32_t kHeaderSizePages = 108;  // ... and the number of pages
constexpr uint32_t kLevelRecord = 40;
constexpr uint32_t kBlockRecord = 44;
constexpr uint32_t kBlockRecordPages = 48;  // ... and the page
constexpr uint32_t kCornerRecord = 16;
constexpr uint32_t kMaxLevels = 14;           // log2(kMaxResolution) + 1
constexpr uint32_t kMaxLevelSide = 1u << 24;  // texels along either side of a level

constexpr uint8_t kFlagShareEdges = 1, kFlagNonManifold = 2, kFlagInconsistent = 4;
constexpr uint8_t kKnownFlags = kFlagShareEdges | kFlagNonManifold | kFlagInconsistent;
constexpr uint8_t kBlockTranspose = 1, kBlockMirrorX = 2, kBlockMirrorY = 4;

bool is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

/// Little-endian bytes, independent of the host's byte order.
class ByteWriter {
  public:
    void u8(uint8_t v) { bytes_.push_back(v); }
    void u32(uint32_t v) {
        for (int k = 0; k < 4; ++k) bytes_.push_back(uint8_t(v >> (8 * k)));
    }
    void u64(uint64_t v) {
        for (int k = 0; k < 8; ++k) bytes_.push_back(uint8_t(v >> (8 * k)));
    }
    void f32(float v) {
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        u32(bits);
    }
    void f64(double v) {
        uint64_t bits;
        std::memcpy(&bits, &v, 8);
        u64(bits);
    }
    void raw(const void* data, size_t size) {
        const uint8_t* p = static_cast<const uint8_t*>(data);
        bytes_.insert(bytes_.end(), p, p + size);
    }
    std::vector<uint8_t>& bytes() { return bytes_; }

  private:
    std::vector<uint8_t> bytes_;
};

/// Reads little-endian fields; running past the end is Error(corrupt_file) naming the
/// section being read.
class ByteReader {
  public:
    ByteReader(const uint8_t* data, size_t size, const std::string& name)
        : data_(data), size_(size), name_(name) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(ErrorCode::corrupt_file, "file " + name_ + ": " + what);
    }
    /// Makes sure `count` records of `record` bytes (the section `what`) follow.
    void need(uint64_t count, uint64_t record, const char* what) const {
        const uint64_t left = size_ - at_;
        if (record != 0 && count > left / record)
            fail(std::string("truncated: ") + what + " needs " + std::to_string(count) + " x " +
                 std::to_string(record) + " bytes at offset " + std::to_string(at_) + ", " +
                 std::to_string(left) + " left");
    }
    uint8_t u8() {
        need(1, 1, "a field");
        return data_[at_++];
    }
    uint32_t u32() {
        need(1, 4, "a field");
        uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= uint32_t(data_[at_ + k]) << (8 * k);
        at_ += 4;
        return v;
    }
    uint64_t u64() {
        const uint64_t lo = u32();
        return lo | (uint64_t(u32()) << 32);
    }
    float f32() {
        const uint32_t bits = u32();
        float v;
        std::memcpy(&v, &bits, 4);
        return v;
    }
    double f64() {
        const uint64_t bits = u64();
        double v;
        std::memcpy(&v, &bits, 8);
        return v;
    }
    void skip(size_t n) {
        need(n, 1, "a field");
        at_ += n;
    }
    const uint8_t* here() const { return data_ + at_; }
    size_t offset() const { return at_; }

  private:
    const uint8_t* data_;
    size_t size_;
    std::string name_;
    size_t at_ = 0;
};

std::string str(uint64_t v) { return std::to_string(v); }

uint32_t block_corners(const AtlasBlock& b) { return b.shape == FaceShape::triangle ? 3 : 4; }

/// Face point of corner k of block b in its face's (sub-face's) corner order: quads and
/// sub-faces (0,0), (1,0), (1,1), (0,1); triangles barycentric (1 - u - v, u, v) = corner.
FacePoint corner_point(const AtlasBlock& b, uint32_t k) {
    static constexpr float kQuad[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    static constexpr float kTriangle[3][2] = {{0, 0}, {1, 0}, {0, 1}};
    const float* uv = b.shape == FaceShape::triangle ? kTriangle[k] : kQuad[k];
    FacePoint p;
    p.face = b.face;
    p.sub = b.sub;
    p.u = uv[0];
    p.v = uv[1];
    return p;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_enum(const ByteReader& in, const char* what, uint8_t value, uint8_t last) {
    if (value > last) in.fail(std::string(what) + " " + str(value) + " is unknown");
}

/// Level-independent checks of the decoded atlas (no cage needed): indices, resolutions,
/// every block inside every level.
void check_atlas(const ByteReader& in, const AtlasDescription& d) {
    const MeshColorAtlas& a = d.atlas;
    const uint32_t L = uint32_t(a.levels.size());
    for (uint32_t l = 0; l < L; ++l) {
        const AtlasLevel& level = a.levels[l];
        const AtlasLevelStats& s = a.stats[l];
        const std::string at = "level " + str(l) + ": ";
        if (level.width == 0 || level.height == 0 || level.width > kMaxLevelSide ||
            level.height > kMaxLevelSide)
            in.fail(at + "size " + str(level.width) + "x" + str(level.height) + " is outside [1, " +
                    str(kMaxLevelSide) + "]");
        if (l > 0 && (level.width > a.levels[l - 1].width || level.height > a.levels[l - 1].height))
            in.fail(at + "size " + str(level.width) + "x" + str(level.height) +
                    " is larger than level " + str(l - 1) + "'s");
        if (s.width != level.width || s.height != level.height ||
            s.texels != uint64_t(level.width) * level.height * a.pages)
            in.fail(at + "statistics of " + str(s.width) + "x" + str(s.height) + " (" +
                    str(s.texels) + " texels) for a level of " + str(level.width) + "x" +
                    str(level.height) + " on " + str(a.pages) + " pages");
        if (!std::isfinite(s.waste)) in.fail(at + "waste is not finite");
    }
    const uint32_t F = d.num_faces;
    const uint32_t step = 1u << (L - 1);  // origin_s must halve exactly down to the last level
    for (uint32_t j = 0; j < a.blocks.size(); ++j) {
        const AtlasBlock& b = a.blocks[j];
        const std::string at = "block " + str(j) + ": ";
        if (b.face >= F) in.fail(at + "face " + str(b.face) + " of " + str(F));
        if (!is_pow2(b.resolution) || b.resolution > kMaxResolution)
            in.fail(at + "resolution " + str(b.resolution) + " is no power of two in [1, " +
                    str(kMaxResolution) + "]");
        if ((b.resolution >> (L - 1)) == 0)
            in.fail(at + "resolution " + str(b.resolution) + " has no level " + str(L - 1));
        if (b.partner != kInvalidIndex && b.partner >= F)
            in.fail(at + "partner face " + str(b.partner) + " of " + str(F));
        if (b.twin != kInvalidIndex && b.twin >= F)
            in.fail(at + "twin face " + str(b.twin) + " of " + str(F));
        if (b.half > 1) in.fail(at + "half " + str(b.half) + " is neither 0 nor 1");
        if (b.page >= a.pages) in.fail(at + "page " + str(b.page) + " of " + str(a.pages));
        const auto& c = b.corners;
        if (c[0] > 2 || c[1] > 2 || c[2] > 2 || c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
            in.fail(at + "corners " + str(c[0]) + " " + str(c[1]) + " " + str(c[2]) +
                    " are no order of 0, 1, 2");
        if (b.origin_s.x % step != 0 || b.origin_s.y % step != 0)
            in.fail(at + "origin_s (" + str(b.origin_s.x) + ", " + str(b.origin_s.y) +
                    ") does not halve down to level " + str(L - 1));
        for (uint32_t l = 0; l < L; ++l) {
            const uint64_t x1 = uint64_t(b.origin_s.x >> l) + b.origin_d.x + (b.resolution >> l);
            const uint64_t y1 = uint64_t(b.origin_s.y >> l) + b.origin_d.y + (b.resolution >> l);
            if (x1 >= a.levels[l].width || y1 >= a.levels[l].height)
                in.fail(at + "reaches texel (" + str(x1) + ", " + str(y1) + ") of level " + str(l) +
                        " (" + str(a.levels[l].width) + "x" + str(a.levels[l].height) + ")");
        }
    }
    // Looking a face point up (face_block[face] + sub) must find its own block.
    for (uint32_t f = 0; f < F; ++f)
        if (a.face_block[f] >= a.blocks.size() || a.blocks[a.face_block[f]].face != f ||
            a.blocks[a.face_block[f]].sub != 0)
            in.fail("face " + str(f) + ": first block " + str(a.face_block[f]) +
                    " is not its sub-face 0");
    for (uint32_t j = 0; j < a.blocks.size(); ++j) {
        const AtlasBlock& b = a.blocks[j];
        const uint64_t k = uint64_t(a.face_block[b.face]) + b.sub;
        if (k != j)
            in.fail("block " + str(j) + ": face " + str(b.face) + " sub-face " + str(b.sub) +
                    " looks up block " + str(k));
    }
}

}  // namespace

const char* level_extension(LevelFormat format) noexcept {
    return format == LevelFormat::u8 ? ".png" : ".exr";
}

std::string level_file_name(uint32_t level, LevelFormat format, uint32_t page, uint32_t pages) {
    const std::string tile = pages > 1 ? "." + std::to_string(udim_tile(page)) : std::string();
    return "level" + std::to_string(level) + tile + level_extension(format);
}

std::vector<uint8_t> encode_atlas_description(const AtlasDescription& d) {
    const MeshColorAtlas& a = d.atlas;
    auto fail = [](const std::string& what) {
        throw Error(ErrorCode::invalid_argument, "encode_atlas_description: " + what);
    };
    if (d.scheme.size() > kMaxSchemeName)
        fail("scheme name '" + d.scheme + "' is longer than " + str(kMaxSchemeName));
    if (a.blocks.size() > std::numeric_limits<uint32_t>::max() || a.levels.size() > kMaxLevels ||
        a.stats.size() != a.levels.size())
        fail(str(a.blocks.size()) + " blocks and " + str(a.levels.size()) + " levels with " +
             str(a.stats.size()) + " statistics");
    if (a.pages == 0 || a.pages > kMaxPages)
        fail(str(a.pages) + " pages (1 to " + str(kMaxPages) + ")");
    const bool paged = a.pages > 1;
    if (d.face_resolutions.size() != d.num_faces || d.edge_resolutions.size() != d.num_edges ||
        a.face_block.size() != d.num_faces)
        fail("resolutions or face blocks do not match " + str(d.num_faces) + " faces and " +
             str(d.num_edges) + " edges");
    // The corner table looks every block up through face_block: it must find itself.
    for (size_t j = 0; j < a.blocks.size(); ++j) {
        const AtlasBlock& b = a.blocks[j];
        if (b.face >= a.face_block.size() || uint64_t(a.face_block[b.face]) + b.sub != j)
            fail("block " + str(j) + " (face " + str(b.face) + ", sub-face " + str(b.sub) +
                 ") is not where face_block finds it");
    }
    ByteWriter out;
    out.raw(kMagic, sizeof kMagic);
    out.u32(paged ? kVersionPages : kVersionOnePage);
    out.u32(paged ? kHeaderSizePages : kHeaderSize);
    out.u64(0);  // total size, patched below
    out.u64(d.topology_fingerprint);
    out.u32(d.num_vertices);
    out.u32(d.num_edges);
    out.u32(d.num_faces);
    out.u32(a.channels);
    out.u32(uint32_t(a.blocks.size()));
    out.u32(uint32_t(a.levels.size()));
    out.u32(a.strips);
    out.u32(d.max_width);
    out.u8(uint8_t(d.type));
    out.u8(uint8_t(d.range));
    out.u8(uint8_t(d.format));
    out.u8(uint8_t(d.positioning));
    out.u8(uint8_t(d.division));
    out.u8(uint8_t((d.share_edges ? kFlagShareEdges : 0) |
                   (d.allow_non_manifold_edges ? kFlagNonManifold : 0) |
                   (d.allow_inconsistent_orientation ? kFlagInconsistent : 0)));
    out.u8(uint8_t(d.scheme.size()));
    out.u8(0);
    char scheme[kMaxSchemeName] = {};
    std::memcpy(scheme, d.scheme.data(), d.scheme.size());
    out.raw(scheme, sizeof scheme);
    if (paged) out.u32(a.pages);
    for (uint32_t r : d.face_resolutions) out.u32(r);
    for (uint32_t r : d.edge_resolutions) out.u32(r);
    for (size_t l = 0; l < a.levels.size(); ++l) {
        const AtlasLevelStats& s = a.stats[l];
        out.u32(a.levels[l].width);
        out.u32(a.levels[l].height);
        out.u32(s.width);
        out.u32(s.height);
        out.u64(s.texels);
        out.u64(s.unique_colors);
        out.f64(s.waste);
    }
    for (const AtlasBlock& b : a.blocks) {
        out.u32(b.face);
        out.u32(b.sub);
        out.u32(b.resolution);
        out.u32(b.origin_s.x);
        out.u32(b.origin_s.y);
        out.u32(b.origin_d.x);
        out.u32(b.origin_d.y);
        out.u32(b.partner);
        out.u32(b.twin);
        out.u8(uint8_t(b.shape));
        out.u8(uint8_t((b.transpose ? kBlockTranspose : 0) | (b.mirror_x ? kBlockMirrorX : 0) |
                       (b.mirror_y ? kBlockMirrorY : 0)));
        out.u8(b.half);
        out.u8(0);
        for (uint8_t c : b.corners) out.u8(c);
        out.u8(0);
        if (paged) out.u32(b.page);
    }
    for (uint32_t first : a.face_block) out.u32(first);
    // The corner table: what a tool needs to map each face onto the atlas (derived data:
    // the reader checks it against the blocks).
    for (const AtlasBlock& b : a.blocks) {
        for (uint32_t k = 0; k < block_corners(b); ++k) {
            const TexCoord4 t = a.coordinate(corner_point(b, k));
            out.f32(t.ts.x);
            out.f32(t.ts.y);
            out.f32(t.td.x);
            out.f32(t.td.y);
        }
    }
    std::vector<uint8_t>& bytes = out.bytes();
    const uint64_t total = bytes.size() + 4;
    for (int k = 0; k < 8; ++k) bytes[16 + k] = uint8_t(total >> (8 * k));
    out.u32(crc32(bytes.data(), bytes.size()));
    return std::move(bytes);
}

AtlasDescription decode_atlas_description(const uint8_t* data, size_t size,
                                          const std::string& name) {
    ByteReader in(data, size, name);
    in.need(1, kHeaderSize + 4, "the header");
    if (std::memcmp(data, kMagic, sizeof kMagic) != 0)
        in.fail("is no atlas description (magic is not MCATLAS)");
    in.skip(sizeof kMagic);
    const uint32_t version = in.u32();
    if (version != kVersionOnePage && version != kVersionPages)
        in.fail("version " + str(version) + " (this build reads 1 and 2)");
    const bool paged = version == kVersionPages;
    const uint32_t header_size = in.u32();
    const uint32_t expected_header = paged ? kHeaderSizePages : kHeaderSize;
    if (header_size != expected_header)
        in.fail("header size " + str(header_size) + ", expected " + str(expected_header));
    in.need(1, uint64_t(expected_header) + 4, "the header");
    const uint64_t total = in.u64();
    if (total != size) in.fail("says it has " + str(total) + " bytes, has " + str(size));
    uint32_t stored_crc = 0;
    for (int k = 0; k < 4; ++k) stored_crc |= uint32_t(data[size - 4 + k]) << (8 * k);
    if (crc32(data, size - 4) != stored_crc) in.fail("checksum mismatch (corrupted)");
    // The checksum is not part of the sections: read them from the bytes before it.
    ByteReader body(data, size - 4, name);
    body.skip(24);

    AtlasDescription d;
    MeshColorAtlas& a = d.atlas;
    d.topology_fingerprint = body.u64();
    d.num_vertices = body.u32();
    d.num_edges = body.u32();
    d.num_faces = body.u32();
    a.channels = body.u32();
    const uint32_t num_blocks = body.u32();
    const uint32_t num_levels = body.u32();
    a.strips = body.u32();
    d.max_width = body.u32();
    const uint8_t type = body.u8(), range = body.u8(), format = body.u8();
    const uint8_t positioning = body.u8(), division = body.u8(), flags = body.u8();
    const uint8_t scheme_size = body.u8();
    if (body.u8() != 0) body.fail("reserved byte at offset 71 is not zero");
    check_enum(body, "color type", type, uint8_t(ColorType::f32));
    check_enum(body, "texel range", range, uint8_t(TexelRange::unit));
    check_enum(body, "level format", format, uint8_t(LevelFormat::f32));
    check_enum(body, "positioning", positioning, uint8_t(Positioning::triangle_pair));
    check_enum(body, "face division", division, uint8_t(FaceDivision::quads));
    d.type = ColorType(type);
    d.range = TexelRange(range);
    d.format = LevelFormat(format);
    d.positioning = Positioning(positioning);
    d.division = FaceDivision(division);
    if (d.range == TexelRange::automatic) body.fail("texel range is 'automatic', not resolved");
    if (d.format == LevelFormat::u8 && (d.type != ColorType::u8 || d.range != TexelRange::unit))
        body.fail("8-bit levels for " + std::string(to_string(d.type)) + " colors would clip them");
    if (flags & ~kKnownFlags) body.fail("unknown flags " + str(flags));
    d.share_edges = flags & kFlagShareEdges;
    d.allow_non_manifold_edges = flags & kFlagNonManifold;
    d.allow_inconsistent_orientation = flags & kFlagInconsistent;
    if (scheme_size > kMaxSchemeName)
        body.fail("scheme name of " + str(scheme_size) + " bytes (at most " + str(kMaxSchemeName) +
                  ")");
    d.scheme.assign(reinterpret_cast<const char*>(body.here()), scheme_size);
    for (char c : d.scheme)
        if (c < 'a' || c > 'z') body.fail("scheme name '" + d.scheme + "' is not lower-case a-z");
    for (uint32_t k = scheme_size; k < kMaxSchemeName; ++k)
        if (body.here()[k] != 0) body.fail("scheme name padding is not zero");
    body.skip(kMaxSchemeName);
    if (paged) {
        a.pages = body.u32();
        if (a.pages < 2 || a.pages > kMaxPages)
            body.fail("pages " + str(a.pages) + " outside [2, " + str(kMaxPages) +
                      "] (one page is version 1)");
    }
    if (a.channels == 0 || a.channels > kMaxChannels)
        body.fail("channels " + str(a.channels) + " outside [1, " + str(kMaxChannels) + "]");
    if (num_levels == 0 || num_levels > kMaxLevels)
        body.fail("levels " + str(num_levels) + " outside [1, " + str(kMaxLevels) + "]");

    body.need(d.num_faces, 4, "face resolutions");
    d.face_resolutions.resize(d.num_faces);
    for (uint32_t& r : d.face_resolutions) r = body.u32();
    body.need(d.num_edges, 4, "edge resolutions");
    d.edge_resolutions.resize(d.num_edges);
    for (uint32_t& r : d.edge_resolutions) r = body.u32();

    body.need(num_levels, kLevelRecord, "levels");
    a.levels.resize(num_levels);
    a.stats.resize(num_levels);
    for (uint32_t l = 0; l < num_levels; ++l) {
        a.levels[l].width = body.u32();
        a.levels[l].height = body.u32();
        AtlasLevelStats& s = a.stats[l];
        s.width = body.u32();
        s.height = body.u32();
        s.texels = body.u64();
        s.unique_colors = body.u64();
        s.waste = body.f64();
    }

    body.need(num_blocks, paged ? kBlockRecordPages : kBlockRecord, "blocks");
    a.blocks.resize(num_blocks);
    uint64_t corners = 0;
    for (uint32_t j = 0; j < num_blocks; ++j) {
        AtlasBlock& b = a.blocks[j];
        b.face = body.u32();
        b.sub = body.u32();
        b.resolution = body.u32();
        b.origin_s.x = body.u32();
        b.origin_s.y = body.u32();
        b.origin_d.x = body.u32();
        b.origin_d.y = body.u32();
        b.partner = body.u32();
        b.twin = body.u32();
        const uint8_t shape = body.u8(), transform = body.u8();
        b.half = body.u8();
        const uint8_t reserved = body.u8();
        for (uint8_t& c : b.corners) c = body.u8();
        const uint8_t reserved2 = body.u8();
        if (paged) b.page = body.u32();
        const std::string at = "block " + str(j) + ": ";
        check_enum(body, (at + "shape").c_str(), shape, uint8_t(FaceShape::divided));
        if (transform & ~(kBlockTranspose | kBlockMirrorX | kBlockMirrorY))
            body.fail(at + "unknown transform bits " + str(transform));
        if (reserved != 0 || reserved2 != 0) body.fail(at + "reserved bytes are not zero");
        b.shape = FaceShape(shape);
        b.transpose = transform & kBlockTranspose;
        b.mirror_x = transform & kBlockMirrorX;
        b.mirror_y = transform & kBlockMirrorY;
        corners += block_corners(b);
    }
    body.need(d.num_faces, 4, "face blocks");
    a.face_block.resize(d.num_faces);
    for (uint32_t& first : a.face_block) first = body.u32();
    check_atlas(body, d);

    body.need(corners, kCornerRecord, "corner coordinates");
    for (uint32_t j = 0; j < num_blocks; ++j) {
        const AtlasBlock& b = a.blocks[j];
        for (uint32_t k = 0; k < block_corners(b); ++k) {
            const TexCoord4 want = a.coordinate(corner_point(b, k));
            const float got[4] = {body.f32(), body.f32(), body.f32(), body.f32()};
            if (!same_bits(got[0], want.ts.x) || !same_bits(got[1], want.ts.y) ||
                !same_bits(got[2], want.td.x) || !same_bits(got[3], want.td.y))
                body.fail("block " + str(j) + " corner " + str(k) + ": coordinate (" +
                          std::to_string(got[0]) + ", " + std::to_string(got[1]) + ", " +
                          std::to_string(got[2]) + ", " + std::to_string(got[3]) +
                          ") is not the block's (" + std::to_string(want.ts.x) + ", " +
                          std::to_string(want.ts.y) + ", " + std::to_string(want.td.x) + ", " +
                          std::to_string(want.td.y) + ")");
        }
    }
    if (body.offset() != size - 4)
        body.fail(str(size - 4 - body.offset()) + " bytes after the last section");
    return d;
}

ColorLayout atlas_layout(const AtlasDescription& d, std::shared_ptr<const Topology> topology,
                         const std::string& name) {
    auto fail = [&name](const std::string& what) {
        throw Error(ErrorCode::corrupt_file, "file " + name + ": " + what);
    };
    const Topology& t = *topology;
    if (t.fingerprint() != d.topology_fingerprint || t.num_vertices() != d.num_vertices ||
        t.num_edges() != d.num_edges || t.num_faces() != d.num_faces)
        fail("was packed on another cage (" + str(d.num_vertices) + " vertices, " +
             str(d.num_edges) + " edges, " + str(d.num_faces) + " faces; the cage has " +
             str(t.num_vertices()) + ", " + str(t.num_edges()) + ", " + str(t.num_faces()) + ")");
    ColorLayout layout;
    try {
        layout = ColorLayout::build(std::move(topology), d.face_resolutions, d.edge_resolutions,
                                    d.positioning, d.division);
    } catch (const Error& e) {
        fail(std::string("layout: ") + e.what());
    }
    const MeshColorAtlas& a = d.atlas;
    uint64_t expected = 0;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const uint32_t subs = layout.num_subfaces(f);
        expected += subs;
        for (uint32_t s = 0; s < subs; ++s) {
            const uint64_t j = uint64_t(a.face_block[f]) + s;
            const std::string at = "face " + str(f) + " sub-face " + str(s) + ": ";
            if (j >= a.blocks.size() || a.blocks[j].face != f || a.blocks[j].sub != s)
                fail(at + "has no block");
            const AtlasBlock& b = a.blocks[j];
            if (b.shape != layout.face_shape(f))
                fail(at + "block shape " + str(uint32_t(b.shape)) + ", the layout's is " +
                     str(uint32_t(layout.face_shape(f))));
            const uint32_t B = detail::block_resolution(layout, f, s);
            if (b.resolution != B)
                fail(at + "block resolution " + str(b.resolution) + ", the layout gives " + str(B));
        }
    }
    if (expected != a.blocks.size())
        fail(str(a.blocks.size()) + " blocks for " + str(expected) + " faces and sub-faces");
    return layout;
}

AtlasDescription describe_atlas(const MeshColorAtlas& atlas, const MeshColors& colors,
                                const AtlasOptions& options, LevelFormat format,
                                const TopologyOptions& topology_options) {
    const ColorLayout& layout = colors.layout();
    const Topology& t = layout.topology();
    AtlasDescription d;
    d.topology_fingerprint = t.fingerprint();
    d.num_vertices = t.num_vertices();
    d.num_edges = t.num_edges();
    d.num_faces = t.num_faces();
    d.allow_non_manifold_edges = topology_options.allow_non_manifold_edges;
    d.allow_inconsistent_orientation = topology_options.allow_inconsistent_orientation;
    d.face_resolutions = layout.face_resolutions();
    d.edge_resolutions = layout.edge_resolutions();
    d.positioning = layout.positioning();
    d.division = layout.division();
    d.type = colors.type();
    const bool unit = options.range == TexelRange::unit ||
                      (options.range == TexelRange::automatic && colors.type() == ColorType::u8);
    d.range = unit ? TexelRange::unit : TexelRange::unbounded;
    d.format = format;
    d.max_width = options.max_width;
    d.max_height = options.max_height;
    d.share_edges = options.share_edges;
    d.atlas = atlas;
    return d;
}

void write_atlas_page(const std::string& dir, const AtlasDescription& description, uint32_t level,
                      uint32_t page, const float* texels, AtomicFileSet& files) {
    const MeshColorAtlas& a = description.atlas;
    const size_t values = level < a.levels.size() ? size_t(a.page_values(level)) : 0;
    write_atlas_page(dir, description, level, page, std::vector<float>(texels, texels + values),
                     files);
}

void write_atlas_page(const std::string& dir, const AtlasDescription& description, uint32_t level,
                      uint32_t page, std::vector<float>&& texels, AtomicFileSet& files) {
    const MeshColorAtlas& a = description.atlas;
    if (level >= a.levels.size() || page >= a.pages)
        throw Error(ErrorCode::invalid_argument,
                    "write_atlas_page: level " + str(level) + " page " + str(page) + " of " +
                        str(a.levels.size()) + " levels and " + str(a.pages) + " pages");
    io::Image image;
    image.width = a.levels[level].width;
    image.height = a.levels[level].height;
    image.channels = a.channels;
    image.pixels = std::move(texels);
    if (image.pixels.size() != a.page_values(level))
        throw Error(ErrorCode::invalid_argument, "write_atlas_page: " + str(image.pixels.size()) +
                                                     " texel values for level " + str(level) +
                                                     ", not " + str(a.page_values(level)));
    // Rows bottom-up (OpenGL's order) to top-down (the image files'), in place.
    const size_t row = size_t(image.width) * image.channels;
    for (uint32_t y = 0; y < image.height / 2; ++y)
        std::swap_ranges(image.pixels.begin() + std::ptrdiff_t(size_t(y) * row),
                         image.pixels.begin() + std::ptrdiff_t(size_t(y + 1) * row),
                         image.pixels.begin() + std::ptrdiff_t(size_t(image.height - 1 - y) * row));
    io::write_image(
        (std::filesystem::path(dir) / level_file_name(level, description.format, page, a.pages))
            .string(),
        image, description.format == LevelFormat::u8 ? io::PixelFormat::u8 : io::PixelFormat::f32,
        &files);
}

void write_atlas_directory(const std::string& dir, const Cage& cage,
                           const AtlasDescription& description, AtomicFileSet& files) {
    const MeshColorAtlas& a = description.atlas;
    for (uint32_t l = 0; l < a.levels.size(); ++l) {
        if (a.levels[l].texels.size() != a.page_values(l) * a.pages)
            throw Error(ErrorCode::invalid_argument,
                        "write_atlas_directory: level " + str(l) + " has no texels");
        for (uint32_t p = 0; p < a.pages; ++p)
            write_atlas_page(dir, description, l, p, a.page_texels(l, p), files);
    }
    write_atlas_index(dir, cage, description, files);
}

void write_atlas_index(const std::string& dir, const Cage& cage,
                       const AtlasDescription& description, AtomicFileSet& files) {
    const std::filesystem::path root(dir);
    const std::string obj = io::format_obj(cage);
    write_file_atomically(files.add((root / "cage.obj").string()), obj.data(), obj.size());
    const std::vector<uint8_t> bytes = encode_atlas_description(description);
    write_file_atomically(files.add((root / "atlas.mca").string()), bytes.data(), bytes.size());
}

AtlasDirectory read_atlas_directory(const std::string& dir) {
    const std::filesystem::path root(dir);
    if (!std::filesystem::is_directory(root))
        throw Error(ErrorCode::io, dir + ": no such atlas directory");
    AtlasDirectory out;
    const std::string mca = (root / "atlas.mca").string();
    {
        const std::vector<uint8_t> bytes = read_whole_file(mca);
        out.description = decode_atlas_description(bytes.data(), bytes.size(), mca);
    }
    AtlasDescription& d = out.description;
    const std::string obj = (root / "cage.obj").string();
    out.cage = io::read_obj(obj);
    TopologyOptions options;
    options.allow_non_manifold_edges = d.allow_non_manifold_edges;
    options.allow_inconsistent_orientation = d.allow_inconsistent_orientation;
    out.topology = std::make_shared<const Topology>(out.cage.topology(options));
    out.layout = atlas_layout(d, out.topology, mca);
    MeshColorAtlas& a = d.atlas;
    for (uint32_t l = 0; l < a.levels.size(); ++l) {
        AtlasLevel& level = a.levels[l];
        const size_t row = size_t(level.width) * a.channels;
        level.texels.resize(a.page_values(l) * a.pages);
        for (uint32_t p = 0; p < a.pages; ++p) {
            const std::string path = (root / level_file_name(l, d.format, p, a.pages)).string();
            io::Image image = io::read_image(path);
            if (image.width != level.width || image.height != level.height ||
                image.channels != a.channels)
                throw Error(ErrorCode::corrupt_file,
                            "file " + path + ": " + str(image.width) + "x" + str(image.height) +
                                " with " + str(image.channels) + " channels, " + mca + " says " +
                                str(level.width) + "x" + str(level.height) + " with " +
                                str(a.channels));
            // Images are top-down; atlas levels bottom-up (row 0 is t = 0).
            float* page = level.texels.data() + p * a.page_values(l);
            for (uint32_t y = 0; y < level.height; ++y)
                std::memcpy(page + row * y, image.pixels.data() + row * (level.height - 1 - y),
                            row * sizeof(float));
        }
    }
    return out;
}

}  // namespace meshcolors::atlas
