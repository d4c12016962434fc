// The topology edits of edit.hpp, each as a plan for the engine (edit.cpp).

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <map>
#include <string>

#include "meshcolors/core/edit_plan.hpp"
#include "meshcolors/core/edit.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"

namespace meshcolors {

namespace {

using detail::EditPlan;
using detail::OnOldEdge;
using detail::PlanFace;
using detail::PlanVertex;

[[noreturn]] void bad_argument(const std::string& op, const std::string& what) {
    throw Error(ErrorCode::invalid_argument, op + ": " + what);
}

void check_input(const Cage& cage, const MeshColors& colors, const std::string& op) {
    // A span face is a knot rectangle of its patch: cutting or removing one would need the
    // patch itself edited (knot insertion, nurbs/surface.hpp), not the cage.
    if (cage.has_nurbs())
        bad_argument(op, "the cage" + (cage.name.empty() ? std::string() : " " + cage.name) +
                             " has NURBS surfaces, whose span faces cannot be edited as "
                             "polygons (insert knots into the patch instead)");
    const Topology& t = colors.topology();
    bool same = cage.num_vertices() == t.num_vertices() && cage.num_faces() == t.num_faces() &&
                cage.face_vertices == t.corner_vertices();
    for (uint32_t f = 0; same && f < t.num_faces(); ++f)
        same = cage.face_sizes[f] == t.face_size(f);
    if (!same)
        bad_argument(op, "the mesh colors are not for this cage" +
                             (cage.name.empty() ? std::string() : " (" + cage.name + ")"));
}

// The inputs of an operation on one edge: colors for this cage, the edge in range.
void check_edge_op(const Cage& cage, const MeshColors& colors, const std::string& op,
                   uint32_t edge) {
    check_input(cage, colors, op);
    const Topology& t = colors.topology();
    if (edge >= t.num_edges())
        bad_argument(op, "edge " + std::to_string(edge) + " is out of range (the cage has " +
                             std::to_string(t.num_edges()) + " edges)");
}

// A side of a face that is its old edge k whole, in the face's direction.
OnOldEdge whole_side(const Topology& t, uint32_t f, uint32_t k) {
    const bool rev = t.face_edge_reversed(f, k);
    return {t.face_edge(f, k), rev ? 1.0f : 0.0f, rev ? 0.0f : 1.0f};
}

// A face kept as it is, its corners renamed through `rename`.
template <typename Rename>
PlanFace kept_face(const ColorLayout& l, uint32_t f, Rename rename) {
    const Topology& t = l.topology();
    PlanFace pf;
    pf.resolution = l.face_resolution(f);
    pf.old_faces = {f};
    pf.keep = true;
    for (uint32_t k = 0; k < t.face_size(f); ++k) {
        pf.corners.push_back(rename(t.face_vertex(f, k)));
        pf.sides.push_back(whole_side(t, f, k));
    }
    pf.map = [f](const FacePoint& p) {
        FacePoint q = p;
        q.face = f;
        return q;
    };
    return pf;
}

void keep_old_vertices(const Cage& cage, EditPlan& plan) {
    for (uint32_t v = 0; v < cage.num_vertices(); ++v) {
        PlanVertex pv;
        pv.old = v;
        pv.position = cage.positions[v];
        plan.vertices.push_back(pv);
        plan.old_to_new_vertex.push_back(v);
    }
}

// ---- rebuilding faces from their boundary: corners, points inserted on their edges and
// points inside, all placed in the old face's chart ------------------------------------------

// One point of an old face's boundary: a corner (s = 0 on edge k) or a point inserted on
// edge k at face-direction parameter s.
struct BoundaryPoint {
    uint32_t vertex;
    glm::dvec2 chart;
    uint32_t k;
    float s;
};

// What a child face is made of: boundary points (by position in the boundary list) and
// points inside the face.
struct ChildItem {
    bool boundary;
    uint32_t index;  // boundary: position; inside: new vertex
    glm::dvec2 chart;
};

class FaceRebuilder {
  public:
    FaceRebuilder(const ColorLayout& l, uint32_t f,
                  const std::map<uint32_t, std::pair<uint32_t, float>>& splits)
        : t_(l.topology()), f_(f), n_(t_.face_size(f)), shape_(l.face_shape(f)) {
        for (uint32_t k = 0; k < n_; ++k) {
            corner_pos_.push_back(uint32_t(boundary_.size()));
            const glm::dvec2 a = detail::corner_chart(shape_, n_, k);
            const glm::dvec2 b = detail::corner_chart(shape_, n_, (k + 1) % n_);
            boundary_.push_back({t_.face_vertex(f, k), a, k, 0.0f});
            split_pos_.push_back(kInvalidIndex);
            const auto it = splits.find(t_.face_edge(f, k));
            if (it == splits.end()) continue;
            const float t = it->second.second;
            const float s = t_.face_edge_reversed(f, k) ? 1.0f - t : t;
            split_pos_[k] = uint32_t(boundary_.size());
            boundary_.push_back({it->second.first, a + double(s) * (b - a), k, s});
        }
    }

