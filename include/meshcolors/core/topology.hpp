#pragma once
/// \file topology.hpp
/// Cage connectivity: faces given as corner-vertex lists (triangles, quads, N-gons), the
/// edges they imply, each with a canonical direction (lower to higher vertex index), and
/// the adjacency mesh colors need. Immutable once built; safe to share between threads.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include "meshcolors/core/span.hpp"

namespace meshcolors {

/// Sentinel for "no such element".
constexpr uint32_t kInvalidIndex = 0xffffffffu;

/// A face and one of its corners; corner k is the start of the face's edge k.
struct FaceCorner {
    uint32_t face;
    uint32_t corner;
};

/// Which irregularities Topology::build accepts instead of rejecting.
struct TopologyOptions {
    /// Accept edges shared by three or more faces (their colors are then shared by all of
    /// them). Off: such an edge is an error naming it and its faces.
    bool allow_non_manifold_edges = false;
    /// Accept neighbouring faces that traverse their shared edge in the same direction.
    /// Mesh colors do not need a consistent orientation; subdivision and rendering do.
    bool allow_inconsistent_orientation = false;
    /// Accept faces that repeat a vertex on consecutive corners (collapsed edges, e.g. at
    /// the poles of a NURBS sphere; Cage::topology() sets this for cages with NURBS).
    /// Such a face must keep at least 3 distinct vertices, and any other repetition is
    /// still an error. Off: a repeated vertex is an error naming the face.
    bool allow_degenerate_edges = false;
};

class Topology;

/// The faces of an edge or around a vertex, each with its corner: a drop-in for a
/// Span<const FaceCorner> (size(), operator[], begin/end, empty()) over the compact
/// storage (docs/design.md, "Memory"). Elements are values; valid while the Topology lives.
class FaceCornerRange {
public:
    class iterator {
    public:
        using iterator_category = std::random_access_iterator_tag;
        using value_type = FaceCorner;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = FaceCorner;
        iterator() = default;
        iterator(const Topology* t, const uint32_t* c) : t_(t), c_(c) {}
        inline FaceCorner operator*() const;
        FaceCorner operator[](difference_type i) const { return *(*this + i); }
        iterator& operator++() { ++c_; return *this; }
        iterator operator++(int) { iterator r = *this; ++c_; return r; }
        iterator& operator--() { --c_; return *this; }
        iterator& operator+=(difference_type d) { c_ += d; return *this; }
        iterator operator+(difference_type d) const { return {t_, c_ + d}; }
        iterator operator-(difference_type d) const { return {t_, c_ - d}; }
        difference_type operator-(const iterator& o) const { return c_ - o.c_; }
        bool operator==(const iterator& o) const { return c_ == o.c_; }
        bool operator!=(const iterator& o) const { return c_ != o.c_; }
        bool operator<(const iterator& o) const { return c_ < o.c_; }

    private:
        const Topology* t_ = nullptr;
        const uint32_t* c_ = nullptr;
    };
    using value_type = FaceCorner;
    using const_iterator = iterator;

