// Shelf packing: strips of equal block resolution B go onto shelves B + 1 texels high,
// left to right; a strip that does not fit in what is left of a shelf is cut there (the cut
// costs one column) and goes on in the next shelf. Every position is kept as a pair
// (s, d): s sums block resolutions (it scales by 1/2^l), d counts shelves and strip pieces
// (one extra texel each; it does not scale), so every block origin is origin_s / 2^l +
// origin_d at every level. The width of level l is the widest shelf at that level,
// max (s / 2^l + d). A few shelf widths are tried; the smallest level-0 texture wins.

#include <algorithm>
#include <cmath>

#include "block_geometry.hpp"

namespace meshcolors::atlas::detail {

namespace {

struct Result {
    uint64_t texels = 0;
    uint32_t pieces = 0;
    std::vector<std::pair<uint64_t, uint64_t>> shelf_width;  // (s, d) of every shelf
    uint64_t height_s = 0, height_d = 0;
    uint64_t width(uint32_t level) const {
        uint64_t w = 0;
        for (const auto& [s, d] : shelf_width) w = std::max(w, (s >> level) + d);
        return w;
    }
};

// Packs at shelf width W (>= largest B + 1); writes placements when `placement` is set.
Result pack_at(const std::vector<Node>& nodes, const std::vector<Strip>& strips,
               const std::vector<uint32_t>& order, uint32_t W, std::vector<Placement>* placement) {
    Result r;
    uint64_t y_s = 0, y_d = 0;
    uint32_t group_B = 0;
    bool open = false;
    uint64_t cs = 0, cd = 0, shelf_s = 0, shelf_d = 0;
    for (uint32_t si : order) {
        const Strip& strip = strips[si];
        const uint32_t B = nodes[strip.nodes[0]].resolution;
        if (B != group_B) {  // every resolution starts its own shelves
            open = false;
            group_B = B;
        }
        size_t k = 0;
        while (k < strip.nodes.size()) {
            if (!open) {
                r.shelf_width.push_back({0, 0});
                shelf_s = y_s;
                shelf_d = y_d;
                y_s += B;
                y_d += 1;
                cs = cd = 0;
                open = true;
            }
            // As many nodes as fit: a piece is 1 + sum of (B + extra) texels wide.
            uint64_t used = cs + cd + 1;
            size_t take = 0;
            while (k + take < strip.nodes.size() &&
                   used + B + extra_width(nodes[strip.nodes[k + take]]) <= W) {
                used += B + extra_width(nodes[strip.nodes[k + take]]);
                ++take;
            }
            if (take == 0) {
                open = false;
                continue;
            }
            for (size_t q = 0; q < take; ++q) {
                if (placement) {
                    Placement& p = (*placement)[strip.nodes[k + q]];
                    p.origin_s = glm::uvec2(uint32_t(cs), uint32_t(shelf_s));
                    p.origin_d = glm::uvec2(uint32_t(cd), uint32_t(shelf_d));
                    p.transform = strip.transforms[k + q];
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
    r.height_s = y_s;
    r.height_d = y_d;
    r.texels = r.width(0) * (y_s + y_d);
    return r;
}

}  // namespace

uint32_t pack_shelves(const std::vector<Node>& nodes, const std::vector<Strip>& strips,
                      uint32_t max_width, uint32_t num_levels, std::vector<Placement>& placement,
                      std::vector<glm::uvec2>& level_size) {
    placement.assign(nodes.size(), Placement{});
    level_size.assign(num_levels, glm::uvec2(0));
    if (strips.empty()) return 0;
    // Largest resolution first; within one resolution, longest strips first.
    std::vector<uint32_t> order(strips.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    auto res = [&](uint32_t i) { return nodes[strips[i].nodes[0]].resolution; };
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (res(a) != res(b)) return res(a) > res(b);
        return strips[a].nodes.size() > strips[b].nodes.size();
    });
    uint32_t min_width = 0;  // the widest node (pack_atlas checked it fits max_width)
    for (const Node& n : nodes) min_width = std::max(min_width, n.resolution + 1 + extra_width(n));

    // Candidate widths: the limit, and for each resolution's total strip width a few
    // divisions into k shelves (with room for the cuts).
    std::vector<uint32_t> candidates = {max_width};
    {
        std::vector<std::pair<uint32_t, uint64_t>> groups;  // (B, total width)
        for (uint32_t si : order) {
            const uint32_t B = res(si);
            if (groups.empty() || groups.back().first != B) groups.push_back({B, 0});
            groups.back().second += strip_width(nodes, strips[si]);
        }
        for (const auto& [B, total] : groups) {
            const uint64_t fewest = (total + max_width - 1) / max_width;  // shelves at least
            for (uint64_t k = std::max<uint64_t>(1, fewest); k < fewest + 12; ++k) {
                for (uint64_t slack : {uint64_t(0), uint64_t(B + 1), uint64_t(2 * (B + 1))}) {
                    const uint64_t w = (total + k - 1) / k + slack;
                    if (w >= min_width && w <= max_width) candidates.push_back(uint32_t(w));
                }
            }
        }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    uint32_t best_w = max_width;
    uint64_t best_texels = ~uint64_t(0);
    for (uint32_t w : candidates) {
        const Result r = pack_at(nodes, strips, order, w, nullptr);
        if (r.texels < best_texels) {
            best_texels = r.texels;
            best_w = w;
        }
    }
    const Result r = pack_at(nodes, strips, order, best_w, &placement);
    for (uint32_t l = 0; l < num_levels; ++l)
        level_size[l] = glm::uvec2(uint32_t(r.width(l)), uint32_t((r.height_s >> l) + r.height_d));
    return r.pieces;
}

}  // namespace meshcolors::atlas::detail
