#include "meshcolors/core/resample.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "transfer.hpp"

namespace meshcolors {

namespace {

void check_resolution(uint32_t r, const char* what, uint32_t index) {
    if (r < 1 || r > kMaxResolution)
        throw Error(ErrorCode::invalid_argument,
                    std::string(what) + " " + std::to_string(index) + ": resolution " +
                        std::to_string(r) + " is outside [1, " + std::to_string(kMaxResolution) +
                        "]");
}

void check_face(const Topology& t, uint32_t face) {
    if (face >= t.num_faces())
        throw Error(ErrorCode::invalid_argument, "face " + std::to_string(face) +
                                                     " is out of range (the cage has " +
                                                     std::to_string(t.num_faces()) + " faces)");
}

/// Largest power of two <= n (n >= 1).
uint32_t floor_pow2(uint32_t n) {
    uint32_t p = 1;
    while (p <= n / 2) p *= 2;
    return p;
}

/// Replaces the colors of `out` on the lowered elements (the inner colors of the faces
/// with face_lowered[f], the colors of the edges with edge_lowered[e]) by the mesh mip-map
/// filter of `colors` (mipmap.cpp's rule): the normalised sum of the old colors, each
/// weighted by the new layout's interpolation weight at its point and counted once over
/// the faces that share it; boundary edge colors gather only from boundary colors.
/// Vertex colors are never lowered (every resolution keeps them).
void filter_lowered(const MeshColors& colors, MeshColors& out,
                    const std::vector<uint8_t>& face_lowered,
                    const std::vector<uint8_t>& edge_lowered) {
    const ColorLayout& fl = colors.layout();
    const ColorLayout& cl = out.layout();
    const Topology& t = fl.topology();
    constexpr uint64_t kNone = UINT64_MAX;
    // Accumulator slot of each lowered element's first color, and the faces to gather from
    // (every face touching a lowered element: no other face has weight on its colors).
    std::vector<uint64_t> edge_slot(t.num_edges(), kNone), face_slot(t.num_faces(), kNone);
    std::vector<uint8_t> gather(t.num_faces(), 0);
    uint64_t slots = 0;
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        if (!edge_lowered[e]) continue;
        edge_slot[e] = slots;
        slots += cl.edge_resolution(e) - 1;
        for (const FaceCorner& fc : t.edge_faces(e)) gather[fc.face] = 1;
    }
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (!face_lowered[f]) continue;
        face_slot[f] = slots;
        slots += cl.face_color_count(f);
        gather[f] = 1;
    }
    if (slots == 0) return;
    // Slot of target color p, or kNone; `boundary`: p lies on a boundary edge.
    auto slot_of = [&](uint64_t p, bool& boundary) -> uint64_t {
        boundary = false;
        if (p < cl.num_vertex_colors()) return kNone;
        const ColorSite s = cl.locate(p);
        if (s.kind == SiteKind::edge) {
            if (edge_slot[s.element] == kNone) return kNone;
            boundary = t.is_boundary_edge(s.element);
            return edge_slot[s.element] + (p - cl.edge_color_offset(s.element));
        }
        if (face_slot[s.element] == kNone) return kNone;
        return face_slot[s.element] + (p - cl.face_color_offset(s.element));
    };
    const uint32_t C = colors.channels();
    std::vector<double> num(size_t(slots) * C, 0.0), den(slots, 0.0);
    std::vector<float> value(C);
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (!gather[f]) continue;
        detail::for_each_face_color(
            fl, cl, f,
            [&](uint64_t q, detail::FineKind kind, uint32_t element, float m,
                const ColorWeights& w) {
                const bool q_boundary =
                    (kind == detail::FineKind::vertex && t.is_boundary_vertex(element)) ||
                    (kind == detail::FineKind::edge && t.is_boundary_edge(element));
                bool loaded = false;
                for (uint32_t k = 0; k < w.count; ++k) {
                    bool p_boundary = false;
                    const uint64_t slot = slot_of(w.index[k], p_boundary);
                    if (slot == kNone || (p_boundary && !q_boundary)) continue;
                    if (!loaded) colors.colors().get_color(q, value.data());
                    loaded = true;
                    const double weight = double(m) * double(w.weight[k]);
                    den[slot] += weight;
                    for (uint32_t c = 0; c < C; ++c) num[slot * C + c] += weight * double(value[c]);
                }
            });
    }
    auto store = [&](uint64_t slot, uint64_t p) {
        if (den[slot] <= 1e-12) return;  // nothing gathered: keep the point sample
        for (uint32_t c = 0; c < C; ++c) value[c] = float(num[slot * C + c] / den[slot]);
        out.colors().set_color(p, value.data());
    };
    for (uint32_t e = 0; e < t.num_edges(); ++e)
        if (edge_slot[e] != kNone)
            for (uint32_t k = 0; k + 1 < cl.edge_resolution(e); ++k)
                store(edge_slot[e] + k, cl.edge_color_index(e, k));
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (face_slot[f] != kNone)
            for (uint64_t q = 0; q < cl.face_color_count(f); ++q)
                store(face_slot[f] + q, cl.face_color_offset(f) + q);
}

}  // namespace

