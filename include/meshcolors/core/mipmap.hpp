#pragma once
/// \file mipmap.hpp
/// Mip-maps of mesh colors, filtered on the mesh itself (docs/design.md section 7).
///
/// Level l+1 halves every face and edge resolution of level l (down to 1: vertex colors,
/// plus one centroid color per N-gon). A coarse color is the normalised weighted sum of
/// the fine colors around it, each weighted by the coarse level's own interpolation
/// weight of that color at the fine color's position (the transpose of interpolation), so
/// vertex and edge colors gather from every face around them and every distinct fine
/// color counts once. On the boundary, boundary edge colors gather only from boundary
/// colors (a 1D filter along the boundary) and boundary vertices keep their color (the
/// boundary may turn there), so a function linear on a flat, regularly divided cage stays
/// linear on every level. Constants stay constant on every cage.

#include <vector>

#include "meshcolors/core/mesh_colors.hpp"

namespace meshcolors {

/// The next coarser level of `fine`. Throws invalid_argument naming the face or edge whose
/// resolution is not a power of two, or if every resolution is already 1.
MeshColors downsample(const MeshColors& fine);

/// The layout of downsample(colors on `fine`): every face and edge resolution halved, down
/// to 1 (no colors needed: e.g. an atlas's level sizes before its texels). No checks.
ColorLayout downsample_layout(const ColorLayout& fine);

/// Level 0 (a copy of `base`) and every coarser level down to resolution 1 everywhere.
std::vector<MeshColors> build_mip_chain(const MeshColors& base);

}  // namespace meshcolors
