// Strips: blocks chained side by side so that each block's right texel column is the next
// block's left column (the shared segment's colors, stored once). A strip enters a block
// through one side and leaves through the opposite side (quads: opposite edges; sub-faces:
// from half an edge to a spoke; triangle pairs: from one triangle's edge to the other's),
// transposing and mirroring each block so the shared segment runs in the same direction.
// Greedy: starts from the blocks with the fewest shareable sides, tries both axes of the
// start block and keeps the longer strip. O(blocks).

#include <algorithm>
#include <numeric>
#include <random>

#include "block_geometry.hpp"

namespace meshcolors::atlas::detail {

namespace {

// Components of at most this many blocks try several strip layouts.
constexpr size_t kTrialComponent = 2048;

// Canonical side joining canonical corners a and b (adjacent).
int side_between(int a, int b) { return b == (a + 1) % 4 ? a : b; }

struct StripBuilder {
    const std::vector<Node>& nodes;
    std::vector<uint32_t> seg_offset, seg_nodes;
    std::vector<uint32_t> mark;  // 0 free, kDone placed, else a trial stamp
    static constexpr uint32_t kDone = 0xffffffffu;

    StripBuilder(const std::vector<Node>& n, uint32_t num_segments) : nodes(n) {
        seg_offset.assign(size_t(num_segments) + 1, 0);
        for (const Node& node : nodes)
            for (uint32_t s : node.segment)
                if (s != kInvalidIndex) ++seg_offset[s + 1];
        std::partial_sum(seg_offset.begin(), seg_offset.end(), seg_offset.begin());
        seg_nodes.resize(seg_offset.back());
        std::vector<uint32_t> fill(seg_offset.begin(), seg_offset.end() - 1);
        for (uint32_t i = 0; i < nodes.size(); ++i)
            for (uint32_t s : nodes[i].segment)
                if (s != kInvalidIndex) seg_nodes[fill[s]++] = i;
        mark.assign(nodes.size(), 0);
    }

    // The node to the right of node n placed with transform t, and its transform.
    bool next(uint32_t n, uint8_t t, uint32_t stamp, uint32_t& m_out, uint8_t& t_out) const {
        const Node& a = nodes[n];
        const int cb = canonical_corner(t, 1), ct = canonical_corner(t, 2);
        const uint32_t seg = a.segment[side_between(cb, ct)];
        if (seg == kInvalidIndex) return false;
        const uint64_t bottom = a.corner[cb], top = a.corner[ct];
        for (uint32_t k = seg_offset[seg]; k < seg_offset[seg + 1]; ++k) {
            const uint32_t m = seg_nodes[k];
            if (m == n || mark[m] == kDone || mark[m] == stamp) continue;
            const Node& b = nodes[m];
            if (b.resolution != a.resolution) continue;
            for (uint8_t u = 0; u < 8; ++u) {
                if (b.twins && (u & kTranspose)) continue;  // twins keep their height
                const int c0 = canonical_corner(u, 0), c3 = canonical_corner(u, 3);
                if (b.corner[c0] == bottom && b.corner[c3] == top &&
                    b.segment[side_between(c0, c3)] == seg) {
                    m_out = m;
                    t_out = u;
                    return true;
                }
            }
        }
        return false;
    }

