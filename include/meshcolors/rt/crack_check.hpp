#pragma once
/// \file crack_check.hpp
/// The displacement crack test (docs/design.md section 10), measured twice.
///
/// (a) Geometric: every interior edge of the cage is sampled at samples_per_edge + 1
///     points (t = k / samples_per_edge in the edge's canonical direction, both vertices
///     included). Each face of the edge evaluates the displaced point on its own — limit
///     position and normal at its own face point, plus scale * d(its face point) along
///     the normal, with no canonical-face trick — so the test measures the map itself.
///     Reported: the largest gap between the faces' points (absolute and relative to the
///     cage's bounding-box diagonal), the largest difference of the displacement values
///     (exactly 0 for mesh colors, by the core's bit-exact edge evaluation; non-zero at
///     every UV seam of a texture), and the worst edges.
/// (b) Images: the closed displaced model is ray-traced from several views (orbit_views),
///     one primary ray per pixel, with Scene's canonical evaluation (so the tracer itself
///     adds no cracks). A pixel is a crack pixel when its ray
///       - first meets the displaced surface from behind (a back-face hit: it entered the
///         model through an opening), or
///       - misses the displaced surface but meets the closed reference surface — the limit
///         surface moved by the innermost displacement everywhere, min(0, min(scale * d))
///         along the outward normal (the limit normal points in on clockwise cages), less
///         reference_margin —
///         which the displaced surface encloses (every point lies further out along the
///         same normal), so a ray reaching it must have gone through a gap.
///     Hits whose |cos| between ray and normal is below grazing_cosine are not counted
///     (a ray skimming the surface may slip between two tessellation triangles).
///     pixels_on_surface counts pixels whose ray meets either surface. The test needs a
///     closed cage (no boundary edges, no holes).

#include <cstdint>
#include <memory>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/rt/camera.hpp"
#include "meshcolors/rt/displacement.hpp"

namespace meshcolors {
class LimitSurface;
}

namespace meshcolors::rt {

struct EdgeCrackOptions {
    /// Intervals per edge (samples_per_edge + 1 points per edge, vertices included).
    uint32_t samples_per_edge = 16;
    /// How many of the worst edges to report.
    uint32_t worst_edges = 10;
};

/// One edge's worst sample.
struct EdgeCrack {
    uint32_t edge = 0;
    uint32_t v0 = 0, v1 = 0;             ///< its vertices, lower first
    double gap = 0.0;                    ///< largest distance between its faces' points
    double displacement_mismatch = 0.0;  ///< largest |d_a - d_b| (before scaling)
    double normal_angle_degrees = 0.0;   ///< largest angle between its faces' limit normals
    bool uv_seam = false;                ///< its faces use different UV indices at a vertex
};

struct EdgeCrackReport {
    uint64_t edges_checked = 0;     ///< interior edges (two or more faces, none a hole)
    uint64_t points_checked = 0;    ///< edge samples (each evaluated from every face)
    uint64_t uv_seam_edges = 0;     ///< checked edges that lie on a UV seam
    uint64_t mismatched_edges = 0;  ///< checked edges whose displacement values differ
    double max_gap = 0.0;           ///< world units
    double max_gap_relative = 0.0;  ///< max_gap / bbox_diagonal
    double max_displacement_mismatch = 0.0;
    /// Largest angle between two faces' limit normals at the same edge point: non-zero
    /// only across infinitely sharp creases and corners, where displacing along the normal
    /// opens the surface even for a continuous map (gap ~ scale * d * angle).
    double max_normal_angle_degrees = 0.0;
    double bbox_diagonal = 0.0;          ///< of the cage's vertex positions
    std::vector<EdgeCrack> worst_edges;  ///< largest gap first
    double seconds = 0.0;
};

/// The geometric test. Thread-parallel; memory bounded (edges go in chunks).
/// Throws Error for invalid options or a surface that is not `cage`'s.
EdgeCrackReport check_edges(const Cage& cage, const LimitSurface& surface,
                            const DisplacementMap& displacement, double scale,
                            const EdgeCrackOptions& options = {});

struct ImageCrackOptions {
    uint32_t views = 4;                ///< orbit_views(views), unless `custom_views` is set
    std::vector<View> custom_views;    ///< used instead when not empty
    uint32_t size = 256;               ///< square images of size x size pixels
    uint32_t tessellation_level = 16;  ///< SceneOptions::tessellation_level
    double grazing_cosine = 0.02;      ///< see the file comment
    /// How far inside the innermost displacement the reference surface lies, relative to
    /// the bounding-box diagonal (so that it never touches the displaced surface).
    double reference_margin = 1e-3;
    bool overlays = true;  ///< make ImageCrackReport::overlays
};

struct ViewCracks {
    View view;
    uint64_t crack_pixels = 0;  ///< back_face_pixels + hole_pixels
    uint64_t back_face_pixels = 0;
    uint64_t hole_pixels = 0;  ///< misses inside the reference surface
    uint64_t pixels_on_surface = 0;
};

struct ImageCrackReport {
    uint32_t size = 0;
    uint64_t crack_pixels = 0;
    uint64_t back_face_pixels = 0;
    uint64_t hole_pixels = 0;
    uint64_t pixels_on_surface = 0;
    std::vector<ViewCracks> views;
    /// Per view, size * size RGBA floats: the displaced model in grey, back-face crack
    /// pixels red (1, 0, 0), hole crack pixels yellow (1, 1, 0), background black.
    std::vector<std::vector<float>> overlays;
    double build_seconds = 0.0;
    double trace_seconds = 0.0;
};

/// The image test. Throws Error(invalid_argument) for an open cage (boundary edges or
/// holes) and invalid options.
ImageCrackReport check_images(const Cage& cage, const LimitSurface& surface,
                              std::shared_ptr<const DisplacementMap> displacement, double scale,
                              const ImageCrackOptions& options = {});

}  // namespace meshcolors::rt
