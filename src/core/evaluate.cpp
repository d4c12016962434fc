#include "meshcolors/core/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/half.hpp"

namespace meshcolors {

const char* to_string(Filter f) noexcept { return f == Filter::nearest ? "nearest" : "linear"; }

namespace {

// An invariant of evaluation failed (evaluate.hpp, kMaxColorWeights): a bug, not bad
// input. Hot loops do not throw, so this stops with a message.
[[noreturn]] void too_many_weights(uint64_t index) {
    std::fprintf(stderr,
                 "meshcolors: internal error: more than %u colors weigh on one point (color %llu); "
                 "please report this\n",
                 kMaxColorWeights, static_cast<unsigned long long>(index));
    std::abort();
}

// Collects (index, weight) pairs, merging repeated colors and dropping zero weights, in
// first-insertion order (so the weighted sum is always formed in the same order).
struct Acc {
    ColorWeights& w;
    void add(uint64_t index, float weight) {
        if (weight == 0.0f) return;
        for (uint32_t k = 0; k < w.count; ++k) {
            if (w.index[k] == index) {
                w.weight[k] += weight;
                return;
            }
        }
        if (w.count == kMaxColorWeights) too_many_weights(index);
        w.index[w.count] = index;
        w.weight[w.count] = weight;
        ++w.count;
    }
    // add() for a color known to differ from every color added so far (at most 4 in all:
    // the fast path's cell corners): the same entries, without the search.
    void add_distinct(uint64_t index, float weight) {
        if (weight == 0.0f) return;
        w.index[w.count] = index;
        w.weight[w.count] = weight;
        ++w.count;
    }
};

// Color at lattice step q (0 .. Re) of edge e, in its canonical direction.
uint64_t edge_lattice_index(const ColorLayout& l, uint32_t e, uint64_t q) {
    const uint32_t Re = l.edge_resolution(e);
    if (q == 0) return l.topology().edge_vertices(e)[0];
    if (q >= Re) return l.topology().edge_vertices(e)[1];
    return l.edge_color_index(e, uint32_t(q - 1));
}

// The edge's own function at canonical parameter t in [0, 1]. x = t * Re is exact in
// double (24 + 13 bits); the canonical parameter nearest to a lattice point k / Re (within
// half a grid step, 2^-25) is that lattice point, so lattice colors are read exactly at
// every resolution, not only where k / Re is a dyadic fraction.
void edge_weights(const ColorLayout& l, uint32_t e, float t, Filter filter, float scale, Acc& acc) {
    if (l.topology().is_degenerate_edge(e)) {  // one point: its vertex color, exactly
        acc.add(l.topology().edge_vertices(e)[0], scale);
        return;
    }
    const uint32_t Re = l.edge_resolution(e);
    double x = double(t) * double(Re);
    x = x < 0.0 ? 0.0 : (x > double(Re) ? double(Re) : x);
    const double k = std::rint(x);
    if (std::abs(x - k) <= double(Re) * 0.5 * double(kEdgeParameterStep)) x = k;
    if (filter == Filter::nearest) {
        const uint64_t q = std::min<uint64_t>(uint64_t(std::floor(x + 0.5)), Re);
        acc.add(edge_lattice_index(l, e, q), scale);
        return;
    }
    const uint32_t q = std::min<uint32_t>(uint32_t(x), Re - 1);
    const float f = float(x - double(q));
    acc.add(edge_lattice_index(l, e, q), scale * (1.0f - f));
    acc.add(edge_lattice_index(l, e, q + 1), scale * f);
}

// A lattice value: a stored color, or the edge function at an exact rational parameter.
void lattice_weights(const ColorLayout& l, const LatticeValue& lv, Filter filter, float scale,
                     Acc& acc) {
    if (lv.stored) {
        acc.add(lv.index, scale);
        return;
    }
    const uint64_t Re = l.edge_resolution(lv.edge);
    const uint64_t scaled = lv.num * Re;
    const uint64_t q = scaled / lv.den;
    if (filter == Filter::nearest) {
        const uint64_t nearest = (2 * scaled + lv.den) / (2 * lv.den);
        acc.add(edge_lattice_index(l, lv.edge, nearest), scale);
        return;
    }
    const float f = float(double(scaled - q * lv.den) / double(lv.den));
    acc.add(edge_lattice_index(l, lv.edge, q), scale * (1.0f - f));
    acc.add(edge_lattice_index(l, lv.edge, q + 1), scale * f);
}

// ---- lattice cells, shared by the general path and the fast path -----------------------------
//
// Both paths find a point's cell, its nearest lattice point and the cell corners that weigh
// on it through these functions, so they see the same floats and list the corners in the
// same order: the fast path then gives the general path's bytes by construction (and
// tests/core/evaluate_fast_test.cpp checks that it does).

// The cell of a quad lattice of resolution L holding (u, v), and the point's fractions
// inside it.
struct QuadCell {
    float x, y;  // u * L, v * L
    uint32_t ci, cj;
    float fu, fv;
    bool lower;  // triangle_pair: the half-cell holding corner 10
};

inline QuadCell quad_cell(float u, float v, uint32_t L) {
    QuadCell c;
    c.x = u * float(L);
    c.y = v * float(L);
    c.ci = std::min<uint32_t>(uint32_t(c.x), L - 1);
    c.cj = std::min<uint32_t>(uint32_t(c.y), L - 1);
    c.fu = c.x - float(c.ci);
    c.fv = c.y - float(c.cj);
    c.lower = c.fu >= c.fv;
    return c;
}

// The corners of a cell that weigh on a point, (ci + di, cj + dj), in the order their
// weights are added.
struct CellCorners {
    uint32_t count;
    uint32_t di[4], dj[4];
    float w[4];
};

// Nearest lattice point of a quad cell: the rounded coordinates (quad positioning), or the
// vertex of the containing half-cell with the largest weight (triangle_pair).
inline void quad_nearest(const QuadCell& c, uint32_t L, bool tri, uint32_t& i, uint32_t& j) {
    if (!tri) {  // (x, y >= 0: the conversion's truncation is the floor)
        i = std::min<uint32_t>(uint32_t(c.x + 0.5f), L);
        j = std::min<uint32_t>(uint32_t(c.y + 0.5f), L);
        return;
    }
    const bool lower = c.lower;
    const float w[3] = {lower ? 1.0f - c.fu : 1.0f - c.fv, lower ? c.fu - c.fv : c.fv - c.fu,
                        lower ? c.fv : c.fu};
    const uint32_t di[3] = {0, lower ? 1u : 0u, 1};
    const uint32_t dj[3] = {0, lower ? 0u : 1u, 1};
    uint32_t best = 0;
    for (uint32_t k = 1; k < 3; ++k)
        if (w[k] > w[best]) best = k;
    i = c.ci + di[best];
    j = c.cj + dj[best];
}

// Bilinear weights of the four corners (quad), or the three of the half-cell
// (triangle_pair).
inline CellCorners quad_corners(const QuadCell& c, bool tri) {
    const float fu = c.fu, fv = c.fv;
    if (!tri)
        return {4,
                {0, 1, 0, 1},
                {0, 0, 1, 1},
                {(1.0f - fu) * (1.0f - fv), fu * (1.0f - fv), (1.0f - fu) * fv, fu * fv}};
    if (c.lower) return {3, {0, 1, 1, 0}, {0, 0, 1, 0}, {1.0f - fu, fu - fv, fv, 0.0f}};
    return {3, {0, 0, 1, 0}, {0, 1, 1, 0}, {1.0f - fv, fv - fu, fu, 0.0f}};
}

// The cell of a triangle lattice of resolution R holding (u, v) (u, v > 0, u + v < 1).
struct TriCell {
    uint32_t ci, cj;
    float fu, fv;
    bool upright;  // the cell (ci, cj), (ci+1, cj), (ci, cj+1); else the inverted one
};

inline TriCell tri_cell(float u, float v, uint32_t R) {
    const float x = u * float(R), y = v * float(R);
    TriCell c;
    c.ci = std::min<uint32_t>(uint32_t(x), R - 1);
    c.cj = std::min<uint32_t>(uint32_t(y), R - 1 - c.ci);
    c.fu = x - float(c.ci);
    c.fv = y - float(c.cj);
    c.upright = c.fu + c.fv <= 1.0f || c.ci + c.cj + 2 > R;
    if (c.upright && c.fu + c.fv > 1.0f) {  // rounding pushed the point past the hypotenuse
        const float s = c.fu + c.fv;
        c.fu /= s;
        c.fv /= s;
    }
    return c;
}

// The vertex of the cell with the largest weight.
inline void tri_nearest(const TriCell& c, uint32_t& i, uint32_t& j) {
    const float fu = c.fu, fv = c.fv;
    if (c.upright) {
        const float w0 = 1.0f - fu - fv;
        if (w0 >= fu && w0 >= fv) {
            i = c.ci;
            j = c.cj;
        } else if (fu >= fv) {
            i = c.ci + 1;
            j = c.cj;
        } else {
            i = c.ci;
            j = c.cj + 1;
        }
        return;
    }
    const float w11 = fu + fv - 1.0f, w10 = 1.0f - fv, w01 = 1.0f - fu;
    if (w11 >= w10 && w11 >= w01) {
        i = c.ci + 1;
        j = c.cj + 1;
    } else if (w10 >= w01) {
        i = c.ci + 1;
        j = c.cj;
    } else {
        i = c.ci;
        j = c.cj + 1;
    }
}

// Linear weights of the cell's three corners.
inline CellCorners tri_corners(const TriCell& c) {
    const float fu = c.fu, fv = c.fv;
    if (!c.upright)
        return {3, {1, 1, 0, 0}, {1, 0, 1, 0}, {fu + fv - 1.0f, 1.0f - fv, 1.0f - fu, 0.0f}};
    return {3, {0, 1, 0, 0}, {0, 0, 1, 0}, {1.0f - fu - fv, fu, fv, 0.0f}};
}

// ---- quad lattices: quad faces and N-gon sub-faces ------------------------------------------

struct QuadLattice {
    const ColorLayout& l;
    uint32_t f, sub, n, L;
    bool ngon;

