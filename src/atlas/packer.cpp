// pack_atlas: blocks, triangle pairs, strips and ribbons, shelves (level-0 placement, shared by
// every level), then one texture per mip level filled from that level's mesh colors.

#include <algorithm>
#include <string>

#include "block_geometry.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/mipmap.hpp"

namespace meshcolors::atlas {

namespace {

bool is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

uint32_t log2_floor(uint32_t x) {
    uint32_t l = 0;
    while (x >>= 1) ++l;
    return l;
}

[[noreturn]] void fail(const std::string& message) {
    throw Error(ErrorCode::invalid_argument, "pack_atlas: " + message);
}

void check_power_of_two(const ColorLayout& layout) {
    const Topology& t = layout.topology();
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (!is_pow2(layout.face_resolution(f)))
            fail("face " + std::to_string(f) + " has resolution " +
                 std::to_string(layout.face_resolution(f)) +
                 ": mesh color textures need powers of two");
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        if (is_pow2(layout.edge_resolution(e))) continue;
        const auto faces = t.edge_faces(e);
        fail("edge " + std::to_string(e) +
             (faces.size() ? " (of face " + std::to_string(faces[0].face) + ")" : std::string()) +
             " has resolution " + std::to_string(layout.edge_resolution(e)) +
             ": mesh color textures need powers of two");
    }
}

bool unit_range(TexelRange range, ColorType type) {
    return range == TexelRange::unit || (range == TexelRange::automatic && type == ColorType::u8);
}

}  // namespace

