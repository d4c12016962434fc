#pragma once
/// \file transfer.hpp
/// Colour transfer from an old colored cage to a new cage (re-modelled in a DCC: vertices
/// moved, faces split or added), docs/design.md "Colour transfer".
///
/// Each color of the new layout sits at its position on the new surface (its limit
/// surface with a scheme, the cage polygons without one). It takes the old colors' linear
/// evaluation at the closest point of the old surface (limit or cage likewise), provided
/// that point is within the maximum distance; otherwise it is unmatched, gets
/// TransferOptions::unmatched_value and is reported. The closest point is seeded by an
/// Embree point query over a tessellation of the old surface and refined by Gauss-Newton
/// steps on the old surface itself (its du, dv), so the match does not depend on the
/// tessellation beyond the seed.
///
/// Deterministic: every color is computed on its own (ties between seed triangles go to
/// the lower triangle), so the result is bit-identical for any thread count.

#include <cstdint>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::transfer {

struct TransferOptions {
    /// Largest distance (cage units) from a new color's position to the old surface at
    /// which it still matches. <= 0: relative_max_distance times the diagonal of the old
    /// cage's bounding box.
    double max_distance = 0.0;
    /// The limit as a fraction of the old model's size, when max_distance <= 0.
    double relative_max_distance = 0.01;
    /// Grid intervals per side of each old (sub-)face in the seed tessellation (1 .. 64).
    uint32_t seed_tessellation = 4;
    /// Seeds refined per color, on distinct old (sub-)faces (1 .. 4): near a face border
    /// the closest point may be on the neighbour even where the face's own chords are
    /// nearer; the closest refined point wins.
    uint32_t candidates = 3;
    /// Gauss-Newton steps on the old surface after the seed (0 .. 32).
    uint32_t refinement_steps = 8;
    /// Value of unmatched colors, one per channel (empty: 0 in every channel).
    std::vector<float> unmatched_value;
    /// Progress in colors of the new layout; returning false cancels (Error cancelled).
    ProgressFunction progress;
};

/// What the transfer matched and what it could not.
struct TransferReport {
    uint64_t colors = 0;            ///< colors of the new layout
    uint64_t matched = 0;           ///< colors within the distance limit
    uint64_t unmatched = 0;         ///< colors beyond it (set to unmatched_value)
    double max_distance = 0.0;      ///< the distance limit used, in cage units
    double largest_distance = 0.0;  ///< largest distance of a matched color
    double mean_distance = 0.0;     ///< mean distance of the matched colors
    /// New faces with an unmatched color (inside, on an edge or at a corner), ascending,
    /// and for each the number of its colors (corners and edges included) unmatched.
    std::vector<uint32_t> unmatched_faces;
    std::vector<uint64_t> unmatched_face_colors;
};

struct TransferResult {
    MeshColors colors;  ///< on the new layout, with the old colors' channels and type
    TransferReport report;
};

/// Transfers `old_colors` (on `old_cage`, whose limit surface is `old_surface`, or the
/// cage polygons when null) onto `new_layout` (on `new_cage`, surface `new_surface` or
/// null). Surfaces and layouts must agree (same faces, the surface's face division).
/// Throws invalid_argument naming what disagrees, a bad option or an unmatched_value of the
/// wrong size; cancelled when progress asks. O(colors x refinement_steps) surface
/// evaluations plus O(log) point queries; memory O(old tessellation + new colors).
TransferResult transfer_colors(const MeshColors& old_colors, const Cage& old_cage,
                               const subdiv::LimitSurface* old_surface,
                               const ColorLayout& new_layout, const Cage& new_cage,
                               const subdiv::LimitSurface* new_surface,
                               const TransferOptions& options = {});

}  // namespace meshcolors::transfer