    uint32_t corner(uint32_t k) const { return corner_pos_[k % n_]; }
    uint32_t split(uint32_t k) const { return split_pos_[k % n_]; }
    uint32_t size() const { return uint32_t(boundary_.size()); }
    FaceShape shape() const { return shape_; }

    // Boundary points from position a to b, cyclically, both included.
    void run(std::vector<ChildItem>& items, uint32_t a, uint32_t b) const {
        for (uint32_t p = a;; p = (p + 1) % size()) {
            items.push_back({true, p, boundary_[p].chart});
            if (p == b) break;
        }
    }

    PlanFace child(std::vector<ChildItem> items, uint32_t resolution, FaceDivision division) const {
        // Drop repeated consecutive points (runs meeting at a corner).
        std::vector<ChildItem> c;
        for (const ChildItem& it : items) {
            const bool same_as_last =
                !c.empty() && c.back().boundary == it.boundary && c.back().index == it.index;
            if (!same_as_last) c.push_back(it);
        }
        while (c.size() > 1 && c.back().boundary == c.front().boundary &&
               c.back().index == c.front().index)
            c.pop_back();
        PlanFace pf;
        pf.resolution = resolution;
        pf.old_faces = {f_};
        std::vector<glm::dvec2> charts;
        const uint32_t m = uint32_t(c.size());
        for (uint32_t i = 0; i < m; ++i) {
            const ChildItem& a = c[i];
            const ChildItem& b = c[(i + 1) % m];
            pf.corners.push_back(a.boundary ? boundary_[a.index].vertex : a.index);
            charts.push_back(a.chart);
            OnOldEdge side;
            if (a.boundary && b.boundary && b.index == (a.index + 1) % size()) {
                const BoundaryPoint& p = boundary_[a.index];
                const BoundaryPoint& q = boundary_[b.index];
                const float s0 = p.s, s1 = q.k == p.k ? q.s : 1.0f;
                const bool rev = t_.face_edge_reversed(f_, p.k);
                side = {t_.face_edge(f_, p.k), rev ? 1.0f - s0 : s0, rev ? 1.0f - s1 : s1};
            }
            pf.sides.push_back(side);
        }
        pf.map = detail::chart_map(f_, shape_, n_, detail::shape_of(m, division), charts);
        return pf;
    }

