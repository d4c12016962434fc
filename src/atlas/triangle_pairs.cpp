// Triangle pairing: a matching of the triangles' dual graph (triangles of equal block
// resolution that share an edge). Pairs of a triangulated quad grid should be its quads, so
// that the pairs form a regular grid again and stack into ribbons; two seeds aim at that
// (PairingSeed): grid propagation, and consecutive faces. Then greedy, always matching a triangle
// with the fewest free neighbours (to its free neighbour with the fewest free neighbours); then,
// from every triangle still alone, a bounded breadth-first search for an augmenting path (alone ->
// matched -> its partner -> ... -> alone), flipped when found. O(triangles).

#include <algorithm>

#include "block_geometry.hpp"

namespace meshcolors::atlas::detail {

void pair_triangles(const ColorLayout& layout, const std::vector<uint32_t>& tri_resolution,
                    PairingSeed seed, std::vector<uint32_t>& partner,
                    std::vector<uint8_t>& partner_edge) {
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
    auto free_triangle = [&](uint32_t g) {
        return g != kInvalidIndex && partner[g] == kInvalidIndex;
    };
    auto edge_index = [&](uint32_t f, uint32_t e) -> uint32_t {
        for (uint32_t k = 0; k < 3; ++k)
            if (t.face_edge(f, k) == e) return k;
        return 0;  // unreachable: e is an edge of f
    };

    if (seed == PairingSeed::consecutive) {
        // Faces 2i and 2i + 1 as a pair where they share an edge: how a quad mesh
        // triangulated in order lists each quad's two triangles.
        for (uint32_t f = 0; f + 1 < F; f += 2) {
            if (tri_resolution[f] == 0) continue;
            for (uint32_t k = 0; k < 3; ++k)
                if (neighbour(f, k) == f + 1) {
                    partner[f] = f + 1;
                    partner[f + 1] = f;
                    break;
                }
        }
    } else if (seed == PairingSeed::grid) {
        // Grown from seeds: across each side of a pair (f, g) with diagonal (p, q) lies a
        // triangle h = (a, b, c) with a the side's end off the diagonal; h pairs with its
        // neighbour across (a, c). On a quad grid triangulated with parallel diagonals (and on
        // any regular triangle grid) that is the next quad of the grid, in every direction.
        std::vector<uint32_t> queue;
        auto grow_from = [&](uint32_t f) {  // f is paired: visit the two sides of f's half
            const uint32_t g = partner[f];
            uint32_t kd = 0;
            for (uint32_t k = 0; k < 3; ++k)
                if (neighbour(f, k) == g) kd = k;
            const uint32_t x = t.face_vertex(f, (kd + 2) % 3);  // f's corner off the diagonal
            for (uint32_t k : {(kd + 1) % 3, (kd + 2) % 3}) {
                const uint32_t h = neighbour(f, k);
                if (!free_triangle(h)) continue;
                const uint32_t side = t.face_edge(f, k);
                const uint32_t ks = edge_index(h, side);
                // h's edges at x: ks and the one before or after it; take the other one.
                const uint32_t kx = t.face_vertex(h, ks) == x ? (ks + 2) % 3 : (ks + 1) % 3;
                const uint32_t w = neighbour(h, kx);
                if (!free_triangle(w)) continue;
                partner[h] = w;
                partner[w] = h;
                queue.push_back(h);
                queue.push_back(w);
            }
        };
        for (uint32_t s0 = 0; s0 < F; ++s0) {
            if (tri_resolution[s0] == 0 || partner[s0] != kInvalidIndex) continue;
            uint32_t first = kInvalidIndex;
            for (uint32_t k = 0; k < 3 && first == kInvalidIndex; ++k)
                if (free_triangle(neighbour(s0, k))) first = neighbour(s0, k);
            if (first == kInvalidIndex) continue;
            partner[s0] = first;
            partner[first] = s0;
            queue.assign({s0, first});
            for (size_t q = 0; q < queue.size(); ++q) grow_from(queue[q]);
        }
    }

    std::vector<uint8_t> degree(F, 0);
    std::vector<uint32_t> stack[4];
    for (uint32_t f = 0; f < F; ++f) {
        if (tri_resolution[f] == 0) continue;
        if (partner[f] != kInvalidIndex) continue;
        for (uint32_t k = 0; k < 3; ++k) degree[f] += free_triangle(neighbour(f, k));
        stack[degree[f]].push_back(f);
    }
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