uint32_t resolution_for_color_count(uint32_t face_size, FaceDivision division, double colors,
                                    uint32_t max_resolution) {
    const uint32_t max_r = floor_pow2(std::max(1u, std::min(max_resolution, kMaxResolution)));
    if (!(colors > 0.0) || !std::isfinite(colors)) return 1;
    // Colors of a face at resolution R: about R^2 (quad), R^2 / 2 (triangle), and
    // N (R/2)^2 for N sub-faces of lattice resolution R/2.
    double r = 0.0;
    if (face_size == 4)
        r = std::sqrt(colors);
    else if (face_size == 3 && division == FaceDivision::natural)
        r = std::sqrt(2.0 * colors);
    else
        r = 2.0 * std::sqrt(colors / double(std::max(face_size, 1u)));
    if (!(r > 1.0)) return 1;
    const double e = std::round(std::log2(r));
    if (e >= 31.0) return max_r;
    return std::min<uint32_t>(uint32_t(1) << uint32_t(e), max_r);
}

MeshColors set_face_resolutions(const MeshColors& colors, Span<const uint32_t> faces,
                                Span<const uint32_t> resolutions) {
    const ColorLayout& ol = colors.layout();
    const Topology& t = ol.topology();
    if (resolutions.size() != 1 && resolutions.size() != faces.size())
        throw Error(ErrorCode::invalid_argument,
                    std::to_string(resolutions.size()) + " resolutions for " +
                        std::to_string(faces.size()) + " faces: give one per face, or one for all");
    std::vector<uint32_t> face_res(ol.face_resolutions());
    std::vector<uint8_t> listed(t.num_faces(), 0);
    for (size_t i = 0; i < faces.size(); ++i) {
        const uint32_t f = faces[i];
        check_face(t, f);
        const uint32_t r = resolutions[resolutions.size() == 1 ? 0 : i];
        check_resolution(r, "face", f);
        if (listed[f] && face_res[f] != r)
            throw Error(ErrorCode::invalid_argument,
                        "face " + std::to_string(f) + " is listed twice, with resolutions " +
                            std::to_string(face_res[f]) + " and " + std::to_string(r));
        listed[f] = 1;
        face_res[f] = r;
    }
    // Edges of changed faces follow the layout's rule; every other edge keeps its own.
    std::vector<uint32_t> edge_res(ol.edge_resolutions());
    for (uint32_t f : faces) {
        if (face_res[f] == ol.face_resolution(f)) continue;
        for (uint32_t k = 0; k < t.face_size(f); ++k) {
            const uint32_t e = t.face_edge(f, k);
            uint32_t r = 1;
            for (const FaceCorner& fc : t.edge_faces(e)) r = std::max(r, face_res[fc.face]);
            edge_res[e] = r;
        }
    }
    const ColorLayout target = ColorLayout::build(ol.shared_topology(), face_res, edge_res,
                                                  ol.positioning(), ol.division());
    MeshColors out = resample(colors, target);
    std::vector<uint8_t> face_lowered(t.num_faces(), 0), edge_lowered(t.num_edges(), 0);
    bool any = false;
    for (uint32_t f : faces) any |= face_lowered[f] = face_res[f] < ol.face_resolution(f);
    for (uint32_t e = 0; e < t.num_edges(); ++e)
        any |= edge_lowered[e] = edge_res[e] < ol.edge_resolution(e);
    if (any) filter_lowered(colors, out, face_lowered, edge_lowered);
    return out;
}