    LatticeValue value(uint32_t i, uint32_t j) const { return l.lattice_value(f, sub, i, j); }

    // Outer edge behind side sd (0: v=0, 1: u=1, 2: v=1, 3: u=0), or kInvalidIndex for the
    // spokes of an N-gon sub-face.
    uint32_t side_edge_corner(uint32_t sd) const {
        if (!ngon) return sd;
        if (sd == 0) return sub;
        if (sd == 3) return (sub + n - 1) % n;
        return kInvalidIndex;
    }
    // Canonical edge parameter of the side point whose raw coordinate (u for sides 0 and 2,
    // v for sides 1 and 3) is x: snapped to the canonical grid before it is turned round,
    // so 1 - x is exact and both faces of an edge get the same t for the same point
    // (layout.hpp, "Canonical edge parameters").
    float side_t(uint32_t sd, float x) const {
        const uint32_t k = side_edge_corner(sd);
        const bool reversed = l.topology().face_edge_reversed(f, k);
        if (!ngon) {
            const bool flipped = (sd >= 2) != reversed;
            const float s = canonical_edge_parameter(x);
            return flipped ? 1.0f - s : s;
        }
        const float half = canonical_edge_parameter(0.5f * x);  // 0.5 * x is exact
        const bool flipped = (sd == 3) != reversed;
        return flipped ? 1.0f - half : half;
    }
    bool side_uniform(uint32_t sd) const {
        const uint32_t k = side_edge_corner(sd);
        if (k == kInvalidIndex) return true;
        const uint32_t e = l.topology().face_edge(f, k);
        // A degenerate edge reads its vertex at every point, lattice points included.
        if (l.topology().is_degenerate_edge(e)) return true;
        const uint32_t Re = l.edge_resolution(e);
        return ngon ? Re == 2 * L : Re == L;
    }
    uint32_t edge_of_side(uint32_t sd) const {
        return l.topology().face_edge(f, side_edge_corner(sd));
    }

    // Spoke side of an N-gon sub-face (sd 1: spoke `sub`, param v; sd 2: spoke sub-1,
    // param u). Always read through the spoke's own sub-face, as (L, m).
    void spoke_weights(uint32_t sd, float x, Filter filter, float scale, Acc& acc) const {
        const uint32_t spoke_sub = sd == 1 ? sub : (sub + n - 1) % n;
        auto at = [&](uint32_t m) { return l.lattice_value(f, spoke_sub, L, m); };
        float y = x * float(L);
        y = y < 0.0f ? 0.0f : (y > float(L) ? float(L) : y);
        if (filter == Filter::nearest) {
            lattice_weights(l, at(std::min<uint32_t>(uint32_t(std::floor(y + 0.5f)), L)), filter,
                            scale, acc);
            return;
        }
        const uint32_t q = std::min<uint32_t>(uint32_t(y), L - 1);
        const float fr = y - float(q);
        if (1.0f - fr != 0.0f) lattice_weights(l, at(q), filter, scale * (1.0f - fr), acc);
        if (fr != 0.0f) lattice_weights(l, at(q + 1), filter, scale * fr, acc);
    }

    void border(uint32_t sd, float x, Filter filter, Acc& acc) const {
        if (side_edge_corner(sd) == kInvalidIndex) {
            spoke_weights(sd, x, filter, 1.0f, acc);
            return;
        }
        edge_weights(l, edge_of_side(sd), side_t(sd, x), filter, 1.0f, acc);
    }

    // scale * (E(t) - ((1-p) A + p B)) for a cell side on a non-uniform outer edge.
    void correction(uint32_t sd, float raw, const LatticeValue& a, const LatticeValue& b, float p,
                    float scale, Acc& acc) const {
        if (scale == 0.0f) return;
        edge_weights(l, edge_of_side(sd), side_t(sd, raw), Filter::linear, scale, acc);
        lattice_weights(l, a, Filter::linear, -scale * (1.0f - p), acc);
        lattice_weights(l, b, Filter::linear, -scale * p, acc);
    }