  private:
    const Topology& t_;
    uint32_t f_, n_;
    FaceShape shape_;
    std::vector<BoundaryPoint> boundary_;
    std::vector<uint32_t> corner_pos_, split_pos_;
};

// How split_faces divides one face.
enum class Division : uint8_t { u, v, quads, triangles, subdivide };

// Inserts the points on edges, then rebuilds every face that is split or has a point on
// an edge; keeps the others. The first child of a face takes its index, further children
// go after the old faces.
EditResult split_faces(const Cage& cage, const MeshColors& colors, std::vector<uint32_t> faces,
                       Division how, std::map<uint32_t, float> edge_splits, const std::string& op) {
    const ColorLayout& l = colors.layout();
    const Topology& t = l.topology();
    EditPlan plan;
    plan.op = op;
    std::vector<char> selected(t.num_faces(), 0);
    for (uint32_t f : faces) selected[f] = 1;
    auto add_split = [&](uint32_t e, float tt) { edge_splits.emplace(e, tt); };
    for (uint32_t f : faces) {
        const uint32_t n = t.face_size(f);
        switch (how) {
            case Division::u:
            case Division::v:
                if (n != 4)
                    bad_argument(op, "face " + std::to_string(f) + " is not a quad (" +
                                         std::to_string(n) + " corners)");
                add_split(t.face_edge(f, how == Division::u ? 0 : 1), 0.5f);
                add_split(t.face_edge(f, how == Division::u ? 2 : 3), 0.5f);
                break;
            case Division::triangles:
                if (n < 4) bad_argument(op, "face " + std::to_string(f) + " is already a triangle");
                break;
            case Division::quads:
            case Division::subdivide:
                for (uint32_t k = 0; k < n; ++k) add_split(t.face_edge(f, k), 0.5f);
                break;
        }
    }
    // Room for every face and vertex of the plan at once (at a million faces, growing by
    // doubling would hold up to twice the plan): a kept face each, at most one new face per
    // corner of a split face; the old vertices, one per split edge and one per split face.
    uint64_t split_corners = 0;
    for (uint32_t f : faces) split_corners += t.face_size(f);
    plan.faces.reserve(size_t(t.num_faces() + split_corners));
    plan.vertices.reserve(
        size_t(uint64_t(cage.num_vertices()) + edge_splits.size() + faces.size()));
    keep_old_vertices(cage, plan);
    // New vertices on edges, in edge order.
    std::map<uint32_t, std::pair<uint32_t, float>> splits;
    for (const auto& [e, tt] : edge_splits) {
        const auto ev = t.edge_vertices(e);
        PlanVertex pv;
        pv.kind = PlanVertex::Kind::old_edge;
        pv.old = e;
        pv.t = tt;
        pv.position = glm::mix(cage.positions[ev[0]], cage.positions[ev[1]], tt);
        splits[e] = {uint32_t(plan.vertices.size()), tt};
        plan.vertices.push_back(pv);
    }
    std::vector<char> touched(t.num_faces(), 0);
    for (const auto& [e, s] : splits)
        for (const FaceCorner& fc : t.edge_faces(e)) touched[fc.face] = 1;
    auto identity = [](uint32_t v) { return v; };
    std::vector<PlanFace> extra;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (!selected[f] && !touched[f]) {
            plan.faces.push_back(kept_face(l, f, identity));
            continue;
        }
        for (uint32_t k = 0; k < t.face_size(f); ++k)
            plan.check_vertices.push_back(t.face_vertex(f, k));
        const FaceRebuilder b(l, f, splits);
        const uint32_t R = l.face_resolution(f), half = (R + 1) / 2;
        const uint32_t n = t.face_size(f);
        std::vector<PlanFace> children;
        auto child = [&](std::vector<ChildItem> items, uint32_t res) {
            children.push_back(b.child(std::move(items), res, l.division()));
        };
        uint32_t split_sides = 0;
        for (uint32_t k = 0; k < n; ++k) split_sides += b.split(k) != kInvalidIndex;
        if (!selected[f] && b.shape() == FaceShape::triangle && split_sides < 3) {
            // A triangle stays triangles (a Loop cage stays a Loop cage): one split side
            // (k) halves it towards the opposite corner; two (k and k+1) cut off their
            // common corner and halve the rest.
            uint32_t k = 0;
            while (b.split(k) == kInvalidIndex ||
                   (split_sides == 2 && b.split(k + 1) == kInvalidIndex))
                ++k;
            std::vector<ChildItem> first, second;
            if (split_sides == 1) {
                b.run(first, b.split(k), b.corner(k + 2));
                b.run(second, b.corner(k + 2), b.split(k));
            } else {
                std::vector<ChildItem> third;
                b.run(first, b.split(k), b.split(k + 1));
                b.run(second, b.corner(k), b.split(k));
                b.run(second, b.split(k + 1), b.split(k + 1));
                b.run(third, b.split(k + 1), b.corner(k));
                child(third, R);
            }
            child(first, R);
            child(second, R);
            std::rotate(children.begin(), children.end() - 2, children.end());
        } else if (!selected[f] && b.shape() != FaceShape::triangle) {
            std::vector<ChildItem> items;
            b.run(items, 0, b.size() - 1);
            child(items, R);
        } else if (selected[f] && (how == Division::u || how == Division::v)) {
            const uint32_t k = how == Division::u ? 0 : 1;
            std::vector<ChildItem> first, second;
            b.run(first, b.split(k + 2), b.split(k));
            b.run(second, b.split(k), b.split(k + 2));
            child(first, R);
            child(second, R);
        } else if (selected[f] && how == Division::triangles) {
            for (uint32_t k = 1; k + 1 < n; ++k) {
                std::vector<ChildItem> items;
                b.run(items, k == 1 ? b.corner(0) : b.corner(k), b.corner(k + 1));
                b.run(items, k + 2 == n ? b.corner(k + 1) : b.corner(0), b.corner(0));
                child(items, R);
            }
        } else if ((how == Division::subdivide || !selected[f]) &&
                   b.shape() == FaceShape::triangle) {
            // Four triangles (a triangle whose three sides are split is subdivided too).
            for (uint32_t k = 0; k < 3; ++k) {
                std::vector<ChildItem> items;
                b.run(items, b.corner(k), b.split(k));
                b.run(items, b.split(k + 2), b.corner(k));
                child(items, half);
            }
            std::vector<ChildItem> middle;
            for (uint32_t k = 0; k < 3; ++k) b.run(middle, b.split(k), b.split(k));
            child(middle, half);
        } else {
            // One quad per corner around the centre.
            PlanVertex centre;
            centre.kind = PlanVertex::Kind::old_face;
            centre.point = detail::chart_point(f, b.shape(), n, detail::centre_chart(b.shape()));
            centre.position = cage_position(cage, l, centre.point);
            const uint32_t cv = uint32_t(plan.vertices.size());
            plan.vertices.push_back(centre);
            for (uint32_t k = 0; k < n; ++k) {
                std::vector<ChildItem> items;
                b.run(items, b.corner(k), b.split(k));
                items.push_back({false, cv, detail::centre_chart(b.shape())});
                b.run(items, b.split(k + n - 1), b.corner(k));
                child(items, half);
            }
        }
        plan.faces.push_back(std::move(children[0]));
        for (size_t c = 1; c < children.size(); ++c) extra.push_back(std::move(children[c]));
    }
    for (PlanFace& pf : extra) plan.faces.push_back(std::move(pf));
    return detail::apply_plan(cage, colors, std::move(plan));
}

}  // namespace

