// Shelf packing: strips and ribbons of equal block resolution B and equal rows h go onto
// shelves h B + 1 texels high, left to right; one that does not fit in what is left of a
// shelf is cut there, between two columns (the cut costs one column), and goes on in the
// next shelf. Every position is kept as a pair
// (s, d): s sums block resolutions (it scales by 1/2^l), d counts shelves and strip pieces
// (one extra texel each; it does not scale), so every block origin is origin_s / 2^l +
// origin_d at every level. The width of level l is the widest shelf at that level,
// max (s / 2^l + d). A few shelf widths are tried; the smallest level-0 texture wins.
//
// Pages: with a height limit, a shelf that would rise above it opens the next page (its
// (s, d) height starts again at 0). All pages of a level share one size: the widest shelf
// and the highest page at that level.

#include <algorithm>
#include <cmath>

#include "block_geometry.hpp"

namespace meshcolors::atlas::detail {

namespace {

// Packings of at most this many nodes try every shelf width in a range (pack_shelves).
constexpr size_t kEveryWidthNodes = 2048;

struct Result {
    uint64_t texels = 0;  // of all pages
    uint32_t pieces = 0;
    std::vector<std::pair<uint64_t, uint64_t>> shelf_width;  // (s, d) of every shelf
    std::vector<std::pair<uint64_t, uint64_t>> page_height;  // (s, d) of every page
    uint64_t width(uint32_t level) const {
        uint64_t w = 0;
        for (const auto& [s, d] : shelf_width) w = std::max(w, (s >> level) + d);
        return w;
    }
    uint64_t height(uint32_t level) const {
        uint64_t h = 0;
        for (const auto& [s, d] : page_height) h = std::max(h, (s >> level) + d);
        return h;
    }
    uint32_t pages() const { return uint32_t(page_height.size()); }
};

// Packs at shelf width W (>= largest B + 1), pages at most H high (0: one page); writes
// placements when `placement` is set. With `mixed`, a shelf also takes the lower ribbons of
// its resolution that follow (bottom aligned, the texels above them unused) instead of
// closing.
Result pack_at(const std::vector<Node>& nodes, const std::vector<Strip>& strips,
               const std::vector<uint32_t>& order, uint32_t W, uint32_t H, bool mixed,
               std::vector<Placement>* placement) {
    Result r;
    uint64_t y_s = 0, y_d = 0;
    uint32_t page = 0;
    uint32_t group_B = 0, group_rows = 0;
    bool open = false;
    uint64_t cs = 0, cd = 0, shelf_s = 0, shelf_d = 0;
    for (uint32_t si : order) {
        const Strip& strip = strips[si];
        const uint32_t B = nodes[strip.nodes[0]].resolution;
        const size_t columns = strip.columns();
        if (B != group_B || (strip.rows != group_rows && !mixed)) {
            open = false;  // each resolution (and each number of rows) its own shelves
            group_B = B;
            group_rows = strip.rows;
        }
        size_t k = 0;
        while (k < columns) {
            if (!open) {
                // A shelf h B + 1 high at level 0; above the page's height it opens a page.
                if (H != 0 && y_s + y_d > 0 && y_s + y_d + uint64_t(strip.rows) * B + 1 > H) {
                    r.page_height.push_back({y_s, y_d});
                    y_s = y_d = 0;
                    ++page;
                }
                r.shelf_width.push_back({0, 0});
                shelf_s = y_s;
                shelf_d = y_d;
                y_s += uint64_t(strip.rows) * B;
                y_d += 1;
                group_rows = strip.rows;
                cs = cd = 0;
                open = true;
            }
            // As many columns as fit: a piece is 1 + sum of (B + extra) texels wide.
            uint64_t used = cs + cd + 1;
            size_t take = 0;
            while (k + take < columns &&
                   used + B + extra_width(nodes[strip.nodes[k + take]]) <= W) {
                used += B + extra_width(nodes[strip.nodes[k + take]]);
                ++take;
            }
            if (take == 0) {
                open = false;
                continue;
            }
            for (size_t q = 0; q < take; ++q) {
                for (uint32_t row = 0; placement && row < strip.rows; ++row) {
                    const size_t i = row * columns + k + q;
                    Placement& p = (*placement)[strip.nodes[i]];
                    p.origin_s = glm::uvec2(uint32_t(cs), uint32_t(shelf_s + uint64_t(row) * B));
                    p.origin_d = glm::uvec2(uint32_t(cd), uint32_t(shelf_d));
                    p.transform = strip.transforms[i];
                    p.page = page;
                }
                cs += B;
                cd += extra_width(nodes[strip.nodes[k + q]]);
            }
            cd += 1;
            r.shelf_width.back() = {cs, cd};
            k += take;
            ++r.pieces;
        }
    }
    r.page_height.push_back({y_s, y_d});
    r.texels = r.width(0) * r.height(0) * r.pages();
    return r;
}

}  // namespace

uint32_t pack_shelves(const std::vector<Node>& nodes, const std::vector<Strip>& strips,
                      uint32_t max_width, uint32_t max_height, uint32_t num_levels,
                      std::vector<Placement>& placement, std::vector<glm::uvec2>& level_size,
                      uint32_t& pages) {
    placement.assign(nodes.size(), Placement{});
    level_size.assign(num_levels, glm::uvec2(0));
    pages = 1;
    if (strips.empty()) return 0;
    // Largest resolution first; within one resolution, most rows first, then longest first.
    std::vector<uint32_t> order(strips.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    auto res = [&](uint32_t i) { return nodes[strips[i].nodes[0]].resolution; };
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (res(a) != res(b)) return res(a) > res(b);
        if (strips[a].rows != strips[b].rows) return strips[a].rows > strips[b].rows;
        return strips[a].columns() > strips[b].columns();
    });
    uint32_t min_width = 0;  // the widest node (pack_atlas checked it fits max_width)
    for (const Node& n : nodes) min_width = std::max(min_width, n.resolution + 1 + extra_width(n));

