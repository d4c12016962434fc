#pragma once
/// \file limit_surface.hpp
/// The limit surface of a cage under Catmull-Clark, Loop or bilinear subdivision,
/// evaluated with OpenSubdiv (Far adaptive patch tables, double precision), at the same
/// face points mesh colors use.
///
/// Face points map to OpenSubdiv's Ptex faces: a quad (or a Loop triangle) is one Ptex
/// face with the same (u, v); sub-face k of a divided face is Ptex face
/// Far::PtexIndices::GetFaceId(face) + k, whose corner (0,0) is the face's vertex k,
/// (1,0) the midpoint of edge k, (1,1) the centroid. Layouts used with a surface must
/// have the surface's division() (face_division(scheme)), or one that is the same lattice
/// on this cage (divisions_agree: a cage without triangles).
///
/// Cages with NURBS (Cage::nurbs): span faces evaluate their patch exactly
/// (nurbs::evaluate at the span's knot rectangle, core/nurbs_model.hpp); du and dv are
/// taken with respect to the face's own (u, v) (the patch derivatives times the span
/// widths), the normal is the patch's (its limit at a pole). The polygon faces before
/// them, if any, are the subdivision surface of those faces alone, under scheme() (span
/// faces ignore it; Loop with span faces is refused, spans are quads). A point of a span
/// face on a cage edge or vertex takes its position from one canonical face: the edge's
/// lowest-index face at the same canonical edge parameter (layout.hpp), the lowest-index
/// face around the vertex (every point of a degenerate edge is its vertex). So positions
/// of shared points are bitwise equal from every face, across joined patches (evaluated
/// from different control points) and at poles; derivatives and normals stay each face's
/// own (a crease between joined patches keeps its two normals). Span faces have no Ptex
/// face (to_ptex throws); they are never holes.

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/core/span.hpp"
#include "meshcolors/subdiv/scheme.hpp"

namespace meshcolors::subdiv {

struct SurfaceOptions {
    Scheme scheme = Scheme::catmark;
    /// Take creases, corners, holes and boundary rules from the cage's tags.
    bool use_tags = true;
    /// Adaptive isolation depth around extraordinary vertices and creases (1 .. 10).
    uint32_t isolation = 6;
    /// Build the face-varying UV channel when the cage has UVs.
    bool uvs = true;
    /// Topology checks for the mesh colors side (OpenSubdiv itself copes with more).
    TopologyOptions topology;
};

/// Limit point with first derivatives (with respect to the face point's u and v) and
/// unit normal (cross(du, dv) normalised; zero where the derivatives are degenerate).
struct LimitPoint {
    glm::dvec3 position{0.0};
    glm::dvec3 du{0.0};
    glm::dvec3 dv{0.0};
    glm::dvec3 normal{0.0};
};

/// OpenSubdiv's name for a face point.
struct PtexPoint {
    uint32_t ptex_face;
    double s, t;
};

class LimitSurface {
public:
    /// Builds the surface. Throws Error naming the cage and the face, edge or tag that
    /// OpenSubdiv or the scheme refuses (e.g. a quad under Loop).
    static LimitSurface build(const Cage& cage, const SurfaceOptions& options = {});

    LimitSurface(LimitSurface&&) noexcept;
    LimitSurface& operator=(LimitSurface&&) noexcept;
    ~LimitSurface();

    /// The subdivision scheme of the polygon faces (span faces of a NURBS cage ignore it).
    Scheme scheme() const;
    FaceDivision division() const { return face_division(scheme()); }
    const std::shared_ptr<const Topology>& topology() const;
    const SubdivisionRules& rules() const;
    /// True when every face has texture coordinates: the cage's face-varying UVs on
    /// polygon faces, the patches' (nurbs::evaluate_texture) on span faces; a cage of span
    /// faces only always has them.
    bool has_uvs() const;
    /// True for faces without a limit surface: holes (the `hole` tag) and, under boundary
    /// rule "none", the faces on the boundary.
    bool is_hole(uint32_t face) const;
    /// True for a NURBS span face (Cage::nurbs), evaluated on its patch.
    bool is_span_face(uint32_t face) const;
    /// True when the cage has span faces (a Catmull-Clark renderer cannot draw those as
    /// subdivision geometry).
    bool has_span_faces() const;
    /// Ptex faces of the polygon faces (span faces have none).
    uint32_t num_ptex_faces() const;
    /// Number of sub-faces of a face (as ColorLayout::num_subfaces with this division).
    uint32_t num_subfaces(uint32_t face) const;

    /// Throws invalid_argument naming the point (index `i`) if it is not on the surface:
    /// face or sub-face out of range, non-finite or out-of-range (u, v), a hole face.
    void validate(const FacePoint& p, size_t i = 0) const;
    /// OpenSubdiv's name for a polygon face's point; throws invalid_argument for a span
    /// face, which has no Ptex face.
    PtexPoint to_ptex(const FacePoint& p) const;

    /// Limit points of `points` (validated first). Multithreaded, no per-point allocation.
    void evaluate(Span<const FacePoint> points, LimitPoint* out) const;
    std::vector<LimitPoint> evaluate(Span<const FacePoint> points) const;
    /// Face-varying UVs (and optionally their u/v derivatives) at `points`; on span faces
    /// the patch's exact texture coordinate. Throws invalid_argument for a point of a
    /// polygon face when the cage has no UVs.
    void evaluate_uv(Span<const FacePoint> points, glm::dvec2* uv, glm::dvec2* duv_du = nullptr,
                     glm::dvec2* duv_dv = nullptr) const;

    /// Limit position of every color of `layout` (whose division must be division(), or
    /// one that agrees with it on this cage: divisions_agree), in index order. Colors on
    /// hole faces get the position of their cage site. On TBB; the same values for any
    /// thread count. Holds only the positions (12 bytes per color).
    std::vector<glm::vec3> color_positions(const ColorLayout& layout) const;
    /// The positions of colors [begin, end) of `layout` into out[0 .. end - begin): a range
    /// of color_positions(layout), the same values, for callers that work chunk by chunk.
    /// Single-threaded; safe to call concurrently on disjoint outputs.
    void color_positions(const ColorLayout& layout, uint64_t begin, uint64_t end,
                         glm::vec3* out) const;
    /// Sets color i of `colors` to fn(limit position of color i), as core's fill_on_cage
    /// does on the cage: positions computed and consumed chunk by chunk
    /// (fill_from_positions), never all at once, so the fill costs only the colors. The
    /// same bytes as fill(colors, color_positions(layout), fn) for any thread count;
    /// `progress` (optional) sees colors done and may cancel.
    void fill(MeshColors& colors, const FillFunction& fn,
              const ProgressFunction& progress = {}) const;

  private:
    struct Impl;
    void positions_unchecked(const ColorLayout& layout, uint64_t begin, uint64_t end,
                             glm::vec3* out) const;
    explicit LimitSurface(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace meshcolors::subdiv