    void eval(float u, float v, Filter filter, Positioning positioning, Acc& acc) const {
        // Exactly on the border: the edge's own function (outer edges first, so that an
        // N-gon's edge midpoint is read through its edge from every sub-face).
        if (v == 0.0f) return border(0, u, filter, acc);
        if (u == 0.0f) return border(3, v, filter, acc);
        if (u == 1.0f) return border(1, v, filter, acc);
        if (v == 1.0f) return border(2, u, filter, acc);

        const QuadCell c = quad_cell(u, v, L);
        const bool tri = positioning == Positioning::triangle_pair;
        if (filter == Filter::nearest) {
            uint32_t i, j;
            quad_nearest(c, L, tri, i, j);
            lattice_weights(l, value(i, j), filter, 1.0f, acc);
            return;
        }
        const CellCorners k = quad_corners(c, tri);
        for (uint32_t m = 0; m < k.count; ++m)
            lattice_weights(l, value(c.ci + k.di[m], c.cj + k.dj[m]), filter, k.w[m], acc);

        // Coons-style corrections towards outer edges whose resolution differs from the
        // lattice's: zero on the other sides of the cell, the edge's function on its side.
        const uint32_t ci = c.ci, cj = c.cj;
        const float fu = c.fu, fv = c.fv;
        const bool lower = c.lower;
        const float L1 = float(L);
        if (cj == 0 && !side_uniform(0) && (!tri || lower)) {
            const float p = tri ? (1.0f - fv > 0.0f ? (fu - fv) / (1.0f - fv) : 0.0f) : fu;
            correction(0, (float(ci) + p) / L1, value(ci, cj), value(ci + 1, cj), p, 1.0f - fv,
                       acc);
        }
        if (ci == L - 1 && !side_uniform(1) && (!tri || lower)) {
            const float p = tri ? (fu > 0.0f ? fv / fu : 0.0f) : fv;
            correction(1, (float(cj) + p) / L1, value(ci + 1, cj), value(ci + 1, cj + 1), p, fu,
                       acc);
        }
        if (cj == L - 1 && !side_uniform(2) && (!tri || !lower)) {
            const float p = tri ? (fv > 0.0f ? fu / fv : 0.0f) : fu;
            correction(2, (float(ci) + p) / L1, value(ci, cj + 1), value(ci + 1, cj + 1), p, fv,
                       acc);
        }
        if (ci == 0 && !side_uniform(3) && (!tri || !lower)) {
            const float p = tri ? (1.0f - fu > 0.0f ? (fv - fu) / (1.0f - fu) : 0.0f) : fv;
            correction(3, (float(cj) + p) / L1, value(ci, cj), value(ci, cj + 1), p, 1.0f - fu,
                       acc);
        }
    }
};

// ---- triangles ------------------------------------------------------------------------------

struct TriLattice {
    const ColorLayout& l;
    uint32_t f, R;

    LatticeValue value(uint32_t i, uint32_t j) const { return l.lattice_value(f, 0, i, j); }

    // Edge 0: v = 0, s = u. Edge 1: u + v = 1, s = v. Edge 2: u = 0, s = 1 - v.
    // Snapped before it is turned round, as QuadLattice::side_t.
    float edge_t(uint32_t k, float x) const {
        const bool reversed = l.topology().face_edge_reversed(f, k);
        const bool flipped = (k == 2) != reversed;
        const float s = canonical_edge_parameter(x);
        return flipped ? 1.0f - s : s;
    }
    bool uniform(uint32_t k) const { return l.edge_resolution(l.topology().face_edge(f, k)) == R; }

    void correction(uint32_t k, float raw, const LatticeValue& a, const LatticeValue& b, float p,
                    float scale, Acc& acc) const {
        if (scale == 0.0f) return;
        edge_weights(l, l.topology().face_edge(f, k), edge_t(k, raw), Filter::linear, scale, acc);
        lattice_weights(l, a, Filter::linear, -scale * (1.0f - p), acc);
        lattice_weights(l, b, Filter::linear, -scale * p, acc);
    }

    void eval(float u, float v, Filter filter, Acc& acc) const {
        const Topology& t = l.topology();
        if (v == 0.0f) return edge_weights(l, t.face_edge(f, 0), edge_t(0, u), filter, 1.0f, acc);
        if (u == 0.0f) return edge_weights(l, t.face_edge(f, 2), edge_t(2, v), filter, 1.0f, acc);
        if (u + v >= 1.0f) {
            const float s = v > 1.0f ? 1.0f : v;
            return edge_weights(l, t.face_edge(f, 1), edge_t(1, s), filter, 1.0f, acc);
        }
        const TriCell c = tri_cell(u, v, R);
        if (filter == Filter::nearest) {
            uint32_t i, j;
            tri_nearest(c, i, j);
            lattice_weights(l, value(i, j), filter, 1.0f, acc);
            return;
        }
        const CellCorners k = tri_corners(c);
        for (uint32_t m = 0; m < k.count; ++m)
            lattice_weights(l, value(c.ci + k.di[m], c.cj + k.dj[m]), filter, k.w[m], acc);
        if (!c.upright) return;  // inverted cells never touch the border
        const uint32_t ci = c.ci, cj = c.cj;
        const float fu = c.fu, fv = c.fv;
        const LatticeValue a = value(ci, cj), b = value(ci + 1, cj), d = value(ci, cj + 1);
        const float Rf = float(R);
        if (cj == 0 && !uniform(0)) {
            const float p = 1.0f - fv > 0.0f ? fu / (1.0f - fv) : 0.0f;
            correction(0, (float(ci) + p) / Rf, a, b, p, 1.0f - fv, acc);
        }
        if (ci == 0 && !uniform(2)) {
            const float p = 1.0f - fu > 0.0f ? fv / (1.0f - fu) : 0.0f;
            correction(2, (float(cj) + p) / Rf, a, d, p, 1.0f - fu, acc);
        }
        if (ci + cj + 1 == R && !uniform(1)) {
            const float s = fu + fv;
            const float p = s > 0.0f ? fv / s : 0.0f;
            correction(1, (float(cj) + p) / Rf, b, d, p, s, acc);
        }
    }
};

}  // namespace

void validate_point(const ColorLayout& layout, const FacePoint& p, size_t point_index) {
    const Topology& t = layout.topology();
    auto fail = [&](const std::string& what) {
        throw Error(ErrorCode::invalid_argument,
                    "point " + std::to_string(point_index) + " (face " + std::to_string(p.face) +
                        ", sub-face " + std::to_string(p.sub) + ", u " + std::to_string(p.u) +
                        ", v " + std::to_string(p.v) + "): " + what);
    };
    if (p.face >= t.num_faces())
        fail("face is out of range (the cage has " + std::to_string(t.num_faces()) + " faces)");
    const uint32_t subs = layout.num_subfaces(p.face);
    if (p.sub >= subs)
        fail("sub-face is out of range (face " + std::to_string(p.face) + " has " +
             std::to_string(subs) + (subs == 1 ? " sub-face)" : " sub-faces)"));
    if (!std::isfinite(p.u) || !std::isfinite(p.v)) fail("u and v must be finite");
    if (p.u < 0.0f || p.u > 1.0f || p.v < 0.0f || p.v > 1.0f) fail("u and v must be in [0, 1]");
    if (layout.face_shape(p.face) == FaceShape::triangle && p.u + p.v > 1.0f + 1e-6f)
        fail("u + v must be at most 1 on a triangle");
}

void color_weights(const ColorLayout& layout, const FacePoint& p, Filter filter,
                   ColorWeights& out) noexcept {
    out.count = 0;
    Acc acc{out};
    const uint32_t n = layout.topology().face_size(p.face);
    const FaceShape shape = layout.face_shape(p.face);
    const float u = p.u < 0.0f ? 0.0f : (p.u > 1.0f ? 1.0f : p.u);
    const float v = p.v < 0.0f ? 0.0f : (p.v > 1.0f ? 1.0f : p.v);
    if (shape == FaceShape::triangle) {
        TriLattice{layout, p.face, layout.face_resolution(p.face)}.eval(u, v, filter, acc);
        return;
    }
    const bool divided = shape == FaceShape::divided;
    QuadLattice q{layout, p.face, divided ? p.sub : 0u, n, layout.lattice_resolution(p.face),
                  divided};
    q.eval(u, v, filter, layout.positioning(), acc);
}

namespace {

template <typename Read>
void accumulate(const ColorWeights& w, uint32_t channels, Read read, float* out) {
    for (uint32_t c = 0; c < channels; ++c) out[c] = 0.0f;
    for (uint32_t k = 0; k < w.count; ++k) {
        const float weight = w.weight[k];
        for (uint32_t c = 0; c < channels; ++c) out[c] += weight * read(w.index[k], c);
    }
}

// Where border lattice point (i, j) of a quad of lattice resolution L is: corner vertex k
// (s = 0), or step s (1 .. L-1, in the face's direction) along the face's edge k, which
// runs from corner k to corner k + 1. The fast path and the uniform kernels name the
// colors of a face's border through it (tri_border_point for triangles).
struct BorderPoint {
    uint32_t k, s;
};
inline BorderPoint quad_border_point(uint32_t L, uint32_t i, uint32_t j) {
    if (j == 0)
        return i == 0 ? BorderPoint{0, 0} : (i == L ? BorderPoint{1, 0} : BorderPoint{0, i});
    if (j == L)
        return i == L ? BorderPoint{2, 0} : (i == 0 ? BorderPoint{3, 0} : BorderPoint{2, L - i});
    return i == L ? BorderPoint{1, j} : BorderPoint{3, L - j};
}

// The same for border lattice point (i, j) (i + j <= L) of a triangle of resolution L: edge
// 0 runs from corner 0 along v = 0, edge 1 from corner 1 along u + v = 1, edge 2 from corner
// 2 along u = 0.
inline BorderPoint tri_border_point(uint32_t L, uint32_t i, uint32_t j) {
    if (j == 0)
        return i == 0 ? BorderPoint{0, 0} : (i == L ? BorderPoint{1, 0} : BorderPoint{0, i});
    if (i + j == L) return j == L ? BorderPoint{2, 0} : BorderPoint{1, j};
    return BorderPoint{2, L - j};
}

// UniformTriangles' weighted sum, channel by channel in registers, in the order the weights
// are added: the general path's accumulate() without a ColorWeights. kU8: the
// colors are u8, so every term is +0 or a finite value and a zero weight's term (+0)
// changes no bit of a sum that started at +0: it is added (no branch) where Acc skips it;
// f16 and f32 colors may be -0 or infinite, so there a zero weight is skipped as Acc does.
// (UniformQuads spells the same sum out: through this struct the quad torus measured 5-10%
// slower, as given and by face, in three alternating rounds.)
template <uint32_t kFixed, bool kU8, typename Read>
struct RegisterSum {
    RegisterSum(uint32_t channels, Read read) : ch(kFixed != 0 ? kFixed : channels), read(read) {
        for (uint32_t c = 0; c < ch; ++c) sum[c] = 0.0f;
    }
    void add(uint64_t index, float weight) {
        if (!kU8 && weight == 0.0f) return;  // as Acc
        for (uint32_t c = 0; c < ch; ++c) sum[c] += weight * read(index, c);
    }
    void store(float* out) const {
        for (uint32_t c = 0; c < ch; ++c) out[c] = sum[c];
    }

