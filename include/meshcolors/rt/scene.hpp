#pragma once
/// \file scene.hpp
/// An Embree 3 scene of one limit surface, optionally displaced.
///
/// Catmull-Clark cages become RTC_GEOMETRY_TYPE_SUBDIVISION geometry with the cage's edge
/// creases, corners (vertex creases), holes and boundary rule (from
/// LimitSurface::rules()). Embree's subdivision is not OpenSubdiv's in every detail
/// (docs/crack-test.md, "Embree and OpenSubdiv"):
///   - boundary rules map to RTC_SUBDIVISION_MODE_NO_BOUNDARY (none),
///     RTC_SUBDIVISION_MODE_SMOOTH_BOUNDARY (edge only) and
///     RTC_SUBDIVISION_MODE_PIN_CORNERS (edge and corner);
///   - Chaikin crease smoothing is not supported (creases use the normal semi-sharp rule);
///   - OpenSubdiv's "smooth triangles" rule is not supported (Embree subdivides triangles
///     with the plain Catmull-Clark rule);
///   - sharpness >= 10 (OpenSubdiv's infinitely sharp) becomes Embree's infinity;
///   - Embree approximates the limit near extraordinary vertices (a few subdivision steps
///     and Gregory patches) where OpenSubdiv evaluates adaptive patches.
/// Loop and bilinear cages, which Embree cannot subdivide, become triangle grids made from
/// LimitSurface::evaluate: each face (each sub-face of a divided face) an independent grid
/// without shared vertices, every hit mapped back to its (face, sub, u, v).
///
/// Tessellation: every cage edge gets `tessellation_level` segments from both of its faces
/// (a per-edge level buffer, RTC_BUFFER_TYPE_LEVEL, with the same value on both sides);
/// sub-faces of divided faces get half as many per half edge, so the level is rounded up
/// to an even number.
///
/// Displacement (and SceneOptions::exact_limit) goes through
/// rtcSetGeometryDisplacementFunction. The callback recomputes every point: it snaps the
/// point's (u, v) to the grid (i / n, j / n), evaluates OpenSubdiv's limit position and
/// normal in double, evaluating every point on a face border from one canonical face (the
/// lowest-index face of the edge, or around the vertex; the lowest sub-face around a
/// spoke) so that both sides produce the same bits, and moves it by scale * d along the
/// normal, d evaluated at the point's own face (on a cage edge at the edge's canonical
/// parameter, the same number from both faces at any level). Crack-free maps (mesh colors) therefore
/// give a watertight surface; maps that jump across an edge (UV seams) open it.

#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>
#include <string>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/rt/displacement.hpp"

namespace meshcolors::subdiv {
class LimitSurface;
}  // namespace meshcolors::subdiv

namespace meshcolors::rt {

struct SceneOptions {
    /// Segments along every cage edge (1 .. 256), rounded up to even (see the file comment).
    uint32_t tessellation_level = 16;
    /// Displacement along the limit normal, or null for none.
    std::shared_ptr<const DisplacementMap> displacement;
    /// World units per unit of d.
    double displacement_scale = 1.0;
    /// Catmull-Clark without displacement: false uses Embree's own limit evaluation (its
    /// approximations included); true places every tessellated point at OpenSubdiv's limit
    /// (like a zero displacement). Ignored with displacement and for triangle grids.
    bool exact_limit = false;
    /// Evaluate border points from one canonical face. Only to measure what it buys:
    /// without it, displaced surfaces leak a few pixels even for crack-free maps.
    bool canonical_borders = true;
    /// Catmull-Clark as Embree subdivision geometry (true) or as triangle grids like Loop
    /// and bilinear (false).
    bool embree_subdivision = true;
    /// Triangle grids: progress over the faces (made and displaced on TBB), reported
    /// between steps of 16,384 faces; false cancels (Error(cancelled)). Subdivision
    /// geometry reports only its end (Embree tessellates inside its commit).
    ProgressFunction progress;
};

/// The first surface a ray meets.
struct Hit {
    bool hit = false;
    FacePoint point;           ///< face, sub-face and parameters of the hit
    double t = 0.0;            ///< distance along the (unit) ray direction
    glm::dvec3 position{0.0};  ///< origin + t * direction
    glm::dvec3 normal{0.0};    ///< unit geometric normal, pointing out of the model
    bool front_face = false;   ///< the ray arrives from outside (dot(normal, dir) < 0)
};

/// Statistics of a scene build.
struct SceneStats {
    double build_seconds = 0.0;       ///< geometry setup + rtcCommitScene
    uint64_t grid_vertices = 0;       ///< triangle grids: vertices made
    uint64_t displaced_points = 0;    ///< points the displacement callback computed
    bool embree_subdivision = false;  ///< Embree subdivision geometry (else triangle grids)
    uint32_t tessellation_level = 0;  ///< the level used (after rounding)
};

class Scene {
  public:
    /// Builds the scene of `surface` (made from `cage`). `surface` must outlive the scene
    /// and stay where it is. Throws Error naming the cage for what Embree refuses (faces
    /// of more than 15 corners) and for Embree errors.
    static Scene build(const Cage& cage, const subdiv::LimitSurface& surface,
                       const SceneOptions& options = {});

    Scene(Scene&&) noexcept;
    Scene& operator=(Scene&&) noexcept;
    ~Scene();

    /// First hit of the ray origin + t * direction, t in (t_min, t_max). `direction`
    /// need not be unit length (Hit::t is then in its units). Thread-safe.
    Hit intersect(const glm::dvec3& origin, const glm::dvec3& direction, double t_min = 0.0,
                  double t_max = 1e300) const;

    /// Bounding box of the cage's vertex positions (the camera's frame, camera.hpp).
    glm::dvec3 box_min() const;
    glm::dvec3 box_max() const;
    const subdiv::LimitSurface& surface() const;
    const SceneStats& stats() const;
    /// True when built with a displacement map.
    bool is_displaced() const;
    /// +1 when the limit normal points out of the model (counter-clockwise faces seen from
    /// outside, by the cage's signed volume), -1 when it points in (clockwise cages such
    /// as catmark_lefthanded). Hit::normal is always the outward one.
    double orientation() const;

    /// Implementation (declared here so that Embree's C callbacks can reach it).
    struct Impl;

  private:
    explicit Scene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// +1 when the cage's faces wind counter-clockwise seen from outside (its signed volume
/// is not negative), so that the limit normal points out of the model; -1 for clockwise
/// (left-handed) cages such as catmark_lefthanded, whose limit normals point in.
double cage_orientation(const Cage& cage);

/// The face point of an Embree subdivision hit or displacement-callback point (primID =
/// face, Embree's u, v). Quads: (u, v) as given. Other faces: Embree 3 encodes sub-patch
/// i = 4 * floor(V / 2) + floor(U / 2) with local (U - 2 floor(U / 2) - 0.5,
/// V - 2 floor(V / 2) - 0.5); sub-patch i is the core's sub-face i. Clamped to [0, 1].
FacePoint embree_face_point(uint32_t face_size, uint32_t face, float u, float v);

}  // namespace meshcolors::rt
