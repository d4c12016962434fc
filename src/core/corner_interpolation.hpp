#pragma once
// Private: a value given at the corners of a face (position, UV, ...) at a face point, the
// way the face's parameters run (layout.hpp): bilinear on quads, barycentric on triangles,
// bilinear over (corner k, midpoint of edge k, centroid, midpoint of edge k-1) on sub-face
// k of a divided face. Shared by cage_position (fill.cpp) and the UVs of edits (edit.cpp).

#include <cstdint>

#include "meshcolors/core/layout.hpp"

namespace meshcolors::detail {

/// `corner(k)` gives the value at corner k (taken mod the face size); T is a glm vector.
template <typename T, typename Corner>
T interpolate_corners(const ColorLayout& layout, const FacePoint& p, Corner corner) {
    const uint32_t n = layout.topology().face_size(p.face);
    const FaceShape shape = layout.face_shape(p.face);
    auto C = [&](uint32_t k) { return corner(k % n); };
    const float u = p.u, v = p.v;
    if (shape == FaceShape::triangle) return C(0) * (1.0f - u - v) + C(1) * u + C(2) * v;
    if (shape == FaceShape::quad)
        return C(0) * ((1.0f - u) * (1.0f - v)) + C(1) * (u * (1.0f - v)) + C(2) * (u * v) +
               C(3) * ((1.0f - u) * v);
    T centroid(0.0f);
    for (uint32_t k = 0; k < n; ++k) centroid += C(k);
    centroid /= float(n);
    const uint32_t k = p.sub;
    const T c0 = C(k), c1 = 0.5f * (C(k) + C(k + 1)), c3 = 0.5f * (C(k + n - 1) + C(k));
    return c0 * ((1.0f - u) * (1.0f - v)) + c1 * (u * (1.0f - v)) + centroid * (u * v) +
           c3 * ((1.0f - u) * v);
}

}  // namespace meshcolors::detail
