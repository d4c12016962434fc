#pragma once
// The cage's own face-varying UVs, checked once: private to the bake layer (uv_map.cpp and
// resolution.cpp share the checks and the polygon areas).

#include <cstdint>
#include <string>
#include <vector>

#include "meshcolors/bake/uv_map.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"

namespace meshcolors::bake::detail {

/// "name: " for messages ("cage: " when the cage has no name).
std::string cage_prefix(const Cage& cage);

/// Index of every face's first corner (num_faces + 1 entries).
std::vector<uint32_t> corner_offsets(const Cage& cage);

/// Signed area of face f's UV polygon (shoelace; positive counter-clockwise in UV space).
double uv_polygon_area(const Cage& cage, uint32_t first_corner, uint32_t size);

/// Throws Error(invalid_argument) naming the cage for a cage without UVs, UV indices that
/// do not match the corners, a non-finite UV value (naming its index) and a face whose UV
/// polygon has zero area (naming the face).
void check_cage_uvs(const Cage& cage);

/// Throws Error(invalid_argument) unless `layout` and `uvs` have the same face division and
/// the same faces (count and sizes). Implemented in bake.cpp.
void check_same_cage(const ColorLayout& layout, const UvMap& uvs);

}  // namespace meshcolors::bake::detail
