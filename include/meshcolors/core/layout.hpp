#pragma once
/// \file layout.hpp
/// Where the colors of a cage are and how they are numbered (docs/design.md sections 2-5).
///
/// Every face f has a resolution R_f >= 1 and every edge e a resolution R_e >= 1 (by
/// default the largest of what its faces ask for). Colors sit on a lattice:
///   - one color per vertex;
///   - R_e - 1 colors on each edge, stored from its lower to its higher vertex;
///   - inside each face: (R-1)^2 for a quad, (R-1)(R-2)/2 for a triangle, and for a face
///     divided into N quad sub-faces (N >= 5, and triangles under FaceDivision::quads) one
///     centroid color, S-1 colors on each of its N spokes (edge midpoint to centroid) and
///     (S-1)^2 inside each sub-face, S = ceil(R/2).
///
/// Face parameters (FacePoint::u, v):
///   - quad: corner 0 at (0,0), 1 at (1,0), 2 at (1,1), 3 at (0,1) (OpenSubdiv's and
///     Embree's convention); lattice point (i, j) is at (i/R, j/R).
///   - triangle: point = (1-u-v) v0 + u v1 + v v2; lattice point (i, j) at (i/R, j/R),
///     i + j <= R.
///   - sub-face k (0 <= k < N) of a divided face: a quad with corners (0,0) at vertex k, (1,0) at
///   the
///     midpoint of edge k (towards vertex k+1), (1,1) at the centroid, (0,1) at the
///     midpoint of edge k-1; lattice (i, j) at (i/S, j/S).
/// A degenerate edge (topology.hpp: a face repeating vertex v on consecutive corners, a
/// NURBS pole) always has resolution 1, whatever the face or the caller asks: every point
/// of it, lattice or not, reads v's color, one vertex color's worth (docs/design.md
/// section 3).
/// Numbering: vertex colors first (index = vertex), then edge colors edge after edge,
/// then face colors face after face. Index <-> site is O(1) both ways.
///
/// Canonical edge parameters (docs/design.md, "Canonical edge parameters"): a point of an
/// edge is the edge and its parameter t in [0, 1] measured from the edge's lower vertex.
/// Every edge parameter is snapped to the multiples of 2^-24, on which t and 1 - t are
/// both exact floats; a face that runs along the edge the other way holds 1 - t, and
/// turns it back into exactly t. Every evaluation of a border point goes through that
/// one t, so both faces of an edge agree bit for bit at every parameter, dyadic or not
/// (k/3, k/5, random floats): canonical_edge_parameter(fl(1 - x)) ==
/// 1 - canonical_edge_parameter(x) for every float x in [0, 1].
///
/// Positioning only changes how a quad interpolates between the same lattice points:
/// `quad` is bilinear per lattice cell; `triangle_pair` splits the quad along its 0-2
/// diagonal into two triangles, interpolating linearly in each half-cell.

#include <cstdint>
#include <memory>
#include <vector>

#include "meshcolors/core/span.hpp"
#include "meshcolors/core/topology.hpp"

