// The engine behind every topology edit (edit_plan.hpp): builds the new cage from a plan,
// decides which colors are copied and which are resampled, carries UVs and tags.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <numeric>
#include <string>

#include "corner_interpolation.hpp"
#include "meshcolors/core/edit_plan.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "parallel.hpp"

namespace meshcolors {

const char* to_string(FaceSplit split) noexcept {
    switch (split) {
        case FaceSplit::u:
            return "u";
        case FaceSplit::v:
            return "v";
        case FaceSplit::quads:
            return "quads";
        default:
            return "triangles";
    }
}

namespace detail {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;
// A mapped site this close to an old lattice point (in lattice steps) is that point: the
// maps are exact up to double rounding, so only genuine coincidences fall inside.
constexpr double kLatticeSnap = 1e-4;

glm::dvec2 bilinear(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                    const glm::dvec2& d, double u, double v) {
    return (1 - u) * (1 - v) * a + u * (1 - v) * b + u * v * c + (1 - u) * v * d;
}

// Sub-face k of a divided chart: corner k, midpoint k, centre, midpoint k-1.
struct SubPatch {
    glm::dvec2 a, b, c, d;
};
SubPatch sub_patch(const std::vector<glm::dvec2>& corners, uint32_t k) {
    const uint32_t n = uint32_t(corners.size());
    glm::dvec2 centre(0.0);
    for (const glm::dvec2& p : corners) centre += p;
    centre /= double(n);
    const glm::dvec2& ck = corners[k];
    return {ck, 0.5 * (ck + corners[(k + 1) % n]), centre, 0.5 * (corners[(k + n - 1) % n] + ck)};
}

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

}  // namespace

FaceShape shape_of(uint32_t n, FaceDivision division) {
    if (n == 4) return FaceShape::quad;
    if (n == 3 && division == FaceDivision::natural) return FaceShape::triangle;
    return FaceShape::divided;
}

glm::dvec2 corner_chart(FaceShape shape, uint32_t n, uint32_t k) {
    if (shape == FaceShape::quad) {
        static const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        return {uv[k][0], uv[k][1]};
    }
    if (shape == FaceShape::triangle) {
        static const double uv[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        return {uv[k][0], uv[k][1]};
    }
    const double a = kTwoPi * double(k) / double(n);
    return {std::cos(a), std::sin(a)};
}

glm::dvec2 centre_chart(FaceShape shape) {
    if (shape == FaceShape::quad) return {0.5, 0.5};
    if (shape == FaceShape::triangle) return {1.0 / 3.0, 1.0 / 3.0};
    return {0.0, 0.0};
}

FacePoint chart_point(uint32_t face, FaceShape shape, uint32_t n, glm::dvec2 c) {
    if (shape == FaceShape::quad) return {face, 0, float(clamp01(c.x)), float(clamp01(c.y))};
    if (shape == FaceShape::triangle) {
        double u = std::max(0.0, c.x), v = std::max(0.0, c.y);
        if (u + v > 1.0) {
            const double s = u + v;
            u /= s;
            v /= s;
        }
        float fu = float(u), fv = float(v);
        if (fu + fv > 1.0f) fv = 1.0f - fu;
        return {face, 0, fu, fv};
    }
    if (glm::dot(c, c) < 1e-24) return {face, 0, 1.0f, 1.0f};  // the centre
    // The sector of the corner nearest in angle; then invert its bilinear patch (Newton).
    const double step = kTwoPi / double(n);
    double angle = std::atan2(c.y, c.x);
    if (angle < 0) angle += kTwoPi;
    const uint32_t k = uint32_t(std::lround(angle / step)) % n;
    std::vector<glm::dvec2> corners(n);
    for (uint32_t q = 0; q < n; ++q) corners[q] = corner_chart(shape, n, q);
    const SubPatch p = sub_patch(corners, k);
    double u = 0.5, v = 0.5;
    for (int it = 0; it < 50; ++it) {
        const glm::dvec2 r = bilinear(p.a, p.b, p.c, p.d, u, v) - c;
        if (glm::dot(r, r) < 1e-30) break;
        const glm::dvec2 du = (1 - v) * (p.b - p.a) + v * (p.c - p.d);
        const glm::dvec2 dv = (1 - u) * (p.d - p.a) + u * (p.c - p.b);
        const double det = du.x * dv.y - du.y * dv.x;
        if (std::abs(det) < 1e-300) break;
        u -= (r.x * dv.y - r.y * dv.x) / det;
        v -= (du.x * r.y - du.y * r.x) / det;
    }
    return {face, k, float(clamp01(u)), float(clamp01(v))};
}

std::function<FacePoint(const FacePoint&)> chart_map(uint32_t old_face, FaceShape old_shape,
                                                     uint32_t old_n, FaceShape new_shape,
                                                     std::vector<glm::dvec2> charts) {
    return [=](const FacePoint& p) {
        const double u = p.u, v = p.v;
        glm::dvec2 c;
        if (new_shape == FaceShape::quad)
            c = bilinear(charts[0], charts[1], charts[2], charts[3], u, v);
        else if (new_shape == FaceShape::triangle)
            c = (1 - u - v) * charts[0] + u * charts[1] + v * charts[2];
        else {
            const SubPatch s = sub_patch(charts, p.sub);
            c = bilinear(s.a, s.b, s.c, s.d, u, v);
        }
        return chart_point(old_face, old_shape, old_n, c);
    };
}

std::vector<uint32_t> checked_faces(const std::string& op, Span<const uint32_t> faces,
                                    uint32_t num_faces) {
    std::vector<uint32_t> out(faces.begin(), faces.end());
    for (uint32_t f : out)
        if (f >= num_faces)
            throw Error(ErrorCode::invalid_argument, op + ": face " + std::to_string(f) +
                                                         " is out of range (the cage has " +
                                                         std::to_string(num_faces) + " faces)");
    if (out.empty()) throw Error(ErrorCode::invalid_argument, op + ": no faces selected");
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

namespace {

[[noreturn]] void invalid(const EditPlan& plan, const std::string& what) {
    throw Error(ErrorCode::invalid_topology, plan.op + ": " + what);
}

// How many fans (sets of faces connected through the edges at v) meet at vertex v.
uint32_t count_fans(const Topology& t, uint32_t v) {
    const auto faces = t.vertex_faces(v);
    if (faces.size() < 2) return uint32_t(faces.size());
    std::vector<uint32_t> parent(faces.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto slot = [&](uint32_t f) {
        for (uint32_t q = 0; q < faces.size(); ++q)
            if (faces[q].face == f) return q;
        return 0u;
    };
    auto find = [&](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (uint32_t e : t.vertex_edges(v)) {
        const auto ef = t.edge_faces(e);
        for (size_t q = 1; q < ef.size(); ++q)
            parent[find(slot(ef[q].face))] = find(slot(ef[0].face));
    }
    uint32_t fans = 0;
    for (uint32_t q = 0; q < faces.size(); ++q) fans += find(q) == q;
    return fans;
}

// Per new edge: the old edge it lies on and its canonical parameters at its lower and
// higher new vertex, when every face side on it agrees.
struct EdgeSource {
    enum class State : uint8_t { unset, sourced, none } state = State::unset;
    uint32_t edge = kInvalidIndex;
    float t_lo = 0, t_hi = 0;
};

// UV at a point of an old face: the face's corner UVs interpolated as cage_position
// interpolates positions.
glm::vec2 uv_at(const Cage& cage, const ColorLayout& l, const FacePoint& p) {
    const uint32_t base = l.topology().face_offset(p.face);
    return interpolate_corners<glm::vec2>(
        l, p, [&](uint32_t k) { return cage.uvs[cage.uv_indices[base + k]]; });
}

// Reads colors of the old mesh colors for new sites: copies at old lattice points,
// evaluates elsewhere.
class OldSurface {
  public:
    explicit OldSurface(const MeshColors& colors)
        : colors_(colors), layout_(colors.layout()), value_(colors.channels()) {}

    // Writes the old color at old edge e, canonical parameter t, into color `to` of `out`.
    bool edge(uint32_t e, double t, ColorBuffer& out, uint64_t to) {
        const uint32_t Re = layout_.edge_resolution(e);
        const double x = t * Re, q = std::rint(x);
        if (std::abs(x - q) < kLatticeSnap) {
            const auto ev = layout_.topology().edge_vertices(e);
            const uint64_t k = uint64_t(q);
            copy(k == 0 ? ev[0] : (k >= Re ? ev[1] : layout_.edge_color_index(e, uint32_t(k - 1))),
                 out, to);
            return true;
        }
        const EdgePoint ep{e, canonical_edge_parameter(float(t))};
        evaluate_at(layout_.face_point(ep), out, to);
        return false;
    }

    // The old color at face point p (of the old layout). Returns true when copied.
    bool point(const FacePoint& p, ColorBuffer& out, uint64_t to) {
        const uint32_t L = layout_.lattice_resolution(p.face);
        const double x = double(p.u) * L, y = double(p.v) * L;
        const double i = std::rint(x), j = std::rint(y);
        const bool tri = layout_.face_shape(p.face) == FaceShape::triangle;
        if (std::abs(x - i) < kLatticeSnap && std::abs(y - j) < kLatticeSnap &&
            (!tri || i + j <= L)) {
            const LatticeValue lv = layout_.lattice_value(p.face, p.sub, uint32_t(i), uint32_t(j));
            if (lv.stored) {
                copy(lv.index, out, to);
                return true;
            }
        }
        evaluate_at(p, out, to);
        return false;
    }

    void copy(uint64_t from, ColorBuffer& out, uint64_t to) { copy_block(from, 1, out, to); }
    // Colors from .. from + count - 1 into to .. to + count - 1, as they are.
    void copy_block(uint64_t from, uint64_t count, ColorBuffer& out, uint64_t to) {
        const size_t b = out.bytes_per_color();
        if (count) std::memcpy(out.data() + to * b, colors_.colors().data() + from * b, count * b);
    }

  private:
    void evaluate_at(const FacePoint& p, ColorBuffer& out, uint64_t to) {
        evaluate(colors_, Span<const FacePoint>(&p, 1), Filter::linear, value_.data());
        out.set_color(to, value_.data());
    }

    const MeshColors& colors_;
    const ColorLayout& layout_;
    std::vector<float> value_;
};

std::vector<CageTag> carry_tags(const Cage& cage, const Topology& old_topology,
                                const Topology& new_topology, const EditMap& map) {
    std::vector<CageTag> out;
    auto new_vertex = [&](int64_t v) -> int64_t {
        if (v < 0 || uint64_t(v) >= map.vertices.size()) return -1;
        const uint32_t n = map.vertices[size_t(v)];
        return n == kInvalidIndex ? -1 : int64_t(n);
    };
    for (const CageTag& tag : cage.tags) {
        CageTag t{tag.name, {}, {}, tag.strings};
        if (tag.name == "crease" && tag.ints.size() % 2 == 0 && !tag.floats.empty()) {
            for (size_t j = 0; j + 1 < tag.ints.size(); j += 2) {
                const double w = tag.floats.size() == 1 ? tag.floats[0] : tag.floats[j / 2];
                const int64_t a = tag.ints[j], b = tag.ints[j + 1];
                uint32_t e = kInvalidIndex;
                if (a >= 0 && b >= 0 && a < old_topology.num_vertices() &&
                    b < old_topology.num_vertices())
                    e = old_topology.find_edge(uint32_t(a), uint32_t(b));
                if (e == kInvalidIndex) continue;
                for (uint32_t ne : map.edges[e]) {
                    const auto ev = new_topology.edge_vertices(ne);
                    t.ints.push_back(ev[0]);
                    t.ints.push_back(ev[1]);
                    t.floats.push_back(w);
                }
            }
            if (t.ints.empty()) continue;
        } else if (tag.name == "corner" && !tag.floats.empty()) {
            for (size_t j = 0; j < tag.ints.size(); ++j) {
                const int64_t v = new_vertex(tag.ints[j]);
                if (v < 0) continue;
                t.ints.push_back(v);
                t.floats.push_back(tag.floats.size() == 1 ? tag.floats[0] : tag.floats[j]);
            }
            if (t.ints.empty()) continue;
        } else if (tag.name == "hole") {
            for (int64_t f : tag.ints) {
                if (f < 0 || uint64_t(f) >= map.faces.size()) continue;
                for (uint32_t nf : map.faces[size_t(f)]) t.ints.push_back(nf);
            }
            if (t.ints.empty()) continue;
        } else {
            t = tag;
        }
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace

EditResult apply_plan(const Cage& cage, const MeshColors& colors, EditPlan plan) {
    const ColorLayout& ol = colors.layout();
    const Topology& ot = ol.topology();
    if (plan.faces.empty()) invalid(plan, "the edit would remove every face");

    // The new cage's connectivity and positions.
    EditResult r;
    Cage& nc = r.cage;
    nc.name = cage.name;
    nc.nurbs = plan.nurbs;  // its span faces may repeat a pole vertex (Cage::topology)
    nc.positions.reserve(plan.vertices.size());
    for (const PlanVertex& v : plan.vertices) nc.positions.push_back(v.position);
    for (const PlanFace& f : plan.faces) {
        nc.face_sizes.push_back(uint32_t(f.corners.size()));
        nc.face_vertices.insert(nc.face_vertices.end(), f.corners.begin(), f.corners.end());
    }
    std::shared_ptr<const Topology> nt;
    try {
        nt = std::make_shared<const Topology>(nc.topology());
    } catch (const Error& e) {
        invalid(plan, std::string("the result would not be a valid cage: ") + e.what());
    }
    // A vertex around the edit must not end up with more fans than it had (a cage that
    // was non-manifold there already stays as it was).
    std::vector<uint32_t> new_to_old(nt->num_vertices(), kInvalidIndex);
    for (uint32_t v = 0; v < plan.old_to_new_vertex.size(); ++v)
        if (plan.old_to_new_vertex[v] != kInvalidIndex &&
            new_to_old[plan.old_to_new_vertex[v]] == kInvalidIndex)
            new_to_old[plan.old_to_new_vertex[v]] = v;
    for (uint32_t v : plan.check_vertices) {
        if (v >= nt->num_vertices()) continue;
        const uint32_t fans = count_fans(*nt, v);
        const uint32_t before =
            new_to_old[v] == kInvalidIndex ? 1u : std::max(1u, count_fans(ot, new_to_old[v]));
        if (fans > before)
            invalid(plan, "the result would be non-manifold at vertex " + std::to_string(v) + " (" +
                              std::to_string(fans) + " separate fans of faces would meet there)");
    }

    // Which new edges lie on one old edge (every face side on them agrees), and the map.
    r.map.vertices = plan.old_to_new_vertex;
    r.map.faces.assign(ot.num_faces(), {});
    r.map.edges.assign(ot.num_edges(), {});
    std::vector<EdgeSource> src(nt->num_edges());
    for (uint32_t f = 0; f < nt->num_faces(); ++f) {
        const PlanFace& pf = plan.faces[f];
        for (uint32_t of : pf.old_faces) r.map.faces[of].push_back(f);
        const uint32_t n = nt->face_size(f);
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t e = nt->face_edge(f, k);
            const OnOldEdge& side = pf.sides[k];
            EdgeSource& s = src[e];
            if (side.edge == kInvalidIndex) {
                s.state = EdgeSource::State::none;
                continue;
            }
            auto& targets = r.map.edges[side.edge];
            if (std::find(targets.begin(), targets.end(), e) == targets.end()) targets.push_back(e);
            const bool rev = nt->face_edge_reversed(f, k);
            const float lo = rev ? side.t1 : side.t0, hi = rev ? side.t0 : side.t1;
            if (s.state == EdgeSource::State::unset) {
                s = {EdgeSource::State::sourced, side.edge, lo, hi};
            } else if (s.state == EdgeSource::State::sourced &&
                       (s.edge != side.edge || s.t_lo != lo || s.t_hi != hi)) {
                s.state = EdgeSource::State::none;
            }
        }
    }
    for (uint32_t e = 0; e < ot.num_edges(); ++e) {
        auto& targets = r.map.edges[e];
        auto start = [&](uint32_t ne) {
            const EdgeSource& s = src[ne];
            return s.state == EdgeSource::State::sourced ? std::min(s.t_lo, s.t_hi) : 0.0f;
        };
        std::stable_sort(targets.begin(), targets.end(),
                         [&](uint32_t a, uint32_t b) { return start(a) < start(b); });
    }

    // Resolutions: faces as planned; edges on an old edge keep its density, others the
    // largest their faces ask for.
    std::vector<uint32_t> face_res(plan.faces.size());
    for (size_t f = 0; f < plan.faces.size(); ++f) face_res[f] = plan.faces[f].resolution;
    std::vector<uint32_t> edge_res(nt->num_edges(), 1);
    for (uint32_t e = 0; e < nt->num_edges(); ++e) {
        const EdgeSource& s = src[e];
        if (s.state == EdgeSource::State::sourced) {
            const uint32_t Re = ol.edge_resolution(s.edge);
            const double d = std::abs(double(s.t_hi) - double(s.t_lo));
            edge_res[e] = d == 1.0 ? Re : std::max<uint32_t>(1, uint32_t(std::lround(Re * d)));
        } else {
            for (const FaceCorner& fc : nt->edge_faces(e))
                edge_res[e] = std::max(edge_res[e], face_res[fc.face]);
        }
    }
    const ColorLayout nl =
        ColorLayout::build(nt, face_res, edge_res, ol.positioning(), ol.division());
    r.colors = MeshColors(nl, colors.channels(), colors.type());
    ColorBuffer& out = r.colors.colors();
    // Every new color is copied or evaluated on its own, into its own bytes, so the three
    // loops run on TBB (detail::parallel_chunks: chunks independent of the thread count,
    // each with its own OldSurface scratch) and give the same bytes for any thread count.
    // Only the counts are shared (integer sums: the same in any order).
    std::atomic<uint64_t> copied{0}, total{0};
    auto mapped = [&](const FacePoint& p) { return plan.faces[p.face].map(p); };
    auto chunked = [&](uint64_t count, uint64_t grain, auto&& body) {
        detail::parallel_chunks(count, grain, 0, [&](uint64_t b, uint64_t e) {
            OldSurface old(colors);
            uint64_t n_copied = 0, n_total = 0;
            auto tally = [&](bool was_copied, uint64_t n = 1) {
                n_copied += was_copied ? n : 0;
                n_total += n;
            };
            for (uint64_t i = b; i < e; ++i) body(old, uint32_t(i), tally);
            copied += n_copied;
            total += n_total;
        });
    };

    chunked(nt->num_vertices(), 4096, [&](OldSurface& old, uint32_t v, auto& tally) {
        const PlanVertex& pv = plan.vertices[v];
        if (pv.kind == PlanVertex::Kind::old_vertex) {
            old.copy(pv.old, out, v);
            tally(true);
        } else if (pv.kind == PlanVertex::Kind::old_edge) {
            tally(old.edge(pv.old, pv.t, out, v));
        } else {
            tally(old.point(pv.point, out, v));
        }
    });
    chunked(nt->num_edges(), 1024, [&](OldSurface& old, uint32_t e, auto& tally) {
        const uint32_t R = nl.edge_resolution(e);
        const EdgeSource& s = src[e];
        for (uint32_t k = 1; k < R; ++k) {
            const uint64_t to = nl.edge_color_index(e, k - 1);
            if (s.state == EdgeSource::State::sourced) {
                const double t = s.t_lo + (double(s.t_hi) - double(s.t_lo)) * k / R;
                tally(old.edge(s.edge, t, out, to));
            } else {
                tally(old.point(mapped(nl.site_point({SiteKind::edge, e, 0, k, 0})), out, to));
            }
        }
    });
    chunked(nt->num_faces(), 256, [&](OldSurface& old, uint32_t f, auto& tally) {
        const PlanFace& pf = plan.faces[f];
        const uint64_t begin = nl.face_color_offset(f), n = nl.face_color_count(f);
        if (pf.keep) {
            old.copy_block(ol.face_color_offset(pf.old_faces[0]), n, out, begin);
            tally(true, n);
            return;
        }
        for (uint64_t q = 0; q < n; ++q)
            tally(old.point(mapped(nl.site_point(nl.locate(begin + q))), out, begin + q));
    });
    r.colors_copied = copied.load();
    r.colors_resampled = total.load() - copied.load();

    // UVs: old corners keep their UV index, new corners interpolate the old face's UVs.
    if (cage.has_uvs()) {
        nc.uvs = cage.uvs;
        nc.uv_indices.reserve(nc.face_vertices.size());
        for (uint32_t f = 0; f < nt->num_faces(); ++f) {
            const PlanFace& pf = plan.faces[f];
            for (uint32_t k = 0; k < nt->face_size(f); ++k) {
                const PlanVertex& pv = plan.vertices[nt->face_vertex(f, k)];
                uint32_t index = kInvalidIndex;
                if (pv.kind == PlanVertex::Kind::old_vertex) {
                    for (uint32_t of : pf.old_faces)
                        for (uint32_t c = 0; c < ot.face_size(of) && index == kInvalidIndex; ++c)
                            if (ot.face_vertex(of, c) == pv.old)
                                index = cage.uv_indices[ot.face_offset(of) + c];
                }
                if (index == kInvalidIndex) {
                    index = uint32_t(nc.uvs.size());
                    nc.uvs.push_back(uv_at(cage, ol, pf.map(nl.corner_point(f, k))));
                }
                nc.uv_indices.push_back(index);
            }
        }
    }
    nc.tags = carry_tags(cage, ot, *nt, r.map);
    return r;
}

}  // namespace detail
}  // namespace meshcolors
