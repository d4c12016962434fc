// Strips: blocks chained side by side so that each block's right texel column is the next
// block's left column (the shared segment's colors, stored once). A strip enters a block
// through one side and leaves through the opposite side (quads: opposite edges; sub-faces:
// from half an edge to a spoke; triangle pairs: from one triangle's edge to the other's),
// transposing and mirroring each block so the shared segment runs in the same direction.
// Greedy: starts from the blocks with the fewest shareable sides, tries both axes of the
// start block and keeps the longer strip.
//
// Ribbons: a strip then grows rows above and below it where the nodes form a regular grid
// (the node across each top side, in a transform whose bottom side is that side, and
// consecutive ones joined side by side): each extra row shares the previous row's top
// texels, so a ribbon of h rows of B stores h B unique rows in h B + 1 texel rows instead of
// h B in h (B + 1) (docs/atlas.md, "Ribbons"). A row that is regular over part of the
// ribbon only trims the ribbon to its longest regular run when that costs fewer texels
// than stopping; trimmed nodes start strips of their own. O(blocks).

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

    // Whether node m placed with u continues node n placed with t to the right: n's right
    // side is m's left side (the same segment, the same two corner points).
    bool joins_right(uint32_t n, uint8_t t, uint32_t m, uint8_t u) const {
        const Node& a = nodes[n];
        const Node& b = nodes[m];
        const int a1 = canonical_corner(t, 1), a2 = canonical_corner(t, 2);
        const int b0 = canonical_corner(u, 0), b3 = canonical_corner(u, 3);
        const uint32_t seg = a.segment[side_between(a1, a2)];
        return seg != kInvalidIndex && b.segment[side_between(b0, b3)] == seg &&
               a.corner[a1] == b.corner[b0] && a.corner[a2] == b.corner[b3];
    }

    // The node above node n placed with transform t (its bottom side is n's top side), and
    // its transform. Twins never stack.
    bool above(uint32_t n, uint8_t t, uint32_t stamp, uint32_t& m_out, uint8_t& t_out) const {
        const Node& a = nodes[n];
        if (a.twins) return false;
        const int c3 = canonical_corner(t, 3), c2 = canonical_corner(t, 2);
        const uint32_t seg = a.segment[side_between(c3, c2)];
        if (seg == kInvalidIndex) return false;
        for (uint32_t k = seg_offset[seg]; k < seg_offset[seg + 1]; ++k) {
            const uint32_t m = seg_nodes[k];
            if (m == n || mark[m] == kDone || mark[m] == stamp) continue;
            const Node& b = nodes[m];
            if (b.twins || b.resolution != a.resolution) continue;
            for (uint8_t u = 0; u < 8; ++u) {
                const int b0 = canonical_corner(u, 0), b1 = canonical_corner(u, 1);
                if (b.corner[b0] == a.corner[c3] && b.corner[b1] == a.corner[c2] &&
                    b.segment[side_between(b0, b1)] == seg) {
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

// Turns a ribbon about its diagonal: node (row r, column c) goes to (c, r), and each
// transform gets the transpose bit flipped and its two mirrors swapped (transposing after
// mirroring x is mirroring y after transposing). Never twins: they lie in one-row strips.
void transpose(Strip& strip) {
    const size_t rows = strip.rows, columns = strip.columns();
    Strip out;
    out.rows = uint32_t(columns);
    out.nodes.resize(strip.nodes.size());
    out.transforms.resize(strip.nodes.size());
    for (size_t r = 0; r < rows; ++r)
        for (size_t c = 0; c < columns; ++c) {
            const uint8_t t = strip.transforms[r * columns + c];
            out.nodes[c * rows + r] = strip.nodes[r * columns + c];
            out.transforms[c * rows + r] = uint8_t((t ^ kTranspose) & kTranspose) |
                                           ((t & kMirrorX) ? kMirrorY : 0) |
                                           ((t & kMirrorY) ? kMirrorX : 0);
        }
    strip = std::move(out);
}

// Texels of a ribbon of w x h blocks of resolution B (in one piece).
int64_t ribbon_texels(int64_t w, int64_t h, int64_t B) { return (w * B + 1) * (h * B + 1); }

// Greedy ribbons over `order` (nodes of one component); marks them done.
void greedy_strips(StripBuilder& sb, const std::vector<uint32_t>& order, uint32_t seed,
                   uint32_t& stamp, uint32_t max_rows, uint32_t max_height,
                   std::vector<Strip>& strips) {
    // Seeded variants end strips early at random: on small cages one long strip (a ring
    // around a cube) can strand single blocks that shorter strips would have taken.
    std::mt19937 rng(seed);
    const uint32_t stop_per_1024 = seed == 0 ? 0 : 64u * (1 + seed % 4);
    std::vector<uint32_t> retry;  // nodes a trimmed ribbon gave back: starts, next
    size_t next_start = 0;
    for (;;) {
        uint32_t start;
        if (!retry.empty()) {
            start = retry.back();
            retry.pop_back();
        } else if (next_start < order.size()) {
            start = order[next_start++];
        } else {
            break;
        }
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
        // Row 0: the strip through the start block, its nodes marked with this ribbon's stamp.
        const uint32_t rs = ++stamp;
        Strip forward, backward;
        uint32_t len = 1;
        sb.mark[start] = rs;
        sb.grow(start, best_t, rs, &forward, len, &rng, stop_per_1024);
        sb.grow(start, uint8_t(best_t ^ kMirrorX), rs, &backward, len, &rng, stop_per_1024);
        struct Row {
            std::vector<uint32_t> nodes;
            std::vector<uint8_t> transforms;
        };
        Row row0;
        row0.nodes.reserve(len);
        row0.transforms.reserve(len);
        for (size_t k = backward.nodes.size(); k-- > 0;) {
            row0.nodes.push_back(backward.nodes[k]);
            row0.transforms.push_back(uint8_t(backward.transforms[k] ^ kMirrorX));
        }
        row0.nodes.push_back(start);
        row0.transforms.push_back(best_t);
        row0.nodes.insert(row0.nodes.end(), forward.nodes.begin(), forward.nodes.end());
        row0.transforms.insert(row0.transforms.end(), forward.transforms.begin(),
                               forward.transforms.end());

        // Rows above (then below) while the grid stays regular and stacking saves texels.
        const size_t m = row0.nodes.size();
        const int64_t B = sb.nodes[start].resolution;
        uint32_t row_limit = uint32_t(std::max<int64_t>(1, (int64_t(max_height) - 1) / B));
        if (max_rows) row_limit = std::min(row_limit, max_rows);
        std::vector<Row> up, down;  // every row m long; columns outside [c0, c1) unused
        size_t c0 = 0, c1 = m;
        uint32_t h = 1;
        auto release = [&](Row& r, size_t a, size_t b) {  // frees columns outside [a, b)
            for (size_t c = c0; c < c1; ++c)
                if ((c < a || c >= b) && r.nodes[c] != kInvalidIndex) {
                    sb.mark[r.nodes[c]] = 0;
                    retry.push_back(r.nodes[c]);
                    r.nodes[c] = kInvalidIndex;
                }
        };
        Row next;
        for (std::vector<Row>* side : {&up, &down}) {
            const uint8_t flip = side == &down ? kMirrorY : 0;  // below = above, mirrored
            while (h < row_limit) {
                const Row& edge = side->empty() ? row0 : side->back();
                next.nodes.assign(m, kInvalidIndex);
                next.transforms.assign(m, 0);
                for (size_t c = c0; c < c1; ++c) {
                    uint32_t n;
                    uint8_t u;
                    if (!sb.above(edge.nodes[c], uint8_t(edge.transforms[c] ^ flip), rs, n, u))
                        continue;
                    next.nodes[c] = n;
                    next.transforms[c] = uint8_t(u ^ flip);
                    sb.mark[n] = rs;
                }
                // The longest run of present, side-by-side joined columns.
                size_t a = c0, b = c0;
                for (size_t r0 = c0; r0 < c1;) {
                    if (next.nodes[r0] == kInvalidIndex) {
                        ++r0;
                        continue;
                    }
                    size_t r1 = r0 + 1;
                    while (r1 < c1 && next.nodes[r1] != kInvalidIndex &&
                           sb.joins_right(next.nodes[r1 - 1], next.transforms[r1 - 1],
                                          next.nodes[r1], next.transforms[r1]))
                        ++r1;
                    if (r1 - r0 > b - a) {
                        a = r0;
                        b = r1;
                    }
                    r0 = r1;
                }
                // Stacking the run (and trimming to it) against leaving the row to a strip.
                const int64_t w = int64_t(c1 - c0), w2 = int64_t(b - a);
                const int64_t strip_texels = B * (B + 1);  // per node of a long strip
                const int64_t pieces = int64_t(a > c0) + int64_t(b < c1);
                const int64_t stacked = ribbon_texels(w2, h + 1, B) + (w - w2) * h * strip_texels +
                                        pieces * h * (B + 1);
                const int64_t apart = ribbon_texels(w, h, B) + w2 * strip_texels + (B + 1);
                if (w2 == 0 || stacked >= apart) {
                    for (size_t c = c0; c < c1; ++c)
                        if (next.nodes[c] != kInvalidIndex) sb.mark[next.nodes[c]] = 0;
                    break;
                }
                release(next, a, b);
                release(row0, a, b);
                for (Row& r : up) release(r, a, b);
                for (Row& r : down) release(r, a, b);
                c0 = a;
                c1 = b;
                side->push_back(std::move(next));
                ++h;
            }
        }
        Strip strip;
        strip.rows = h;
        strip.nodes.reserve(size_t(h) * (c1 - c0));
        strip.transforms.reserve(size_t(h) * (c1 - c0));
        auto emit = [&](const Row& r) {
            for (size_t c = c0; c < c1; ++c) {
                strip.nodes.push_back(r.nodes[c]);
                strip.transforms.push_back(r.transforms[c]);
                sb.mark[r.nodes[c]] = StripBuilder::kDone;
            }
        };
        for (size_t k = down.size(); k-- > 0;) emit(down[k]);
        emit(row0);
        for (const Row& r : up) emit(r);
        if (strip.rows > strip.columns()) transpose(strip);  // shelves take wide ribbons
        strips.push_back(std::move(strip));
    }
}

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

}  // namespace

std::vector<Strip> build_strips(const std::vector<Node>& nodes, uint32_t num_segments,
                                bool share_edges, uint32_t max_rows, uint32_t max_height) {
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
            greedy_strips(sb, starts, seed, stamp, max_rows, max_height, trial);
            const uint64_t area = strips_texels(nodes, trial);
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

std::vector<Strip> cut_rows(const std::vector<Strip>& strips, uint32_t max_rows) {
    std::vector<Strip> out;
    out.reserve(strips.size());
    for (const Strip& st : strips) {
        if (st.rows <= max_rows) {
            out.push_back(st);
            continue;
        }
        const size_t columns = st.columns();
        for (uint32_t r0 = 0; r0 < st.rows; r0 += max_rows) {
            Strip piece;
            piece.rows = std::min(max_rows, st.rows - r0);
            piece.nodes.assign(st.nodes.begin() + std::ptrdiff_t(r0 * columns),
                               st.nodes.begin() + std::ptrdiff_t((r0 + piece.rows) * columns));
            piece.transforms.assign(
                st.transforms.begin() + std::ptrdiff_t(r0 * columns),
                st.transforms.begin() + std::ptrdiff_t((r0 + piece.rows) * columns));
            out.push_back(std::move(piece));
        }
    }
    return out;
}

}  // namespace meshcolors::atlas::detail