    FaceCornerRange() = default;
    FaceCornerRange(const Topology* t, const uint32_t* corners, size_t size)
        : t_(t), corners_(corners), size_(size) {}
    size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    inline FaceCorner operator[](size_t i) const;
    FaceCorner front() const { return (*this)[0]; }
    FaceCorner back() const { return (*this)[size_ - 1]; }
    iterator begin() const { return {t_, corners_}; }
    iterator end() const { return {t_, corners_ + size_}; }

private:
    const Topology* t_ = nullptr;
    const uint32_t* corners_ = nullptr;  // global corner indices (Topology::face_offset + k)
    size_t size_ = 0;
};

/// The edges at a vertex, in increasing edge order: a small value (inline up to 16 edges)
/// with size(), operator[], begin/end and empty(), computed from the vertex's corners.
class EdgeList {
public:
    size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    uint32_t operator[](size_t i) const { return data()[i]; }
    const uint32_t* begin() const { return data(); }
    const uint32_t* end() const { return data() + size_; }
    const uint32_t* data() const { return heap_.empty() ? inline_ : heap_.data(); }
    void push_back(uint32_t e);
    /// Sorts and drops repeats.
    void sort_unique();

private:
    uint32_t* mutable_data() { return heap_.empty() ? inline_ : heap_.data(); }
    uint32_t inline_[16];
    std::vector<uint32_t> heap_;
    size_t size_ = 0;
};

/// Connectivity of a polygon cage. Edge e joins edge_vertices(e)[0] < edge_vertices(e)[1]
/// (equal for a degenerate edge); face f's edge k joins its corners k and k+1 (mod
/// face_size(f)).
///
/// Degenerate edges (TopologyOptions::allow_degenerate_edges): a face that repeats a
/// vertex on two consecutive corners, as a NURBS span face does at a sphere's pole
/// (core/nurbs_model.hpp), has an edge (v, v) there. Each such edge belongs to its one face
/// only (never shared, even with another face's degenerate edge at the same vertex), is
/// neither a boundary nor a shared edge, and holds no colors of its own (ColorLayout gives
/// it resolution 1: every point of it reads v's color). The face is listed in
/// vertex_faces(v) once per corner at v; the edge is listed once in vertex_edges(v).
///
/// Storage (docs/design.md, "Memory"): corner vertices and corner edges (4 bytes a corner),
/// each edge's two face corners (8 bytes an edge; edges of three or more faces in an
/// overflow table), each vertex's corners (4 bytes a corner + 4 a vertex); face offsets
/// only when face sizes differ (then also each corner's face). 68 bytes a face for a
/// closed all-quad cage.
class Topology {
public:
    /// Builds the topology of `face_sizes.size()` faces whose corner vertices are listed,
    /// face after face, in `face_vertices` (sum of face_sizes entries). Throws Error with
    /// code invalid_topology naming the face or edge at fault for: a face with fewer than 3
    /// corners, a vertex index >= num_vertices, a vertex repeated within a face (unless on
    /// consecutive corners and allowed by options: degenerate edges), an edge used twice by
    /// one face, and (unless allowed by options) non-manifold edges and
    /// inconsistent orientation. O(corners log corners).
    static Topology build(uint32_t num_vertices, Span<const uint32_t> face_sizes,
                          Span<const uint32_t> face_vertices, const TopologyOptions& options = {});
    /// The same, taking over `face_vertices` (no copy of the corner array is kept twice).
    static Topology build(uint32_t num_vertices, Span<const uint32_t> face_sizes,
                          std::vector<uint32_t>&& face_vertices,
                          const TopologyOptions& options = {});

    Topology() = default;

    uint32_t num_vertices() const { return num_vertices_; }
    uint32_t num_faces() const { return num_faces_; }
    uint32_t num_edges() const { return num_edges_; }
    /// Total number of face corners (sum of face sizes).
    uint32_t num_corners() const { return static_cast<uint32_t>(corner_vertices_.size()); }

    uint32_t face_size(uint32_t f) const {
        return uniform_size_ ? uniform_size_ : face_offsets_[f + 1] - face_offsets_[f];
    }
    /// Index of face f's first corner in the corner arrays.
    uint32_t face_offset(uint32_t f) const {
        return uniform_size_ ? f * uniform_size_ : face_offsets_[f];
    }
    uint32_t face_vertex(uint32_t f, uint32_t k) const { return corner_vertices_[face_offset(f) + k]; }
    /// Edge from corner k to corner k+1 of face f.
    uint32_t face_edge(uint32_t f, uint32_t k) const { return corner_edges_[face_offset(f) + k]; }
    /// True when face f runs along its edge k from the higher to the lower vertex index,
    /// i.e. against the edge's canonical direction.
    bool face_edge_reversed(uint32_t f, uint32_t k) const {
        return face_vertex(f, k) > face_vertex(f, (k + 1) % face_size(f));
    }

    /// The two vertices of edge e, lower index first.
    std::array<uint32_t, 2> edge_vertices(uint32_t e) const {
        const FaceCorner fc = edge_faces(e)[0];
        const uint32_t a = face_vertex(fc.face, fc.corner);
        const uint32_t b = face_vertex(fc.face, (fc.corner + 1) % face_size(fc.face));
        return a < b ? std::array<uint32_t, 2>{a, b} : std::array<uint32_t, 2>{b, a};
    }
    /// The faces that use edge e, in increasing face order (one for a boundary edge).
    FaceCornerRange edge_faces(uint32_t e) const {
        const uint32_t* c = edge_corners_.data() + 2 * size_t(e);
        if (c[1] == kOverflow) {
            const uint32_t i = c[0];
            return {this, overflow_corners_.data() + overflow_offsets_[i],
                    overflow_offsets_[i + 1] - overflow_offsets_[i]};
        }
        return {this, c, c[1] == kInvalidIndex ? size_t(1) : size_t(2)};
    }
    uint32_t edge_face_count(uint32_t e) const { return uint32_t(edge_faces(e).size()); }
    /// True for an edge of one face that is not degenerate.
    bool is_boundary_edge(uint32_t e) const {
        return edge_face_count(e) == 1 && !is_degenerate_edge(e);
    }
    /// True for an edge whose two vertices are the same (see the class comment).
    bool is_degenerate_edge(uint32_t e) const {
        const auto ev = edge_vertices(e);
        return ev[0] == ev[1];
    }