    const uint32_t ch;
    Read read;
    float sum[kFixed != 0 ? kFixed : kMaxChannels];
};

// What the one-pass kernels of uniform layouts (UniformQuads, UniformTriangles) read of the
// layout: the lattice resolution, where face and edge colors start, the corner tables and
// the colors.
struct UniformFaces {
    UniformFaces(const ColorLayout& layout, const uint8_t* colors, size_t bytes_per_color)
        : L_(layout.uniform_lattice_resolution()),
          num_faces_(layout.topology().num_faces()),
          face0_(layout.face_color_offset(0)),
          face_count_(layout.face_color_count(0)),
          edge0_(layout.topology().num_vertices()),
          corner_vertices_(layout.topology().corner_vertices().data()),
          corner_edges_(layout.topology().corner_edges().data()),
          colors_(colors),
          bytes_per_color_(bytes_per_color) {}

    // The vertex or edge color at border point b of face f (n corners, every face of the
    // layout has n), named straight from the face's corner vertices and edges: b.s == 0
    // reads one corner vertex, else two (whose order is Topology::face_edge_reversed) and
    // one corner edge. Cheaper than a per-run table of the face's border colors (eval3's
    // FaceBorder) on batches of one point a face (measured on random and sorted batches).
    uint64_t border_color(uint32_t f, uint32_t n, BorderPoint b) const {
        const uint32_t* vertex = corner_vertices_ + size_t(f) * n;
        if (b.s == 0) return vertex[b.k];
        const bool reversed = vertex[b.k] > vertex[b.k + 1 == n ? 0 : b.k + 1];
        return edge0_ + uint64_t(corner_edges_[size_t(f) * n + b.k]) * (L_ - 1) +
               (reversed ? L_ - b.s : b.s) - 1;
    }

    // Nearest in stages (evaluate's visit_nearest): a point's plan, its lattice point (i, j),
    // found a few points ahead of its evaluation; then its color index (color_index),
    // closer to it. kNoPlan for a point the kernel does not evaluate (not valid, or
    // exactly on the face's border: the general path's).
    static constexpr uint64_t kNoPlan = ~uint64_t(0);
    static uint64_t pack_plan(uint32_t i, uint32_t j) { return uint64_t(i) | uint64_t(j) << 32; }
    static void unpack_plan(uint64_t plan, uint32_t& i, uint32_t& j) {
        i = uint32_t(plan);
        j = uint32_t(plan >> 32);
    }
    void prefetch_color(uint64_t index) const {
        __builtin_prefetch(colors_ + index * bytes_per_color_);
    }
    // The color at `index` (from the plan) into out: 0 + 1 * x, as the general path sums a
    // single color of weight 1 (that is x itself for u8: no -0 among them).
    template <uint32_t kFixed, bool kU8, typename Read>
    void store_nearest(uint64_t index, uint32_t channels, Read read, float* out) const {
        const uint32_t ch = kFixed != 0 ? kFixed : channels;
        for (uint32_t k = 0; k < ch; ++k)
            out[k] = kU8 ? read(index, k) : 0.0f + 1.0f * read(index, k);
    }

    const uint32_t L_, num_faces_;
    const uint64_t face0_, face_count_, edge0_;
    const uint32_t* corner_vertices_;
    const uint32_t* corner_edges_;
    const uint8_t* colors_;
    const size_t bytes_per_color_;
};

// ---- the fast path --------------------------------------------------------------------------
//
// For layouts that are not uniform (uniform ones take UniformQuads or UniformTriangles): a
// point of a quad or a triangle (not on its border) whose cell corners are all interior
// colors, named without ColorLayout::lattice_value. It adds the general path's corners,
// with the general path's weights, in its order, through the same Acc, so the weights (and
// so the bytes) are the general path's. Face data is looked up once per run of points on
// one face.
class FastPath {
  public:
    FastPath(const ColorLayout& layout, Filter filter)
        : l_(layout),
          nearest_(filter == Filter::nearest),
          tri_pair_(layout.positioning() == Positioning::triangle_pair) {}

    // The weights of p (a validated point) into w; false where the general path must
    // compute them.
    bool weights(const FacePoint& p, ColorWeights& w) {
        if (p.face != face_) load_face(p.face);
        if (shape_ == FaceShape::divided) return false;
        const float u = p.u, v = p.v;
        w.count = 0;
        Acc acc{w};
        uint32_t i, j;
        if (shape_ == FaceShape::quad) {
            if (v == 0.0f || u == 0.0f || u == 1.0f || v == 1.0f) return false;  // the edge's
            const QuadCell c = quad_cell(u, v, L_);
            if (nearest_) {
                quad_nearest(c, L_, tri_pair_, i, j);
                return add(i, j, 1.0f, acc);
            }
            const CellCorners k = quad_corners(c, tri_pair_);
            for (uint32_t m = 0; m < k.count; ++m)
                if (!add(c.ci + k.di[m], c.cj + k.dj[m], k.w[m], acc)) return false;
            return true;
        }
        if (v == 0.0f || u == 0.0f || u + v >= 1.0f) return false;
        const TriCell c = tri_cell(u, v, L_);
        if (nearest_) {
            tri_nearest(c, i, j);
            return add(i, j, 1.0f, acc);
        }
        const CellCorners k = tri_corners(c);
        for (uint32_t m = 0; m < k.count; ++m)
            if (!add(c.ci + k.di[m], c.cj + k.dj[m], k.w[m], acc)) return false;
        return true;
    }