    // Candidate widths: the limit, and for each resolution's total strip width a few
    // divisions into k shelves (with room for the cuts).
    std::vector<uint32_t> candidates = {max_width};
    {
        struct Group {
            uint32_t B, rows;
            uint64_t total;  // width of all its strips
        };
        std::vector<Group> groups;  // per (B, rows), and per B alone (rows 0: mixed shelves)
        for (uint32_t si : order) {
            const uint32_t B = res(si), rows = strips[si].rows;
            if (groups.empty() || groups.back().B != B || groups.back().rows != rows)
                groups.push_back({B, rows, 0});
            groups.back().total += strip_width(nodes, strips[si]);
        }
        for (uint32_t si : order) {  // strips of one B are consecutive in `order`
            const uint32_t B = res(si);
            if (groups.back().rows != 0 || groups.back().B != B) groups.push_back({B, 0, 0});
            groups.back().total += strip_width(nodes, strips[si]);
        }
        for (const auto& [B, rows, total] : groups) {
            const uint64_t fewest = (total + max_width - 1) / max_width;  // shelves at least
            for (uint64_t k = std::max<uint64_t>(1, fewest); k < fewest + 12; ++k) {
                for (uint64_t slack : {uint64_t(0), uint64_t(B + 1), uint64_t(2 * (B + 1))}) {
                    const uint64_t w = (total + k - 1) / k + slack;
                    if (w >= min_width && w <= max_width) candidates.push_back(uint32_t(w));
                }
            }
        }
    }
    // Small packings (few nodes) try every width from the widest node up to twice the
    // side of a square of the strips' texels: a few texels of width can decide a shelf.
    if (nodes.size() <= kEveryWidthNodes) {
        const uint64_t area = strips_texels(nodes, strips);
        const uint64_t widest =
            std::min<uint64_t>(max_width, 2 * uint64_t(std::ceil(std::sqrt(double(area)))));
        for (uint64_t w = min_width; w <= widest; ++w) candidates.push_back(uint32_t(w));
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    // The fewest pages, then the fewest texels wins, among the packings at most max_width
    // high where there are any (tall, narrow ribbons would otherwise win with one narrow,
    // very high texture). Without pages (max_height 0) every packing has one page; with
    // them, a packing that fits one page is chosen exactly as without pages.
    uint32_t best_w = max_width, best_pages = ~0u;
    bool best_mixed = false, best_fits = false;
    uint64_t best_texels = ~uint64_t(0);
    for (uint32_t w : candidates) {
        for (bool mixed : {false, true}) {
            const Result r = pack_at(nodes, strips, order, w, max_height, mixed, nullptr);
            const bool fits = r.pages() > 1 || r.height(0) <= max_width;
            if (r.pages() < best_pages || (r.pages() == best_pages && fits && !best_fits) ||
                (r.pages() == best_pages && fits == best_fits && r.texels < best_texels)) {
                best_texels = r.texels;
                best_w = w;
                best_mixed = mixed;
                best_fits = fits;
                best_pages = r.pages();
            }
        }
    }
    const Result r = pack_at(nodes, strips, order, best_w, max_height, best_mixed, &placement);
    for (uint32_t l = 0; l < num_levels; ++l)
        level_size[l] = glm::uvec2(uint32_t(r.width(l)), uint32_t(r.height(l)));
    pages = r.pages();
    return r.pieces;
}

}  // namespace meshcolors::atlas::detail