    // Grows to the right from (n, t), marking with `stamp`; appends to out (n excluded).
    // With stop_per_1024 > 0 each step ends the strip with that probability.
    void grow(uint32_t n, uint8_t t, uint32_t stamp, Strip* out, uint32_t& count,
              std::mt19937* rng = nullptr, uint32_t stop_per_1024 = 0) {
        uint32_t m;
        uint8_t u;
        while (next(n, t, stamp, m, u)) {
            if (rng && stop_per_1024 && ((*rng)() & 1023u) < stop_per_1024) break;
            mark[m] = stamp;
            ++count;
            if (out) {
                out->nodes.push_back(m);
                out->transforms.push_back(u);
            }
            n = m;
            t = u;
        }
    }
};

}  // namespace

namespace {

// Greedy strips over `order` (nodes of one component); marks them done.
void greedy_strips(StripBuilder& sb, const std::vector<uint32_t>& order, uint32_t seed,
                   uint32_t& stamp, std::vector<Strip>& strips) {
    // Seeded variants end strips early at random: on small cages one long strip (a ring
    // around a cube) can strand single blocks that shorter strips would have taken.
    std::mt19937 rng(seed);
    const uint32_t stop_per_1024 = seed == 0 ? 0 : 64u * (1 + seed % 4);
    for (uint32_t start : order) {
        if (sb.mark[start] == StripBuilder::kDone) continue;
        // Dry runs along both axes of the start block.
        uint32_t best_len = 0;
        uint8_t best_t = 0;
        for (uint8_t t0 : {uint8_t(0), kTranspose}) {
            if (t0 && sb.nodes[start].twins) continue;
            const uint32_t s = ++stamp;
            Strip probe;
            uint32_t len = 1;
            sb.mark[start] = s;
            sb.grow(start, t0, s, &probe, len);
            sb.grow(start, uint8_t(t0 ^ kMirrorX), s, &probe, len);
            for (uint32_t m : probe.nodes) sb.mark[m] = 0;
            sb.mark[start] = 0;
            if (len > best_len) {
                best_len = len;
                best_t = t0;
            }
        }
        Strip forward, backward;
        uint32_t len = 1;
        sb.mark[start] = StripBuilder::kDone;
        sb.grow(start, best_t, StripBuilder::kDone, &forward, len, &rng, stop_per_1024);
        sb.grow(start, uint8_t(best_t ^ kMirrorX), StripBuilder::kDone, &backward, len, &rng,
                stop_per_1024);
        Strip strip;
        strip.nodes.reserve(len);
        strip.transforms.reserve(len);
        for (size_t k = backward.nodes.size(); k-- > 0;) {
            strip.nodes.push_back(backward.nodes[k]);
            strip.transforms.push_back(uint8_t(backward.transforms[k] ^ kMirrorX));
        }
        strip.nodes.push_back(start);
        strip.transforms.push_back(best_t);
        strip.nodes.insert(strip.nodes.end(), forward.nodes.begin(), forward.nodes.end());
        strip.transforms.insert(strip.transforms.end(), forward.transforms.begin(),
                                forward.transforms.end());
        strips.push_back(std::move(strip));
    }
}

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

}  // namespace

std::vector<Strip> build_strips(const std::vector<Node>& nodes, uint32_t num_segments,
                                bool share_edges) {
    std::vector<Strip> strips;
    if (!share_edges) {
        strips.resize(nodes.size());
        for (uint32_t i = 0; i < nodes.size(); ++i) {
            strips[i].nodes = {i};
            strips[i].transforms = {0};
        }
        return strips;
    }
    StripBuilder sb(nodes, num_segments);
    // Components of blocks joined by shareable segments (strips never leave one).
    std::vector<uint32_t> parent(nodes.size());
    std::iota(parent.begin(), parent.end(), 0u);
    for (uint32_t seg = 0; seg < num_segments; ++seg)
        for (uint32_t k = sb.seg_offset[seg] + 1; k < sb.seg_offset[seg + 1]; ++k) {
            const uint32_t a = find_root(parent, sb.seg_nodes[sb.seg_offset[seg]]);
            const uint32_t b = find_root(parent, sb.seg_nodes[k]);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
    // Starts: fewest shareable sides first (boundary and lone blocks begin strips).
    std::vector<uint32_t> order(nodes.size());
    std::vector<uint8_t> sides(nodes.size());
    for (uint32_t i = 0; i < nodes.size(); ++i) {
        order[i] = i;
        for (uint32_t s : nodes[i].segment) sides[i] += s != kInvalidIndex;
    }
    std::vector<uint32_t> root(nodes.size());
    for (uint32_t i = 0; i < nodes.size(); ++i) root[i] = find_root(parent, i);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (root[a] != root[b]) return root[a] < root[b];
        return sides[a] < sides[b];
    });

    uint32_t stamp = 1;
    std::vector<uint32_t> component;
    for (size_t begin = 0; begin < order.size();) {
        size_t end = begin;
        while (end < order.size() && root[order[end]] == root[order[begin]]) ++end;
        component.assign(order.begin() + std::ptrdiff_t(begin),
                         order.begin() + std::ptrdiff_t(end));
        // Small components try seeded variants (shuffled starts, strips that may end
        // early) and keep the layout with the fewest strip texels. Deterministic.
        const uint32_t trials = component.size() <= kTrialComponent ? 32 : 1;
        std::vector<Strip> best;
        uint64_t best_area = ~uint64_t(0);
        for (uint32_t seed = 0; seed < trials; ++seed) {
            std::vector<uint32_t> starts = component;
            if (seed != 0) {
                std::mt19937 shuffle_rng(seed * 7919u);
                std::shuffle(starts.begin(), starts.end(), shuffle_rng);
            }
            std::vector<Strip> trial;
            greedy_strips(sb, starts, seed, stamp, trial);
            uint64_t area = 0;
            for (const Strip& st : trial) {
                area += strip_width(nodes, st) * (nodes[st.nodes[0]].resolution + 1);
            }
            if (area < best_area) {
                best_area = area;
                best = std::move(trial);
            }
            for (uint32_t n : component) sb.mark[n] = 0;
        }
        for (uint32_t n : component) sb.mark[n] = StripBuilder::kDone;
        for (Strip& st : best) strips.push_back(std::move(st));
        begin = end;
    }
    return strips;
}

}  // namespace meshcolors::atlas::detail
