#pragma once
/// \file atlas.hpp
/// Mesh color textures (Yuksel, HPG 2017; docs/design.md section 8; docs/atlas.md): mesh colors
/// copied into ordinary 2D textures, one per mip level, so that a GPU's own bilinear
/// filtering reproduces mesh color interpolation, with 4D texture coordinates that serve
/// every level.
///
/// Packing. Every quad face (and every sub-face of a divided face) of block resolution B
/// becomes a (B+1) x (B+1) block of texels holding its lattice colors, texel centre (i, j)
/// of the block at lattice point (i/B, j/B). Two triangles that share an edge are paired
/// into one (B+1) x (B+1) block split along its diagonal, the shared edge's colors on the
/// diagonal texels. A triangle left without a partner keeps its staircase and, just beyond
/// its diagonal, interpolated texels c3 = c1 + c2 - c0, so that bilinear filtering along its
/// diagonal depends on the diagonal's colors alone (see TexelRange for 8-bit data); two
/// such lone triangles share one (B+1) x (B+4) rectangle as twins, the second turned half
/// a turn (AtlasBlock::twin). A face whose edges have other resolutions uses
/// B = max(R_face, R_edges) (two resolutions per face). Blocks are chained into strips across
/// shared edges of equal block resolution (transposed and mirrored so the shared edge is one common
/// texel column); where the faces form a regular grid, strips are stacked into ribbons that
/// also share their rows (four blocks around each shared corner texel), and strips and
/// ribbons are cut into shelves of at most max_width texels.
///
/// What the GPU's bilinear filter reproduces exactly (docs/atlas.md, "Exactness"): quads
/// with Positioning::quad and sub-faces everywhere; triangles at every lattice point and on
/// every edge except a pair's shared diagonal, where it is exact at the lattice points and
/// within s(1-s)|c0 + c3 - c1 - c2| between them (c0, c3: the texels on both sides).
///
/// 4D coordinates. At level l a block of resolution B is (B/2^l + 1) texels wide; a texel
/// coordinate at level l is t_l = t_s / 2^l + t_d, where t_s counts lattice intervals (it
/// scales with the level) and t_d counts extra texels and the half-texel offset (it does
/// not). Every block origin is origin_s / 2^l + origin_d at every level, so one (t_s, t_d)
/// pair per render vertex serves every level. The chain stops at the level where the
/// smallest block reaches resolution 1 (clamp the GPU with GL_TEXTURE_MAX_LEVEL or by
/// clamping the level in the shader to levels.size() - 1).
///
/// Level sizes (width(l), height(l)) do not halve like an OpenGL mip chain: upload each
/// level as its own texture (or array layer / atlas region) and normalise t_l by its size.
///
/// Pages (docs/atlas.md, "Pages"). With AtlasOptions::max_height set, shelves that would
/// rise above it start a new page: several textures of one size per level (a GL texture
/// array, or UDIM tiles 1001, 1002, ... on export), every block on one page
/// (AtlasBlock::page), the same page at every level. A face point's 4D coordinate then
/// names its page too (TexCoord4::page); within the page t_l = t_s / 2^l + t_d as above.
/// Without max_height (the default) everything lies on page 0, as before pages existed.

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"

