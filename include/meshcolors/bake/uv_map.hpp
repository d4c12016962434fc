#pragma once
/// \file uv_map.hpp
/// The UV mapping of a cage at face points: either the cage's own face-varying UVs
/// interpolated over each polygon (no subdivision), or the face-varying limit UVs of a
/// subdivision surface. Both give UVs and their derivatives with respect to the face
/// point's (u, v), which baking needs for its filter footprints.

#include <glm/vec2.hpp>
#include <memory>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/span.hpp"

namespace meshcolors::subdiv {
class LimitSurface;
}  // namespace meshcolors::subdiv

namespace meshcolors::bake {

/// UV and its derivatives at one face point.
struct UvSample {
    glm::dvec2 uv{0.0};
    glm::dvec2 duv_du{0.0};  ///< d(uv)/du
    glm::dvec2 duv_dv{0.0};  ///< d(uv)/dv
};

class UvMap {
  public:
    /// The cage's own UVs, interpolated like cage_position (barycentric on triangles,
    /// bilinear on quads and sub-faces) for layouts of the given face division. Throws
    /// Error naming the cage for missing UVs, non-finite UVs (naming the UV index) and
    /// faces whose UV polygon has zero area (naming the face).
    static UvMap from_cage(const Cage& cage, FaceDivision division);
    /// The limit UVs of `surface` (built from `cage` with UVs). Same checks on the cage.
    /// The UvMap keeps a pointer to `surface`: it must outlive the UvMap and stay where it
    /// is (not be moved from). Hole faces of the surface (LimitSurface::is_hole) have no
    /// limit UVs: has_face() is false for them and sample() gives their cage UVs.
    static UvMap from_surface(const Cage& cage, const subdiv::LimitSurface& surface);

    UvMap(UvMap&&) noexcept;
    UvMap& operator=(UvMap&&) noexcept;
    ~UvMap();

    FaceDivision division() const;
    /// Faces of the cage the map was made for.
    uint32_t num_faces() const;
    /// Corners of face f (so that users can check a layout belongs to the same cage).
    uint32_t face_size(uint32_t f) const;
    /// False for the faces of a surface map that have no limit UVs (holes); true otherwise.
    bool has_face(uint32_t f) const;
    /// True where the map is exactly affine in (u, v) on face f's sub-face `sub` (valid
    /// indices): a cage map's triangles, and its quads and sub-faces whose UV corners form
    /// a parallelogram (bilinear interpolation of a parallelogram is affine); never on a
    /// surface map's faces with limit UVs. There one triangle of the UV corners (two on a
    /// quad) is the map exactly, and its inverse is barycentric.
    bool is_affine(uint32_t f, uint32_t sub) const;
    /// Samples `points` (valid for a layout of division()). Throws invalid_argument naming
    /// the first point whose face or sub-face is out of range or whose (u, v) is not
    /// finite or outside [0, 1]. Thread-safe.
    void sample(Span<const FacePoint> points, UvSample* out) const;
    std::vector<UvSample> sample(Span<const FacePoint> points) const;

  private:
    struct Impl;
    explicit UvMap(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace meshcolors::bake