MeshColorAtlas place_atlas(const MeshColors& colors, const AtlasOptions& options) {
    using namespace detail;
    const ColorLayout& layout = colors.layout();
    check_power_of_two(layout);
    MeshColorAtlas atlas;
    atlas.channels = colors.channels();

    const bool unit = unit_range(options.range, colors.type());
    // Pages: shelves (and ribbons) at most max_height high; without, ribbons at most
    // max_width high and one page.
    const uint32_t max_height = options.max_height;
    const uint32_t ribbon_height =
        max_height == 0 ? options.max_width : std::min(options.max_width, max_height);
    bool triangles = false;
    for (uint32_t f = 0; f < layout.topology().num_faces() && !triangles; ++f)
        triangles = layout.face_shape(f) == FaceShape::triangle;

    // One placement per triangle pairing seed (one seed without triangles), each with
    // ribbons and with one-row strips; the smallest level-0 texture wins (ties: the first).
    uint32_t num_levels = 0;
    std::vector<glm::uvec2> level_size;
    uint64_t best_texels = ~uint64_t(0);
    uint32_t best_pages = ~0u;
    for (const PairingSeed seed : kPairingSeeds) {
        if (!triangles && seed != PairingSeed::none) continue;
        std::vector<AtlasBlock> blocks;
        std::vector<uint32_t> face_block;
        std::vector<Node> nodes;
        const uint32_t num_segments = build_blocks(colors, unit, seed, blocks, face_block, nodes);

        // How many levels every block allows: B / 2^l >= 1 for all of them.
        uint32_t max_levels = 0;
        uint32_t limiting = kInvalidIndex;
        for (const AtlasBlock& b : blocks) {
            const uint32_t block_width =
                b.resolution + 1 + (b.twin != kInvalidIndex ? kTwinOffset : 0);
            if (block_width > options.max_width)
                fail("face " + std::to_string(b.face) + " needs a block of " +
                     std::to_string(block_width) + " texels, wider than max_width " +
                     std::to_string(options.max_width));
            if (max_height != 0 && b.resolution + 1 > max_height)
                fail("face " + std::to_string(b.face) + " needs a block of " +
                     std::to_string(b.resolution + 1) + " texels, higher than max_height " +
                     std::to_string(max_height));
            const uint32_t l = log2_floor(b.resolution) + 1;
            if (limiting == kInvalidIndex || l < max_levels) {
                max_levels = l;
                limiting = b.face;
            }
        }
        num_levels = max_levels;
        if (options.levels > 0) {
            if (options.levels > max_levels)
                fail(std::to_string(options.levels) + " levels requested, but face " +
                     std::to_string(limiting) + " (block resolution " +
                     std::to_string(blocks[face_block[limiting]].resolution) + ") allows only " +
                     std::to_string(max_levels));
            num_levels = options.levels;
        }

        // Ribbons, and one-row strips: on small cages ribbons of many heights can leave more
        // of their shelves empty than they save.
        // Shelves for `strips`; keeps them when the smallest yet (the fewest pages, then
        // the fewest texels). Returns its texels (of all pages).
        auto try_shelves = [&](const std::vector<Strip>& strips) -> uint64_t {
            std::vector<Placement> placement;
            std::vector<glm::uvec2> sizes;
            uint32_t pages = 1;
            const uint32_t pieces = pack_shelves(nodes, strips, options.max_width, max_height,
                                                 num_levels, placement, sizes, pages);
            const uint64_t texels = sizes.empty() ? 0 : uint64_t(sizes[0].x) * sizes[0].y * pages;
            if (pages > best_pages || (pages == best_pages && texels >= best_texels)) return texels;
            best_texels = texels;
            best_pages = pages;
            level_size = std::move(sizes);
            atlas.strips = pieces;
            atlas.pages = pages;
            for (uint32_t n = 0; n < nodes.size(); ++n) {
                for (uint32_t k = 0; k < nodes[n].block_count; ++k) {
                    AtlasBlock& b = blocks[nodes[n].block[k]];
                    const Placement p = block_placement(nodes[n], placement[n], k);
                    b.origin_s = p.origin_s;
                    b.origin_d = p.origin_d;
                    b.page = p.page;
                    set_transform(b, p.transform);
                }
            }
            atlas.blocks = blocks;
            atlas.face_block = face_block;
            return texels;
        };
        auto try_placement = [&](uint32_t max_rows) {
            const std::vector<Strip> ribbons =
                build_strips(nodes, num_segments, options.share_edges, max_rows, ribbon_height);
            const uint64_t texels = try_shelves(ribbons);
            // Ribbons cut to at most 2, 3 or 4 rows: fewer heights can fill shelves better,
            // where shelves leave more than 1% of the ribbons' own texels empty.
            const uint64_t area = strips_texels(nodes, ribbons);
            if (max_rows == 1 || texels * 100 <= area * 101) return;
            for (uint32_t cut : {2u, 3u, 4u}) try_shelves(cut_rows(ribbons, cut));
        };
        try_placement(options.max_rows);
        // One-row strips store each node in at least B (B + 1) texels (twins: (B + 4)
        // (B + 1)); skip them where the ribbons already need fewer texels than that.
        uint64_t strip_floor = 0;
        for (const Node& n : nodes)
            strip_floor += uint64_t(n.resolution + extra_width(n)) * (n.resolution + 1);
        if (options.max_rows != 1 && best_texels > strip_floor) try_placement(1);
    }

    if (atlas.pages > kMaxPages)
        fail("the atlas needs " + std::to_string(atlas.pages) + " pages of " +
             std::to_string(level_size[0].x) + "x" + std::to_string(level_size[0].y) +
             " texels, more than " + std::to_string(kMaxPages) + " (raise max_height)");
    // Level sizes and statistics; the texels stay empty (fill_atlas_page).
    const ColorLayout* level_layout = &layout;
    ColorLayout coarser;
    for (uint32_t l = 0; l < num_levels; ++l) {
        if (l > 0) coarser = downsample_layout(*level_layout);
        if (l > 0) level_layout = &coarser;
        AtlasLevel out;
        out.width = level_size[l].x;
        out.height = level_size[l].y;
        AtlasLevelStats s;
        s.width = out.width;
        s.height = out.height;
        s.texels = uint64_t(out.width) * out.height * atlas.pages;
        s.unique_colors = level_layout->num_colors();
        s.waste = s.texels ? 1.0 - double(s.unique_colors) / double(s.texels) : 0.0;
        atlas.levels.push_back(std::move(out));
        atlas.stats.push_back(s);
    }
    return atlas;
}