MeshColors resample(const MeshColors& colors, const ColorLayout& target) {
    const ColorLayout& ol = colors.layout();
    if (&ol.topology() != &target.topology() &&
        ol.topology().fingerprint() != target.topology().fingerprint())
        throw Error(ErrorCode::invalid_argument, "resample: the target layout is for another cage");
    const Topology& t = ol.topology();
    MeshColors out(target, colors.channels(), colors.type());
    const uint32_t C = colors.channels();
    std::vector<float> value(C);
    ColorBuffer& ob = out.colors();
    const ColorBuffer& ib = colors.colors();
    auto copy = [&](uint64_t from, uint64_t to) {
        ib.get_color(from, value.data());
        ob.set_color(to, value.data());
    };
    // The old colors' value at a point (site points are valid points of both layouts).
    auto sample = [&](const FacePoint& p) {
        evaluate(colors, Span<const FacePoint>(&p, 1), Filter::linear, value.data());
    };
    for (uint32_t v = 0; v < t.num_vertices(); ++v) copy(v, v);
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        const uint32_t R = target.edge_resolution(e);
        for (uint32_t k = 0; k + 1 < R; ++k) {
            if (ol.edge_resolution(e) == R) {
                copy(ol.edge_color_index(e, k), target.edge_color_index(e, k));
            } else {
                sample(target.site_point({SiteKind::edge, e, 0, k + 1, 0}));
                ob.set_color(target.edge_color_index(e, k), value.data());
            }
        }
    }
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const uint64_t begin = target.face_color_offset(f), count = target.face_color_count(f);
        const bool same = ol.face_resolution(f) == target.face_resolution(f);
        for (uint64_t q = 0; q < count; ++q) {
            if (same) {
                copy(ol.face_color_offset(f) + q, begin + q);
            } else {
                sample(target.site_point(target.locate(begin + q)));
                ob.set_color(begin + q, value.data());
            }
        }
    }
    return out;
}

MeshColors set_face_resolution(const MeshColors& colors, uint32_t face, uint32_t resolution) {
    const ColorLayout& ol = colors.layout();
    check_face(ol.topology(), face);
    check_resolution(resolution, "face", face);
    std::vector<uint32_t> face_res(ol.face_resolutions());
    const uint32_t old_res = face_res[face];
    face_res[face] = resolution;
    const ColorLayout target =
        ColorLayout::build(ol.shared_topology(), face_res, ol.edge_resolutions(), ol.positioning(),
                           ol.division());
    MeshColors out = resample(colors, target);
    if (resolution >= old_res) return out;
    // Lowering: the mip-map filter onto the face's new inner colors (its edges keep theirs).
    std::vector<uint8_t> face_lowered(ol.topology().num_faces(), 0);
    face_lowered[face] = 1;
    filter_lowered(colors, out, face_lowered, std::vector<uint8_t>(ol.topology().num_edges(), 0));
    return out;
}

MeshColors set_edge_resolution(const MeshColors& colors, uint32_t edge, uint32_t resolution) {
    const ColorLayout& ol = colors.layout();
    if (edge >= ol.topology().num_edges())
        throw Error(ErrorCode::invalid_argument,
                    "edge " + std::to_string(edge) + " is out of range (the cage has " +
                        std::to_string(ol.topology().num_edges()) + " edges)");
    check_resolution(resolution, "edge", edge);
    std::vector<uint32_t> edge_res(ol.edge_resolutions());
    const uint32_t old_res = edge_res[edge];
    edge_res[edge] = resolution;
    const ColorLayout target = ColorLayout::build(ol.shared_topology(), ol.face_resolutions(),
                                                  edge_res, ol.positioning(), ol.division());
    MeshColors out = resample(colors, target);
    if (resolution >= old_res || resolution < 2) return out;

    // Lowering: 1D hat filter of the old edge lattice (endpoints included) onto the new.
    const uint32_t C = colors.channels();
    const auto ev = ol.topology().edge_vertices(edge);
    auto old_index = [&](uint32_t q) -> uint64_t {
        return q == 0 ? ev[0] : (q == old_res ? ev[1] : ol.edge_color_index(edge, q - 1));
    };
    std::vector<double> num(size_t(resolution - 1) * C, 0.0), den(resolution - 1, 0.0);
    std::vector<float> value(C);
    for (uint32_t q = 0; q <= old_res; ++q) {
        const double x = double(q) * resolution / old_res;  // position in new lattice steps
        colors.colors().get_color(old_index(q), value.data());
        const uint32_t lo = uint32_t(x);
        for (uint32_t p = lo; p <= lo + 1 && p <= resolution; ++p) {
            const double hat = 1.0 - std::abs(x - double(p));
            if (p == 0 || p == resolution || hat <= 0.0) continue;
            den[p - 1] += hat;
            for (uint32_t c = 0; c < C; ++c) num[(p - 1) * C + c] += hat * value[c];
        }
    }
    for (uint32_t p = 0; p + 1 < resolution; ++p) {
        if (den[p] <= 0.0) continue;
        for (uint32_t c = 0; c < C; ++c) value[c] = float(num[size_t(p) * C + c] / den[p]);
        out.colors().set_color(target.edge_color_index(edge, p), value.data());
    }
    return out;
}

}  // namespace meshcolors