namespace meshcolors {

/// Largest resolution accepted for a face or an edge.
constexpr uint32_t kMaxResolution = 8192;
/// Largest number of colors a layout may hold (so indices and byte counts stay sane).
constexpr uint64_t kMaxColors = uint64_t(1) << 32;

/// How quads interpolate their lattice (see the file comment).
enum class Positioning : uint8_t { quad = 0, triangle_pair = 1 };
const char* to_string(Positioning p) noexcept;

/// Which faces are divided into quad sub-faces ("dividing faces only", docs/design.md
/// section 6): the way the subdivision scheme divides them at its first level.
enum class FaceDivision : uint8_t {
    natural = 0,  ///< polygon cages and Loop: triangles and quads kept, N >= 5 divided
    quads = 1,    ///< Catmull-Clark and bilinear: every non-quad (triangles too) divided
};
const char* to_string(FaceDivision d) noexcept;
/// True when layouts of divisions `a` and `b` on `topology` are one lattice: the same
/// division, or a cage without triangles. The two divisions differ only in how they hold
/// a triangle (natural: a triangle lattice; quads: three sub-faces); quads and N-gons
/// (N >= 5) get the same face shape, sub-face numbering and color order under both, so
/// the two layouts' colors are byte for byte the same and either fits a surface of the
/// other. O(1) when every face has one size, else one pass over the faces.
bool divisions_agree(const Topology& topology, FaceDivision a, FaceDivision b);

/// How a face holds its colors.
enum class FaceShape : uint8_t {
    triangle = 0,  ///< a triangle lattice
    quad = 1,      ///< a quad lattice
    divided = 2,   ///< N quad sub-faces around the centroid
};

/// A point on the cage: face, sub-face (N-gons; 0 otherwise) and face parameters.
struct FacePoint {
    uint32_t face = 0;
    uint32_t sub = 0;
    float u = 0.0f;
    float v = 0.0f;
};

/// A point of an edge: the edge and its canonical parameter (see the file comment).
struct EdgePoint {
    uint32_t edge = 0;
    float t = 0.0f;  ///< from the edge's lower vertex (0) to its higher vertex (1)
};

/// Spacing of the grid canonical edge parameters are snapped to: 2^-24.
constexpr float kEdgeParameterStep = 1.0f / 16777216.0f;

/// The canonical form of edge parameter t: the nearest multiple of 2^-24 in [0, 1]
/// (ties to even), so that 1 - result is exact. NaN gives 0.
float canonical_edge_parameter(float t) noexcept;
/// The canonical form of the exact parameter num / den (den > 0, num <= den), rounded
/// once: the same value for every face that names the same rational point of an edge.
float canonical_edge_parameter(uint64_t num, uint64_t den) noexcept;

/// Which kind of element stores a color.
enum class SiteKind : uint8_t { vertex = 0, edge = 1, face = 2 };

/// Where one stored color lives.
///   vertex: element = vertex; sub = i = j = 0.
///   edge:   element = edge; i = lattice step along the edge from its lower vertex
///           (1 .. R_e-1); sub = j = 0.
///   face:   element = face; (i, j) = lattice point of the face (triangles, quads) or of
///           sub-face `sub` (N-gons: spoke k is (S, m) of sub-face k, the centroid is
///           (S, S) of sub-face 0).
struct ColorSite {
    SiteKind kind = SiteKind::vertex;
    uint32_t element = 0;
    uint32_t sub = 0;
    uint32_t i = 0;
    uint32_t j = 0;
    bool operator==(const ColorSite& o) const {
        return kind == o.kind && element == o.element && sub == o.sub && i == o.i && j == o.j;
    }
};

/// What a point of a face lattice (border included) reads: a stored color, or the edge's
/// own function at a parameter that is not one of its lattice points (non-uniform
/// resolution). `t = num / den` is measured along the edge's canonical direction.
struct LatticeValue {
    bool stored;  ///< true: `index` is the color; false: sample edge `edge` at num/den
    uint64_t index;
    uint32_t edge;
    uint64_t num;
    uint64_t den;
};

/// The color layout of a cage. Cheap to copy (shares the topology).
class ColorLayout {
  public:
    /// All faces at `resolution`, edges at their default resolution.
    static ColorLayout uniform(std::shared_ptr<const Topology> topology, uint32_t resolution,
                               Positioning positioning = Positioning::quad,
                               FaceDivision division = FaceDivision::natural);
    /// Per-face resolutions (one per face) and optional per-edge resolutions (one per edge,
    /// or empty for the default: the largest resolution any of the edge's faces uses along
    /// it; degenerate edges get 1 either way). Throws invalid_argument naming the face or
    /// edge for a resolution outside
    /// [1, kMaxResolution], and when the total exceeds kMaxColors.
    static ColorLayout build(std::shared_ptr<const Topology> topology,
                             Span<const uint32_t> face_resolutions,
                             Span<const uint32_t> edge_resolutions = {},
                             Positioning positioning = Positioning::quad,
                             FaceDivision division = FaceDivision::natural);

    ColorLayout() = default;

    const Topology& topology() const { return *topology_; }
    const std::shared_ptr<const Topology>& shared_topology() const { return topology_; }
    Positioning positioning() const { return positioning_; }
    FaceDivision division() const { return division_; }
    /// How face f holds its colors (from its size and division()).
    FaceShape face_shape(uint32_t f) const {
        const uint32_t n = topology_->face_size(f);
        if (n == 4) return FaceShape::quad;
        if (n == 3 && division_ == FaceDivision::natural) return FaceShape::triangle;
        return FaceShape::divided;
    }

    uint32_t face_resolution(uint32_t f) const { return uniform_res_ ? uniform_res_ : face_res_[f]; }
    uint32_t edge_resolution(uint32_t e) const { return uniform_res_ ? uniform_res_ : edge_res_[e]; }
    /// All face (edge) resolutions, one per face (edge): a copy, since a uniform layout
    /// stores only its one resolution (see is_uniform()).
    std::vector<uint32_t> face_resolutions() const;
    std::vector<uint32_t> edge_resolutions() const;
    /// True when the layout is implicit: every face and edge has one resolution (returned)
    /// and every face one size, so offsets are computed, not stored; else 0.
    uint32_t uniform_resolution() const { return uniform_res_; }
    /// Heap bytes the layout holds itself (its topology not included).
    size_t memory_bytes() const;
    /// Resolution of the lattice a face point is evaluated on: R for triangles and quads,
    /// ceil(R/2) for each sub-face of a divided face.
    uint32_t lattice_resolution(uint32_t f) const;
    /// Number of sub-faces: N for a divided face, 1 otherwise.
    uint32_t num_subfaces(uint32_t f) const;
    /// The resolution face f asks of its edges: its own resolution R (N-gons too: each
    /// half edge then gets ceil(R/2) intervals from either side when R is even).
    uint32_t edge_demand(uint32_t f) const { return face_resolution(f); }
    /// True when every face and edge resolution is a power of two.
    bool is_power_of_two() const;
    /// R when the layout is uniform (uniform_resolution() != 0) and every face is a plain
    /// quad or triangle lattice (no divided face) with no degenerate edge: every cell of
    /// every face is then a lattice cell of resolution R needing no edge correction, edge
    /// e's colors start at num_vertices() + e * (R - 1) and face f's at
    /// face_color_offset(0) + f * face_color_count(0). Evaluation's fast paths use it; 0
    /// otherwise. O(1).
    uint32_t uniform_lattice_resolution() const {
        return uniform_res_ && topology_->num_faces() > 0 &&
                       face_shape(0) != FaceShape::divided &&
                       topology_->num_degenerate_edges() == 0
                   ? uniform_res_
                   : 0;
    }