void fill_atlas_rows(const MeshColors& level_colors, const MeshColorAtlas& atlas, uint32_t level,
                     uint32_t page, uint32_t first_row, uint32_t rows, std::vector<float>& texels,
                     TexelRange range) {
    using namespace detail;
    if (level >= atlas.levels.size() || page >= atlas.pages)
        fail("fill_atlas_page: level " + std::to_string(level) + " page " + std::to_string(page) +
             " of an atlas of " + std::to_string(atlas.levels.size()) + " levels and " +
             std::to_string(atlas.pages) + " pages");
    const AtlasLevel& L = atlas.levels[level];
    if (uint64_t(first_row) + rows > L.height)
        fail("fill_atlas_page: rows " + std::to_string(first_row) + " to " +
             std::to_string(uint64_t(first_row) + rows) + " of level " + std::to_string(level) +
             ", whose pages have " + std::to_string(L.height));
    // The level's own block resolutions must be B / 2^l (they are, for power-of-two
    // resolutions with B / 2^l >= 1); checked because the coordinates rely on it.
    const ColorLayout& layout = level_colors.layout();
    if (layout.topology().num_faces() != atlas.face_block.size())
        fail("fill_atlas_page: colors on " + std::to_string(layout.topology().num_faces()) +
             " faces for an atlas of " + std::to_string(atlas.face_block.size()));
    for (const AtlasBlock& b : atlas.blocks)
        if (block_resolution(layout, b.face, b.sub) != (b.resolution >> level))
            throw Error(ErrorCode::unsupported,
                        "pack_atlas: face " + std::to_string(b.face) + " has block resolution " +
                            std::to_string(block_resolution(layout, b.face, b.sub)) +
                            " at mip level " + std::to_string(level) + ", not " +
                            std::to_string(b.resolution >> level));
    fill_level(level_colors, atlas.blocks, level, page, unit_range(range, level_colors.type()),
               L.width, first_row, rows, texels);
}

void fill_atlas_page(const MeshColors& level_colors, const MeshColorAtlas& atlas, uint32_t level,
                     uint32_t page, std::vector<float>& texels, TexelRange range) {
    const uint32_t rows = level < atlas.levels.size() ? atlas.levels[level].height : 0;
    fill_atlas_rows(level_colors, atlas, level, page, 0, rows, texels, range);
}

MeshColorAtlas pack_atlas(const MeshColors& colors, const AtlasOptions& options) {
    MeshColorAtlas atlas = place_atlas(colors, options);
    const uint32_t num_levels = uint32_t(atlas.levels.size());
    uint64_t all_texels = 0, filled = 0;
    for (const AtlasLevelStats& s : atlas.stats) all_texels += s.texels;
    auto report = [&] {
        if (options.progress && !options.progress(filled, all_texels))
            throw Error(ErrorCode::cancelled, "packing cancelled");
    };
    report();
    MeshColors coarser;
    std::vector<float> page;
    for (uint32_t l = 0; l < num_levels; ++l) {
        if (l == 1)
            coarser = downsample(colors);
        else if (l > 1)
            coarser = downsample(coarser);
        const MeshColors& level = l == 0 ? colors : coarser;
        AtlasLevel& out = atlas.levels[l];
        if (atlas.pages == 1) {
            fill_atlas_page(level, atlas, l, 0, out.texels, options.range);
        } else {
            out.texels.reserve(atlas.page_values(l) * atlas.pages);
            for (uint32_t p = 0; p < atlas.pages; ++p) {
                fill_atlas_page(level, atlas, l, p, page, options.range);
                out.texels.insert(out.texels.end(), page.begin(), page.end());
            }
        }
        filled += atlas.stats[l].texels;
        report();
    }
    return atlas;
}

}  // namespace meshcolors::atlas