namespace meshcolors::atlas {

/// Most pages an atlas may have: the UDIM tiles 1001 to 2000 (ten per row, 100 rows).
constexpr uint32_t kMaxPages = 1000;
/// UDIM tile number of page p (tile 1001 + u + 10 v, u = p mod 10, v = p / 10).
constexpr uint32_t udim_tile(uint32_t page) { return 1001 + page; }

/// Which values the texels must stay in.
enum class TexelRange : uint8_t {
    automatic = 0,  ///< unit for ColorType::u8 colors, unbounded otherwise
    unbounded = 1,  ///< float textures: interpolated texels may leave [0, 1]
    unit = 2,       ///< 8-bit textures: every texel in [0, 1] (interpolated texels shifted)
};

/// Packing options (xatlas style: one struct, a comment per field).
struct AtlasOptions {
    /// Largest texture width in texels at level 0; shelves wrap at it. Must exceed the
    /// largest block resolution.
    uint32_t max_width = 4096;
    /// Largest page height in texels at level 0 (0: no limit, one page). Shelves that do
    /// not fit below it go onto the next page, so an atlas larger than one GPU texture
    /// (GL_MAX_TEXTURE_SIZE) packs into several pages of at most max_width x max_height.
    /// Must exceed the largest block resolution. With max_height >= max_width (square
    /// pages: `--page-size N`), an atlas that max_height = 0 packs at most max_height high
    /// packs the same, block for block and texel for texel, on one page. Lower pages also
    /// cap ribbons at max_height, which can change the packing.
    uint32_t max_height = 0;
    /// Place neighbouring faces so they share edge texels (off: every block separate).
    bool share_edges = true;
    /// Most block rows a ribbon (strips stacked where the faces form a regular grid, sharing
    /// their rows) may have: 0 as many as fit in max_width texels of height, 1 one-row strips
    /// only (the packer before ribbons).
    uint32_t max_rows = 0;
    /// Number of mip levels to build (0: every level down to the one where the smallest
    /// block reaches resolution 1). More than that is an error naming the limiting face.
    uint32_t levels = 0;
    /// Value range of the texels; see TexelRange and docs/atlas.md ("Interpolated texels").
    TexelRange range = TexelRange::automatic;
    /// Texels filled of all levels' texels, reported after the placement and after each
    /// level (core/progress.hpp); false cancels.
    ProgressFunction progress;
};

/// Where one face (or sub-face, or one triangle of a pair) sits in the atlas.
struct AtlasBlock {
    uint32_t face = 0;
    uint32_t sub = 0;                   ///< sub-face of a divided face, 0 otherwise
    FaceShape shape = FaceShape::quad;  ///< shape of the face (divided: this is a sub-face)
    uint32_t resolution = 1;            ///< block resolution B at level 0
    /// Level-0 texel origin of the block split as origin = origin_s + origin_d, with
    /// origin_s in lattice intervals (scales by 1/2^l) and origin_d in texels (constant).
    glm::uvec2 origin_s{0};
    glm::uvec2 origin_d{0};
    /// Page (layer of a texture array, UDIM tile 1001 + page) the block lies on, at every
    /// level; origin_s and origin_d are within the page.
    uint32_t page = 0;
    /// How the block's canonical parameters (X, Y) in [0, 1]^2 map onto its texels: first
    /// (X, Y) -> (Y, X) when transpose, then x -> 1 - x when mirror_x, y -> 1 - y when
    /// mirror_y; texel position = origin + B (x, y). For quads and sub-faces (X, Y) = (u, v).
    bool transpose = false;
    bool mirror_x = false;
    bool mirror_y = false;
    /// For triangles: the partner triangle's face index (kInvalidIndex if alone) and which
    /// half of the block this triangle holds (0: X + Y <= 1, 1: X + Y >= 1).
    uint32_t partner = 0xffffffffu;
    /// For a lone triangle: the other lone triangle (no common edge) that shares its
    /// rectangle, turned half a turn beside it, or kInvalidIndex.
    uint32_t twin = 0xffffffffu;
    uint8_t half = 0;
    /// For triangles: the triangle's corners (0, 1, 2 as in the face) at the half's
    /// right-angle corner (canonical (0, 0) for half 0, (1, 1) for half 1), at canonical
    /// (1, 0) and at canonical (0, 1); the last two are the diagonal's ends.
    std::array<uint8_t, 3> corners{{0, 1, 2}};
};

/// 4D texture coordinate of a point: level-l texel coordinate = ts / 2^l + td, on page
/// `page` (constant across a face: a flat attribute, or a lookup by face).
struct TexCoord4 {
    glm::vec2 ts{0.0f};
    glm::vec2 td{0.0f};
    uint32_t page = 0;
};

/// One level's texture: pages x height x width x channels floats, page after page, each
/// page's rows bottom-up as OpenGL expects (row 0 is t = 0). Texels no block uses are 0.
/// Every page of a level has the same size (one layer of a texture array each).
struct AtlasLevel {
    uint32_t width = 0, height = 0;
    std::vector<float> texels;
};

struct AtlasLevelStats {
    uint32_t width = 0, height = 0;
    uint64_t texels = 0;         ///< width * height * pages
    uint64_t unique_colors = 0;  ///< mesh colors of this level
    double waste = 0.0;          ///< 1 - unique_colors / texels
};

/// A packed mesh color texture with its mip levels.
struct MeshColorAtlas {
    uint32_t channels = 0;
    std::vector<AtlasBlock> blocks;      ///< one per face (triangles, quads) or sub-face
    std::vector<uint32_t> face_block;    ///< first block of each face (sub-faces follow)
    std::vector<AtlasLevel> levels;      ///< level 0 first
    std::vector<AtlasLevelStats> stats;  ///< per level
    uint32_t strips = 0;                 ///< number of strip (and ribbon) pieces placed
    uint32_t pages = 1;                  ///< pages of every level (1 without max_height)