    uint64_t num_colors() const { return num_colors_; }
    uint64_t num_vertex_colors() const { return topology_ ? topology_->num_vertices() : 0; }
    uint64_t num_edge_colors() const { return face_colors_begin_ - num_vertex_colors(); }
    uint64_t num_face_colors() const { return num_colors_ - face_colors_begin_; }

    uint64_t vertex_color_index(uint32_t v) const { return v; }
    /// Color k (0 .. R_e-2) of edge e, counted from its lower vertex.
    uint64_t edge_color_index(uint32_t e, uint32_t k) const { return edge_color_offset(e) + k; }
    uint64_t edge_color_offset(uint32_t e) const {
        return uniform_res_ ? num_vertex_colors() + uint64_t(e) * (uniform_res_ - 1)
                            : edge_offsets_[e];
    }
    uint64_t face_color_offset(uint32_t f) const {
        return uniform_res_ ? face_colors_begin_ + uint64_t(f) * uniform_face_count_
                            : face_offsets_[f];
    }
    uint64_t face_color_count(uint32_t f) const {
        return uniform_res_ ? uniform_face_count_ : face_offsets_[f + 1] - face_offsets_[f];
    }
    /// Stored color at an interior lattice point of face f (sub-face `sub` for N-gons,
    /// including its spoke and centroid points). Precondition: the point is not on the
    /// face's outer border.
    uint64_t face_color_index(uint32_t f, uint32_t sub, uint32_t i, uint32_t j) const;

    /// The color at any lattice point (i, j) of face f / sub-face sub, border included.
    LatticeValue lattice_value(uint32_t f, uint32_t sub, uint32_t i, uint32_t j) const;

    /// Site of color `index` (< num_colors()). O(1).
    ColorSite locate(uint64_t index) const;
    /// Index of the color at `site`; throws invalid_argument if there is none.
    uint64_t index_of(const ColorSite& site) const;
    /// A face point where the color at `site` lies. Shared colors use their lowest-index
    /// face, so every caller gets the same point.
    FacePoint site_point(const ColorSite& site) const;
    /// The point of face f at its corner c.
    FacePoint corner_point(uint32_t f, uint32_t c) const;
    /// The point of face f on its edge k at parameter num/den of the edge's canonical
    /// direction (lower to higher vertex): edge_point(f, k, canonical_edge_parameter(num,
    /// den)), so every face of the edge gets the same canonical parameter.
    FacePoint edge_point(uint32_t f, uint32_t k, uint64_t num, uint64_t den) const;
    /// The point of face f on its edge k at canonical parameter t (snapped with
    /// canonical_edge_parameter first). Its face coordinates are t or exactly 1 - t (2t or
    /// exactly 2(1 - t) on the half-edges of a divided face), so evaluating it from any
    /// face of the edge reads the edge at the same t.
    FacePoint edge_point(uint32_t f, uint32_t k, float t) const;
    /// The point of edge `p.edge` at `p.t`, on the edge's `which`-th face (in
    /// Topology::edge_faces order).
    FacePoint face_point(const EdgePoint& p, uint32_t which = 0) const;

  private:
    void finish();  // offsets and the inverse table
    ColorSite face_site(uint32_t f, uint64_t local) const;  // color `local` of face f

    std::shared_ptr<const Topology> topology_;
    Positioning positioning_ = Positioning::quad;
    FaceDivision division_ = FaceDivision::natural;
    // Uniform (implicit) layout: one resolution, every face uniform_face_count_ colors;
    // the arrays below stay empty. Otherwise uniform_res_ is 0 and they hold it all.
    uint32_t uniform_res_ = 0;
    uint64_t uniform_face_count_ = 0;
    uint64_t face_colors_begin_ = 0;  // vertex and edge colors
    uint64_t num_colors_ = 0;
    std::vector<uint32_t> face_res_;
    std::vector<uint32_t> edge_res_;
    std::vector<uint64_t> edge_offsets_;  // E+1 entries, first = V
    std::vector<uint64_t> face_offsets_;  // F+1 entries, first = edge_offsets_.back()
    // Inverse lookup: the elements (edges, then faces) that hold at least one color, in
    // index order, and for every block of kLocateBlock colors the first of them whose range
    // reaches into the block. A block holds at most kLocateBlock + 1 element starts, so
    // locate() is a binary search over a bounded range: O(1).
    std::vector<uint32_t> nonempty_elements_;  // edge e as e, face f as num_edges + f
    std::vector<uint32_t> locate_block_;
};

}  // namespace meshcolors
