#pragma once
// Internal to the atlas layer: the square blocks the packer places, how their canonical
// parameters map onto faces and texels, and the steps of pack_atlas (one source each).
//
// Canonical frame of a block: (X, Y) in [0, 1]^2, corners numbered 0 (0,0), 1 (1,0),
// 2 (1,1), 3 (0,1); side s joins corners s and s+1 (0: bottom, 1: right, 2: top, 3: left).
// A transform (3 bits: transpose, mirror_x, mirror_y) maps the canonical frame onto the
// block's texels (AtlasBlock).

#include <array>
#include <cstdint>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"

namespace meshcolors::atlas::detail {

constexpr uint8_t kTranspose = 1, kMirrorX = 2, kMirrorY = 4;

/// A packing unit: a quad, a sub-face, a triangle pair, a lone triangle or twin lone
/// triangles.
struct Node {
    uint32_t resolution = 1;  // B
    /// Its AtlasBlocks: one, or two for a triangle pair (both get the node's placement) or
    /// twins (block[1] turned half a turn, kTwinOffset texels to the right: block_placement).
    std::array<uint32_t, 2> block{{0, 0}};
    uint32_t block_count = 1;
    /// Twins: two lone triangles without a common edge in one rectangle kTwinOffset texels
    /// wider than B + 1, each with its own interpolated texels. Never transposed (the
    /// rectangle keeps its height B + 1); only its left and right sides are shared.
    bool twins = false;
    /// Point keys (vertex, edge midpoint or face centroid) at the canonical corners; equal
    /// keys are the same point of the cage.
    std::array<uint64_t, 4> corner{};
    /// Segment shared with other blocks along canonical side s, or kInvalidIndex.
    std::array<uint32_t, 4> segment{};
};

/// Where the packer put a node.
struct Placement {
    glm::uvec2 origin_s{0}, origin_d{0};
    uint8_t transform = 0;
    uint32_t page = 0;
};

/// Twins: the second triangle's staircase starts this many texels (at every level) to the
/// right of the first's: one column for each triangle's interpolated texels and one so that
/// the two never touch (B + 4 texels wide in all).
constexpr uint32_t kTwinOffset = 3;
/// Extra level-independent width of a node beyond B + 1 texels.
inline uint32_t extra_width(const Node& n) { return n.twins ? kTwinOffset : 0; }
/// The placement of block k (0 or 1) of a node placed at p (for twins: the first triangle
/// on the left unless mirrored, the second half a turn from the node's transform).
Placement block_placement(const Node& n, const Placement& p, uint32_t k);

/// Final corner (0..3) that canonical corner c lands on under transform t.
int final_corner(uint8_t t, int c);
/// Canonical corner that lands on final corner f under transform t.
int canonical_corner(uint8_t t, int f);

uint8_t transform_of(const AtlasBlock& b);
void set_transform(AtlasBlock& b, uint8_t t);

/// Canonical (X, Y) of face parameters (u, v) of block b (its half, for triangles).
void face_to_canonical(const AtlasBlock& b, float u, float v, float& X, float& Y);
/// Face point at canonical lattice point (i, j) of a block of resolution B (exact: dyadic).
FacePoint lattice_point(const AtlasBlock& b, uint32_t i, uint32_t j, uint32_t B);

/// Texel-space position of face point p at `level` (ts / 2^l + td), in double: the
/// sampler's reference precision (MeshColorAtlas::coordinate is the float version).
void texel_position(const MeshColorAtlas& atlas, const FacePoint& p, uint32_t level, double& x,
                    double& y);

/// Block resolution of face f / sub-face sub: max(lattice resolution, edge resolutions
/// along its sides).
uint32_t block_resolution(const ColorLayout& layout, uint32_t f, uint32_t sub);

/// How triangle pairing starts, before greedy matching and augmenting paths complete it.
enum class PairingSeed : uint8_t {
    none,         ///< greedy only (fewest free neighbours first)
    grid,         ///< grown pair by pair so that pairs continue a regular grid
    consecutive,  ///< faces 2i and 2i + 1 where they share an edge (quads triangulated in order)
};
constexpr PairingSeed kPairingSeeds[] = {PairingSeed::grid, PairingSeed::consecutive,
                                         PairingSeed::none};

/// Blocks (in face order, sub-faces in order) and the nodes that hold them; lone triangles
/// of equal block resolution become twins, two per node. Returns the number of segment ids
/// the nodes use.
/// With unit_range, a lone triangle's diagonal is the edge whose interpolated texels leave
/// [0, 1] least (at level 0), so that the fewest colors next to it need shifting.
uint32_t build_blocks(const MeshColors& colors, bool unit_range, PairingSeed seed,
                      std::vector<AtlasBlock>& blocks, std::vector<uint32_t>& face_block,
                      std::vector<Node>& nodes);

/// Triangle pairing: partner[t] for every face (kInvalidIndex: none or not a triangle),
/// and across which edge of t (partner_edge[t]). Seeded (see PairingSeed), then a greedy
/// maximal matching, fewest free neighbours first, then bounded augmenting paths.
void pair_triangles(const ColorLayout& layout, const std::vector<uint32_t>& tri_resolution,
                    PairingSeed seed, std::vector<uint32_t>& partner,
                    std::vector<uint8_t>& partner_edge);

/// A strip or ribbon: a rectangle of `rows` x columns nodes, row-major with row 0 at the
/// bottom. Side by side, each node's right column is the next one's left column; stacked,
/// each node's top row is the bottom row of the node above (rows > 1: every node of the
/// rectangle is one of the four around each shared corner, so corner texels agree too).
/// Twins only ever lie in one-row strips (their top and bottom are not shared).
struct Strip {
    std::vector<uint32_t> nodes;
    std::vector<uint8_t> transforms;
    uint32_t rows = 1;
    size_t columns() const { return nodes.size() / rows; }
};
/// Level-0 width of a strip in one piece: 1 + sum over its columns of B + extra_width.
inline uint64_t strip_width(const std::vector<Node>& nodes, const Strip& strip) {
    uint64_t width = 1;
    for (size_t c = 0; c < strip.columns(); ++c)
        width += nodes[strip.nodes[c]].resolution + extra_width(nodes[strip.nodes[c]]);
    return width;
}
/// Level-0 height of a strip: rows B + 1.
inline uint64_t strip_height(const std::vector<Node>& nodes, const Strip& strip) {
    return uint64_t(strip.rows) * nodes[strip.nodes[0]].resolution + 1;
}
/// Level-0 texels of strips and ribbons, each in one piece: sum of width x height.
inline uint64_t strips_texels(const std::vector<Node>& nodes, const std::vector<Strip>& strips) {
    uint64_t texels = 0;
    for (const Strip& st : strips) texels += strip_width(nodes, st) * strip_height(nodes, st);
    return texels;
}
/// Chains nodes into strips across shared segments of equal block resolution, and stacks
/// strips into ribbons where the nodes form a regular grid (four nodes around every shared
/// corner), at most max_rows rows (0: no limit) and at most max_height texels high.
std::vector<Strip> build_strips(const std::vector<Node>& nodes, uint32_t num_segments,
                                bool share_edges, uint32_t max_rows, uint32_t max_height);

/// The strips with every ribbon of more than max_rows rows cut between its rows into
/// ribbons of max_rows rows (the last one keeps the rest): each cut costs one texel row,
/// and fewer different heights can fill shelves better.
std::vector<Strip> cut_rows(const std::vector<Strip>& strips, uint32_t max_rows);

/// Shelf packing of strips and ribbons (cut between columns where a shelf is full) into
/// at most max_width level-0 texels, on pages at most max_height high (0: one page of any
/// height); a shelf holds ribbons of one resolution and one number of rows. Fills the
/// placement of every node, the size of every level (each page's) and the number of
/// pages. Returns the number of strip pieces.
uint32_t pack_shelves(const std::vector<Node>& nodes, const std::vector<Strip>& strips,
                      uint32_t max_width, uint32_t max_height, uint32_t num_levels,
                      std::vector<Placement>& placement, std::vector<glm::uvec2>& level_size,
                      uint32_t& pages);

/// Fills rows [first_row, first_row + rows) of page `page` of level `level` (width x rows
/// x C floats, rows bottom-up) from that level's mesh colors: the blocks on that page that
/// reach those rows. The texels are those of the whole page's fill, row for row.
void fill_level(const MeshColors& colors, const std::vector<AtlasBlock>& blocks, uint32_t level,
                uint32_t page, bool unit_range, uint32_t width, uint32_t first_row, uint32_t rows,
                std::vector<float>& texels);

}  // namespace meshcolors::atlas::detail
