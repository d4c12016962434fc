#pragma once
/// \file displacement.hpp
/// Scalar displacement maps d(face point): the surface point p moves to
/// p + scale * d * n along the unit limit normal n. A map is either mesh colors (one
/// channel; continuous across every edge bit for bit, by the core's contract), an ordinary
/// 2D texture sampled through the cage's face-varying limit UVs (which jumps at UV seams),
/// a constant, or any function of face points.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/span.hpp"
#include "meshcolors/rt/texture.hpp"

namespace meshcolors::subdiv {
class LimitSurface;
}  // namespace meshcolors::subdiv

namespace meshcolors::rt {

/// How a DisplacementMap gets its values.
enum class DisplacementKind : uint8_t { mesh_colors = 0, texture = 1, constant = 2, function = 3 };
const char* to_string(DisplacementKind kind) noexcept;

class DisplacementMap {
  public:
    /// User function: writes d for every point (points are valid face points).
    using Function = std::function<void(Span<const FacePoint> points, float* out)>;

    /// Channel `channel` of `colors` (any type; a 1-channel f32 map is the usual one),
    /// evaluated with `filter`. Throws invalid_argument for null colors or a channel they
    /// do not have.
    static DisplacementMap from_mesh_colors(std::shared_ptr<const MeshColors> colors,
                                            Filter filter = Filter::linear, uint32_t channel = 0);
    /// Channel `channel` of `texture` at the face-varying limit UVs of `surface` (which
    /// must have UVs, outlive the map and stay where it is). Throws invalid_argument
    /// naming what is missing.
    static DisplacementMap from_texture(std::shared_ptr<const Texture> texture,
                                        const subdiv::LimitSurface& surface, uint32_t channel = 0,
                                        TextureFilter filter = TextureFilter::bilinear);
    /// The same value everywhere (the crack test's closed reference surface).
    static DisplacementMap constant(float value);
    /// Any function; [min_value, max_value] must bound what it returns.
    static DisplacementMap from_function(Function fn, float min_value, float max_value,
                                         std::string name = "function");

    DisplacementKind kind() const { return kind_; }
    /// Bounds of the values (mesh colors: of the stored colors; textures: of the texels).
    float min_value() const { return min_; }
    float max_value() const { return max_; }
    const std::string& name() const { return name_; }

    /// d at every point into out[i]. Points must be valid for the cage (unchecked for
    /// mesh colors and constants; the texture path validates through the surface and
    /// throws). Thread-safe; allocates only for textures (UV scratch).
    void evaluate(Span<const FacePoint> points, float* out) const;

  private:
    DisplacementKind kind_ = DisplacementKind::constant;
    float min_ = 0.0f, max_ = 0.0f;
    std::string name_;
    std::shared_ptr<const MeshColors> colors_;
    Filter filter_ = Filter::linear;
    std::shared_ptr<const Texture> texture_;
    const subdiv::LimitSurface* surface_ = nullptr;
    uint32_t channel_ = 0;
    TextureFilter texture_filter_ = TextureFilter::bilinear;
    Function function_;
};

}  // namespace meshcolors::rt