    /// Faces around vertex v (each with the corner at v), in increasing face order.
    FaceCornerRange vertex_faces(uint32_t v) const {
        return {this, vertex_corners_.data() + vertex_offsets_[v],
                vertex_offsets_[v + 1] - vertex_offsets_[v]};
    }
    /// Edges at vertex v, in increasing edge order (computed from its corners).
    EdgeList vertex_edges(uint32_t v) const;
    /// True when v lies on a boundary edge.
    bool is_boundary_vertex(uint32_t v) const;
    /// The edge joining a and b, or kInvalidIndex (always for a == b: a vertex may have
    /// several degenerate edges; use face_edge). O(valence).
    uint32_t find_edge(uint32_t a, uint32_t b) const;

    uint32_t num_boundary_edges() const { return num_boundary_edges_; }
    /// Degenerate edges (only non-zero when allowed by TopologyOptions).
    uint32_t num_degenerate_edges() const { return num_degenerate_edges_; }
    /// Edges with three or more faces (only non-zero when allowed by TopologyOptions).
    uint32_t num_non_manifold_edges() const { return num_non_manifold_edges_; }
    /// Vertices that no face uses (they still get a vertex color).
    uint32_t num_unused_vertices() const { return num_unused_vertices_; }
    bool is_closed() const { return num_boundary_edges_ == 0; }
    /// The size of every face when all faces have one size, else 0.
    uint32_t uniform_face_size() const { return uniform_size_; }

    /// 64-bit fingerprint of the connectivity (vertex count, face sizes and corner
    /// vertices, in order). Files of mesh colors carry it so that colors are never applied
    /// to another cage. Geometry (positions, UVs) does not enter it.
    uint64_t fingerprint() const { return fingerprint_; }

    /// Heap bytes this topology holds (its arrays' capacities).
    size_t memory_bytes() const;

    /// Raw arrays, for serialisation and bindings.
    const std::vector<uint32_t>& corner_vertices() const { return corner_vertices_; }
    /// The edge after each corner: face_edge(f, k) is corner_edges()[face_offset(f) + k].
    const std::vector<uint32_t>& corner_edges() const { return corner_edges_; }
    /// Face offsets (num_faces() + 1 entries; a copy: they are implicit when every face has
    /// one size).
    std::vector<uint32_t> face_offsets() const;

    /// The face and corner of corner index c (face_offset(face) + corner).
    FaceCorner corner_face(uint32_t c) const {
        if (uniform_size_) return {c / uniform_size_, c % uniform_size_};
        const uint32_t f = corner_faces_[c];
        return {f, c - face_offsets_[f]};
    }

private:
    static constexpr uint32_t kOverflow = kInvalidIndex - 1;

    uint32_t num_vertices_ = 0;
    uint32_t num_faces_ = 0;
    uint32_t num_edges_ = 0;
    uint32_t uniform_size_ = 0;              // every face's size, or 0 (then face_offsets_)
    std::vector<uint32_t> face_offsets_;     // F + 1, only when sizes differ
    std::vector<uint32_t> corner_faces_;     // per corner, only when sizes differ
    std::vector<uint32_t> corner_vertices_;  // per corner
    std::vector<uint32_t> corner_edges_;     // per corner
    // Per edge: the corners of its first two faces (increasing face order); the second is
    // kInvalidIndex for an edge of one face. An edge of three or more faces holds
    // (i, kOverflow): its corners are overflow_corners_[overflow_offsets_[i] ..].
    std::vector<uint32_t> edge_corners_;
    std::vector<uint32_t> overflow_offsets_;
    std::vector<uint32_t> overflow_corners_;
    std::vector<uint32_t> vertex_offsets_{0};  // V + 1
    std::vector<uint32_t> vertex_corners_;     // corners at each vertex, increasing
    uint32_t num_boundary_edges_ = 0;
    uint32_t num_non_manifold_edges_ = 0;
    uint32_t num_degenerate_edges_ = 0;
    uint32_t num_unused_vertices_ = 0;
    uint64_t fingerprint_ = 0;
};

inline FaceCorner FaceCornerRange::iterator::operator*() const { return t_->corner_face(*c_); }
inline FaceCorner FaceCornerRange::operator[](size_t i) const {
    return t_->corner_face(corners_[i]);
}

}  // namespace meshcolors