EditResult split_edge(const Cage& cage, const MeshColors& colors, uint32_t edge, float t) {
    const std::string op = "split-edge";
    check_edge_op(cage, colors, op, edge);
    const float tc = canonical_edge_parameter(t);
    if (!std::isfinite(t) || !(tc > 0.0f) || !(tc < 1.0f))
        bad_argument(op, "parameter " + std::to_string(t) + " is not inside (0, 1)");
    return split_faces(cage, colors, {}, Division::quads, {{edge, tc}}, op);
}

EditResult split_face(const Cage& cage, const MeshColors& colors, Span<const uint32_t> faces,
                      FaceSplit how) {
    const std::string op = "split-face";
    check_input(cage, colors, op);
    const auto list = detail::checked_faces(op, faces, colors.topology().num_faces());
    const Division d = how == FaceSplit::u       ? Division::u
                       : how == FaceSplit::v     ? Division::v
                       : how == FaceSplit::quads ? Division::quads
                                                 : Division::triangles;
    return split_faces(cage, colors, list, d, {}, op);
}

EditResult subdivide_faces(const Cage& cage, const MeshColors& colors, Span<const uint32_t> faces) {
    const std::string op = "subdivide-faces";
    check_input(cage, colors, op);
    const auto list = detail::checked_faces(op, faces, colors.topology().num_faces());
    return split_faces(cage, colors, list, Division::subdivide, {}, op);
}

EditResult delete_faces(const Cage& cage, const MeshColors& colors, Span<const uint32_t> faces) {
    const std::string op = "delete-faces";
    check_input(cage, colors, op);
    const ColorLayout& l = colors.layout();
    const Topology& t = l.topology();
    const auto list = detail::checked_faces(op, faces, t.num_faces());
    std::vector<char> removed(t.num_faces(), 0);
    for (uint32_t f : list) removed[f] = 1;
    std::vector<char> used(t.num_vertices(), 0);
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (!removed[f])
            for (uint32_t k = 0; k < t.face_size(f); ++k) used[t.face_vertex(f, k)] = 1;
    EditPlan plan;
    plan.op = op;
    plan.old_to_new_vertex.assign(t.num_vertices(), kInvalidIndex);
    for (uint32_t v = 0; v < t.num_vertices(); ++v) {
        if (!used[v]) continue;
        plan.old_to_new_vertex[v] = uint32_t(plan.vertices.size());
        PlanVertex pv;
        pv.old = v;
        pv.position = cage.positions[v];
        plan.vertices.push_back(pv);
    }
    auto rename = [&](uint32_t v) { return plan.old_to_new_vertex[v]; };
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (!removed[f]) plan.faces.push_back(kept_face(l, f, rename));
    for (uint32_t f : list)
        for (uint32_t k = 0; k < t.face_size(f); ++k) {
            const uint32_t v = rename(t.face_vertex(f, k));
            if (v != kInvalidIndex) plan.check_vertices.push_back(v);
        }
    return detail::apply_plan(cage, colors, std::move(plan));
}

