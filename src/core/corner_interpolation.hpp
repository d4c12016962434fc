#pragma once
// Private: a value given at the corners of a face (position, UV, ...) at a face point, the
// way the face's parameters run (layout.hpp): bilinear on quads, barycentric on triangles,
// bilinear over (corner k, midpoint of edge k, centroid, midpoint of edge k-1) on sub-face
// k of a divided face. Shared by cage_position (fill.cpp) and the UVs of edits (edit.cpp).

#include <algorithm>
#include <cstdint>

#include "meshcolors/core/layout.hpp"

namespace meshcolors::detail {

/// The four corners of a bilinear patch of a face: the quad's corners 0-3, or for sub-face
/// `sub` of a divided face (corner sub, midpoint of edge sub, centroid, midpoint of edge
/// sub - 1). Triangles use c[0..2] (their corners). `corner(k)` as below.
template <typename T, typename Corner>
void patch_corners(const ColorLayout& layout, uint32_t face, uint32_t sub, Corner corner, T c[4]) {
    const uint32_t n = layout.topology().face_size(face);
    auto C = [&](uint32_t k) { return corner(k % n); };
    if (layout.face_shape(face) != FaceShape::divided) {
        for (uint32_t k = 0; k < std::min<uint32_t>(n, 4); ++k) c[k] = C(k);
        return;
    }
    T centroid(0.0f);
    for (uint32_t k = 0; k < n; ++k) centroid += C(k);
    centroid /= float(n);
    const uint32_t k = sub;
    c[0] = C(k);
    c[1] = 0.5f * (C(k) + C(k + 1));
    c[2] = centroid;
    c[3] = 0.5f * (C(k + n - 1) + C(k));
}

/// The value at (u, v) of a patch whose corners patch_corners gave: barycentric for a
/// triangle face, bilinear otherwise.
template <typename T>
T interpolate_patch(bool triangle, const T c[4], float u, float v) {
    if (triangle) return c[0] * (1.0f - u - v) + c[1] * u + c[2] * v;
    return c[0] * ((1.0f - u) * (1.0f - v)) + c[1] * (u * (1.0f - v)) + c[2] * (u * v) +
           c[3] * ((1.0f - u) * v);
}

/// `corner(k)` gives the value at corner k (taken mod the face size); T is a glm vector.
template <typename T, typename Corner>
T interpolate_corners(const ColorLayout& layout, const FacePoint& p, Corner corner) {
    T c[4];
    patch_corners(layout, p.face, p.sub, corner, c);
    return interpolate_patch(layout.face_shape(p.face) == FaceShape::triangle, c, p.u, p.v);
}

}  // namespace meshcolors::detail
