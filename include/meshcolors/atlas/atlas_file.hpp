#pragma once
/// \file atlas_file.hpp
/// A mesh color texture on disk (docs/atlas.md, "On disk"): a directory that draws without
/// the .mcol and without repacking.
///
///   DIR/atlas.mca         the description: every field of MeshColorAtlas and AtlasBlock
///                         (level texels excepted), the layout it was packed from (face
///                         and edge resolutions, positioning, division), the cage's
///                         topology fingerprint, the scheme, the color type and the texel
///                         format, and every block's corner coordinates (t_s, t_d) in the
///                         face's corner order. Binary, little-endian, versioned, CRC-32.
///   DIR/cage.obj          the cage (positions, UVs, OpenSubdiv tags), io's OBJ writer
///   DIR/level<N>.png|exr  level N, rows top-down: 8-bit PNG for u8 colors (texels in
///                         [0, 1], TexelRange::unit), float OpenEXR otherwise
///   DIR/level<N>.<T>.png|exr  with several pages: page p of level N, T = 1001 + p (UDIM)
///
/// atlas.mca is version 1 for one page (as before pages existed: old directories read
/// unchanged, and a one-page atlas writes the same bytes) and version 2 for several.
///
/// Placement (docs/design.md, "The atlas on disk"): the format speaks of atlas types, so it
/// lives in the atlas layer; the layer uses io (above it) for the images and the OBJ, as
/// any layer may use the layers above it. io itself knows nothing of atlases.
///
/// Reading never trusts the file: every count is checked against the bytes that hold it
/// before anything is allocated, every index and rectangle against the sizes it refers
/// to, and the corner table against the coordinates the block table implies. Errors are
/// Error(corrupt_file) naming the file, the field and the value.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"

namespace meshcolors::atlas {

/// How level images are stored (the texel format follows the data).
enum class LevelFormat : uint8_t {
    u8 = 0,   ///< 8-bit PNG (u8 mesh colors: exact, with the paper's shifted c0)
    f32 = 1,  ///< float OpenEXR (f16 and f32 mesh colors, or pack --float: nothing clipped)
};
/// File extension of a level image: ".png" or ".exr".
const char* level_extension(LevelFormat format) noexcept;
/// File name of page `page` of level `level`: "level<N>.png" (or .exr) for an atlas of one
/// page, "level<N>.<1001 + page>.png" for several.
std::string level_file_name(uint32_t level, LevelFormat format, uint32_t page = 0,
                            uint32_t pages = 1);

/// Everything a directory holds but the cage and the level texels.
struct AtlasDescription {
    /// The cage the colors live on (checked against DIR/cage.obj when read).
    uint64_t topology_fingerprint = 0;
    uint32_t num_vertices = 0, num_edges = 0, num_faces = 0;
    /// The TopologyOptions the cage's topology was built with.
    bool allow_non_manifold_edges = false;
    bool allow_inconsistent_orientation = false;
    /// The layout the atlas was packed from.
    std::vector<uint32_t> face_resolutions;  ///< one per face
    std::vector<uint32_t> edge_resolutions;  ///< one per edge
    Positioning positioning = Positioning::quad;
    FaceDivision division = FaceDivision::natural;
    /// The mesh colors' type, and how their texels were kept in range.
    ColorType type = ColorType::u8;
    TexelRange range = TexelRange::unit;  ///< unit or unbounded (never automatic)
    LevelFormat format = LevelFormat::u8;
    /// The subdivision scheme to draw the surface with: "catmark", "loop", "bilinear" or
    /// "none" (the cage's polygons). The atlas layer only stores it; the cli interprets it.
    std::string scheme = "none";
    /// The packing options used (for the record; reading needs neither).
    uint32_t max_width = 4096;
    uint32_t max_height = 0;  ///< not stored in the file (the pages are): 0 when read
    bool share_edges = true;
    /// The atlas: every field; levels[l].texels stays empty here (the images hold them).
    MeshColorAtlas atlas;
};

/// Serialises a description to the bytes of DIR/atlas.mca (docs/atlas.md, "atlas.mca").
/// Throws Error(invalid_argument) for a description the format cannot hold (a count above
/// 2^32 - 1, a scheme name longer than kMaxSchemeName).
std::vector<uint8_t> encode_atlas_description(const AtlasDescription& description);
/// Parses bytes (`name` in messages). Throws Error(corrupt_file) for truncated, corrupted
/// or forged data, never allocating more than the data can hold. Checks everything that
/// needs no cage: ranges of every field, blocks inside every level, the corner table.
AtlasDescription decode_atlas_description(const uint8_t* data, size_t size,
                                          const std::string& name = "<memory>");
/// Longest scheme name the format holds.
constexpr uint32_t kMaxSchemeName = 32;

/// The layout of a decoded description on `topology`, checked against it: counts and
/// fingerprint, and every block (face, sub-face, shape, block resolution) against the
/// layout's faces. Throws Error(corrupt_file) naming `name`.
ColorLayout atlas_layout(const AtlasDescription& description,
                         std::shared_ptr<const Topology> topology,
                         const std::string& name = "<memory>");

/// The description of an atlas packed from `colors` with `options` (the scheme is the
/// caller's: "none" unless set).
AtlasDescription describe_atlas(const MeshColorAtlas& atlas, const MeshColors& colors,
                                const AtlasOptions& options, LevelFormat format,
                                const TopologyOptions& topology_options = {});

/// A directory read back: what `meshcolors render --atlas DIR` draws.
struct AtlasDirectory {
    Cage cage;
    std::shared_ptr<const Topology> topology;
    ColorLayout layout;
    AtlasDescription description;  ///< its atlas with the level texels (rows bottom-up)
};

/// Writes DIR/atlas.mca, DIR/cage.obj and DIR/level<N>.<ext> as members of `files` (the
/// caller commits the set: all of them or none). `description.atlas` must have its level
/// texels. With LevelFormat::u8 texels are rounded to 8 bits (docs/atlas.md). Throws
/// Error(io) or Error(invalid_argument).
void write_atlas_directory(const std::string& dir, const Cage& cage,
                           const AtlasDescription& description, AtomicFileSet& files);
/// The same, piece by piece, so that a caller can fill and write one page at a time
/// (place_atlas, fill_atlas_page): page `page` of level `level` from its texels
/// (atlas.page_values(level) floats, rows bottom-up) ...
void write_atlas_page(const std::string& dir, const AtlasDescription& description, uint32_t level,
                      uint32_t page, const float* texels, AtomicFileSet& files);
/// The same from a page buffer that it takes over (`texels` is left empty): its rows are
/// turned top-down in place for the image writer, without a copy of the page.
void write_atlas_page(const std::string& dir, const AtlasDescription& description, uint32_t level,
                      uint32_t page, std::vector<float>&& texels, AtomicFileSet& files);
/// ... and DIR/cage.obj and DIR/atlas.mca (description.atlas's texels are not needed).
void write_atlas_index(const std::string& dir, const Cage& cage,
                       const AtlasDescription& description, AtomicFileSet& files);
/// Reads a directory written by write_atlas_directory: the description, the cage (its
/// topology built with the recorded options and checked against the fingerprint) and
/// every level image (size and channels checked). Throws Error(io) for a missing or
/// unreadable file, Error(corrupt_file) for one that does not fit.
AtlasDirectory read_atlas_directory(const std::string& dir);

}  // namespace meshcolors::atlas
