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
///     adds no cracks). A pixel is flagged when its ray
///       - first meets the displaced surface from behind (a back-face hit), or
///       - misses the displaced surface but meets the front of the closed reference
///         surface — the limit surface moved by the innermost displacement everywhere,
///         min(0, min(scale * d)) along the outward normal (the limit normal points in on
///         clockwise cages), less reference_margin — which a displaced surface without
///         folds encloses (every point lies further out along the same normal).
///     Hits whose |cos| between ray and normal is below grazing_cosine are not flagged
///     (a ray skimming the surface may slip between two tessellation triangles).
///     Every flagged pixel is then classified by the one property that tells an opening
///     from a fold: a closed surface, however it passes through itself, is crossed as
///     often inwards as outwards by a ray that starts and ends outside it.
///       - Back-face hit: the signed crossings of the displaced surface along the whole
///         ray (+1 front face, -1 back face) add up to 0: the surface is closed along this
///         ray, the ray met a fold — a self-intersection pixel. Any other sum, for this ray
///         and for one of four rays 1/100 pixel away (so that a single ray slipping
///         between two fold-distorted tessellation triangles does not decide it): the ray
///         entered through an opening — a back-face crack pixel. Openings narrower than
///         about 1/100 pixel are left to the geometric test (a).
///       - Reference hit: the reference point is inside the displaced surface (the signed
///         crossings from it outwards are non-zero for most of seven directions: its
///         normal and the six axis directions) — the ray got in through an opening, a hole
///         crack pixel; otherwise the displaced surface folded inside the reference (it is
///         outside the displaced surface) — a self-intersection pixel.
///     Where an opening lies is not needed for this: the back-face point of a ray that went
///     through a crack is wherever the ray meets the inside, often far from the edge.
///     pixels_on_surface counts pixels whose ray meets either surface. The test needs a
///     closed cage (no boundary edges, no holes).

#include <cstdint>
#include <memory>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/rt/camera.hpp"
#include "meshcolors/rt/displacement.hpp"

namespace meshcolors::subdiv {
class LimitSurface;
}  // namespace meshcolors::subdiv

namespace meshcolors::rt {

struct EdgeCrackOptions {
    /// Intervals per edge (samples_per_edge + 1 points per edge, vertices included).
    uint32_t samples_per_edge = 16;
    /// How many of the worst edges to report.
    uint32_t worst_edges = 10;
    /// An edge whose faces' limit normals differ by more than this (degrees) somewhere is
    /// a sharp edge: displacing along a normal that jumps opens a gap there even for a
    /// continuous map, so its gap is reported apart (EdgeCrackReport::sharp_edges).
    double sharp_angle_degrees = 1e-4;
    /// How many sharp edge ids to list.
    uint32_t listed_sharp_edges = 32;
    /// Edges checked of all edges to check (core/progress.hpp); false cancels.
    ProgressFunction progress;
};

/// One edge's worst sample.
struct EdgeCrack {
    uint32_t edge = 0;
    uint32_t v0 = 0, v1 = 0;             ///< its vertices, lower first
    double gap = 0.0;                    ///< largest distance between its faces' points
    double displacement_mismatch = 0.0;  ///< largest |d_a - d_b| (before scaling)
    double normal_angle_degrees = 0.0;   ///< largest angle between its faces' limit normals
    bool uv_seam = false;                ///< its faces use different UV indices at a vertex
    bool sharp = false;  ///< normal_angle_degrees > EdgeCrackOptions::sharp_angle_degrees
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
    /// The same gaps over the smooth edges only (every checked edge that is not sharp):
    /// the gap criterion of a continuous map, which no crease elsewhere switches off.
    double max_smooth_gap = 0.0;
    double max_smooth_gap_relative = 0.0;
    /// Checked edges whose limit normal jumps (EdgeCrackOptions::sharp_angle_degrees), and
    /// the first EdgeCrackOptions::listed_sharp_edges of their ids, ascending.
    uint64_t sharp_edges = 0;
    std::vector<uint32_t> sharp_edge_ids;
    double bbox_diagonal = 0.0;          ///< of the cage's vertex positions
    std::vector<EdgeCrack> worst_edges;  ///< largest gap first
    double seconds = 0.0;
};

/// The geometric test. Thread-parallel; memory bounded (edges go in chunks).
/// Throws Error for invalid options or a surface that is not `cage`'s.
EdgeCrackReport check_edges(const Cage& cage, const subdiv::LimitSurface& surface,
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
    /// SceneOptions::canonical_borders of the displaced scene. Only to measure what the
    /// canonical evaluation buys: without it even crack-free maps leak.
    bool canonical_borders = true;
    /// Image rows traced of all views' rows (core/progress.hpp), reported per view; false
    /// cancels.
    ProgressFunction progress;
    /// The two scenes' builds (displaced, then the reference inside it), over their faces
    /// (SceneOptions::progress: the first half for the displaced scene).
    ProgressFunction build_progress;
};

struct ViewCracks {
    View view;
    uint64_t crack_pixels = 0;      ///< back_face_pixels + hole_pixels
    uint64_t back_face_pixels = 0;  ///< back-face hits through an opening
    uint64_t hole_pixels = 0;       ///< reference hits inside the displaced surface
    uint64_t self_intersection_pixels = 0;  ///< flagged pixels explained by a fold
    uint64_t pixels_on_surface = 0;
};

struct ImageCrackReport {
    uint32_t size = 0;
    uint64_t crack_pixels = 0;
    uint64_t back_face_pixels = 0;
    uint64_t hole_pixels = 0;
    uint64_t self_intersection_pixels = 0;
    uint64_t pixels_on_surface = 0;
    /// Scene::orientation of the displaced scene (-1: a clockwise, left-handed cage).
    double orientation = 1.0;
    std::vector<ViewCracks> views;
    /// Per view, size * size RGBA floats: the displaced model in grey, back-face crack
    /// pixels red (1, 0, 0), hole crack pixels yellow (1, 1, 0), self-intersection pixels
    /// magenta (1, 0, 1), background black.
    std::vector<std::vector<float>> overlays;
    double build_seconds = 0.0;
    double trace_seconds = 0.0;
};

/// Which way scale * d moves the surface relative to the cage's outside, over the range
/// [min_value, max_value] of the map: none (all zero), outward, inward or both.
enum class DisplacementDirection : uint8_t { none = 0, outward = 1, inward = 2, both = 3 };
const char* to_string(DisplacementDirection direction) noexcept;
/// `orientation` is cage_orientation(cage) (scene.hpp).
DisplacementDirection displacement_direction(const DisplacementMap& displacement, double scale,
                                             double orientation);

/// The verdict of both tests, what `meshcolors crackcheck` exits with: cracks when a pixel
/// sees through the surface, when the faces of an edge read different displacement values,
/// or when a smooth edge (one whose limit normal does not jump) opens by more than
/// `gap_tolerance` of the bounding-box diagonal; self-intersections when a pixel shows a
/// fold. An image report of a test that did not run is all zero.
struct CrackVerdict {
    bool cracks = false;
    bool self_intersections = false;
};
CrackVerdict crack_verdict(const EdgeCrackReport& edges, const ImageCrackReport& images,
                           double gap_tolerance);

/// The image test. Throws Error(invalid_argument) for an open cage (boundary edges or
/// holes) and invalid options.
ImageCrackReport check_images(const Cage& cage, const subdiv::LimitSurface& surface,
                              std::shared_ptr<const DisplacementMap> displacement, double scale,
                              const ImageCrackOptions& options = {});

}  // namespace meshcolors::rt