EditResult collapse_edge(const Cage& cage, const MeshColors& colors, uint32_t edge) {
    const std::string op = "collapse-edge";
    check_edge_op(cage, colors, op, edge);
    const ColorLayout& l = colors.layout();
    const Topology& t = l.topology();
    const auto ev = t.edge_vertices(edge);
    const uint32_t a = ev[0], b = ev[1];
    EditPlan plan;
    plan.op = op;
    for (uint32_t v = 0; v < t.num_vertices(); ++v) {
        plan.old_to_new_vertex.push_back(v < b ? v : (v == b ? a : v - 1));
        if (v == b) continue;
        PlanVertex pv;
        pv.old = v;
        pv.position = cage.positions[v];
        if (v == a) {
            pv.kind = PlanVertex::Kind::old_edge;
            pv.old = edge;
            pv.t = 0.5f;
            pv.position = 0.5f * (cage.positions[a] + cage.positions[b]);
        }
        plan.vertices.push_back(pv);
    }
    auto rename = [&](uint32_t v) { return plan.old_to_new_vertex[v]; };
    std::vector<char> on_edge(t.num_faces(), 0);
    for (const FaceCorner& fc : t.edge_faces(edge)) on_edge[fc.face] = 1;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const uint32_t n = t.face_size(f);
        bool near = false;
        for (uint32_t k = 0; k < n; ++k)
            near |= t.face_vertex(f, k) == a || t.face_vertex(f, k) == b;
        if (near)
            for (uint32_t k = 0; k < n; ++k)
                plan.check_vertices.push_back(rename(t.face_vertex(f, k)));
        if (!on_edge[f]) {
            plan.faces.push_back(kept_face(l, f, rename));
            continue;
        }
        if (n == 3) continue;  // the triangle shrinks to the collapsed edge
        // Drop the edge's corner at b (so the face keeps its first corner where it can);
        // the merged corner, at a, sits at the edge's midpoint in the old face's chart. Every
        // remaining side is an old side, whole: the merged corner's is the one after the edge.
        uint32_t j = 0;
        while (t.face_edge(f, j) != edge) ++j;
        const uint32_t drop = t.face_vertex(f, j) == b ? j : (j + 1) % n;
        const uint32_t kept = drop == j ? (j + 1) % n : j;
        const FaceShape shape = l.face_shape(f);
        PlanFace pf;
        pf.resolution = l.face_resolution(f);
        pf.old_faces = {f};
        std::vector<glm::dvec2> charts;
        for (uint32_t k = 0; k < n; ++k) {
            if (k == drop) continue;
            pf.corners.push_back(rename(t.face_vertex(f, k)));
            if (k == kept) {
                charts.push_back(0.5 * (detail::corner_chart(shape, n, j) +
                                        detail::corner_chart(shape, n, (j + 1) % n)));
                pf.sides.push_back(whole_side(t, f, (j + 1) % n));
            } else {
                charts.push_back(detail::corner_chart(shape, n, k));
                pf.sides.push_back(whole_side(t, f, k));
            }
        }
        pf.map = detail::chart_map(f, shape, n, detail::shape_of(n - 1, l.division()), charts);
        plan.faces.push_back(std::move(pf));
    }
    // Two faces on the same corners (a collapsed tetrahedron, a pinched strip) are a
    // degenerate cage even where each edge has two faces.
    std::map<std::vector<uint32_t>, uint32_t> seen;
    for (uint32_t f = 0; f < plan.faces.size(); ++f) {
        std::vector<uint32_t> key = plan.faces[f].corners;
        std::sort(key.begin(), key.end());
        const auto [it, fresh] = seen.emplace(key, f);
        // Two faces that were already on the same corners (a two-sided pillow) stay allowed.
        auto old_corners = [&](uint32_t nf) {
            const uint32_t of = plan.faces[nf].old_faces[0];
            std::vector<uint32_t> c(
                t.corner_vertices().begin() + t.face_offset(of),
                t.corner_vertices().begin() + t.face_offset(of) + t.face_size(of));
            std::sort(c.begin(), c.end());
            return c;
        };
        if (!fresh && old_corners(it->second) != old_corners(f))
            throw Error(ErrorCode::invalid_topology,
                        op + ": the result would be degenerate (new faces " +
                            std::to_string(it->second) + " and " + std::to_string(f) +
                            " would have the same corners)");
    }
    return detail::apply_plan(cage, colors, std::move(plan));
}