  private:
    void load_face(uint32_t f) {
        face_ = f;
        shape_ = l_.face_shape(f);
        if (shape_ == FaceShape::divided) return;
        L_ = l_.face_resolution(f);
        base_ = l_.face_color_offset(f);
    }

    // Adds the color at interior lattice point (i, j) (i + j < L on a triangle) as
    // lattice_value names it; false for a border point. The corners of one cell are distinct
    // interior colors, so Acc needs no search.
    bool add(uint32_t i, uint32_t j, float weight, Acc& acc) {
        const uint32_t L = L_;
        const bool quad = shape_ == FaceShape::quad;
        if (i > 0 && j > 0 && (quad ? i < L && j < L : i + j < L)) {
            acc.add_distinct(quad ? base_ + uint64_t(j - 1) * (L - 1) + (i - 1)
                                  : l_.face_color_index(face_, 0, i, j),
                             weight);
            return true;
        }
        return false;
    }

    const ColorLayout& l_;
    const bool nearest_, tri_pair_;

    uint32_t face_ = kInvalidIndex;  // the face loaded last
    FaceShape shape_ = FaceShape::divided;
    uint32_t L_ = 0;
    uint64_t base_ = 0;
};

// ---- uniform layouts of quads ---------------------------------------------------------------
//
// The common case (a quad cage at one resolution: ColorLayout::uniform_lattice_resolution()
// with quad faces) in one pass over the batch: each point is checked as validate_point
// would (it is called to name the first bad one), its cell found with quad_cell, its corners
// and weights listed with quad_corners and summed in that order straight into registers (no
// ColorWeights); nearest finds its lattice point with quad_nearest (in stages where it
// prefetches: nearest_plan, color_index, evaluate's visit_nearest). A face's colors start at
// an offset computed from its index; interior corners are named from it without touching the
// topology, border corners (vertex and edge colors) from the face's corner vertices and edges.
// Points exactly on the border take the general path, as in FastPath. Same weights, same order, so
// the general path's bytes.
class UniformQuads : public UniformFaces {  // (public: visit_nearest reads its plans)
  public:
    UniformQuads(const ColorLayout& layout, Filter filter, const uint8_t* colors,
                 size_t bytes_per_color)
        : UniformFaces(layout, colors, bytes_per_color),
          nearest_(filter == Filter::nearest),
          tri_pair_(layout.positioning() == Positioning::triangle_pair) {}

    // validate_point's test for a face of this layout (NaN fails every comparison).
    bool valid(const FacePoint& p) const {
        return p.face < num_faces_ && p.sub == 0 && p.u >= 0.0f && p.u <= 1.0f && p.v >= 0.0f &&
               p.v <= 1.0f;
    }
    // Whether evaluate() calls the prefetches below (always: measured on the 1M-quad torus).
    bool prefetches() const { return true; }
    bool nearest() const { return nearest_; }

    // Nearest in stages (UniformFaces::kNoPlan): the plan of p, its lattice point as
    // quad_nearest finds it, prefetching the face's corner vertices (and edges) where that
    // point is a vertex's (an edge's) color; color_index (below) names its color later.
    __attribute__((always_inline)) uint64_t nearest_plan(const FacePoint& p) const {
        const float u = p.u, v = p.v;
        if (!valid(p) || v == 0.0f || u == 0.0f || u == 1.0f || v == 1.0f) return kNoPlan;
        const uint32_t L = L_;
        uint32_t i, j;
        quad_nearest(quad_cell(u, v, L), L, tri_pair_, i, j);
        const bool border = i == 0 || j == 0 || i == L || j == L;
        if (border) {
            __builtin_prefetch(corner_vertices_ + size_t(p.face) * 4);
            if (quad_border_point(L, i, j).s != 0)
                __builtin_prefetch(corner_edges_ + size_t(p.face) * 4);
        }
        return pack_plan(i, j);
    }
    // The color at lattice point (i, j) of face f: an interior one from the face's offset,
    // a border one from the topology.
    uint64_t color_index(uint32_t f, uint32_t i, uint32_t j) const {
        const uint32_t L = L_;
        if (i > 0 && j > 0 && i < L && j < L)
            return face0_ + uint64_t(f) * face_count_ + uint64_t(j - 1) * (L - 1) + (i - 1);
        return border_index(f, i, j);
    }

    // The color at p (a valid point) into out[0 .. channels); false for a point on the
    // face's border (the general path's). kU8: the colors are u8, so every term of the sum
    // is +0 or more and a zero weight's term (+0) changes no bit: it is added instead of
    // skipped (Acc skips it), which leaves the bilinear sum without branches.
    // Border colors are named straight from the topology (border_index): a per-run table
    // of the face's border colors measured 10-30% slower on random and sorted batches, where
    // a run is one point (docs/performance.md, "Nearest and dense batches").
    template <uint32_t kFixed, bool kU8, typename Read>
    bool eval(const FacePoint& p, uint32_t channels, Read read, float* out) const {
        const float u = p.u, v = p.v;
        if (v == 0.0f || u == 0.0f || u == 1.0f || v == 1.0f) return false;
        const uint32_t ch = kFixed != 0 ? kFixed : channels;
        float sum[kFixed != 0 ? kFixed : kMaxChannels];
        for (uint32_t c = 0; c < ch; ++c) sum[c] = 0.0f;
        auto add = [&](uint64_t index, float weight) {
            if (!kU8 && weight == 0.0f) return;  // as Acc::add_distinct
            for (uint32_t c = 0; c < ch; ++c) sum[c] += weight * read(index, c);
        };
        const uint32_t L = L_;
        const QuadCell c = quad_cell(u, v, L);
        const uint64_t base = face0_ + uint64_t(p.face) * face_count_;
        // color_index, with the face's base and L at hand (calling it measured 3% slower on
        // the cow's batches).
        auto index = [&](uint32_t i, uint32_t j) {
            if (i > 0 && j > 0 && i < L && j < L) return base + uint64_t(j - 1) * (L - 1) + (i - 1);
            return border_index(p.face, i, j);
        };
        if (nearest_) {  // (where visit_nearest's stages do not run)
            uint32_t i, j;
            quad_nearest(c, L, tri_pair_, i, j);
            const uint64_t at = index(i, j);
            if (kU8) {  // 0 + 1 * x is x for every u8 color (no -0 among them)
                for (uint32_t k = 0; k < ch; ++k) out[k] = read(at, k);
                return true;
            }
            add(at, 1.0f);
        } else if (!tri_pair_) {  // corners (0, 0), (1, 0), (0, 1), (1, 1) of the cell
            const CellCorners k = quad_corners(c, false);
            uint64_t i00, i10, i01, i11;
            if (c.ci > 0 && c.cj > 0 && c.ci + 1 < L && c.cj + 1 < L) {  // an interior cell
                i00 = base + uint64_t(c.cj - 1) * (L - 1) + (c.ci - 1);
                i10 = i00 + 1;
                i01 = i00 + (L - 1);
                i11 = i01 + 1;
            } else {
                i00 = index(c.ci, c.cj);
                i10 = index(c.ci + 1, c.cj);
                i01 = index(c.ci, c.cj + 1);
                i11 = index(c.ci + 1, c.cj + 1);
            }
            add(i00, k.w[0]);
            add(i10, k.w[1]);
            add(i01, k.w[2]);
            add(i11, k.w[3]);
        } else {
            const CellCorners k = quad_corners(c, true);
            for (uint32_t m = 0; m < k.count; ++m) {
                if (k.w[m] == 0.0f) continue;  // as Acc::add_distinct
                add(index(c.ci + k.di[m], c.cj + k.dj[m]), k.w[m]);
            }
        }
        for (uint32_t k = 0; k < ch; ++k) out[k] = sum[k];
        return true;
    }

