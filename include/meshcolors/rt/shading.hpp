#pragma once
/// \file shading.hpp
/// What colors a surface point: mesh colors evaluated in software at the hit's
/// (face, sub, u, v) — the reference the GPU path is compared with — or an ordinary 2D
/// texture through the face-varying limit UVs, for comparison; and the lighting.
///
/// Filters (core texture_filter.hpp):
///   - nearest: the closest lattice color (core Filter::nearest) / the texel under uv;
///   - bilinear: core Filter::linear on level 0 / bilinear on texture level 0;
///   - trilinear: two mip levels blended. The level is log2 of the pixel's footprint in
///     level-0 lattice intervals (mesh colors: R_f per unit of the face's (u, v); a
///     sub-face counts ceil(R/2)) or texels, from ray differentials: the neighbouring
///     pixels' rays are intersected with the hit's tangent plane and the larger of the two
///     screen-axis derivatives is taken (as GPUs do). Mesh color levels come from the
///     core's MipChain (powers of two only; level 0 is the colors themselves).
///
/// Lighting: a headlight (a directional light along the view ray), Lambert, two-sided:
///   color = albedo * (ambient + diffuse * |dot(n, -ray)|).

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/core/texture_filter.hpp"
#include "meshcolors/rt/texture.hpp"

namespace meshcolors::subdiv {
class LimitSurface;
struct LimitPoint;
}  // namespace meshcolors::subdiv

namespace meshcolors::rt {

struct Lighting {
    float ambient = 0.2f;  ///< light everywhere
    float diffuse = 0.8f;  ///< weight of the headlight's Lambert term
};

/// The albedo of every surface point.
class ColorSource {
  public:
    /// Mesh colors (1 channel: grey; 2: grey from channel 0; 3 or more: RGB from the first
    /// three). The mip chain for trilinear filtering is built here when `mip_chain` is set
    /// and every resolution is a power of two (has_mip_chain()): core's MipChain, whose
    /// level 0 is `colors` itself (shared, not copied), so it costs the coarser levels (a
    /// third of the colors) and the sums of the first downsample (checked first:
    /// core/memory.hpp). Without it the source holds `colors` alone, which is all that
    /// nearest and bilinear read (reads_mip_levels). `progress`: MipChain's.
    static ColorSource from_mesh_colors(std::shared_ptr<const MeshColors> colors,
                                        bool mip_chain = true,
                                        const ProgressFunction& progress = {});
    /// A texture through the limit UVs of `surface` (must have UVs, outlive the source and
    /// stay where it is).
    static ColorSource from_texture(std::shared_ptr<const Texture> texture,
                                    const subdiv::LimitSurface& surface);
    /// One color everywhere.
    static ColorSource constant(const glm::vec3& rgb);

    bool is_mesh_colors() const { return colors_ != nullptr; }
    bool is_texture() const { return texture_ != nullptr; }
    /// Trilinear filtering is possible (always for textures and constants).
    bool has_mip_chain() const { return chain_.size() > 1 || !is_mesh_colors(); }
    /// The mip chain (empty without one; its level 0 is the source's colors).
    const MipChain& mip_chain() const { return chain_; }
    uint32_t num_levels() const;

    /// Albedo of `count` hit points. For trilinear filtering `duv_dx` and `duv_dy` hold the
    /// derivatives of each point's face parameters (u, v) along the image's x and y axes
    /// (per pixel); they may be null for the other filters. Thread-safe.
    void albedo(const FacePoint* points, const glm::dvec2* duv_dx, const glm::dvec2* duv_dy,
                size_t count, TextureFilter filter, glm::vec3* out) const;

  private:
    std::shared_ptr<const MeshColors> colors_;  // level 0
    MipChain chain_;                            // level 0 (colors_) and the coarser, or empty
    std::shared_ptr<const Texture> texture_;
    const subdiv::LimitSurface* surface_ = nullptr;
    glm::vec3 constant_{0.8f};
};

}  // namespace meshcolors::rt
