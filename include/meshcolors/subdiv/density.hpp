#pragma once
/// \file density.hpp
/// Face resolutions from a target density of colors per unit area: the area of each face
/// on the limit surface (or on the cage, with no subdivision scheme), turned into the
/// power-of-two resolution that gives the face about density x area colors
/// (resolution_for_color_count in core/resample.hpp).

#include <cstdint>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/span.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::subdiv {

/// Area of each listed face, in the cage's units squared: on `surface`'s limit surface
/// (composite Gauss-Legendre quadrature of |du x dv|, 256 points per sub-face; hole faces have
/// area 0), or, when `surface` is null, of the cage polygon (triangles fanned from its
/// centroid). Throws invalid_argument naming a face out of range, or when the cage, the
/// surface and the layout disagree on the number of faces or on the face division.
std::vector<double> face_areas(const LimitSurface* surface, const Cage& cage,
                               const ColorLayout& layout, Span<const uint32_t> faces);

/// One resolution per listed face: the power of two (at most kMaxResolution) closest on a
/// log scale to colors_per_unit_area x face_areas(...). Throws invalid_argument for a
/// density that is not finite and positive, and as face_areas does.
std::vector<uint32_t> resolutions_for_density(const LimitSurface* surface, const Cage& cage,
                                              const ColorLayout& layout, Span<const uint32_t> faces,
                                              double colors_per_unit_area);

}  // namespace meshcolors::subdiv
