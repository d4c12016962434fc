// Blocks: which faces become which square blocks, their resolution, the points and
// segments along their sides (for edge sharing), and the map between face parameters and
// a block's canonical frame.

#include "block_geometry.hpp"

#include <algorithm>

#include "meshcolors/core/evaluate.hpp"

namespace meshcolors::atlas::detail {

namespace {

constexpr uint64_t kNoKey = ~uint64_t(0);

// Point keys: the same point of the cage gets the same key from every block.
uint64_t vertex_key(uint32_t v) { return v; }
uint64_t midpoint_key(uint32_t e) { return (uint64_t(1) << 40) + e; }
uint64_t centroid_key(uint32_t f) { return (uint64_t(2) << 40) + f; }

void corner_xy(int c, int& x, int& y) {
    x = (c == 1 || c == 2) ? 1 : 0;
    y = c >= 2 ? 1 : 0;
}
int corner_at(int x, int y) { return y == 0 ? (x == 0 ? 0 : 1) : (x == 1 ? 2 : 3); }

// Index (0..2) of the triangle edge that joins corners a and b.
uint32_t tri_edge(uint32_t a, uint32_t b) { return b == (a + 1) % 3 ? a : b; }

// Twins: lone triangles of equal block resolution, two by two in face order, share one
// rectangle (B + 1 + kTwinOffset texels wide). Its left side is the first triangle's left
// leg, its right side the second's (turned half a turn); top and bottom are not segments.
// Each triangle shows an edge with a neighbour on its outer leg where it has one.
void make_twins(const Topology& t, std::vector<AtlasBlock>& blocks, std::vector<Node>& nodes) {
    std::vector<uint32_t> lone;
    for (uint32_t i = 0; i < nodes.size(); ++i) {
        const AtlasBlock& b = blocks[nodes[i].block[0]];
        if (b.shape == FaceShape::triangle && nodes[i].block_count == 1) lone.push_back(i);
    }
    if (lone.size() < 2) return;
    std::stable_sort(lone.begin(), lone.end(), [&](uint32_t a, uint32_t b) {
        return nodes[a].resolution < nodes[b].resolution;
    });
    // The outer (left) leg joins canonical corners 2 and 0: prefer one with a neighbour.
    auto face_left_leg_out = [&](Node& n) {
        AtlasBlock& b = blocks[n.block[0]];
        const uint32_t f = b.face;
        auto& c = b.corners;
        const uint32_t left = t.face_edge(f, tri_edge(c[2], c[0]));
        const uint32_t bottom = t.face_edge(f, tri_edge(c[0], c[1]));
        if (t.is_boundary_edge(left) && !t.is_boundary_edge(bottom)) {
            std::swap(c[1], c[2]);
            std::swap(n.corner[1], n.corner[3]);
            std::swap(n.segment[0], n.segment[3]);
        }
    };
    std::vector<uint8_t> gone(nodes.size(), 0);
    std::vector<Node> twins;
    for (size_t k = 0; k + 1 < lone.size(); ++k) {
        Node& a = nodes[lone[k]];
        Node& b = nodes[lone[k + 1]];
        if (a.resolution != b.resolution) continue;
        face_left_leg_out(a);
        face_left_leg_out(b);
        Node n;
        n.resolution = a.resolution;
        n.block = {{a.block[0], b.block[0]}};
        n.block_count = 2;
        n.twins = true;
        n.corner = {{a.corner[0], b.corner[3], b.corner[0], a.corner[3]}};
        n.segment = {{kInvalidIndex, b.segment[3], kInvalidIndex, a.segment[3]}};
        blocks[a.block[0]].twin = blocks[b.block[0]].face;
        blocks[b.block[0]].twin = blocks[a.block[0]].face;
        gone[lone[k]] = gone[lone[k + 1]] = 1;
        twins.push_back(n);
        ++k;
    }
    size_t w = 0;
    for (size_t i = 0; i < nodes.size(); ++i)
        if (!gone[i]) nodes[w++] = nodes[i];
    nodes.resize(w);
    nodes.insert(nodes.end(), twins.begin(), twins.end());
}

}  // namespace

int final_corner(uint8_t t, int c) {
    int X, Y;
    corner_xy(c, X, Y);
    const int a = (t & kTranspose) ? Y : X, b = (t & kTranspose) ? X : Y;
    return corner_at((t & kMirrorX) ? 1 - a : a, (t & kMirrorY) ? 1 - b : b);
}

int canonical_corner(uint8_t t, int f) {
    for (int c = 0; c < 4; ++c)
        if (final_corner(t, c) == f) return c;
    return 0;  // unreachable: a transform is a bijection of the corners
}

uint8_t transform_of(const AtlasBlock& b) {
    return uint8_t((b.transpose ? kTranspose : 0) | (b.mirror_x ? kMirrorX : 0) |
                   (b.mirror_y ? kMirrorY : 0));
}

void set_transform(AtlasBlock& b, uint8_t t) {
    b.transpose = (t & kTranspose) != 0;
    b.mirror_x = (t & kMirrorX) != 0;
    b.mirror_y = (t & kMirrorY) != 0;
}

void face_to_canonical(const AtlasBlock& b, float u, float v, float& X, float& Y) {
    if (b.shape != FaceShape::triangle) {
        X = u;
        Y = v;
        return;
    }
    const float w[3] = {1.0f - u - v, u, v};
    if (b.half == 0) {
        X = w[b.corners[1]];
        Y = w[b.corners[2]];
    } else {
        X = 1.0f - w[b.corners[2]];
        Y = 1.0f - w[b.corners[1]];
    }
}

FacePoint lattice_point(const AtlasBlock& b, uint32_t i, uint32_t j, uint32_t B) {
    const float inv = 1.0f / float(B);  // B is a power of two: every product below is exact
    FacePoint p{b.face, b.sub, float(i) * inv, float(j) * inv};
    if (b.shape != FaceShape::triangle) return p;
    float w[3];
    if (b.half == 0) {
        w[b.corners[0]] = float(B - i - j) * inv;
        w[b.corners[1]] = float(i) * inv;
        w[b.corners[2]] = float(j) * inv;
    } else {
        w[b.corners[0]] = float(i + j - B) * inv;
        w[b.corners[2]] = float(B - i) * inv;
        w[b.corners[1]] = float(B - j) * inv;
    }
    p.u = w[1];
    p.v = w[2];
    return p;
}

uint32_t block_resolution(const ColorLayout& layout, uint32_t f, uint32_t sub) {
    const Topology& t = layout.topology();
    const uint32_t n = t.face_size(f);
    uint32_t B = layout.lattice_resolution(f);
    if (layout.face_shape(f) != FaceShape::divided) {
        for (uint32_t k = 0; k < n; ++k) B = std::max(B, layout.edge_resolution(t.face_edge(f, k)));
        return B;
    }
    // A sub-face holds half of edge `sub` and half of edge `sub - 1`.
    B = std::max(B, layout.edge_resolution(t.face_edge(f, sub)) / 2);
    B = std::max(B, layout.edge_resolution(t.face_edge(f, (sub + n - 1) % n)) / 2);
    return B;
}

namespace {

// How far the interpolated texels c3 = c1 + c2 - c0 of lone triangle f leave [0, 1] when its
// diagonal is edge k (corners k, k + 1; c0 at corner k + 2): the largest excess over the
// diagonal's cells and channels, at level 0.
float diagonal_excess(const MeshColors& colors, uint32_t f, uint32_t k, uint32_t B) {
    const uint32_t C = colors.channels();
    AtlasBlock b;
    b.face = f;
    b.shape = FaceShape::triangle;
    b.corners = {{uint8_t((k + 2) % 3), uint8_t(k), uint8_t((k + 1) % 3)}};
    std::vector<float> value(3 * size_t(C));
    float worst = 0.0f;
    for (uint32_t i = 1; i <= B; ++i) {
        const uint32_t j = B + 1 - i;
        const FacePoint at[3] = {lattice_point(b, i, j - 1, B), lattice_point(b, i - 1, j, B),
                                 lattice_point(b, i - 1, j - 1, B)};  // c1, c2, c0
        evaluate(colors, Span<const FacePoint>(at, 3), Filter::linear, value.data());
        for (uint32_t c = 0; c < C; ++c) {
            const float c3 = value[c] + value[C + c] - value[2 * C + c];
            worst = std::max({worst, -c3, c3 - 1.0f});
        }
    }
    return worst;
}

}  // namespace

uint32_t build_blocks(const MeshColors& colors, bool unit_range, PairingSeed seed,
                      std::vector<AtlasBlock>& blocks, std::vector<uint32_t>& face_block,
                      std::vector<Node>& nodes) {
    const ColorLayout& layout = colors.layout();
    const Topology& t = layout.topology();
    const uint32_t F = t.num_faces(), E = t.num_edges();
    // Segment ids: full edge e; half h (0: at the lower vertex) of edge e; spoke k of an
    // N-gon f.
    auto full_segment = [](uint32_t e) { return e; };
    auto half_segment = [&](uint32_t e, uint32_t vertex) {
        return E + 2 * e + (t.edge_vertices(e)[0] == vertex ? 0u : 1u);
    };
    auto spoke_segment = [&](uint32_t f, uint32_t k) { return 3 * E + t.face_offset(f) + k; };
    const uint32_t num_segments = 3 * E + t.num_corners();

    std::vector<uint32_t> tri_res(F, 0);
    for (uint32_t f = 0; f < F; ++f)
        if (layout.face_shape(f) == FaceShape::triangle)
            tri_res[f] = block_resolution(layout, f, 0);
    std::vector<uint32_t> partner;
    std::vector<uint8_t> partner_edge;
    pair_triangles(layout, tri_res, seed, partner, partner_edge);

    blocks.clear();
    face_block.assign(F, 0);
    for (uint32_t f = 0; f < F; ++f) {
        face_block[f] = uint32_t(blocks.size());
        const FaceShape shape = layout.face_shape(f);
        for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
            AtlasBlock b;
            b.face = f;
            b.sub = s;
            b.shape = shape;
            b.resolution =
                shape == FaceShape::triangle ? tri_res[f] : block_resolution(layout, f, s);
            if (shape == FaceShape::triangle) {
                const uint32_t p = partner[f];
                if (p == kInvalidIndex) {
                    // Alone: its diagonal is a boundary edge where there is one (the two
                    // other edges can then join strips), else edge 1; for 8-bit textures
                    // first the edge whose interpolated texels need the least shifting.
                    uint32_t k = 1;
                    for (uint32_t q = 0; q < 3; ++q)
                        if (t.is_boundary_edge(t.face_edge(f, q))) k = q;
                    if (unit_range) {
                        float best = diagonal_excess(colors, f, k, b.resolution);
                        for (uint32_t q = 0; q < 3 && best > 0.0f; ++q) {
                            const float e = diagonal_excess(colors, f, q, b.resolution);
                            if (e < best) {
                                best = e;
                                k = q;
                            }
                        }
                    }
                    b.corners = {{uint8_t((k + 2) % 3), uint8_t(k), uint8_t((k + 1) % 3)}};
                } else {
                    const uint32_t k = partner_edge[f];
                    b.partner = p;
                    if (p > f) {
                        b.half = 0;
                        b.corners = {{uint8_t((k + 2) % 3), uint8_t(k), uint8_t((k + 1) % 3)}};
                    } else {
                        // Half 1: the diagonal's ends match the partner's (half 0) ends.
                        b.half = 1;
                        const AtlasBlock& other = blocks[face_block[p]];
                        const uint32_t da = t.face_vertex(p, other.corners[1]);
                        const bool direct = t.face_vertex(f, k) == da;
                        b.corners = {{uint8_t((k + 2) % 3), uint8_t(direct ? k : (k + 1) % 3),
                                      uint8_t(direct ? (k + 1) % 3 : k)}};
                    }
                }
            }
            blocks.push_back(b);
        }
    }