    // Software prefetch for linear, in two stages for a point some places ahead: topology(p)
    // first (the face's corner vertices and edges, where its cell reaches the border),
    // colors(p) later (the two lattice rows of its cell in the face's colors, and the vertex
    // and edge colors of its border corners, named from the topology fetched before).
    void prefetch_topology(const FacePoint& p) const {
        if (!(p.face < num_faces_)) return;  // (not validated yet)
        uint32_t ci, cj;
        if (!border_cell(p, ci, cj)) return;
        __builtin_prefetch(corner_vertices_ + size_t(p.face) * 4);
        __builtin_prefetch(corner_edges_ + size_t(p.face) * 4);
    }
    void prefetch_colors(const FacePoint& p) const {
        const uint32_t L = L_;
        if (L < 2 || !(p.face < num_faces_)) return;  // (not validated yet)
        uint32_t ci, cj;
        const bool on_border = border_cell(p, ci, cj);
        const uint8_t* face =
            colors_ + (face0_ + uint64_t(p.face) * face_count_) * bytes_per_color_;
        const uint64_t i = std::max<uint32_t>(ci, 1) - 1;
        const uint64_t j0 = std::max<uint32_t>(cj, 1) - 1;
        const uint64_t j1 = std::min<uint32_t>(cj + 1, L - 1) - 1;
        __builtin_prefetch(face + (j0 * (L - 1) + i) * bytes_per_color_);
        __builtin_prefetch(face + (j1 * (L - 1) + i) * bytes_per_color_);
        if (!on_border) return;
        for (uint32_t dj = 0; dj < 2; ++dj)
            for (uint32_t di = 0; di < 2; ++di) {
                const uint32_t a = ci + di, b = cj + dj;
                if (a == 0 || b == 0 || a == L || b == L)
                    __builtin_prefetch(colors_ + border_index(p.face, a, b) * bytes_per_color_);
            }
    }

  private:
    // The cell of p as quad_cell finds it (clamped: p may not be validated yet); true where it
    // reaches the face's border.
    bool border_cell(const FacePoint& p, uint32_t& ci, uint32_t& cj) const {
        const uint32_t L = L_;
        const float x = p.u * float(L), y = p.v * float(L);
        ci = x > 0.0f ? std::min<uint32_t>(uint32_t(std::min(x, float(L))), L - 1) : 0;
        cj = y > 0.0f ? std::min<uint32_t>(uint32_t(std::min(y, float(L))), L - 1) : 0;
        return ci == 0 || cj == 0 || ci + 1 == L || cj + 1 == L;
    }

    // The vertex or edge color at border lattice point (i, j) of face f, from the topology.
    uint64_t border_index(uint32_t f, uint32_t i, uint32_t j) const {
        return border_color(f, 4, quad_border_point(L_, i, j));
    }

    const bool nearest_, tri_pair_;
};

// Colors of at least this many bytes are beyond a core's caches: UniformTriangles prefetches
// only then.
constexpr size_t kPrefetchMinColorBytes = size_t(4) << 20;

// ---- uniform layouts of triangles -----------------------------------------------------------
//
// UniformQuads' counterpart for a triangle cage at one resolution R (ColorLayout::
// uniform_lattice_resolution() with triangle faces, as the cow is): one pass, each point
// checked as validate_point would, its cell found with tri_cell, its corners and weights
// listed with tri_corners and summed in that order in registers (nearest: tri_nearest, in
// stages as UniformQuads). Interior
// corners are named from the face's color offset and the triangular row numbering of
// ColorLayout::face_color_index (row j holds R - 1 - j colors); border corners (vertex and
// edge colors) from the face's three corner vertices and edges (tri_border_point,
// UniformFaces::border_color). A uniform layout has no edge correction and no degenerate
// edge (so a cell's corners are three distinct colors and Acc merges none): the same
// weights in the same order as the general path, so its bytes. Points exactly on the border (u = 0,
// v = 0, u + v >= 1) take the general path.
class UniformTriangles : public UniformFaces {
  public:
    UniformTriangles(const ColorLayout& layout, Filter filter, const ColorBuffer& colors)
        : UniformFaces(layout, colors.data(), colors.bytes_per_color()),
          nearest_(filter == Filter::nearest),
          prefetch_(colors.size_bytes() >= kPrefetchMinColorBytes) {}

    // validate_point's test for a face of this layout (NaN fails every comparison).
    bool valid(const FacePoint& p) const {
        return p.face < num_faces_ && p.sub == 0 && p.u >= 0.0f && p.u <= 1.0f && p.v >= 0.0f &&
               p.v <= 1.0f && p.u + p.v <= 1.0f + 1e-6f;
    }

    // Whether evaluate() calls the prefetches below: only for colors beyond a core's caches.
    // Below (the cow at R = 16, 2.25 MB, just beyond the dev VM's 2 MiB L2), prefetching
    // measured up to 2x slower on random batches and 25% slower on the unbake's; at R = 64
    // (36 MB) it gains 20% on random batches (docs/performance.md).
    bool prefetches() const { return prefetch_; }
    bool nearest() const { return nearest_; }

    // Nearest in stages, as UniformQuads: the lattice point as tri_nearest finds it,
    // prefetching the face's corner vertices and edges where it is on the border.
    __attribute__((always_inline)) uint64_t nearest_plan(const FacePoint& p) const {
        const float u = p.u, v = p.v;
        if (!valid(p) || v == 0.0f || u == 0.0f || u + v >= 1.0f) return kNoPlan;
        const uint32_t R = L_;
        uint32_t i, j;
        tri_nearest(tri_cell(u, v, R), i, j);
        const bool border = i == 0 || j == 0 || i + j == R;
        if (border) {
            __builtin_prefetch(corner_vertices_ + size_t(p.face) * 3);
            __builtin_prefetch(corner_edges_ + size_t(p.face) * 3);
        }
        return pack_plan(i, j);
    }
    // The color at lattice point (i, j) of face f, as UniformQuads::color_index.
    uint64_t color_index(uint32_t f, uint32_t i, uint32_t j) const {
        if (i > 0 && j > 0 && i + j < L_)
            return face0_ + uint64_t(f) * face_count_ + row_offset(j) + (i - 1);
        return border_index(f, i, j);
    }

    // The color at p (a valid point) into out[0 .. channels); false for a point on the
    // face's border. Zero weights as RegisterSum says (added for u8, skipped for f16 and
    // f32). Inlined into evaluate's loop: a call per point measured 15% slower on the
    // unbake's batches.
    template <uint32_t kFixed, bool kU8, typename Read>
    __attribute__((always_inline)) bool eval(const FacePoint& p, uint32_t channels, Read read,
                                             float* out) const {
        const float u = p.u, v = p.v;
        if (v == 0.0f || u == 0.0f || u + v >= 1.0f) return false;
        const uint32_t ch = kFixed != 0 ? kFixed : channels;
        RegisterSum<kFixed, kU8, Read> sum(ch, read);
        auto add = [&](uint64_t index, float weight) { sum.add(index, weight); };
        const uint32_t R = L_;
        const TriCell c = tri_cell(u, v, R);
        const uint64_t base = face0_ + uint64_t(p.face) * face_count_;
        auto index = [&](uint32_t i, uint32_t j) {  // color_index, as UniformQuads::eval's
            if (i > 0 && j > 0 && i + j < R) return base + row_offset(j) + (i - 1);
            return border_index(p.face, i, j);
        };
        if (nearest_) {  // (where visit_nearest's stages do not run)
            uint32_t i, j;
            tri_nearest(c, i, j);
            const uint64_t at = index(i, j);
            if (kU8) {  // 0 + 1 * x is x for every u8 color
                for (uint32_t k = 0; k < ch; ++k) out[k] = read(at, k);
                return true;
            }
            add(at, 1.0f);
        } else {
            const CellCorners k = tri_corners(c);
            uint64_t a, b, d;  // the corners in k's order
            const bool interior = c.ci > 0 && c.cj > 0 && c.ci + c.cj + (c.upright ? 1 : 2) < R;
            if (interior) {
                const uint64_t row = base + row_offset(c.cj) + (c.ci - 1);  // (ci, cj)
                const uint64_t next = row + (R - 1 - c.cj);                 // (ci, cj + 1)
                a = c.upright ? row : next + 1;
                b = row + 1;
                d = next;
            } else {
                a = index(c.ci + k.di[0], c.cj + k.dj[0]);
                b = index(c.ci + k.di[1], c.cj + k.dj[1]);
                d = index(c.ci + k.di[2], c.cj + k.dj[2]);
            }
            add(a, k.w[0]);
            add(b, k.w[1]);
            add(d, k.w[2]);
        }
        sum.store(out);
        return true;
    }

