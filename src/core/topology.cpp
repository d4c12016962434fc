#include "meshcolors/core/topology.hpp"

#include <algorithm>
#include <iterator>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/memory.hpp"

namespace meshcolors {

namespace {

[[noreturn]] void fail(const std::string& message) {
    throw Error(ErrorCode::invalid_topology, message);
}

std::string face_text(uint32_t f, const uint32_t* verts, uint32_t n) {
    std::string s = "face " + std::to_string(f) + " (vertices";
    const uint32_t shown = std::min<uint32_t>(n, 8);
    for (uint32_t k = 0; k < shown; ++k) s += " " + std::to_string(verts[k]);
    if (shown < n) s += " ...";
    return s + ")";
}

// 64-bit mixing (splitmix64 finaliser) for the topology fingerprint.
uint64_t mix(uint64_t h, uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
    return h;
}

}  // namespace

void EdgeList::push_back(uint32_t e) {
    if (heap_.empty() && size_ == std::size(inline_)) heap_.assign(inline_, inline_ + size_);
    if (!heap_.empty()) {
        if (size_ == heap_.size()) heap_.resize(2 * heap_.size());
        heap_[size_++] = e;
    } else {
        inline_[size_++] = e;
    }
}

void EdgeList::sort_unique() {
    uint32_t* d = mutable_data();
    std::sort(d, d + size_);
    size_ = size_t(std::unique(d, d + size_) - d);
}

Topology Topology::build(uint32_t num_vertices, Span<const uint32_t> face_sizes,
                         Span<const uint32_t> face_vertices, const TopologyOptions& options) {
    return build(num_vertices, face_sizes,
                 std::vector<uint32_t>(face_vertices.begin(), face_vertices.end()), options);
}

Topology Topology::build(uint32_t num_vertices, Span<const uint32_t> face_sizes,
                         std::vector<uint32_t>&& face_vertices, const TopologyOptions& options) {
    Topology t;
    t.num_vertices_ = num_vertices;
    const size_t num_faces = face_sizes.size();
    if (num_faces >= kInvalidIndex) fail("too many faces: " + std::to_string(num_faces));
    t.num_faces_ = uint32_t(num_faces);

    // Faces: sizes, index ranges, repeated vertices.
    uint64_t corners = 0;
    bool uniform = num_faces > 0;
    for (size_t f = 0; f < num_faces; ++f) {
        const uint32_t n = face_sizes[f];
        if (n < 3)
            fail("face " + std::to_string(f) + " has " + std::to_string(n) +
                 " corners; a face needs at least 3");
        uniform &= n == face_sizes[0];
        corners += n;
        if (corners > face_vertices.size())
            fail("face " + std::to_string(f) + " needs corners up to " + std::to_string(corners) +
                 " but only " + std::to_string(face_vertices.size()) + " corner vertices are given");
        if (corners >= kOverflow) fail("too many face corners");
    }
    if (corners != face_vertices.size())
        fail(std::to_string(face_vertices.size()) + " corner vertices given but the face sizes add up to " +
             std::to_string(corners));
    if (uniform) {
        t.uniform_size_ = face_sizes[0];
    } else {
        t.face_offsets_.resize(num_faces + 1);
        t.corner_faces_.resize(corners);
        uint32_t c = 0;
        for (size_t f = 0; f < num_faces; ++f) {
            t.face_offsets_[f] = c;
            for (uint32_t k = 0; k < face_sizes[f]; ++k) t.corner_faces_[c++] = uint32_t(f);
        }
        t.face_offsets_[num_faces] = c;
    }
    // The corner tables in huge pages: evaluation reads them at random (a face's corner
    // vertices and edges name its border colors), and with 4 KB pages nearly every such
    // read of a large cage walks the page tables (docs/performance.md, "Nearest in
    // stages"). Copied rather than taken over: the new array is also the exact size (a
    // cage read with push_back may hold up to twice).
    reserve_in_huge_pages(t.corner_vertices_, face_vertices.size());
    t.corner_vertices_.assign(face_vertices.begin(), face_vertices.end());
    face_vertices = {};

    std::vector<uint32_t> scratch;
    for (size_t f = 0; f < num_faces; ++f) {
        const uint32_t* verts = t.corner_vertices_.data() + t.face_offset(uint32_t(f));
        const uint32_t n = face_sizes[f];
        for (uint32_t k = 0; k < n; ++k) {
            if (verts[k] >= num_vertices)
                fail(face_text(uint32_t(f), verts, n) + " uses vertex " + std::to_string(verts[k]) +
                     " but the cage has " + std::to_string(num_vertices) + " vertices");
        }
        scratch.assign(verts, verts + n);
        std::sort(scratch.begin(), scratch.end());
        const auto dup = std::adjacent_find(scratch.begin(), scratch.end());
        if (dup == scratch.end()) continue;
        if (!options.allow_degenerate_edges)
            fail(face_text(uint32_t(f), verts, n) + " is degenerate: vertex " + std::to_string(*dup) +
                 " repeats");
        // Degenerate edges: repeats only on consecutive corners. Dropping every corner equal
        // to the next one must leave distinct vertices, at least 3 of them.
        scratch.clear();
        for (uint32_t k = 0; k < n; ++k)
            if (verts[k] != verts[(k + 1) % n]) scratch.push_back(verts[k]);
        const size_t distinct = scratch.size();
        std::sort(scratch.begin(), scratch.end());
        const auto again = std::adjacent_find(scratch.begin(), scratch.end());
        if (again != scratch.end())
            fail(face_text(uint32_t(f), verts, n) + " is degenerate: vertex " +
                 std::to_string(*again) + " repeats on corners that are not consecutive");
        if (distinct < 3)
            fail(face_text(uint32_t(f), verts, n) + " is degenerate: only " +
                 std::to_string(distinct) + " distinct vertices");
    }

    // Edges: bucket the corners by their lower vertex (counting sort), then sort each bucket
    // by the higher vertex, so edges come out ordered by (lo, hi) deterministically. A
    // half-edge is its corner (4 bytes: the scratch of the build); its higher vertex is
    // looked up (HalfEdge); corners increase with the face.
    const auto next_vertex = [&](uint32_t f, uint32_t k) {
        return t.corner_vertices_[t.face_offset(f) + (k + 1 == face_sizes[f] ? 0 : k + 1)];
    };
    const auto next_corner_vertex = [&](uint32_t c) {
        const FaceCorner fc = t.corner_face(c);
        return next_vertex(fc.face, fc.corner);
    };
    struct HalfEdge {
        uint32_t hi, corner;
    };
    const auto half_edge = [&](uint32_t c) {
        return HalfEdge{std::max(t.corner_vertices_[c], next_corner_vertex(c)), c};
    };
    std::vector<uint32_t> bucket(size_t(num_vertices) + 1, 0);
    for (size_t f = 0; f < num_faces; ++f) {
        const uint32_t n = face_sizes[f];
        const uint32_t* verts = t.corner_vertices_.data() + t.face_offset(uint32_t(f));
        for (uint32_t k = 0; k < n; ++k) ++bucket[std::min(verts[k], verts[(k + 1) % n]) + 1];
    }
    for (size_t v = 0; v < num_vertices; ++v) bucket[v + 1] += bucket[v];
    std::vector<uint32_t> halves(corners);
    {
        std::vector<uint32_t> fill(bucket.begin(), bucket.end() - 1);
        uint32_t c = 0;
        for (size_t f = 0; f < num_faces; ++f) {
            for (uint32_t k = 0; k < face_sizes[f]; ++k, ++c) {
                const uint32_t a = t.corner_vertices_[c], b = next_vertex(uint32_t(f), k);
                halves[fill[std::min(a, b)]++] = c;
            }
        }
    }
    // Sort each bucket and count the edges (one per run of equal (lo, hi); a degenerate
    // half-edge, hi == lo, is an edge of its own), so the edge array is allocated once.
    // A bucket is sorted through a small buffer of (hi, corner) pairs, reused.
    uint64_t num_edges = 0;
    std::vector<HalfEdge> sorted;
    for (uint32_t lo = 0; lo < num_vertices; ++lo) {
        uint32_t* begin = halves.data() + bucket[lo];
        uint32_t* end = halves.data() + bucket[lo + 1];
        sorted.clear();
        for (uint32_t* c = begin; c != end; ++c) sorted.push_back(half_edge(*c));
        std::sort(sorted.begin(), sorted.end(), [](const HalfEdge& x, const HalfEdge& y) {
            return x.hi != y.hi ? x.hi < y.hi : x.corner < y.corner;
        });
        for (size_t k = 0; k < sorted.size(); ++k) {
            begin[k] = sorted[k].corner;
            if (sorted[k].hi == lo || k == 0 || sorted[k - 1].hi != sorted[k].hi) ++num_edges;
        }
    }
    if (num_edges >= kOverflow) fail("too many edges");
    t.num_edges_ = uint32_t(num_edges);
    assign_in_huge_pages(t.corner_edges_, corners, kInvalidIndex);
    t.edge_corners_.resize(2 * num_edges);
    t.overflow_offsets_.clear();
    uint32_t e = 0;
    for (uint32_t lo = 0; lo < num_vertices; ++lo) {
        sorted.clear();
        for (uint32_t k = bucket[lo]; k != bucket[lo + 1]; ++k)
            sorted.push_back(half_edge(halves[k]));
        HalfEdge* begin = sorted.data();
        HalfEdge* end = sorted.data() + sorted.size();
        for (HalfEdge* h = begin; h != end; ++e) {
            HalfEdge* run = h + 1;
            if (h->hi != lo)
                while (run != end && run->hi == h->hi) ++run;
            const size_t count = size_t(run - h);
            const auto face_of = [&](const HalfEdge& x) { return t.corner_face(x.corner).face; };
            if (count > 2) {
                if (!options.allow_non_manifold_edges) {
                    std::string faces;
                    for (HalfEdge* x = h; x != run; ++x) faces += " " + std::to_string(face_of(*x));
                    fail("edge " + std::to_string(e) + " (vertices " + std::to_string(lo) + " " +
                         std::to_string(h->hi) + ") is non-manifold: shared by " +
                         std::to_string(count) + " faces:" + faces);
                }
                ++t.num_non_manifold_edges_;
            }
            if (count == 2 && !options.allow_inconsistent_orientation) {
                const auto forward = [&](const HalfEdge& x) { return t.corner_vertices_[x.corner] == lo; };
                if (forward(h[0]) == forward(h[1]))
                    fail("faces " + std::to_string(face_of(h[0])) + " and " +
                         std::to_string(face_of(h[1])) +
                         " have inconsistent orientation: both run along edge " +
                         std::to_string(e) + " from vertex " +
                         std::to_string(forward(h[0]) ? lo : h->hi) + " to vertex " +
                         std::to_string(forward(h[0]) ? h->hi : lo));
            }
            if (count == 1) ++(h->hi == lo ? t.num_degenerate_edges_ : t.num_boundary_edges_);
            for (HalfEdge* x = h; x != run; ++x) t.corner_edges_[x->corner] = e;
            if (count <= 2) {
                t.edge_corners_[2 * size_t(e)] = h[0].corner;
                t.edge_corners_[2 * size_t(e) + 1] = count == 2 ? h[1].corner : kInvalidIndex;
            } else {
                if (t.overflow_offsets_.empty()) t.overflow_offsets_.push_back(0);
                t.edge_corners_[2 * size_t(e)] = uint32_t(t.overflow_offsets_.size() - 1);
                t.edge_corners_[2 * size_t(e) + 1] = kOverflow;
                for (HalfEdge* x = h; x != run; ++x) t.overflow_corners_.push_back(x->corner);
                t.overflow_offsets_.push_back(uint32_t(t.overflow_corners_.size()));
            }
            h = run;
        }
    }
    std::vector<uint32_t>().swap(halves);  // `= {}` would keep the capacity
    std::vector<uint32_t>().swap(bucket);
    t.overflow_offsets_.shrink_to_fit();
    t.overflow_corners_.shrink_to_fit();

    // Vertex -> corners, in corner (so face) order.
    t.vertex_offsets_.assign(size_t(num_vertices) + 1, 0);
    for (uint32_t v : t.corner_vertices_) ++t.vertex_offsets_[v + 1];
    for (size_t v = 0; v < num_vertices; ++v) t.vertex_offsets_[v + 1] += t.vertex_offsets_[v];
    t.vertex_corners_.resize(corners);
    {
        std::vector<uint32_t> fill(t.vertex_offsets_.begin(), t.vertex_offsets_.end() - 1);
        for (uint32_t c = 0; c < corners; ++c) t.vertex_corners_[fill[t.corner_vertices_[c]]++] = c;
    }
    for (uint32_t v = 0; v < num_vertices; ++v)
        if (t.vertex_offsets_[v] == t.vertex_offsets_[v + 1]) ++t.num_unused_vertices_;

    uint64_t h = mix(0x6d657368636f6c72ull, num_vertices);  // "meshcolr"
    h = mix(h, num_faces);
    for (size_t f = 0; f < num_faces; ++f) h = mix(h, face_sizes[f]);
    for (uint32_t v : t.corner_vertices_) h = mix(h, v);
    t.fingerprint_ = h;
    return t;
}

std::vector<uint32_t> Topology::face_offsets() const {
    if (!uniform_size_) return face_offsets_.empty() ? std::vector<uint32_t>{0} : face_offsets_;
    std::vector<uint32_t> offsets(size_t(num_faces_) + 1);
    for (uint32_t f = 0; f <= num_faces_; ++f) offsets[f] = f * uniform_size_;
    return offsets;
}

size_t Topology::memory_bytes() const {
    const auto bytes = [](const std::vector<uint32_t>& v) { return v.capacity() * sizeof(uint32_t); };
    return bytes(face_offsets_) + bytes(corner_faces_) + bytes(corner_vertices_) +
           bytes(corner_edges_) + bytes(edge_corners_) + bytes(overflow_offsets_) +
           bytes(overflow_corners_) + bytes(vertex_offsets_) + bytes(vertex_corners_);
}

EdgeList Topology::vertex_edges(uint32_t v) const {
    EdgeList edges;
    for (const FaceCorner fc : vertex_faces(v)) {
        const uint32_t n = face_size(fc.face);
        edges.push_back(face_edge(fc.face, fc.corner));
        edges.push_back(face_edge(fc.face, fc.corner == 0 ? n - 1 : fc.corner - 1));
    }
    edges.sort_unique();
    return edges;
}

bool Topology::is_boundary_vertex(uint32_t v) const {
    for (const FaceCorner fc : vertex_faces(v)) {
        const uint32_t n = face_size(fc.face);
        if (is_boundary_edge(face_edge(fc.face, fc.corner)) ||
            is_boundary_edge(face_edge(fc.face, fc.corner == 0 ? n - 1 : fc.corner - 1)))
            return true;
    }
    return false;
}

uint32_t Topology::find_edge(uint32_t a, uint32_t b) const {
    if (a >= num_vertices_ || b >= num_vertices_ || a == b) return kInvalidIndex;
    for (const FaceCorner fc : vertex_faces(a)) {
        const uint32_t n = face_size(fc.face);
        const uint32_t prev = fc.corner == 0 ? n - 1 : fc.corner - 1;
        if (face_vertex(fc.face, (fc.corner + 1) % n) == b) return face_edge(fc.face, fc.corner);
        if (face_vertex(fc.face, prev) == b) return face_edge(fc.face, prev);
    }
    return kInvalidIndex;
}

}  // namespace meshcolors
