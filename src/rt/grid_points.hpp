#pragma once
// Lattice points of the tessellation grids and their canonical face points (private to rt).
//
// A grid of level n covers a quad face or a sub-face of a divided face with points
// (i / n, j / n), 0 <= i, j <= n, and a triangle face with barycentric points (i / n, j / n),
// i + j <= n. A point on a face border is shared with the neighbouring face (or sub-face);
// canonical() names the one face point every side evaluates it at: the lowest-index face
// of an edge (at the same rational edge parameter), the lowest-index face around a vertex,
// the lower sub-face of a spoke (sub-face 0 for the centroid). Positions and normals
// evaluated at canonical points are then bitwise equal from every side.

#include <cstdint>
#include <vector>

#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/topology.hpp"

namespace meshcolors::rt {

class GridPoints {
  public:
    /// `layout` gives the face shapes and edge points (any resolution; its division must
    /// be the surface's).
    explicit GridPoints(const ColorLayout& layout) : layout_(layout) {}

    /// The point (i, j) of the level-n grid of face f / sub-face `sub`, on the canonical
    /// edge-parameter grid (layout.hpp): a point of a cage edge gets the same edge
    /// parameter from every face of the edge, at every level (the displacement value each
    /// face evaluates on its own is then the same).
    FacePoint own(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const;
    /// Where that point is evaluated so that every face sharing it agrees.
    FacePoint canonical(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const;
    /// For a point on the face's outer border (a cage vertex or a point of a cage edge):
    /// appends to `out` the face points of every face that shares it (all of them, any
    /// valence), in a global order (the vertex's or edge's face order); appends nothing
    /// for other points and returns how many it appended. The normalised sum of their
    /// limit normals is the same from every side, and where the normal jumps (sharp
    /// creases and corners) it points between the faces instead of along one of them.
    uint32_t shared_points(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n,
                           std::vector<FacePoint>& out) const;
    bool is_triangle(uint32_t f) const { return layout_.face_shape(f) == FaceShape::triangle; }

  private:
    // Where a grid point lies: a cage vertex, a point of a cage edge (num / den in its
    // canonical direction), or inside the face.
    struct Site {
        enum Kind { vertex, edge, inside } kind;
        uint32_t element;  // vertex or edge
        uint64_t num, den;
    };
    Site classify(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const;
    Site vertex_site(uint32_t f, uint32_t corner) const;
    // Step `step` of `steps` along face f's edge k, counted from its corner k.
    Site edge_site(uint32_t f, uint32_t k, uint32_t step, uint32_t steps) const;
    // The canonical point of a point inside face f (spokes and centroid included).
    FacePoint inside_point(uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const;

    const ColorLayout& layout_;
};

}  // namespace meshcolors::rt
