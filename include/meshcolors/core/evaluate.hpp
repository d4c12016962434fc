#pragma once
/// \file evaluate.hpp
/// Evaluating mesh colors at points of the cage.
///
/// Contract: at every point of a shared edge, both faces give bit-identical results, for
/// every mix of face and edge resolutions, positionings and N-gon sub-faces. Points
/// exactly on a face's border (u or v exactly 0 or 1, u + v exactly 1 for triangles) are
/// evaluated from the edge's own colors in its canonical direction; points inside blend
/// towards the edges' functions where an edge's resolution differs from the face's
/// (a Coons-style correction), so the result is continuous everywhere.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/span.hpp"

namespace meshcolors {

/// How to interpolate between lattice colors.
enum class Filter : uint8_t {
    nearest = 0,  ///< the closest lattice color (ties go to the larger lattice index)
    linear = 1,   ///< bilinear per quad cell, linear per triangle cell
};
const char* to_string(Filter f) noexcept;

/// At most this many colors contribute to one evaluated point. By construction no point
/// needs more than 12: a lattice cell has at most 4 lattice values (each a stored color
/// or two colors of one edge, 8 in all), and each outer side it touches on a non-uniform
/// edge adds the edge's two colors around the point (a cell of a 1 x 1 lattice touches
/// 4 sides, whose corners are then vertices: 4 + 4 * 2 = 12; larger lattices touch at
/// most 2: 8 + 2 * 2). A point that would need more is a bug: evaluation stops the
/// process with a message (never drops a weight).
constexpr uint32_t kMaxColorWeights = 16;

/// The colors (and their weights, summing to 1) whose weighted sum is the color at a
/// point. Weights are listed in a deterministic order, so Σ weight * color is computed
/// the same way by every caller.
struct ColorWeights {
    uint32_t count = 0;
    uint64_t index[kMaxColorWeights];
    float weight[kMaxColorWeights];
};

/// Throws invalid_argument (naming the point) if `p` is not a valid point of `layout`:
/// face or sub-face out of range, u or v not finite or outside [0, 1], u + v > 1 on a
/// triangle (beyond a 1e-6 tolerance, which is clamped).
void validate_point(const ColorLayout& layout, const FacePoint& p, size_t point_index = 0);

/// Weights of the colors that make up the color at `p`. No checks, no allocation.
void color_weights(const ColorLayout& layout, const FacePoint& p, Filter filter,
                   ColorWeights& out) noexcept;

/// The order in which evaluate() visits a batch. Every order gives every point the same
/// bytes (each point is evaluated on its own); they differ only in speed.
enum class BatchOrder : uint8_t {
    /// The order that measured fastest: as_given. Grouping by face (by_face) measured
    /// slower than the input order on every batch tried on the current dev machine, random
    /// or dense, linear or nearest, with and without another core streaming memory; it
    /// had paid on an earlier one under load. by_face stays for callers who measure that it
    /// pays on theirs.
    automatic = 0,
    /// In input order, prefetching the colors of the points a few places ahead (in uniform
    /// layouts; once per run of points on one face): for small or already coherent
    /// batches.
    as_given = 1,
    /// Grouped by face, 2^20 points at a time: a counting sort of the chunk's points by
    /// face (O(points) time; scratch of 20 bytes and at most one 4-byte count per point of
    /// a chunk), evaluated in that order, each result written to its input position.
    /// Random batches over a large cage then read the colors nearly in memory order.
    by_face = 2,
};
const char* to_string(BatchOrder o) noexcept;

/// Evaluates `points` into `out`: point i's channel c goes to out[i * out_stride + c]
/// (out_stride 0 means channels()). Throws invalid_argument naming the first invalid point
/// (in input order; what `out` holds then is unspecified): uniform layouts (quads, triangles)
/// check each point in the pass that evaluates it, other layouts validate the batch first.
/// Evaluates without allocating (BatchOrder::by_face allocates its scratch once per call).
/// Same bytes as color_weights() followed by the weighted sum in weight order, for every
/// point, whatever the order: interior cells of quads and triangles (every cell in a
/// uniform layout, ColorLayout::uniform_lattice_resolution()) take a fast path that names
/// their colors directly. Thread-safe on a const object.
void evaluate(const MeshColors& colors, Span<const FacePoint> points, Filter filter, float* out,
              size_t out_stride = 0, BatchOrder order = BatchOrder::automatic);

/// Convenience: returns points.size() * channels() floats.
std::vector<float> evaluate(const MeshColors& colors, Span<const FacePoint> points,
                            Filter filter = Filter::linear,
                            BatchOrder order = BatchOrder::automatic);

}  // namespace meshcolors
