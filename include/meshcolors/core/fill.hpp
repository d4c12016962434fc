#pragma once
/// \file fill.hpp
/// Positions of colors on the cage, and filling mesh colors from a function of 3D position
/// (demos, tests, procedural data). The subdivision layer supplies limit-surface positions
/// instead of cage positions through the same fill function.

#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"

namespace meshcolors {

/// Point of the cage polygon at `p`: bilinear on quads, barycentric on triangles, bilinear
/// over (vertex, edge midpoint, centroid, edge midpoint) on sub-faces of divided faces.
glm::vec3 cage_position(const Cage& cage, const ColorLayout& layout, const FacePoint& p);

/// Cage position of every color of `layout`, in index order (on TBB; the same values for
/// any thread count).
std::vector<glm::vec3> color_positions(const Cage& cage, const ColorLayout& layout);

/// Cage positions of colors [begin, end) of `layout` into out[0 .. end - begin): a range
/// of color_positions(), for callers that work chunk by chunk and never hold all of them.
/// Single-threaded; safe to call concurrently on disjoint outputs.
void color_positions(const Cage& cage, const ColorLayout& layout, uint64_t begin, uint64_t end,
                     glm::vec3* out);

/// A procedural 3D function writing `channels` floats. The fills below call it from several
/// TBB workers at once: it must be safe to call concurrently (the built-in fills are).
using FillFunction = std::function<void(const glm::vec3& position, float* out)>;

/// Built-in fills: "checker", "noise", "position" (RGB = position normalised to the
/// bounding box), "constant:V" and "linear" (x + 2y + 3z scaled to the box; for tests).
/// `channels` values are written per call (the first value repeats for 1 channel).
/// Throws invalid_argument for an unknown name, listing the known ones.
FillFunction builtin_fill(const std::string& name, const glm::vec3& box_min,
                          const glm::vec3& box_max, uint32_t channels);
/// builtin_fill over the bounding box of the cage's positions (what `meshcolors new` fills
/// with; a cage without vertices gives the box [0, 0]).
FillFunction builtin_fill(const std::string& name, const Cage& cage, uint32_t channels);
/// Names accepted by builtin_fill, for --help texts.
std::vector<std::string> builtin_fill_names();

/// Sets color i to fn(positions[i]). positions.size() must equal colors.num_colors().
/// Runs on TBB in fixed chunks: the same bytes for any thread count.
void fill(MeshColors& colors, const std::vector<glm::vec3>& positions, const FillFunction& fn);

/// Positions of colors [begin, end) into out[0 .. end - begin), for fill_from_positions.
using PositionsFunction = std::function<void(uint64_t begin, uint64_t end, glm::vec3* out)>;

/// Sets color i to fn(position of color i), asking `positions` for them block by block
/// (at most 1024 colors, on the stack) inside fixed chunks on TBB: no array of positions
/// is held, and the bytes are the same for any thread count. `positions` is called
/// concurrently on disjoint ranges. `progress` (optional) sees colors done of
/// num_colors() and may cancel. fill_on_cage and LimitSurface::fill are this with the
/// cage's and the limit surface's positions.
void fill_from_positions(MeshColors& colors, const PositionsFunction& positions,
                         const FillFunction& fn, const ProgressFunction& progress = {});

/// Sets color i to fn(cage position of color i), computing the positions chunk by chunk
/// in place: no array of positions (12 bytes per color) is ever held, so filling costs
/// only the colors themselves. Runs on TBB in fixed chunks (the same bytes for any thread
/// count); `progress` (optional) sees colors done of num_colors() and may cancel.
void fill_on_cage(MeshColors& colors, const Cage& cage, const FillFunction& fn,
                  const ProgressFunction& progress = {});

}  // namespace meshcolors
