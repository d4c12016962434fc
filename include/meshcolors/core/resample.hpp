#pragma once
/// \file resample.hpp
/// Local resolution readjustment: change the resolution of faces or edges and resample
/// only the colors of the elements whose resolution changes; every other stored color
/// keeps its value bit for bit.
/// Raising a resolution interpolates the old colors (the evaluated function is unchanged
/// up to the storage type's rounding where the new lattice refines the old, e.g. when a
/// resolution doubles); lowering it filters them with the mesh mip-map filter
/// (mipmap.hpp: the new lattice's interpolation weights, transposed, every distinct old
/// color counted once, boundary edges gathering only from the boundary).

#include <cstdint>

#include "meshcolors/core/mesh_colors.hpp"

namespace meshcolors {

/// New mesh colors where face `face` has resolution `resolution`; its edges keep theirs.
MeshColors set_face_resolution(const MeshColors& colors, uint32_t face, uint32_t resolution);

/// New mesh colors where edge `edge` has resolution `resolution`; its faces keep theirs.
MeshColors set_edge_resolution(const MeshColors& colors, uint32_t edge, uint32_t resolution);

/// New mesh colors where each face faces[i] has resolution resolutions[i] (or every listed
/// face resolutions[0] when exactly one resolution is given), in one layout rebuild.
/// Edges of faces whose resolution changes follow the layout's rule for edge resolutions
/// (ColorLayout::build: the largest resolution any of the edge's faces asks of it); every
/// other edge keeps its resolution. Vertex colors, the colors of faces and edges whose
/// resolution stays, and every color away from the selection are copied bit for bit.
/// Throws invalid_argument naming the face or the value for a face out of range, a
/// resolution outside [1, kMaxResolution], a count of resolutions other than 1 or
/// faces.size(), or a face listed twice with different resolutions.
/// O(colors of the cage) to copy plus O(colors of the changed elements) to resample.
MeshColors set_face_resolutions(const MeshColors& colors, Span<const uint32_t> faces,
                                Span<const uint32_t> resolutions);

/// The power-of-two resolution (1 .. max_resolution, itself rounded down to a power of
/// two) that gives a face of `face_size` corners under `division` about `colors` colors:
/// R^2 on a quad, R^2 / 2 on a triangle, N (R/2)^2 on a face divided into N sub-faces,
/// rounded to the nearest power of two on a log scale. Non-finite or non-positive
/// `colors` give 1.
uint32_t resolution_for_color_count(uint32_t face_size, FaceDivision division, double colors,
                                    uint32_t max_resolution = kMaxResolution);

/// Any change of layout on the same topology: every color of `target` is the old colors'
/// value at its site (interpolated), except sites whose element keeps its resolution,
/// which are copied. Used by the two functions above.
MeshColors resample(const MeshColors& colors, const ColorLayout& target);

}  // namespace meshcolors
