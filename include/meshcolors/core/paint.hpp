#pragma once
/// \file paint.hpp
/// Painting on the surface: brush stamps and strokes that change the colors whose 3D
/// positions lie within the brush radius, found through a PointIndex over the color
/// positions (limit surface with a scheme, the cage otherwise; see point_index.hpp), or a
/// BlockPointIndex that computes the positions a brush reaches on the fly (for meshes
/// whose positions do not fit in memory; the same results).
///
/// A stamp at centre c with radius r reaches exactly the colors i with
/// within_radius(position(i), c, r); every other stored color keeps its bytes. Each
/// reached color, channel by channel, becomes
///     new = (1 - w) * old + w * blend(old, value),   w = opacity * falloff(d / r),
/// with blend = value (replace), old + value (add), old * value (multiply) or
/// max(old, value) (max), d the color's distance to the centre, falloff 1 (constant) or
/// 1 - s^2 (3 - 2s) (smooth: 1 at the centre, 0 with zero slope at the rim); w is computed
/// in double and rounded to float, the blend in float, and the result stored with the
/// buffer's rounding (u8 rounds to nearest and clamps to [0, 1]). w = 1 writes exactly
/// blend(old, value), w = 0 keeps exactly old.
/// Values are in the buffer's float domain (u8: [0, 1] for 0 .. 255).
///
/// Every stamp and stroke returns what it reached (colors, the vertices, edges and faces
/// that own them, and the faces to redraw) and an UndoRecord that restores the old bytes
/// bit for bit. Painting never moves a color, so the index needs no update; an edit that
/// does (core/edit) is followed by PointIndex::move or PointIndex::remap.

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/point_index.hpp"
#include "meshcolors/core/span.hpp"

namespace meshcolors {

/// How the brush weight falls off from its centre to its rim.
enum class Falloff : uint8_t {
    constant = 0,  ///< 1 everywhere inside the radius
    smooth = 1,    ///< 1 - s^2 (3 - 2s) of s = distance / radius
};
const char* to_string(Falloff f) noexcept;

/// How the brush value combines with the stored color before weighting.
enum class BlendMode : uint8_t { replace = 0, add = 1, multiply = 2, max = 3 };
const char* to_string(BlendMode b) noexcept;

/// A brush: plain data, checked by every call that paints with it.
struct Brush {
    float radius = 1.0f;                ///< in the units of the color positions, > 0
    Falloff falloff = Falloff::smooth;  ///< weight from centre to rim
    float opacity = 1.0f;               ///< the weight at the centre, in [0, 1]
    BlendMode blend = BlendMode::replace;
    std::vector<float> value;  ///< one per channel of the colors painted
};

/// The weight w of `brush` at `distance` from its centre (0 beyond the radius).
float brush_weight(const Brush& brush, double distance) noexcept;
/// (1 - weight) * old + weight * blend(old, value), as documented above.
float blend_value(BlendMode blend, float old, float value, float weight) noexcept;

/// The stored bytes of some colors before a change, to restore them (undo()).
struct UndoRecord {
    std::vector<uint64_t> colors;  ///< increasing color indices
    std::vector<uint8_t> bytes;    ///< colors.size() * bytes per color, in that order
    uint64_t num_colors = 0;       ///< of the mesh colors it was taken from
    uint32_t channels = 0;
    ColorType type = ColorType::u8;
};

/// What a stamp or stroke did.
struct PaintChange {
    /// Colors the brush reached (within its radius), increasing. Each may keep its value
    /// (a weight of 0 at a smooth rim, or the value already there); no other color changed.
    std::vector<uint64_t> colors;
    std::vector<uint32_t> vertices;  ///< vertices whose own color is in `colors`, increasing
    std::vector<uint32_t> edges;     ///< edges with a color in `colors`, increasing
    std::vector<uint32_t> faces;     ///< faces with an interior color in `colors`, increasing
    /// Every face whose evaluation reads a color in `colors` (the faces above, the faces of
    /// the edges and the faces around the vertices), increasing: what a viewer redraws.
    std::vector<uint32_t> redraw_faces;
    uint64_t stamps = 0;  ///< stamps applied (1 for stamp(); stroke_centres().size())
    UndoRecord undo;      ///< restores every color in `colors` to its value before
};

/// Applies one stamp of `brush` at `centre`. `index` must index the positions of every
/// color of `colors` (index.size() == colors.num_colors()). Throws Error(invalid_argument)
/// for a radius that is not finite and positive, an opacity outside [0, 1], a value count
/// other than colors.channels(), a non-finite value or centre, or a mismatched index,
/// before changing anything. A centre farther than the radius from every color reaches
/// nothing: an empty change (the CLI calls that "off the surface").
PaintChange stamp(MeshColors& colors, const PointIndex& index, const glm::vec3& centre,
                  const Brush& brush);
/// The same stamp through a BlockPointIndex over the same positions (the index that
/// fits at a billion colors): the same change and the same colors, bit for bit.
PaintChange stamp(MeshColors& colors, const BlockPointIndex& index, const glm::vec3& centre,
                  const Brush& brush);

/// The stamp centres of a stroke along `polyline` (at least one point): points of the
/// polyline at arc lengths 0, h, 2h, ... <= its length, h = spacing * radius, and its last
/// point when the last of those lies before it. Throws Error(invalid_argument) for an empty
/// or non-finite polyline, a spacing or radius that is not finite and positive, or more
/// than 10^7 stamps.
std::vector<glm::vec3> stroke_centres(Span<const glm::vec3> polyline, float radius, float spacing);

/// Stamps `brush` at every stroke_centres(polyline, brush.radius, spacing), in order (each
/// stamp blends with what the ones before left). One change for the whole stroke; its
/// undo record restores every color to its value before the first stamp.
PaintChange stroke(MeshColors& colors, const PointIndex& index, Span<const glm::vec3> polyline,
                   float spacing, const Brush& brush);
/// The same stroke through a BlockPointIndex (bit-identical to the PointIndex stroke); the
/// block positions its stamps compute are kept for the stroke's duration.
PaintChange stroke(MeshColors& colors, const BlockPointIndex& index, Span<const glm::vec3> polyline,
                   float spacing, const Brush& brush);

/// Restores the bytes saved in `record`. Throws Error(invalid_argument) when the record
/// was taken from mesh colors of another count, channel count or type, before changing
/// anything. Undo records of several changes are undone in reverse order.
void undo(MeshColors& colors, const UndoRecord& record);

}  // namespace meshcolors