EditResult merge_triangles(const Cage& cage, const MeshColors& colors, uint32_t edge) {
    const std::string op = "merge-triangles";
    check_edge_op(cage, colors, op, edge);
    const ColorLayout& l = colors.layout();
    const Topology& t = l.topology();
    const auto ef = t.edge_faces(edge);
    if (ef.size() != 2)
        bad_argument(op, "edge " + std::to_string(edge) + " has " + std::to_string(ef.size()) +
                             (ef.size() == 1 ? " face" : " faces") + ", not two");
    const uint32_t f1 = ef[0].face, f2 = ef[1].face;
    for (uint32_t f : {f1, f2})
        if (t.face_size(f) != 3)
            bad_argument(op, "face " + std::to_string(f) + " on edge " + std::to_string(edge) +
                                 " is not a triangle (" + std::to_string(t.face_size(f)) +
                                 " corners)");
    // f1 runs a -> b at corner j1, c opposite; f2 runs b -> a at j2, d opposite. The quad
    // is (a, d, b, c): its 0-2 diagonal is the old edge.
    const uint32_t j1 = ef[0].corner, j2 = ef[1].corner;
    if (t.face_vertex(f1, j1) != t.face_vertex(f2, (j2 + 1) % 3))
        bad_argument(op, "faces " + std::to_string(f1) + " and " + std::to_string(f2) +
                             " run along edge " + std::to_string(edge) + " in the same direction");
    EditPlan plan;
    plan.op = op;
    keep_old_vertices(cage, plan);
    const uint32_t a = t.face_vertex(f1, j1), b = t.face_vertex(f1, (j1 + 1) % 3);
    const uint32_t c = t.face_vertex(f1, (j1 + 2) % 3), d = t.face_vertex(f2, (j2 + 2) % 3);
    PlanFace quad;
    quad.corners = {a, d, b, c};
    quad.resolution = std::max(l.face_resolution(f1), l.face_resolution(f2));
    quad.old_faces = {f1, f2};
    quad.sides = {whole_side(t, f2, (j2 + 1) % 3), whole_side(t, f2, (j2 + 2) % 3),
                  whole_side(t, f1, (j1 + 1) % 3), whole_side(t, f1, (j1 + 2) % 3)};
    const FaceShape s1 = l.face_shape(f1), s2 = l.face_shape(f2);
    // Point of triangle f at corner weights (w[corner j], w[j+1], w[j+2]).
    auto at = [](uint32_t f, FaceShape shape, uint32_t j, double w0, double w1, double w2) {
        const glm::dvec2 c = w0 * detail::corner_chart(shape, 3, j) +
                             w1 * detail::corner_chart(shape, 3, (j + 1) % 3) +
                             w2 * detail::corner_chart(shape, 3, (j + 2) % 3);
        return detail::chart_point(f, shape, 3, c);
    };
    quad.map = [=](const FacePoint& p) {
        const double u = p.u, v = p.v;
        // Lower half (corner 1 = d): f2 = (b, a, d) from j2 with weights b: v, a: 1-u, d: u-v.
        if (u >= v) return at(f2, s2, j2, v, 1 - u, u - v);
        // Upper half (corner 3 = c): f1 = (a, b, c) from j1 with a: 1-v, b: u, c: v-u.
        return at(f1, s1, j1, 1 - v, u, v - u);
    };
    for (uint32_t v : {a, b, c, d}) plan.check_vertices.push_back(v);
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (f == f1) {
            plan.faces.push_back(quad);
        } else if (f != f2) {
            plan.faces.push_back(kept_face(l, f, [](uint32_t v) { return v; }));
        }
    }
    return detail::apply_plan(cage, colors, std::move(plan));
}

}  // namespace meshcolors