    // Software prefetch for linear in two stages, as UniformQuads: the face's corner vertices
    // and edges where p's cell reaches the border, then its colors: the two interior rows
    // around its cell, and the border corners named from the topology.
    void prefetch_topology(const FacePoint& p) const {
        if (!(p.face < num_faces_)) return;  // (not validated yet)
        uint32_t ci, cj;
        if (!near_cell(p, ci, cj)) return;
        __builtin_prefetch(corner_vertices_ + size_t(p.face) * 3);
        __builtin_prefetch(corner_edges_ + size_t(p.face) * 3);
    }
    void prefetch_colors(const FacePoint& p) const {
        const uint32_t R = L_;
        if (!(p.face < num_faces_)) return;  // (not validated yet)
        const uint64_t base = face0_ + uint64_t(p.face) * face_count_;
        uint32_t i, j;
        const bool border = near_cell(p, i, j);
        if (R >= 3) {
            const uint32_t j0 = std::min<uint32_t>(std::max<uint32_t>(j, 1), R - 2);
            const uint64_t row = base + row_offset(j0) + (std::max<uint32_t>(i, 1) - 1);
            __builtin_prefetch(colors_ + row * bytes_per_color_);
            __builtin_prefetch(colors_ + (row + (R - 1 - j0)) * bytes_per_color_);
        }
        if (!border) return;
        const uint32_t di[3] = {0, 1, 0}, dj[3] = {0, 0, 1};
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t a = i + di[k], b = j + dj[k];
            if (a == 0 || b == 0 || a + b >= R)
                __builtin_prefetch(colors_ +
                                   border_index(p.face, a, std::min(b, R - a)) * bytes_per_color_);
        }
    }

  private:
    // Colors of a face before interior row j (1 .. R-2), rows j' < j holding R - 1 - j'
    // (ColorLayout::face_color_index's numbering; below 2^32 for R <= kMaxResolution).
    uint32_t row_offset(uint32_t j) const {
        const uint32_t r = j - 1;
        return r * (L_ - 1) - r * (r + 1) / 2;
    }

    // The upright cell of p as tri_cell finds it, clamped (p may not be validated yet); true
    // where that cell reaches the border (a guess for the inverted cells: a prefetch).
    bool near_cell(const FacePoint& p, uint32_t& ci, uint32_t& cj) const {
        const uint32_t R = L_;
        const float x = p.u * float(R), y = p.v * float(R);
        ci = x > 0.0f ? std::min<uint32_t>(uint32_t(std::min(x, float(R))), R - 1) : 0;
        cj = y > 0.0f ? std::min<uint32_t>(uint32_t(std::min(y, float(R))), R - 1 - ci) : 0;
        return ci == 0 || cj == 0 || ci + cj + 2 >= R;
    }

    // The vertex or edge color at border lattice point (i, j) of face f, from the topology.
    uint64_t border_index(uint32_t f, uint32_t i, uint32_t j) const {
        return border_color(f, 3, tri_border_point(L_, i, j));
    }

    const bool nearest_, prefetch_;
};

// How far ahead the as-given order prefetches (points).
constexpr size_t kPrefetchDistance = 24;
// BatchOrder::by_face groups chunks of this many points at a time (bounded scratch: 20
// bytes per point of a chunk, and a count per bucket).
constexpr size_t kGroupChunk = size_t(1) << 20;
// A point of a grouped chunk and its position in the chunk.
struct GroupedPoint {
    FacePoint point;
    uint32_t index;
};

// The points of one chunk (at most kGroupChunk), grouped by face into `out`: a stable
// counting sort on face >> shift, the shift chosen so that there are no more buckets than
// points (O(points) time and memory, whatever the face count; faces within one bucket are
// neighbours in memory). The copy is read in order afterwards, so evaluation reads no
// point out of order. check(point, i) sees every point, in order, before its face is used.
template <typename Check>
void group_by_face(const FacePoint* points, size_t n, uint32_t num_faces,
                   std::vector<uint32_t>& start, std::vector<GroupedPoint>& out, Check check) {
    uint32_t shift = 0;
    while ((uint64_t(num_faces - 1) >> shift) + 1 > n) ++shift;
    start.assign(((size_t(num_faces) - 1) >> shift) + 2, 0);
    for (size_t i = 0; i < n; ++i) {
        check(points[i], i);
        ++start[(points[i].face >> shift) + 1];
    }
    for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    out.resize(n);
    for (size_t i = 0; i < n; ++i) out[start[points[i].face >> shift]++] = {points[i], uint32_t(i)};
}

}  // namespace

const char* to_string(BatchOrder o) noexcept {
    switch (o) {
        case BatchOrder::as_given:
            return "as-given";
        case BatchOrder::by_face:
            return "by-face";
        default:
            return "automatic";
    }
}

