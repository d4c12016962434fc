// Canonical face points of tessellation grid points (grid_points.hpp).

#include "grid_points.hpp"

namespace meshcolors::rt {

FacePoint GridPoints::own(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const {
    // Coordinates on the canonical edge-parameter grid (layout.hpp): a neighbour that
    // runs along a shared edge the other way holds exactly 1 - x, so both evaluate the
    // edge at the same parameter for every n, not only powers of two. A sub-face of a
    // divided face spans half an edge: 2 * (i / 2n), with the doubling exact.
    FacePoint p;
    p.face = f;
    p.sub = sub;
    if (layout_.face_shape(f) == FaceShape::divided) {
        p.u = 2.0f * canonical_edge_parameter(i, 2 * uint64_t(n));
        p.v = 2.0f * canonical_edge_parameter(j, 2 * uint64_t(n));
    } else {
        p.u = canonical_edge_parameter(i, n);
        p.v = canonical_edge_parameter(j, n);
    }
    return p;
}

GridPoints::Site GridPoints::vertex_site(uint32_t f, uint32_t corner) const {
    return {Site::vertex, layout_.topology().face_vertex(f, corner), 0, 1};
}

GridPoints::Site GridPoints::edge_site(uint32_t f, uint32_t k, uint32_t step,
                                       uint32_t steps) const {
    const Topology& t = layout_.topology();
    const uint64_t num = t.face_edge_reversed(f, k) ? steps - step : step;
    return {Site::edge, t.face_edge(f, k), num, steps};
}

GridPoints::Site GridPoints::classify(uint32_t f, uint32_t sub, uint32_t i, uint32_t j,
                                      uint32_t n) const {
    const uint32_t size = layout_.topology().face_size(f);
    const Site inside{Site::inside, 0, 0, 1};
    switch (layout_.face_shape(f)) {
        case FaceShape::triangle:
            if (j == 0) {
                if (i == 0) return vertex_site(f, 0);
                if (i == n) return vertex_site(f, 1);
                return edge_site(f, 0, i, n);
            }
            if (i == 0) return j == n ? vertex_site(f, 2) : edge_site(f, 2, n - j, n);
            if (i + j == n) return edge_site(f, 1, j, n);
            return inside;
        case FaceShape::quad:
            if (j == 0) {
                if (i == 0) return vertex_site(f, 0);
                if (i == n) return vertex_site(f, 1);
                return edge_site(f, 0, i, n);
            }
            if (j == n) {
                if (i == 0) return vertex_site(f, 3);
                if (i == n) return vertex_site(f, 2);
                return edge_site(f, 2, n - i, n);
            }
            if (i == 0) return edge_site(f, 3, n - j, n);
            if (i == n) return edge_site(f, 1, j, n);
            return inside;
        case FaceShape::divided:
        default:
            // Sub-face `sub`: (0,0) vertex sub, (1,0) midpoint of edge sub, (1,1) centroid,
            // (0,1) midpoint of edge sub-1.
            if (i == 0 && j == 0) return vertex_site(f, sub);
            if (j == 0) return edge_site(f, sub, i, 2 * n);  // i = n: the edge midpoint
            if (i == 0) return edge_site(f, (sub + size - 1) % size, 2 * n - j, 2 * n);
            return inside;
    }
}

FacePoint GridPoints::inside_point(uint32_t f, uint32_t sub, uint32_t i, uint32_t j,
                                   uint32_t n) const {
    if (layout_.face_shape(f) != FaceShape::divided) return own(f, sub, i, j, n);
    const uint32_t size = layout_.topology().face_size(f);
    if (i == n && j == n) return own(f, 0, n, n, n);  // centroid
    if (i == n) {  // spoke sub: shared with sub-face sub+1 at (j, n)
        const uint32_t next = (sub + 1) % size;
        return next < sub ? own(f, next, j, n, n) : own(f, sub, n, j, n);
    }
    if (j == n) {  // spoke sub-1: shared with sub-face sub-1 at (n, i)
        const uint32_t prev = (sub + size - 1) % size;
        return prev < sub ? own(f, prev, n, i, n) : own(f, sub, i, n, n);
    }
    return own(f, sub, i, j, n);
}

FacePoint GridPoints::canonical(uint32_t f, uint32_t sub, uint32_t i, uint32_t j,
                                uint32_t n) const {
    const Topology& t = layout_.topology();
    const Site s = classify(f, sub, i, j, n);
    switch (s.kind) {
        case Site::vertex: {
            const FaceCorner first = t.vertex_faces(s.element)[0];
            return layout_.corner_point(first.face, first.corner);
        }
        case Site::edge: {
            const FaceCorner first = t.edge_faces(s.element)[0];
            return layout_.edge_point(first.face, first.corner, s.num, s.den);
        }
        default:
            return inside_point(f, sub, i, j, n);
    }
}

uint32_t GridPoints::shared_points(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n,
                                   std::vector<FacePoint>& out) const {
    const Topology& t = layout_.topology();
    const Site s = classify(f, sub, i, j, n);
    const size_t before = out.size();
    if (s.kind == Site::vertex) {
        for (const FaceCorner& fc : t.vertex_faces(s.element))
            out.push_back(layout_.corner_point(fc.face, fc.corner));
    } else if (s.kind == Site::edge) {
        for (const FaceCorner& fc : t.edge_faces(s.element))
            out.push_back(layout_.edge_point(fc.face, fc.corner, s.num, s.den));
    }
    return uint32_t(out.size() - before);
}

}  // namespace meshcolors::rt
