#include "meshcolors/core/file_format.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/memory.hpp"

// The byte-level specification of this file is docs/file-format.md; keep the two in step.

namespace meshcolors {

namespace {

// ---- layout of version 1 -------------------------------------------------------------

constexpr char kMagic[8] = {'M', 'C', 'O', 'L', 'O', 'R', 'S', '\0'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kHeaderSize = 64;
constexpr uint64_t kChecksumSize = 4;

// Field offsets inside the header.
constexpr size_t kOffVersion = 8;
constexpr size_t kOffHeaderSize = 12;
constexpr size_t kOffFingerprint = 16;
constexpr size_t kOffNumVertices = 24;
constexpr size_t kOffNumEdges = 28;
constexpr size_t kOffNumFaces = 32;
constexpr size_t kOffReserved0 = 36;  // u32, zero
constexpr size_t kOffNumColors = 40;
constexpr size_t kOffChannels = 48;
constexpr size_t kOffColorType = 52;
constexpr size_t kOffPositioning = 53;
constexpr size_t kOffFlags = 54;
constexpr size_t kOffReserved1 = 56;  // u64, zero

constexpr uint16_t kFlagDefaultEdges = 1u << 0;  // edge resolution section omitted
constexpr uint16_t kFlagUniformFaces = 1u << 1;  // one face resolution for every face
constexpr uint16_t kFlagQuadDivision = 1u << 2;  // FaceDivision::quads (else natural)
constexpr uint16_t kKnownFlags = kFlagDefaultEdges | kFlagUniformFaces | kFlagQuadDivision;

// ---- CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320; equal to zlib's crc32) ------

constexpr std::array<uint32_t, 256> make_crc_table() {
    std::array<uint32_t, 256> table{};
    for (uint32_t n = 0; n < 256; ++n) {
        uint32_t c = n;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        table[n] = c;
    }
    return table;
}

constexpr std::array<uint32_t, 256> kCrcTable = make_crc_table();

}  // namespace

namespace {

// The running CRC register over more bytes (start from 0xFFFFFFFF, finish with ^ ~0), so
// that files can be checked and written chunk by chunk.
uint32_t crc32_update(uint32_t c, const uint8_t* data, size_t size) {
    for (size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
    return c;
}

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size) {
    return crc32_update(0xFFFFFFFFu, data, size) ^ 0xFFFFFFFFu;
}

namespace {

// ---- little-endian encoding, independent of the host's byte order ---------------------

void put_u16(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
    for (int k = 0; k < 4; ++k) p[k] = uint8_t(v >> (8 * k));
}
void put_u64(uint8_t* p, uint64_t v) {
    for (int k = 0; k < 8; ++k) p[k] = uint8_t(v >> (8 * k));
}
uint16_t get_u16(const uint8_t* p) { return uint16_t(p[0] | (uint32_t(p[1]) << 8)); }
uint32_t get_u32(const uint8_t* p) {
    return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
uint64_t get_u64(const uint8_t* p) {
    return uint64_t(get_u32(p)) | (uint64_t(get_u32(p + 4)) << 32);
}

// ColorBuffer keeps f16 and f32 values in host byte order (it memcpy's them); these copy
// whole arrays between host order and little-endian file order.
void host_to_le(const uint8_t* host, uint8_t* file, uint64_t values, size_t width) {
    if (width == 1) {
        std::memcpy(file, host, size_t(values));
    } else if (width == 2) {
        for (uint64_t i = 0; i < values; ++i) {
            uint16_t v;
            std::memcpy(&v, host + i * 2, 2);
            put_u16(file + i * 2, v);
        }
    } else {
        for (uint64_t i = 0; i < values; ++i) {
            uint32_t v;
            std::memcpy(&v, host + i * 4, 4);
            put_u32(file + i * 4, v);
        }
    }
}
void le_to_host(const uint8_t* file, uint8_t* host, uint64_t values, size_t width) {
    if (width == 1) {
        std::memcpy(host, file, size_t(values));
    } else if (width == 2) {
        for (uint64_t i = 0; i < values; ++i) {
            const uint16_t v = get_u16(file + i * 2);
            std::memcpy(host + i * 2, &v, 2);
        }
    } else {
        for (uint64_t i = 0; i < values; ++i) {
            const uint32_t v = get_u32(file + i * 4);
            std::memcpy(host + i * 4, &v, 4);
        }
    }
}

// ---- overflow-checked arithmetic ------------------------------------------------------

bool mul_ok(uint64_t a, uint64_t b, uint64_t& out) { return !__builtin_mul_overflow(a, b, &out); }
bool add_ok(uint64_t a, uint64_t b, uint64_t& out) { return !__builtin_add_overflow(a, b, &out); }

std::string hex(uint64_t v, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%0*llx", digits, static_cast<unsigned long long>(v));
    return buf;
}

[[noreturn]] void corrupt(const std::string& name, const std::string& what) {
    throw Error(ErrorCode::corrupt_file, "file " + name + " " + what);
}

std::string str(uint64_t v) { return std::to_string(v); }

/// Everything the header says, and where the sections start. Only produced by
/// parse_header, which has checked that the data is exactly as long as the header implies
/// and that the checksum matches.
struct Parsed {
    MeshColorsFileInfo info;
    uint16_t flags = 0;
    size_t face_res_offset = 0;
    size_t face_res_count = 0;  // 1 when uniform
    size_t edge_res_offset = 0;
    size_t edge_res_count = 0;  // 0 when default
    size_t colors_offset = 0;
    uint64_t color_values = 0;  // num_colors x channels
};

void check_checksum(uint32_t stored, uint32_t computed, const std::string& name) {
    if (stored != computed)
        corrupt(name, "fails its checksum (stored CRC-32 " + hex(stored, 8) + ", computed " +
                          hex(computed, 8) + ")");
}

bool known_color_type(uint8_t t) {
    return t == uint8_t(ColorType::u8) || t == uint8_t(ColorType::f16) ||
           t == uint8_t(ColorType::f32);
}
bool known_positioning(uint8_t p) {
    return p == uint8_t(Positioning::quad) || p == uint8_t(Positioning::triangle_pair);
}

/// Checks the header at `data` (min(size, kHeaderSize) bytes of it) of a file of `size`
/// bytes. With `check_sum`, `data` holds the whole file and its checksum is checked too;
/// without, the caller checks it (files read in chunks).
Parsed parse_header(const uint8_t* data, uint64_t size, const std::string& name,
                    bool check_sum = true) {
    if (!data && size) throw Error(ErrorCode::invalid_argument, "null data for file " + name);
    // Magic and version first: a later version may have another header size.
    if (size < sizeof kMagic)
        corrupt(name, "is too short to hold mesh colors (" + str(size) + " bytes; the header " +
                          "alone is " + str(kHeaderSize) + ")");
    if (std::memcmp(data, kMagic, sizeof kMagic) != 0)
        corrupt(name, "is not a mesh colors file (bad magic; expected \"MCOLORS\\0\")");
    if (size < kOffHeaderSize + 4)
        corrupt(name, "is too short to hold mesh colors (" + str(size) + " bytes; the header " +
                          "alone is " + str(kHeaderSize) + ")");
    Parsed p;
    MeshColorsFileInfo& info = p.info;
    info.version = get_u32(data + kOffVersion);
    if (info.version != kVersion)
        corrupt(name, "has unsupported format version " + str(info.version) +
                          " (this build reads version " + str(kVersion) + ")");
    const uint32_t header_size = get_u32(data + kOffHeaderSize);
    if (header_size != kHeaderSize)
        corrupt(name, "has header size " + str(header_size) + ", but version " + str(kVersion) +
                          " headers are " + str(kHeaderSize) + " bytes");
    if (size < kHeaderSize + kChecksumSize)
        corrupt(name, "is too short to hold mesh colors (" + str(size) + " bytes; the header " +
                          "and checksum alone are " + str(kHeaderSize + kChecksumSize) + ")");

    info.topology_fingerprint = get_u64(data + kOffFingerprint);
    info.num_vertices = get_u32(data + kOffNumVertices);
    info.num_edges = get_u32(data + kOffNumEdges);
    info.num_faces = get_u32(data + kOffNumFaces);
    info.num_colors = get_u64(data + kOffNumColors);
    info.channels = get_u32(data + kOffChannels);
    const uint8_t type = data[kOffColorType];
    const uint8_t positioning = data[kOffPositioning];
    p.flags = get_u16(data + kOffFlags);

    if (get_u32(data + kOffReserved0) != 0)
        corrupt(name, "has non-zero reserved header bytes at offset " + str(kOffReserved0));
    if (get_u64(data + kOffReserved1) != 0)
        corrupt(name, "has non-zero reserved header bytes at offset " + str(kOffReserved1));
    if (!known_color_type(type)) corrupt(name, "has unknown color type " + str(type));
    if (!known_positioning(positioning))
        corrupt(name, "has unknown positioning " + str(positioning));
    if (p.flags & ~kKnownFlags) corrupt(name, "has unknown flags " + hex(p.flags, 4));
    if (info.channels < 1 || info.channels > kMaxChannels)
        corrupt(name,
                "has " + str(info.channels) + " channels, outside [1, " + str(kMaxChannels) + "]");
    if ((p.flags & kFlagUniformFaces) && info.num_faces == 0)
        corrupt(name, "has the uniform face resolution flag but no faces");
    info.type = ColorType(type);
    info.positioning = Positioning(positioning);
    info.division = (p.flags & kFlagQuadDivision) ? FaceDivision::quads : FaceDivision::natural;

    // The size the header implies, overflow-checked, before anything is allocated.
    const uint64_t face_res_count = (p.flags & kFlagUniformFaces) ? 1 : info.num_faces;
    const uint64_t edge_res_count = (p.flags & kFlagDefaultEdges) ? 0 : info.num_edges;
    const uint64_t width = bytes_per_channel(info.type);
    uint64_t color_values = 0, color_bytes = 0, expected = 0;
    const bool fits =
        mul_ok(info.num_colors, info.channels, color_values) &&
        mul_ok(color_values, width, color_bytes) &&
        add_ok(kHeaderSize + 4 * (face_res_count + edge_res_count), color_bytes, expected) &&
        add_ok(expected, kChecksumSize, expected);
    if (!fits)
        corrupt(name, "claims a size that overflows 64 bits (" + str(info.num_colors) +
                          " colors x " + str(info.channels) + " channels x " + str(width) +
                          " bytes)");
    if (info.num_colors > kMaxColors)
        corrupt(name, "claims " + str(info.num_colors) + " colors, more than the limit of " +
                          str(kMaxColors));
    if (size < expected)
        corrupt(name,
                "is truncated: " + str(size) + " bytes, but its header implies " + str(expected));
    if (size > expected)
        corrupt(name, "has " + str(size - expected) + " bytes of trailing data: " + str(size) +
                          " bytes, but its header implies " + str(expected));

    if (check_sum)
        check_checksum(get_u32(data + size - kChecksumSize), crc32(data, size - kChecksumSize),
                       name);

    // Every offset below is less than `expected` == size, so size_t holds it.
    p.face_res_offset = kHeaderSize;
    p.face_res_count = size_t(face_res_count);
    p.edge_res_offset = p.face_res_offset + 4 * p.face_res_count;
    p.edge_res_count = size_t(edge_res_count);
    p.colors_offset = p.edge_res_offset + 4 * p.edge_res_count;
    p.color_values = color_values;
    return p;
}

/// Stored colors of face f at resolution r, as layout.hpp counts them. Exact in 64 bits
/// for r <= kMaxResolution.
uint64_t interior_colors(uint32_t face_size, uint64_t r, FaceDivision division) {
    if (face_size == 3 && division == FaceDivision::natural) return r >= 2 ? (r - 1) * (r - 2) / 2 : 0;
    if (face_size == 4) return (r - 1) * (r - 1);
    const uint64_t s = (r + 1) / 2;
    return 1 + face_size * (s - 1) + face_size * (s - 1) * (s - 1);
}

std::string cage_counts(uint64_t v, uint64_t e, uint64_t f) {
    return str(v) + " vertices, " + str(e) + " edges, " + str(f) + " faces";
}

}  // namespace

// ---- encoding -------------------------------------------------------------------------

namespace {

// Bytes of colors converted or read at a time by the chunked paths (files are written and
// read through buffers of this size, never through a second copy of the colors).
constexpr size_t kChunkBytes = size_t(1) << 20;

/// Resolution of edge e when the file omits the edge section: the larger of its faces'
/// (at least 1), as ColorLayout::build gives an edge without its own resolution.
uint32_t default_edge_resolution(const Topology& t, const std::vector<uint32_t>& face_res,
                                 uint32_t e) {
    if (t.is_degenerate_edge(e)) return 1;  // layout.hpp: a degenerate edge holds no colors
    uint32_t r = 1;
    for (const FaceCorner& fc : t.edge_faces(e)) r = std::max(r, face_res[fc.face]);
    return r;
}

/// Header and resolution sections of the file of `colors`: every byte before the colors.
std::vector<uint8_t> encode_prefix(const MeshColors& colors) {
    const ColorLayout& layout = colors.layout();
    if (!layout.shared_topology())
        throw Error(ErrorCode::invalid_argument, "cannot encode mesh colors without a layout");
    const Topology& topology = layout.topology();
    const ColorBuffer& buffer = colors.colors();
    if (buffer.count() != layout.num_colors())
        throw Error(ErrorCode::invalid_argument, "mesh colors hold " + str(buffer.count()) +
                                                     " colors, their layout " +
                                                     str(layout.num_colors()));

    // A uniform layout (one resolution, default edges) is one face resolution and no edge
    // section; it stores no per-element resolutions to copy.
    const uint32_t uniform = layout.uniform_resolution();
    const std::vector<uint32_t> face_res =
        uniform ? std::vector<uint32_t>{uniform} : layout.face_resolutions();
    const std::vector<uint32_t> edge_res = uniform ? std::vector<uint32_t>{} : layout.edge_resolutions();
    uint16_t flags = 0;
    if (uniform || (!face_res.empty() && std::all_of(face_res.begin(), face_res.end(),
                                                     [&](uint32_t r) { return r == face_res[0]; })))
        flags |= kFlagUniformFaces;
    bool default_edges = uniform || edge_res.size() == topology.num_edges();
    for (uint32_t e = 0; !uniform && default_edges && e < topology.num_edges(); ++e)
        default_edges = edge_res[e] == default_edge_resolution(topology, face_res, e);
    if (default_edges) flags |= kFlagDefaultEdges;
    if (layout.division() == FaceDivision::quads) flags |= kFlagQuadDivision;

    const size_t face_count = (flags & kFlagUniformFaces) ? 1 : face_res.size();
    const size_t edge_count = (flags & kFlagDefaultEdges) ? 0 : edge_res.size();
    std::vector<uint8_t> out(kHeaderSize + 4 * (face_count + edge_count), 0);
    uint8_t* p = out.data();

    std::memcpy(p, kMagic, sizeof kMagic);
    put_u32(p + kOffVersion, kVersion);
    put_u32(p + kOffHeaderSize, kHeaderSize);
    put_u64(p + kOffFingerprint, topology.fingerprint());
    put_u32(p + kOffNumVertices, topology.num_vertices());
    put_u32(p + kOffNumEdges, topology.num_edges());
    put_u32(p + kOffNumFaces, topology.num_faces());
    put_u64(p + kOffNumColors, buffer.count());
    put_u32(p + kOffChannels, buffer.channels());
    p[kOffColorType] = uint8_t(buffer.type());
    p[kOffPositioning] = uint8_t(layout.positioning());
    put_u16(p + kOffFlags, flags);
    // Reserved fields stay zero.

    size_t at = kHeaderSize;
    for (size_t f = 0; f < face_count; ++f, at += 4) put_u32(p + at, face_res[f]);
    for (size_t e = 0; e < edge_count; ++e, at += 4) put_u32(p + at, edge_res[e]);
    return out;
}

/// Calls sink(bytes, size) over the colors of `buffer` in file order (little-endian), in
/// pieces of at most kChunkBytes: u8 colors straight from the buffer, wider ones through
/// one chunk of scratch.
template <typename Sink>
void for_each_color_chunk(const ColorBuffer& buffer, Sink&& sink) {
    const size_t width = bytes_per_channel(buffer.type());
    const size_t bytes = buffer.size_bytes();
    std::vector<uint8_t> scratch(width == 1 ? 0 : std::min(bytes, kChunkBytes));
    for (size_t at = 0; at < bytes; at += kChunkBytes) {
        const size_t n = std::min(kChunkBytes, bytes - at);
        if (width == 1) {
            sink(buffer.data() + at, n);
        } else {
            host_to_le(buffer.data() + at, scratch.data(), n / width, width);
            sink(scratch.data(), n);
        }
    }
}

}  // namespace

std::vector<uint8_t> encode_mesh_colors(const MeshColors& colors) {
    std::vector<uint8_t> out = encode_prefix(colors);
    out.reserve(out.size() + colors.colors().size_bytes() + size_t(kChecksumSize));
    for_each_color_chunk(colors.colors(),
                         [&](const uint8_t* d, size_t n) { out.insert(out.end(), d, d + n); });
    uint8_t checksum[kChecksumSize];
    put_u32(checksum, crc32(out.data(), out.size()));
    out.insert(out.end(), checksum, checksum + kChecksumSize);
    return out;
}

// ---- decoding -------------------------------------------------------------------------

namespace {

void check_topology_given(const std::shared_ptr<const Topology>& topology,
                          const std::string& name) {
    if (!topology)
        throw Error(ErrorCode::invalid_argument, "no cage given to read file " + name + " for");
}

/// The layout a parsed header and its resolution sections (`sections`: the bytes from
/// p.face_res_offset to p.colors_offset) describe, checked against `topology`.
ColorLayout decode_layout(const Parsed& p, const uint8_t* sections,
                          const std::shared_ptr<const Topology>& topology,
                          const std::string& name) {
    const MeshColorsFileInfo& info = p.info;
    if (info.num_vertices != topology->num_vertices() || info.num_edges != topology->num_edges() ||
        info.num_faces != topology->num_faces())
        corrupt(name, "is for a cage with " +
                          cage_counts(info.num_vertices, info.num_edges, info.num_faces) +
                          "; this cage has " +
                          cage_counts(topology->num_vertices(), topology->num_edges(),
                                      topology->num_faces()));
    if (info.topology_fingerprint != topology->fingerprint())
        corrupt(name, "does not fit this cage: colors were made for another cage (fingerprint " +
                          hex(info.topology_fingerprint, 16) + " vs " +
                          hex(topology->fingerprint(), 16) + ")");

    const uint32_t num_faces = info.num_faces;
    const uint32_t num_edges = info.num_edges;
    const uint8_t* face_bytes = sections;
    const uint8_t* edge_bytes = sections + 4 * p.face_res_count;
    const auto count_mismatch = [&](uint64_t count) {
        corrupt(name, "has resolutions that give " + str(count) + " colors, but its header says " +
                          str(info.num_colors));
    };
    const auto build_failed = [&](const Error& e) {
        corrupt(name, std::string("has resolutions the layout rejects: ") + e.what());
    };
    if (p.face_res_count == 1 && p.edge_res_count == 0) {
        // One resolution and the default edges: ColorLayout::uniform, which stores nothing
        // per element on a cage of one face size, so reading holds no per-face arrays.
        const uint32_t r = get_u32(face_bytes);
        if (r < 1 || r > kMaxResolution)
            corrupt(name, "gives face 0 resolution " + str(r) + ", outside [1, " +
                              str(kMaxResolution) + "]");
        ColorLayout layout;
        try {
            layout = ColorLayout::uniform(topology, r, info.positioning, info.division);
        } catch (const Error& e) {
            build_failed(e);
        }
        if (layout.num_colors() != info.num_colors) count_mismatch(layout.num_colors());
        return layout;
    }
    std::vector<uint32_t> face_res(num_faces);
    for (uint32_t f = 0; f < num_faces; ++f) {
        const size_t k = p.face_res_count == 1 ? 0 : f;
        face_res[f] = get_u32(face_bytes + 4 * k);
        if (face_res[f] < 1 || face_res[f] > kMaxResolution)
            corrupt(name, "gives face " + str(f) + " resolution " + str(face_res[f]) +
                              ", outside [1, " + str(kMaxResolution) + "]");
    }
    std::vector<uint32_t> edge_res(p.edge_res_count);
    for (uint32_t e = 0; e < p.edge_res_count; ++e) {
        edge_res[e] = get_u32(edge_bytes + 4 * size_t(e));
        if (edge_res[e] < 1 || edge_res[e] > kMaxResolution)
            corrupt(name, "gives edge " + str(e) + " resolution " + str(edge_res[e]) +
                              ", outside [1, " + str(kMaxResolution) + "]");
    }

    // Count the colors these resolutions give (layout.hpp's formulas) before building the
    // layout, so that resolutions which disagree with the header never cost more memory
    // than the element counts, which the cage bounds.
    uint64_t count = topology->num_vertices();
    for (uint32_t e = 0; e < num_edges; ++e) {
        const uint32_t r = topology->is_degenerate_edge(e) ? 1u  // whatever is stored (layout.hpp)
                           : p.edge_res_count ? edge_res[e]
                                              : default_edge_resolution(*topology, face_res, e);
        count += r - 1;
    }
    for (uint32_t f = 0; f < num_faces; ++f)
        count += interior_colors(topology->face_size(f), face_res[f], info.division);
    if (count != info.num_colors) count_mismatch(count);

    ColorLayout layout;
    try {
        layout = ColorLayout::build(topology, face_res, edge_res, info.positioning, info.division);
    } catch (const Error& e) {
        build_failed(e);
    }
    if (layout.num_colors() != info.num_colors)
        corrupt(name, "has resolutions whose layout holds " + str(layout.num_colors()) +
                          " colors, but its header says " + str(info.num_colors));
    return layout;
}

/// A file opened for reading, with its size; every failure is Error(io) naming the path.
class InputFile {
  public:
    explicit InputFile(const std::string& path)
        : path_(path), file_(std::fopen(path.c_str(), "rb")) {
        if (!file_) throw Error(ErrorCode::io, "cannot open " + path + ": " + std::strerror(errno));
        struct stat info{};
        const bool stat_ok = ::fstat(::fileno(file_), &info) == 0;
        if (!stat_ok || !S_ISREG(info.st_mode)) {
            const int saved = !stat_ok ? errno : S_ISDIR(info.st_mode) ? EISDIR : 0;
            std::fclose(file_);
            throw Error(ErrorCode::io, "cannot read " + path + ": " +
                                           (saved ? std::strerror(saved) : "not a regular file"));
        }
        size_ = uint64_t(info.st_size);
    }
    ~InputFile() { std::fclose(file_); }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    uint64_t size() const { return size_; }
    /// Reads exactly `n` bytes at `offset`.
    void read(uint64_t offset, void* out, size_t n) {
        if (::fseeko(file_, off_t(offset), SEEK_SET) != 0 || std::fread(out, 1, n, file_) != n)
            throw Error(ErrorCode::io, "cannot read " + path_ + ": " +
                                           (std::ferror(file_) ? std::strerror(errno)
                                                               : "the file changed while read"));
    }
    /// The CRC-32 of the first `n` bytes, read in chunks.
    uint32_t crc_of_first(uint64_t n) {
        std::vector<uint8_t> chunk(size_t(std::min<uint64_t>(n, kChunkBytes)));
        uint32_t c = 0xFFFFFFFFu;
        for (uint64_t at = 0; at < n; at += chunk.size()) {
            const size_t k = size_t(std::min<uint64_t>(chunk.size(), n - at));
            read(at, chunk.data(), k);
            c = crc32_update(c, chunk.data(), k);
        }
        return c ^ 0xFFFFFFFFu;
    }