void evaluate(const MeshColors& colors, Span<const FacePoint> points, Filter filter, float* out,
              size_t out_stride, BatchOrder order) {
    const ColorLayout& layout = colors.layout();
    // Uniform layouts check each point where they reach it (UniformQuads, UniformTriangles:
    // one pass over the batch); the others validate the batch first.
    const bool uniform = layout.uniform_lattice_resolution() != 0;
    const bool uniform_quads = uniform && layout.face_shape(0) == FaceShape::quad;
    if (!uniform)
        for (size_t i = 0; i < points.size(); ++i) validate_point(layout, points[i], i);
    if (points.empty()) return;
    const ColorBuffer& buf = colors.colors();
    const uint32_t channels = buf.channels();
    if (out_stride == 0) out_stride = channels;
    // BatchOrder::automatic is the input order: grouping by face measured slower on every
    // batch tried on the dev VM's current CPU (docs/performance.md, "Grouping by face on the
    // Intel CPU").
    if (order == BatchOrder::automatic) order = BatchOrder::as_given;
    const uint8_t* bytes = buf.data();
    FastPath fast(layout, filter);
    const UniformQuads quads(layout, filter, bytes, buf.bytes_per_color());
    const UniformTriangles triangles(layout, filter, buf);
    ColorWeights w;
    // Run with the channel count as a constant where it is a common one (1, 3, 4), so the
    // sums unroll; the arithmetic is the same either way.
    auto run_channels = [&](auto read, auto fixed, auto u8) {
        constexpr uint32_t kFixed = decltype(fixed)::value;
        constexpr bool kU8 = decltype(u8)::value;
        const uint32_t ch = kFixed != 0 ? kFixed : channels;
        constexpr size_t D = kPrefetchDistance;
        // visit (below) for nearest on a one-pass kernel that prefetches (colors beyond a
        // core's caches), in three stages D points apart: each point's lattice point is
        // found once, 2D ahead (its plan, prefetching the topology it needs), its color
        // index D ahead (prefetching that color), and the color stored when the point is
        // reached; a ring holds plans and indices in between. The first two points of a run
        // on one face take the stages too (skipping the point after a new face measured
        // slower on batches sorted by face: a face's 49 interior colors span two or three
        // lines); the rest of a run is evaluated where it is reached, as linear is (its
        // face's colors are cached or on their way; docs/performance.md, "Nearest in
        // stages"). A point without a plan (invalid, or on its face's border) is checked
        // and takes the general path where it is reached.
        auto visit_nearest = [&](const auto* kernel, size_t m, auto at, auto out_at, bool checked) {
            auto store = [&](size_t k, uint64_t index) {
                float* o = out_at(k);
                if (index != kernel->kNoPlan) {
                    kernel->template store_nearest<kFixed, kU8>(index, ch, read, o);
                    return;
                }
                const FacePoint& p = at(k);
                if (!checked && !kernel->valid(p)) validate_point(layout, p, k);
                color_weights(layout, p, filter, w);
                accumulate(w, ch, read, o);
            };
            constexpr size_t kRing = 64;
            static_assert(kRing > 2 * D, "a ring slot per point in flight");
            constexpr uint64_t kDirect = ~uint64_t(1);  // evaluated where it is reached
            uint64_t ring[kRing];
            // The third point of a run on one face and the ones after it: its face's
            // colors are cached or on their way, and the stages only cost (dense batches
            // in face order).
            auto in_run = [&](size_t k) {
                return k >= 2 && at(k).face == at(k - 1).face && at(k - 1).face == at(k - 2).face;
            };
            auto plan = [&](size_t k) {
                ring[k % kRing] = in_run(k) ? kDirect : kernel->nearest_plan(at(k));
            };
            auto color = [&](size_t k) {
                uint64_t& slot = ring[k % kRing];
                if (slot == kernel->kNoPlan || slot == kDirect) return;
                uint32_t i, j;
                kernel->unpack_plan(slot, i, j);
                slot = kernel->color_index(at(k).face, i, j);
                kernel->prefetch_color(slot);
            };
            for (size_t k = 0; k < std::min(2 * D, m); ++k) plan(k);
            for (size_t k = 0; k < std::min(D, m); ++k) color(k);
            for (size_t k = 0; k < m; ++k) {
                if (k + 2 * D < m) plan(k + 2 * D);
                if (k + D < m) color(k + D);
                const uint64_t slot = ring[k % kRing];
                if (slot != kDirect) {
                    store(k, slot);
                    continue;
                }
                const FacePoint& p = at(k);
                float* o = out_at(k);
                if (!checked && !kernel->valid(p)) validate_point(layout, p, k);
                if (kernel->template eval<kFixed, kU8>(p, ch, read, o)) continue;
                color_weights(layout, p, filter, w);
                accumulate(w, ch, read, o);
            }
        };
        // Visits m points in order: at(k) is the k-th, out_at(k) where its color goes;
        // `checked`: validated already (else k names it). `kernel`: the one-pass kernel of a
        // uniform layout, or a FastPath pointer standing for `fast` (validated points, the
        // two-pass path). The kernels prefetch (where they say it pays) for the points D
        // ahead, and their topology 2D ahead; for linear, unless the point before is on the
        // same face (dense batches in face order: its colors are on their way or cached
        // already, and a prefetch per point, its cell found once more, measured 15-25%
        // slower there).
        auto visit = [&](const auto* kernel, size_t m, auto at, auto out_at, bool checked) {
            constexpr bool kOnePass = !std::is_same_v<decltype(kernel), const FastPath*>;
            auto new_face = [&](size_t k) { return at(k).face != at(k - 1).face; };
            bool prefetch = false;
            if constexpr (kOnePass) {
                prefetch = kernel->prefetches();
                if (kernel->nearest() && prefetch)
                    return visit_nearest(kernel, m, at, out_at, checked);
            }
            for (size_t k = 0; k < m; ++k) {
                const FacePoint& p = at(k);
                float* o = out_at(k);
                if constexpr (kOnePass) {
                    if (prefetch && k + 2 * D < m && new_face(k + 2 * D))
                        kernel->prefetch_topology(at(k + 2 * D));
                    if (prefetch && k + D < m && new_face(k + D))
                        kernel->prefetch_colors(at(k + D));
                    if (!checked && !kernel->valid(p)) validate_point(layout, p, k);
                    if (kernel->template eval<kFixed, kU8>(p, ch, read, o)) continue;
                    color_weights(layout, p, filter, w);
                } else {
                    if (!fast.weights(p, w)) color_weights(layout, p, filter, w);
                }
                accumulate(w, ch, read, o);
            }
        };
        auto run_order = [&](const auto* kernel) {
            constexpr bool kOnePass = !std::is_same_v<decltype(kernel), const FastPath*>;
            if (order != BatchOrder::by_face) {
                visit(
                    kernel, points.size(), [&](size_t k) -> const FacePoint& { return points[k]; },
                    [&](size_t k) { return out + k * out_stride; }, false);
                return;
            }
            std::vector<uint32_t> start;
            std::vector<GroupedPoint> grouped;
            for (size_t begin = 0; begin < points.size(); begin += kGroupChunk) {
                const size_t m = std::min(kGroupChunk, points.size() - begin);
                group_by_face(points.data() + begin, m, layout.topology().num_faces(), start,
                              grouped, [&](const FacePoint& p, size_t i) {
                                  if constexpr (kOnePass)
                                      if (!kernel->valid(p)) validate_point(layout, p, begin + i);
                              });
                float* chunk_out = out + begin * out_stride;
                visit(
                    kernel, m, [&](size_t k) -> const FacePoint& { return grouped[k].point; },
                    [&](size_t k) { return chunk_out + size_t(grouped[k].index) * out_stride; },
                    true);
            }
        };
        if (uniform_quads)
            run_order(&quads);
        else if (uniform)
            run_order(&triangles);
        else
            run_order(static_cast<const FastPath*>(&fast));
    };
    auto run = [&](auto read, auto u8) {
        switch (channels) {
            case 1:
                return run_channels(read, std::integral_constant<uint32_t, 1>{}, u8);
            case 3:
                return run_channels(read, std::integral_constant<uint32_t, 3>{}, u8);
            case 4:
                return run_channels(read, std::integral_constant<uint32_t, 4>{}, u8);
            default:
                return run_channels(read, std::integral_constant<uint32_t, 0>{}, u8);
        }
    };
    // The type is chosen once per batch, not per channel; u8 and f16 decode inline (the same
    // values as ColorBuffer::get).
    switch (buf.type()) {
        case ColorType::u8:
            run(
                [&](uint64_t index, uint32_t c) {
                    return ColorBuffer::u8_to_float(bytes[size_t(index) * channels + c]);
                },
                std::true_type{});
            break;
        case ColorType::f16:
            run(
                [&](uint64_t index, uint32_t c) {
                    uint16_t h;
                    std::memcpy(&h, bytes + (size_t(index) * channels + c) * 2, 2);
                    return half_to_float(h);
                },
                std::false_type{});
            break;
        default:
            run(
                [&](uint64_t index, uint32_t c) {
                    float f;
                    std::memcpy(&f, bytes + (size_t(index) * channels + c) * 4, 4);
                    return f;
                },
                std::false_type{});
            break;
    }
}

std::vector<float> evaluate(const MeshColors& colors, Span<const FacePoint> points, Filter filter,
                            BatchOrder order) {
    std::vector<float> out(points.size() * colors.channels());
    evaluate(colors, points, filter, out.data(), 0, order);
    return out;
}

}  // namespace meshcolors