    nodes.clear();
    nodes.reserve(blocks.size());
    for (uint32_t i = 0; i < blocks.size(); ++i) {
        const AtlasBlock& b = blocks[i];
        const uint32_t f = b.face;
        Node node;
        node.resolution = b.resolution;
        node.block = {{i, i}};
        node.segment = {{kInvalidIndex, kInvalidIndex, kInvalidIndex, kInvalidIndex}};
        if (b.shape == FaceShape::quad) {
            for (uint32_t c = 0; c < 4; ++c) {
                node.corner[c] = vertex_key(t.face_vertex(f, c));
                node.segment[c] = full_segment(t.face_edge(f, c));
            }
        } else if (b.shape == FaceShape::divided) {
            const uint32_t n = t.face_size(f), k = b.sub, km = (k + n - 1) % n;
            const uint32_t v = t.face_vertex(f, k);
            const uint32_t ek = t.face_edge(f, k), em = t.face_edge(f, km);
            node.corner = {{vertex_key(v), midpoint_key(ek), centroid_key(f), midpoint_key(em)}};
            node.segment = {{half_segment(ek, v), spoke_segment(f, k), spoke_segment(f, km),
                             half_segment(em, v)}};
        } else {
            if (b.half == 1) continue;  // the pair's node is made with its half 0
            const auto& c = b.corners;
            node.corner = {{vertex_key(t.face_vertex(f, c[0])), vertex_key(t.face_vertex(f, c[1])),
                            kNoKey, vertex_key(t.face_vertex(f, c[2]))}};
            node.segment[0] = full_segment(t.face_edge(f, tri_edge(c[0], c[1])));
            node.segment[3] = full_segment(t.face_edge(f, tri_edge(c[2], c[0])));
            if (b.partner != kInvalidIndex) {
                const uint32_t j = face_block[b.partner];
                const AtlasBlock& o = blocks[j];
                const auto& d = o.corners;
                node.block[1] = j;
                node.block_count = 2;
                node.corner[2] = vertex_key(t.face_vertex(o.face, d[0]));
                node.segment[1] = full_segment(t.face_edge(o.face, tri_edge(d[1], d[0])));
                node.segment[2] = full_segment(t.face_edge(o.face, tri_edge(d[0], d[2])));
            }
        }
        nodes.push_back(node);
    }
    make_twins(t, blocks, nodes);
    return num_segments;
}

Placement block_placement(const Node& n, const Placement& p, uint32_t k) {
    if (!n.twins) return p;
    // The second triangle is the first turned half a turn (mirror_x and mirror_y) and
    // kTwinOffset texels further right; a mirrored rectangle swaps the two columns.
    Placement q = p;
    const bool right = (k == 1) != ((p.transform & kMirrorX) != 0);
    if (right) q.origin_d.x += kTwinOffset;
    if (k == 1) q.transform = uint8_t(p.transform ^ (kMirrorX | kMirrorY));
    return q;
}

}  // namespace meshcolors::atlas::detail