  private:
    std::string path_;
    std::FILE* file_;
    uint64_t size_ = 0;
};

/// Parses and checks the header of an open file (checksum included, read in chunks).
Parsed parse_file_header(InputFile& in, const std::string& name) {
    uint8_t head[kHeaderSize];
    const size_t n = size_t(std::min<uint64_t>(in.size(), kHeaderSize));
    in.read(0, head, n);
    const Parsed p = parse_header(head, in.size(), name, false);
    uint8_t stored[kChecksumSize];
    in.read(in.size() - kChecksumSize, stored, kChecksumSize);
    check_checksum(get_u32(stored), in.crc_of_first(in.size() - kChecksumSize), name);
    return p;
}

}  // namespace

MeshColorsFileInfo decode_mesh_colors_info(const uint8_t* data, size_t size,
                                           const std::string& name) {
    return parse_header(data, size, name).info;
}

MeshColors decode_mesh_colors(const uint8_t* data, size_t size,
                              std::shared_ptr<const Topology> topology, const std::string& name) {
    check_topology_given(topology, name);
    const Parsed p = parse_header(data, size, name);
    MeshColors colors(decode_layout(p, data + p.face_res_offset, topology, name), p.info.channels,
                      p.info.type);
    le_to_host(data + p.colors_offset, colors.colors().data(), p.color_values,
               bytes_per_channel(p.info.type));
    return colors;
}

// ---- files ----------------------------------------------------------------------------

std::vector<uint8_t> read_whole_file(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(ErrorCode::io, "cannot open " + path + ": " + std::strerror(errno));
    std::vector<uint8_t> bytes;
    struct stat info{};
    if (::fstat(::fileno(f), &info) == 0 && S_ISREG(info.st_mode))
        bytes.reserve(size_t(info.st_size));  // one allocation, no doubling, for plain files
    uint8_t chunk[1 << 16];
    for (;;) {
        const size_t n = std::fread(chunk, 1, sizeof chunk, f);
        bytes.insert(bytes.end(), chunk, chunk + n);
        if (n < sizeof chunk) break;
    }
    const bool failed = std::ferror(f) != 0;
    const int saved = errno;
    std::fclose(f);
    if (failed) throw Error(ErrorCode::io, "cannot read " + path + ": " + std::strerror(saved));
    return bytes;
}

void write_mesh_colors(const std::string& path, const MeshColors& colors,
                       const ProgressFunction& progress) {
    // Streamed: the header, then the colors chunk by chunk, the checksum computed on the
    // way; no copy of the colors is made. Atomic: no partial file on failure.
    const std::vector<uint8_t> prefix = encode_prefix(colors);
    AtomicFile file(path);
    uint32_t c = crc32_update(0xFFFFFFFFu, prefix.data(), prefix.size());
    file.write(prefix.data(), prefix.size());
    const uint64_t total = colors.colors().size_bytes();
    uint64_t done = 0;
    for_each_color_chunk(colors.colors(), [&](const uint8_t* d, size_t n) {
        c = crc32_update(c, d, n);
        file.write(d, n);
        done += n;
        if (progress && !progress(done, total))
            throw Error(ErrorCode::cancelled, path + ": writing cancelled");
    });
    uint8_t checksum[kChecksumSize];
    put_u32(checksum, c ^ 0xFFFFFFFFu);
    file.write(checksum, kChecksumSize);
    file.commit();
}

MeshColors read_mesh_colors(const std::string& path, std::shared_ptr<const Topology> topology,
                            const ProgressFunction& progress) {
    // Streamed into the final buffer: one pass checks the checksum in chunks, a second
    // reads the resolutions and then the colors straight into the colors' own storage, so
    // reading costs the colors and the layout, never a copy of the file.
    check_topology_given(topology, path);
    InputFile in(path);
    const Parsed p = parse_file_header(in, path);
    std::vector<uint8_t> sections(p.colors_offset - p.face_res_offset);
    in.read(p.face_res_offset, sections.data(), sections.size());
    // The colors' own bytes, and the layout's (about 4 bytes per color offset and
    // resolution entry: the sections' size, twice over).
    check_memory("reading " + path + " (" + std::to_string(p.info.num_colors) + " colors)",
                 p.info.num_colors * p.info.channels * bytes_per_channel(p.info.type) +
                     2 * uint64_t(sections.size()));
    MeshColors colors(decode_layout(p, sections.data(), topology, path), p.info.channels,
                      p.info.type);
    ColorBuffer& buffer = colors.colors();
    const size_t width = bytes_per_channel(p.info.type);
    for (size_t at = 0; at < buffer.size_bytes(); at += kChunkBytes) {
        const size_t n = std::min(kChunkBytes, buffer.size_bytes() - at);
        uint8_t* chunk = buffer.data() + at;
        in.read(p.colors_offset + at, chunk, n);
        if (width > 1) le_to_host(chunk, chunk, n / width, width);  // in place, value by value
        if (progress && !progress(at + n, buffer.size_bytes()))
            throw Error(ErrorCode::cancelled, path + ": reading cancelled");
    }
    return colors;
}

MeshColorsFileInfo read_mesh_colors_info(const std::string& path) {
    InputFile in(path);
    return parse_file_header(in, path).info;
}

}  // namespace meshcolors