    /// Size of level `level` in texels (levels[level].width / height; 0 beyond the last).
    /// height(l) = height_s / 2^l + height_d; width(l) = max over shelves of the same form.
    uint32_t width(uint32_t level) const;
    uint32_t height(uint32_t level) const;
    /// 4D texture coordinate of face point p (its block, its (u, v), its page). No checks.
    TexCoord4 coordinate(const FacePoint& p) const;
    /// Floats of one page of level `level`: width(level) * height(level) * channels.
    size_t page_values(uint32_t level) const {
        return size_t(width(level)) * height(level) * channels;
    }
    /// Page `page` of level `level` (levels[level].texels from page * page_values(level)).
    const float* page_texels(uint32_t level, uint32_t page) const {
        return levels[level].texels.data() + page * page_values(level);
    }
};

/// Packs `colors` (power-of-two resolutions; build_mip_chain supplies the levels, each
/// level's texels come from that level's mesh colors, never from downsampling images).
/// Throws Error naming the face for a non-power-of-two resolution, a block wider than
/// max_width (or higher than max_height), or more levels than the blocks allow.
/// O(texels of all levels). Levels are filled on TBB, bit-identically for any thread
/// count; the placement is serial. Equivalent to place_atlas, then fill_atlas_page for
/// every level and page.
MeshColorAtlas pack_atlas(const MeshColors& colors, const AtlasOptions& options = {});

/// The placement alone: blocks, pages, level sizes and statistics, every level's texels
/// left empty (fill them page by page with fill_atlas_page, e.g. to write pages one at a
/// time without holding the whole atlas). Same errors as pack_atlas; options.progress is
/// not called.
MeshColorAtlas place_atlas(const MeshColors& colors, const AtlasOptions& options = {});

/// Fills page `page` of level `level` of a placed atlas into `texels` (resized to
/// atlas.page_values(level) floats, rows bottom-up) from `level_colors`, the mesh colors of
/// that level (the colors for level 0, downsample() of the level above for the next:
/// build_mip_chain). `range` as AtlasOptions::range (automatic follows level_colors' type).
/// Throws Error when level_colors' block resolutions are not those of the level. TBB,
/// bit-identical for any thread count.
void fill_atlas_page(const MeshColors& level_colors, const MeshColorAtlas& atlas, uint32_t level,
                     uint32_t page, std::vector<float>& texels,
                     TexelRange range = TexelRange::automatic);

/// Rows [first_row, first_row + rows) of that page alone (texels resized to
/// width(level) * rows * channels floats, rows bottom-up): the same values, row for row, as
/// fill_atlas_page's, in a buffer the band's size (e.g. to upload a page band by band
/// without holding its floats). Blocks that cross the band's edges are evaluated whole,
/// so bands of fewer rows than the blocks are tall cost more. Errors as fill_atlas_page's,
/// and for rows beyond the page.
void fill_atlas_rows(const MeshColors& level_colors, const MeshColorAtlas& atlas, uint32_t level,
                     uint32_t page, uint32_t first_row, uint32_t rows, std::vector<float>& texels,
                     TexelRange range = TexelRange::automatic);

/// What a GPU's bilinear filter returns at level `level` for face point p, emulated in
/// software (normalised coordinate t_l / size_l, texel centres at +0.5, clamp to the
/// level's edges, full-precision weights): for tests and the reference renderer. Writes
/// channels floats. Throws Error for a level out of range.
void sample_atlas(const MeshColorAtlas& atlas, const FacePoint& p, uint32_t level, float* out);

/// Page `page` of level `level` as an 8-bit-ready float image: width x height x channels,
/// rows top-down (for image files; AtlasLevel rows are bottom-up for OpenGL). Throws Error
/// for a level or page out of range.
std::vector<float> level_top_down(const MeshColorAtlas& atlas, uint32_t level, uint32_t page = 0);
/// The same from one page's texels (width x height x channels floats, rows bottom-up).
std::vector<float> rows_top_down(const float* texels, uint32_t width, uint32_t height,
                                 uint32_t channels);

}  // namespace meshcolors::atlas
