// Triangle pairing: a matching of the triangles' dual graph (triangles of equal block
// resolution that share an edge). First greedy, always matching a triangle with the fewest
// free neighbours (to its free neighbour with the fewest free neighbours); then, from every
// triangle still alone, a bounded breadth-first search for an augmenting path (alone ->
// matched -> its partner -> ... -> alone), flipped when found. O(triangles).

#include <algorithm>

#include "block_geometry.hpp"

namespace meshcolors::atlas::detail {

void pair_triangles(const ColorLayout& layout, const std::vector<uint32_t>& tri_resolution,
                    std::vector<uint32_t>& partner, std::vector<uint8_t>& partner_edge) {
    const Topology& t = layout.topology();
    const uint32_t F = t.num_faces();
    partner.assign(F, kInvalidIndex);
    partner_edge.assign(F, 0);

    // The triangle across edge k of triangle f that it may pair with, or kInvalidIndex.
    auto neighbour = [&](uint32_t f, uint32_t k) -> uint32_t {
        const uint32_t e = t.face_edge(f, k);
        if (t.edge_face_count(e) != 2) return kInvalidIndex;
        const auto faces = t.edge_faces(e);
        const uint32_t g = faces[0].face == f ? faces[1].face : faces[0].face;
        if (g == f || tri_resolution[g] == 0 || tri_resolution[g] != tri_resolution[f])
            return kInvalidIndex;
        return g;
    };
    std::vector<uint8_t> degree(F, 0);
    std::vector<uint32_t> stack[4];
    for (uint32_t f = 0; f < F; ++f) {
        if (tri_resolution[f] == 0) continue;
        for (uint32_t k = 0; k < 3; ++k) degree[f] += neighbour(f, k) != kInvalidIndex;
        stack[degree[f]].push_back(f);
    }
    auto free_triangle = [&](uint32_t g) {
        return g != kInvalidIndex && partner[g] == kInvalidIndex;
    };
    auto release = [&](uint32_t f) {  // f is matched: its free neighbours lose a neighbour
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t g = neighbour(f, k);
            if (!free_triangle(g) || degree[g] == 0) continue;
            --degree[g];
            stack[degree[g]].push_back(g);
        }
    };
    for (;;) {
        uint32_t f = kInvalidIndex;
        for (uint32_t d = 1; d < 4 && f == kInvalidIndex; ++d) {
            while (!stack[d].empty()) {
                const uint32_t c = stack[d].back();
                stack[d].pop_back();
                if (partner[c] == kInvalidIndex && degree[c] == d) {
                    f = c;
                    break;
                }
            }
        }
        if (f == kInvalidIndex) break;
        uint32_t best = kInvalidIndex, best_k = 0;
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t g = neighbour(f, k);
            if (!free_triangle(g)) continue;
            if (best == kInvalidIndex || degree[g] < degree[best]) {
                best = g;
                best_k = k;
            }
        }
        if (best == kInvalidIndex) continue;  // stale degree; cannot happen with d >= 1
        (void)best_k;
        partner[f] = best;
        partner[best] = f;
        release(f);
        release(best);
    }

    // Augmenting paths from every lone triangle, each search visiting at most kSearch
    // triangles; every triangle enters a search tree once, so a found path is simple.
    constexpr size_t kSearch = 4096;
    std::vector<uint32_t> seen(F, kInvalidIndex), parent(F, kInvalidIndex), queue;
    for (uint32_t root = 0; root < F; ++root) {
        if (tri_resolution[root] == 0 || partner[root] != kInvalidIndex) continue;
        queue.assign(1, root);
        seen[root] = root;
        uint32_t end = kInvalidIndex, end_from = kInvalidIndex;
        for (size_t q = 0; q < queue.size() && queue.size() < kSearch && end == kInvalidIndex;
             ++q) {
            const uint32_t x = queue[q];  // reached at even distance: x is alone or re-matched
            for (uint32_t k = 0; k < 3; ++k) {
                const uint32_t y = neighbour(x, k);
                if (y == kInvalidIndex || seen[y] == root) continue;
                seen[y] = root;
                if (partner[y] == kInvalidIndex) {
                    end = y;
                    end_from = x;
                    break;
                }
                const uint32_t w = partner[y];
                if (seen[w] == root) continue;
                seen[w] = root;
                parent[y] = x;
                parent[w] = y;
                queue.push_back(w);
            }
        }
        if (end == kInvalidIndex) continue;
        // Flip: end - end_from, then up the tree (end_from's old partner y pairs with
        // parent[y]) until the root.
        uint32_t a = end, b = end_from;
        for (;;) {
            const uint32_t old = b == root ? kInvalidIndex : partner[b];
            partner[a] = b;
            partner[b] = a;
            if (old == kInvalidIndex) break;
            a = old;
            b = parent[old];
        }
    }

    for (uint32_t f = 0; f < F; ++f) {
        if (partner[f] == kInvalidIndex) continue;
        for (uint32_t k = 0; k < 3; ++k)
            if (neighbour(f, k) == partner[f]) partner_edge[f] = uint8_t(k);
    }
}

}  // namespace meshcolors::atlas::detail
