// Topology and geometry edits (edit.hpp), as properties over every bundled cage: what the
// edit does not touch keeps its colors bit for bit, the counts are right, every edge is
// continuous bit for bit afterwards (at non-dyadic parameters too), subdivision keeps every
// old color at its old position, tags follow their elements, bad edits are refused.

#include "meshcolors/core/edit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <random>
#include <set>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"

namespace meshcolors {
namespace {

using testing::LoadedCage;
using testing::strict_cages;

FaceDivision division_of(const std::string& name) {
    return name.rfind("catmark_", 0) == 0 || name.rfind("bilinear_", 0) == 0
               ? FaceDivision::quads
               : FaceDivision::natural;
}

// Random mesh colors on a cage: resolutions in [1, 8] (powers of two when pow2), random
// edge resolutions when asked.
MeshColors colors_for(const LoadedCage& c, std::mt19937& rng, bool pow2, bool random_edges,
                      ColorType type = ColorType::f32,
                      Positioning positioning = Positioning::quad) {
    const ColorLayout l = testing::random_layout(c.topology, rng, 8, pow2, random_edges,
                                                 positioning, division_of(c.name));
    return testing::random_colors(l, 3, type, rng);
}

bool same_bytes(const MeshColors& a, uint64_t i, const MeshColors& b, uint64_t j) {
    const size_t n = a.colors().bytes_per_color();
    return std::memcmp(a.colors().data() + i * n, b.colors().data() + j * n, n) == 0;
}

// Both faces of every edge give bit-identical colors at lattice and non-dyadic parameters.
void expect_continuous(const MeshColors& mc, const std::string& what) {
    const ColorLayout& l = mc.layout();
    const Topology& t = l.topology();
    const float params[] = {0.0f, 1.0f / 3.0f, 0.5f, 2.0f / 7.0f, 0.70710678f, 0.9f, 1.0f};
    std::vector<float> a(mc.channels()), b(mc.channels());
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        const auto faces = t.edge_faces(e);
        if (faces.size() < 2) continue;
        std::vector<float> ts(std::begin(params), std::end(params));
        const uint32_t Re = l.edge_resolution(e);
        for (uint32_t k = 1; k < Re; ++k) ts.push_back(float(k) / float(Re));
        for (float p : ts) {
            const float tc = canonical_edge_parameter(p);
            const FacePoint p0 = testing::point_on_edge(l, faces[0].face, faces[0].corner, tc);
            const FacePoint p1 = testing::point_on_edge(l, faces[1].face, faces[1].corner, tc);
            evaluate(mc, Span<const FacePoint>(&p0, 1), Filter::linear, a.data());
            evaluate(mc, Span<const FacePoint>(&p1, 1), Filter::linear, b.data());
            ASSERT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)))
                << what << ": edge " << e << " at t = " << p;
        }
    }
}

// The counts of a layout, by brute force over its colors' sites.
void expect_counts(const MeshColors& mc, const std::string& what) {
    const ColorLayout& l = mc.layout();
    const Topology& t = l.topology();
    uint64_t vertex = 0, edge = 0, face = 0;
    for (uint64_t i = 0; i < l.num_colors(); ++i) {
        const ColorSite s = l.locate(i);
        ASSERT_EQ(i, l.index_of(s)) << what;
        (s.kind == SiteKind::vertex ? vertex : s.kind == SiteKind::edge ? edge : face)++;
    }
    uint64_t expect_edge = 0, expect_face = 0;
    for (uint32_t e = 0; e < t.num_edges(); ++e) expect_edge += l.edge_resolution(e) - 1;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        const uint64_t R = l.face_resolution(f), n = t.face_size(f), S = (R + 1) / 2;
        switch (l.face_shape(f)) {
            case FaceShape::quad:
                expect_face += (R - 1) * (R - 1);
                break;
            case FaceShape::triangle:
                expect_face += R >= 2 ? (R - 1) * (R - 2) / 2 : 0;
                break;
            default:
                expect_face += 1 + n * (S - 1) + n * (S - 1) * (S - 1);
        }
    }
    EXPECT_EQ(vertex, t.num_vertices()) << what;
    EXPECT_EQ(edge, expect_edge) << what;
    EXPECT_EQ(face, expect_face) << what;
}

// Old face f's interior colors are new face nf's, bit for bit.
void expect_face_kept(const MeshColors& old, const EditResult& r, uint32_t f, uint32_t nf,
                      const std::string& what) {
    const ColorLayout &ol = old.layout(), &nl = r.colors.layout();
    ASSERT_EQ(ol.face_resolution(f), nl.face_resolution(nf)) << what << ": face " << f;
    ASSERT_EQ(ol.face_color_count(f), nl.face_color_count(nf)) << what << ": face " << f;
    for (uint64_t q = 0; q < ol.face_color_count(f); ++q)
        ASSERT_TRUE(
            same_bytes(old, ol.face_color_offset(f) + q, r.colors, nl.face_color_offset(nf) + q))
            << what << ": face " << f << " color " << q;
}

// Old edge e is a new edge with the same colors (in the new canonical direction).
void expect_edge_kept(const MeshColors& old, const EditResult& r, uint32_t e,
                      const std::string& what) {
    const ColorLayout &ol = old.layout(), &nl = r.colors.layout();
    const auto ev = ol.topology().edge_vertices(e);
    const uint32_t a = r.map.vertices[ev[0]], b = r.map.vertices[ev[1]];
    const uint32_t ne = nl.topology().find_edge(a, b);
    ASSERT_NE(ne, kInvalidIndex) << what << ": edge " << e;
    const uint32_t R = ol.edge_resolution(e);
    ASSERT_EQ(R, nl.edge_resolution(ne)) << what << ": edge " << e;
    const bool flipped = a > b;
    for (uint32_t k = 0; k + 1 < R; ++k)
        ASSERT_TRUE(same_bytes(old, ol.edge_color_index(e, k), r.colors,
                               nl.edge_color_index(ne, flipped ? R - 2 - k : k)))
            << what << ": edge " << e << " color " << k;
}

void expect_vertex_kept(const MeshColors& old, const EditResult& r, uint32_t v,
                        const std::string& what) {
    ASSERT_NE(r.map.vertices[v], kInvalidIndex) << what;
    ASSERT_TRUE(same_bytes(old, v, r.colors, r.map.vertices[v])) << what << ": vertex " << v;
}

// What every edit must give: a valid cage whose mesh colors have the right counts and
// continuous edges, and colors accounted for.
void expect_sound(const EditResult& r, const std::string& what) {
    ASSERT_EQ(r.colors.topology().fingerprint(), r.cage.topology().fingerprint()) << what;
    EXPECT_EQ(r.colors_copied + r.colors_resampled, r.colors.num_colors()) << what;
    expect_counts(r.colors, what);
    expect_continuous(r.colors, what);
}

std::vector<uint32_t> some_edges(const Topology& t) {
    std::set<uint32_t> s{0, t.num_edges() / 2, t.num_edges() - 1};
    return {s.begin(), s.end()};
}

TEST(Edit, GeometryEditsKeepEveryColor) {
    std::mt19937 rng(1);
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, true);
        Cage moved = c->cage;
        for (glm::vec3& p : moved.positions) p = 2.0f * p + glm::vec3(0.25f, -1.0f, 3.0f);
        moved.tags.push_back({"crease", {0, 1}, {3.0}, {}});
        moved.tags.push_back({"interpolateboundary", {2}, {}, {}});
        const auto topology = std::make_shared<const Topology>(moved.topology());
        ASSERT_EQ(topology->fingerprint(), c->topology->fingerprint()) << c->name;
        // The file of the painted cage is accepted for the moved one, and evaluates the same.
        const std::vector<uint8_t> bytes = encode_mesh_colors(mc);
        const MeshColors again = decode_mesh_colors(bytes.data(), bytes.size(), topology);
        ASSERT_TRUE(again.colors() == mc.colors()) << c->name;
        std::uniform_real_distribution<float> d(0.0f, 1.0f);
        for (uint32_t f = 0; f < topology->num_faces(); f += 7) {
            FacePoint p{f, 0, d(rng), d(rng)};
            if (mc.layout().face_shape(f) == FaceShape::triangle && p.u + p.v > 1.0f)
                p.v = 1.0f - p.u;
            p.sub = mc.layout().num_subfaces(f) - 1;
            EXPECT_EQ(evaluate(mc, Span<const FacePoint>(&p, 1)),
                      evaluate(again, Span<const FacePoint>(&p, 1)))
                << c->name << " face " << f;
        }
    }
}

TEST(Edit, SplitEdgeKeepsEverythingElse) {
    std::mt19937 rng(2);
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, false);
        const Topology& t = mc.topology();
        for (uint32_t e : some_edges(t)) {
            for (float param : {0.5f, 1.0f / 3.0f}) {
                const std::string what =
                    c->name + " edge " + std::to_string(e) + " t " + std::to_string(param);
                const EditResult r = split_edge(c->cage, mc, e, param);
                expect_sound(r, what);
                const Topology& nt = r.colors.topology();
                EXPECT_EQ(nt.num_vertices(), t.num_vertices() + 1) << what;
                // Triangles on the edge split in two (a Loop cage stays triangles), other
                // faces on it gain a corner.
                std::set<uint32_t> on_edge;
                uint32_t halved = 0;
                for (const FaceCorner& fc : t.edge_faces(e)) {
                    on_edge.insert(fc.face);
                    halved += mc.layout().face_shape(fc.face) == FaceShape::triangle;
                }
                EXPECT_EQ(nt.num_faces(), t.num_faces() + halved) << what;
                EXPECT_EQ(nt.num_edges(), t.num_edges() + 1 + halved) << what;
                ASSERT_EQ(r.map.edges[e].size(), 2u) << what;
                for (uint32_t f = 0; f < t.num_faces(); ++f) {
                    const bool tri = mc.layout().face_shape(f) == FaceShape::triangle;
                    EXPECT_EQ(nt.face_size(f), t.face_size(f) + (on_edge.count(f) && !tri)) << what;
                    if (on_edge.count(f)) EXPECT_EQ(r.map.faces[f].size(), tri ? 2u : 1u) << what;
                    if (!on_edge.count(f)) expect_face_kept(mc, r, f, f, what);
                }
                for (uint32_t x = 0; x < t.num_edges(); ++x)
                    if (x != e) expect_edge_kept(mc, r, x, what);
                for (uint32_t v = 0; v < t.num_vertices(); ++v) expect_vertex_kept(mc, r, v, what);
                // At the middle of an edge of even resolution, both halves are the old colors.
                const uint32_t Re = mc.layout().edge_resolution(e);
                if (param == 0.5f && Re % 2 == 0) {
                    const uint32_t mid = t.num_vertices();
                    EXPECT_TRUE(
                        same_bytes(mc, mc.layout().edge_color_index(e, Re / 2 - 1), r.colors, mid))
                        << what;
                }
            }
        }
    }
}

// Every color of the children of a subdivided face is the old color at the same cage
// position, and every old color of the face is found there: nothing invented or lost.
// Every color face f reads: interior, edges, corners.
std::vector<uint64_t> colors_of_face(const ColorLayout& l, uint32_t f) {
    const Topology& t = l.topology();
    std::vector<uint64_t> out;
    for (uint64_t q = 0; q < l.face_color_count(f); ++q) out.push_back(l.face_color_offset(f) + q);
    for (uint32_t k = 0; k < t.face_size(f); ++k) {
        const uint32_t e = t.face_edge(f, k);
        for (uint32_t s = 0; s + 1 < l.edge_resolution(e); ++s)
            out.push_back(l.edge_color_index(e, s));
        out.push_back(t.face_vertex(f, k));
    }
    return out;
}

// `op` and `np`: color_positions of the old and the new cage.
void expect_same_colors_at_same_places(const MeshColors& old, const Cage& old_cage,
                                       const EditResult& r, uint32_t f,
                                       const std::vector<glm::vec3>& op,
                                       const std::vector<glm::vec3>& np, const std::string& what) {
    const ColorLayout &ol = old.layout(), &nl = r.colors.layout();
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : old_cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const float tol = 1e-5f * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
    // The colors of face f (old) and of the faces covering it (new).
    std::vector<uint64_t> old_colors = colors_of_face(ol, f);
    std::vector<uint64_t> new_colors;
    for (uint32_t nf : r.map.faces[f]) {
        const std::vector<uint64_t> c = colors_of_face(nl, nf);
        new_colors.insert(new_colors.end(), c.begin(), c.end());
    }
    std::sort(new_colors.begin(), new_colors.end());
    new_colors.erase(std::unique(new_colors.begin(), new_colors.end()), new_colors.end());
    EXPECT_EQ(new_colors.size(), old_colors.size()) << what << ": face " << f;
    auto near = [&](const glm::vec3& a, const glm::vec3& b) {
        return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol &&
               std::abs(a.z - b.z) <= tol;
    };
    for (uint64_t j : new_colors) {
        bool found = false;
        for (uint64_t i : old_colors) {
            if (!near(np[j], op[i])) continue;
            found = true;
            ASSERT_TRUE(same_bytes(old, i, r.colors, j)) << what << ": new color " << j;
            break;
        }
        ASSERT_TRUE(found) << what << ": new color " << j << " is at no old color's place";
    }
}

TEST(Edit, SubdivideFacesKeepsEveryOldColorAtItsPlace) {
    std::mt19937 rng(3);
    for (const LoadedCage* c : strict_cages()) {
        // Even resolutions everywhere: every child color is an old color.
        const MeshColors mc = colors_for(*c, rng, true, false);
        const ColorLayout& l = mc.layout();
        bool even = true;
        for (uint32_t r : l.face_resolutions()) even &= r >= 2;
        if (!even) {
            std::vector<uint32_t> res(l.face_resolutions());
            for (uint32_t& r : res) r = std::max(r, 2u);
            const MeshColors m2 = testing::random_colors(
                ColorLayout::build(l.shared_topology(), res, {}, l.positioning(), l.division()), 3,
                ColorType::f32, rng);
            const Topology& t = m2.topology();
            const std::vector<uint32_t> faces{0, t.num_faces() / 2};
            const EditResult r = subdivide_faces(c->cage, m2, faces);
            const std::string what = c->name + " subdivide";
            expect_sound(r, what);
            const auto op = color_positions(c->cage, m2.layout());
            const auto np = color_positions(r.cage, r.colors.layout());
            for (uint32_t f : faces)
                expect_same_colors_at_same_places(m2, c->cage, r, f, op, np, what);
            std::set<uint32_t> near(faces.begin(), faces.end());
            for (uint32_t f : faces)
                for (uint32_t k = 0; k < t.face_size(f); ++k)
                    for (const FaceCorner& fc : t.edge_faces(t.face_edge(f, k)))
                        near.insert(fc.face);
            for (uint32_t f = 0; f < t.num_faces(); ++f)
                if (!near.count(f)) expect_face_kept(m2, r, f, f, what);
            for (uint32_t v = 0; v < t.num_vertices(); ++v) expect_vertex_kept(m2, r, v, what);
        }
    }
}

TEST(Edit, TriangleCagesStayTriangleCages) {
    std::mt19937 rng(12);
    uint32_t checked = 0;
    for (const LoadedCage* c : strict_cages()) {
        const Topology& t = *c->topology;
        bool triangles = division_of(c->name) == FaceDivision::natural;
        for (uint32_t f = 0; f < t.num_faces(); ++f) triangles &= t.face_size(f) == 3;
        if (!triangles) continue;
        const MeshColors mc = colors_for(*c, rng, false, false);
        const std::vector<uint32_t> faces{0, t.num_faces() / 2};
        for (const EditResult& r :
             {subdivide_faces(c->cage, mc, faces), split_edge(c->cage, mc, t.num_edges() / 3)}) {
            expect_sound(r, c->name);
            const Topology& nt = r.colors.topology();
            for (uint32_t f = 0; f < nt.num_faces(); ++f)
                ASSERT_EQ(nt.face_size(f), 3u) << c->name << " new face " << f;
        }
        ++checked;
    }
    EXPECT_GT(checked, 10u);  // the loop_ shapes and the cow
}

TEST(Edit, SubdividingEveryFaceInventsNoColor) {
    std::mt19937 rng(4);
    for (const LoadedCage* c : strict_cages()) {
        const Topology& t = *c->topology;
        const MeshColors mc = testing::random_colors(
            ColorLayout::uniform(c->topology, 4, Positioning::quad, division_of(c->name)), 3,
            ColorType::u8, rng);
        std::vector<uint32_t> all(t.num_faces());
        for (uint32_t f = 0; f < t.num_faces(); ++f) all[f] = f;
        const EditResult r = subdivide_faces(c->cage, mc, all);
        const std::string what = c->name + " subdivide all";
        expect_sound(r, what);
        EXPECT_EQ(r.colors.num_colors(), mc.num_colors()) << what;
        EXPECT_EQ(r.colors_resampled, 0u) << what;
        const auto op = color_positions(c->cage, mc.layout());
        const auto np = color_positions(r.cage, r.colors.layout());
        for (uint32_t f = 0; f < t.num_faces(); f += 5)
            expect_same_colors_at_same_places(mc, c->cage, r, f, op, np, what);
    }
}

TEST(Edit, SplitFaceEveryWay) {
    std::mt19937 rng(5);
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, true);
        const Topology& t = mc.topology();
        for (FaceSplit how : {FaceSplit::u, FaceSplit::v, FaceSplit::quads, FaceSplit::triangles}) {
            std::vector<uint32_t> faces;
            for (uint32_t f : {0u, t.num_faces() / 2, t.num_faces() - 1}) {
                const uint32_t n = t.face_size(f);
                if ((how == FaceSplit::u || how == FaceSplit::v) && n != 4) continue;
                if (how == FaceSplit::triangles && n < 4) continue;
                faces.push_back(f);
            }
            if (faces.empty()) continue;
            faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
            const std::string what = c->name + " split " + to_string(how);
            EditResult r;
            try {
                r = split_face(c->cage, mc, faces, how);
            } catch (const Error& e) {
                // A fan diagonal that is already an edge elsewhere (catmark_val2_foldover).
                EXPECT_EQ(e.code(), ErrorCode::invalid_topology) << what << ": " << e.what();
                EXPECT_EQ(how, FaceSplit::triangles) << what << ": " << e.what();
                continue;
            }
            expect_sound(r, what);
            std::set<uint32_t> split_edges;
            for (uint32_t f : faces) {
                const uint32_t n = t.face_size(f);
                for (uint32_t k = 0; k < n; ++k) {
                    const bool split = how == FaceSplit::quads ||
                                       (how == FaceSplit::u && k % 2 == 0) ||
                                       (how == FaceSplit::v && k % 2 == 1);
                    if (split) split_edges.insert(t.face_edge(f, k));
                }
                const size_t children = how == FaceSplit::triangles ? n - 2
                                        : how == FaceSplit::quads   ? n
                                                                    : 2;
                EXPECT_EQ(r.map.faces[f].size(), children) << what << " face " << f;
            }
            std::set<uint32_t> near(faces.begin(), faces.end());
            for (uint32_t e : split_edges)
                for (const FaceCorner& fc : t.edge_faces(e)) near.insert(fc.face);
            for (uint32_t f = 0; f < t.num_faces(); ++f)
                if (!near.count(f)) expect_face_kept(mc, r, f, f, what);
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                if (!split_edges.count(e)) expect_edge_kept(mc, r, e, what);
            EXPECT_EQ(r.colors.topology().num_vertices(),
                      t.num_vertices() + split_edges.size() +
                          (how == FaceSplit::quads ? faces.size() : 0))
                << what;
        }
    }
}

TEST(Edit, TrianglesFromAQuadCopyItsLattice) {
    std::mt19937 rng(6);
    for (const LoadedCage* c : strict_cages()) {
        const Topology& t = *c->topology;
        if (t.face_size(0) != 4) continue;
        const MeshColors mc = testing::random_colors(
            ColorLayout::uniform(c->topology, 6, Positioning::quad, FaceDivision::natural), 2,
            ColorType::f32, rng);
        const uint32_t f0 = 0;
        EditResult r;
        try {
            r = split_face(c->cage, mc, Span<const uint32_t>(&f0, 1), FaceSplit::triangles);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_topology) << c->name << ": " << e.what();
            continue;
        }
        // Every lattice point of the two triangles is a lattice point of the quad.
        EXPECT_EQ(r.colors_resampled, 0u) << c->name;
        expect_sound(r, c->name);
    }
}

TEST(Edit, CollapseEdge) {
    std::mt19937 rng(7);
    uint32_t collapsed = 0, refused = 0;
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, false);
        const Topology& t = mc.topology();
        for (uint32_t e : some_edges(t)) {
            const std::string what = c->name + " collapse " + std::to_string(e);
            EditResult r;
            try {
                r = collapse_edge(c->cage, mc, e);
            } catch (const Error& err) {
                EXPECT_EQ(err.code(), ErrorCode::invalid_topology) << what << ": " << err.what();
                EXPECT_NE(std::string(err.what()).find("collapse-edge"), std::string::npos);
                ++refused;
                continue;
            }
            ++collapsed;
            expect_sound(r, what);
            const auto ev = t.edge_vertices(e);
            const Topology& nt = r.colors.topology();
            EXPECT_EQ(nt.num_vertices(), t.num_vertices() - 1) << what;
            EXPECT_EQ(r.map.vertices[ev[0]], r.map.vertices[ev[1]]) << what;
            EXPECT_TRUE(r.map.edges[e].empty()) << what;
            uint32_t triangles = 0;
            for (const FaceCorner& fc : t.edge_faces(e)) triangles += t.face_size(fc.face) == 3;
            EXPECT_EQ(nt.num_faces(), t.num_faces() - triangles) << what;
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                bool on = false;
                for (const FaceCorner& fc : t.edge_faces(e)) on |= fc.face == f;
                if (!on) {
                    ASSERT_EQ(r.map.faces[f].size(), 1u) << what;
                    expect_face_kept(mc, r, f, r.map.faces[f][0], what);
                }
            }
            for (uint32_t x = 0; x < t.num_edges(); ++x) {
                const auto xv = t.edge_vertices(x);
                if (xv[0] != ev[0] && xv[0] != ev[1] && xv[1] != ev[0] && xv[1] != ev[1])
                    expect_edge_kept(mc, r, x, what);
            }
            for (uint32_t v = 0; v < t.num_vertices(); ++v)
                if (v != ev[0] && v != ev[1]) expect_vertex_kept(mc, r, v, what);
        }
    }
    EXPECT_GT(collapsed, 50u);
    (void)refused;
}

TEST(Edit, CollapseRefusesDegenerateResults) {
    for (const LoadedCage* c : strict_cages()) {
        if (c->name != "loop_tetrahedron") continue;
        const MeshColors mc(ColorLayout::uniform(c->topology, 2), 1, ColorType::f32);
        try {
            collapse_edge(c->cage, mc, 0);
            ADD_FAILURE() << "collapsing a tetrahedron's edge was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_topology);
            EXPECT_NE(std::string(e.what()).find("collapse-edge"), std::string::npos) << e.what();
        }
        return;
    }
    FAIL() << "loop_tetrahedron is not bundled";
}

TEST(Edit, DeleteFacesKeepsTheRestAndPartitionsTheColors) {
    std::mt19937 rng(8);
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, true, ColorType::f16);
        const Topology& t = mc.topology();
        if (t.num_faces() < 3) continue;
        std::vector<uint32_t> gone, kept;
        for (uint32_t f = 0; f < t.num_faces(); ++f) (f % 3 == 1 ? gone : kept).push_back(f);
        for (const auto* list : {&gone, &kept}) {
            const std::vector<uint32_t>& other = list == &gone ? kept : gone;
            EditResult r;
            try {
                r = delete_faces(c->cage, mc, *list);
            } catch (const Error& e) {
                // Deleting every third face can leave a vertex with two fans: refused.
                EXPECT_EQ(e.code(), ErrorCode::invalid_topology) << c->name << ": " << e.what();
                continue;
            }
            const std::string what = c->name + " delete";
            expect_sound(r, what);
            EXPECT_EQ(r.colors_resampled, 0u) << what;
            ASSERT_EQ(r.colors.topology().num_faces(), other.size()) << what;
            for (size_t q = 0; q < other.size(); ++q) {
                ASSERT_EQ(r.map.faces[other[q]], std::vector<uint32_t>{uint32_t(q)}) << what;
                expect_face_kept(mc, r, other[q], uint32_t(q), what);
            }
            for (uint32_t f : *list) EXPECT_TRUE(r.map.faces[f].empty()) << what;
            for (uint32_t e = 0; e < t.num_edges(); ++e)
                if (!r.map.edges[e].empty()) expect_edge_kept(mc, r, e, what);
            for (uint32_t v = 0; v < t.num_vertices(); ++v)
                if (r.map.vertices[v] != kInvalidIndex) expect_vertex_kept(mc, r, v, what);
            // Vertices are renumbered in order, faces too.
            uint32_t last = 0;
            bool first = true;
            for (uint32_t v = 0; v < t.num_vertices(); ++v) {
                if (r.map.vertices[v] == kInvalidIndex) continue;
                if (!first) EXPECT_EQ(r.map.vertices[v], last + 1) << what;
                last = r.map.vertices[v];
                first = false;
            }
        }
    }
}

TEST(Edit, DeleteNothingLeftIsRefused) {
    const LoadedCage* c = strict_cages().front();
    const MeshColors mc(ColorLayout::uniform(c->topology, 2), 1, ColorType::f32);
    std::vector<uint32_t> all(c->topology->num_faces());
    for (uint32_t f = 0; f < all.size(); ++f) all[f] = f;
    EXPECT_THROW(delete_faces(c->cage, mc, all), Error);
    const uint32_t out_of_range = c->topology->num_faces();
    try {
        delete_faces(c->cage, mc, Span<const uint32_t>(&out_of_range, 1));
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("face " + std::to_string(out_of_range)),
                  std::string::npos)
            << e.what();
    }
}

// Undo-style round trip: split an edge, then collapse the half at its lower vertex. On a
// cage whose faces along the edge are not triangles this gives the old cage's topology
// back (same fingerprint), and every color away from the edge is the old one, bit for bit.
TEST(Edit, SplitThenCollapseGivesTheCageBack) {
    std::mt19937 rng(13);
    uint32_t round_trips = 0;
    for (const LoadedCage* c : strict_cages()) {
        const MeshColors mc = colors_for(*c, rng, false, false);
        const Topology& t = mc.topology();
        for (uint32_t e : some_edges(t)) {
            bool quads = true;
            for (const FaceCorner& fc : t.edge_faces(e))
                quads &= mc.layout().face_shape(fc.face) != FaceShape::triangle;
            if (!quads) continue;
            const std::string what = c->name + " edge " + std::to_string(e);
            const EditResult split = split_edge(c->cage, mc, e, 0.5f);
            const auto ev = t.edge_vertices(e);
            const uint32_t half = split.colors.topology().find_edge(ev[0], t.num_vertices());
            ASSERT_NE(half, kInvalidIndex) << what;
            const EditResult back = collapse_edge(split.cage, split.colors, half);
            ASSERT_EQ(back.colors.topology().fingerprint(), t.fingerprint()) << what;
            ++round_trips;
            std::set<uint32_t> on_edge;
            for (const FaceCorner& fc : t.edge_faces(e)) on_edge.insert(fc.face);
            // Compose the two maps: old -> split -> back is the identity on kept elements.
            for (uint32_t f = 0; f < t.num_faces(); ++f)
                if (!on_edge.count(f)) expect_face_kept(mc, back, f, f, what);
            for (uint32_t x = 0; x < t.num_edges(); ++x) {
                const auto xv = t.edge_vertices(x);
                if (x != e && xv[0] != ev[0] && xv[1] != ev[0]) expect_edge_kept(mc, back, x, what);
            }
            for (uint32_t v = 0; v < t.num_vertices(); ++v)
                if (v != ev[0]) expect_vertex_kept(mc, back, v, what);
        }
    }
    EXPECT_GT(round_trips, 50u);
}

TEST(Edit, MergeTrianglesCopiesTheirLattices) {
    std::mt19937 rng(9);
    uint32_t merged = 0;
    for (const LoadedCage* c : strict_cages()) {
        if (division_of(c->name) != FaceDivision::natural) continue;
        const Topology& t = *c->topology;
        for (Positioning pos : {Positioning::quad, Positioning::triangle_pair}) {
            const MeshColors mc = testing::random_colors(
                ColorLayout::uniform(c->topology, 5, pos, FaceDivision::natural), 3, ColorType::f32,
                rng);
            for (uint32_t e = 0; e < t.num_edges(); e += std::max(1u, t.num_edges() / 4)) {
                const auto ef = t.edge_faces(e);
                if (ef.size() != 2 || t.face_size(ef[0].face) != 3 || t.face_size(ef[1].face) != 3)
                    continue;
                const std::string what = c->name + " merge " + std::to_string(e);
                EditResult r;
                try {
                    r = merge_triangles(c->cage, mc, e);
                } catch (const Error& err) {
                    EXPECT_EQ(err.code(), ErrorCode::invalid_topology) << what << err.what();
                    continue;
                }
                ++merged;
                expect_sound(r, what);
                EXPECT_EQ(r.colors_resampled, 0u) << what;
                EXPECT_EQ(r.colors.topology().num_faces(), t.num_faces() - 1) << what;
                for (uint32_t x = 0; x < t.num_edges(); ++x)
                    if (x != e) expect_edge_kept(mc, r, x, what);
                const uint32_t f1 = ef[0].face, f2 = ef[1].face;
                EXPECT_EQ(r.map.faces[f1], r.map.faces[f2]) << what;
                if (pos == Positioning::triangle_pair) {
                    // The quad interpolates exactly as the two triangles did.
                    std::uniform_real_distribution<float> d(0.0f, 1.0f);
                    const uint32_t q = r.map.faces[f1][0];
                    const auto& map_face = r.map.faces;
                    (void)map_face;
                    for (int s = 0; s < 20; ++s) {
                        const float u = d(rng), v = d(rng);
                        const FacePoint np{q, 0, u, v};
                        const std::vector<float> a =
                            evaluate(r.colors, Span<const FacePoint>(&np, 1));
                        // The old point under it (corners a, d, b, c of the quad).
                        const uint32_t j1 = ef[0].corner, j2 = ef[1].corner;
                        FacePoint op;
                        if (u >= v) {  // f2 = (b, a, d) from j2: weights b v, a 1-u, d u-v
                            float w[3];
                            w[j2] = v;
                            w[(j2 + 1) % 3] = 1 - u;
                            w[(j2 + 2) % 3] = u - v;
                            op = {f2, 0, w[1], w[2]};
                        } else {  // f1 = (a, b, c) from j1: a 1-v, b u, c v-u
                            float w[3];
                            w[j1] = 1 - v;
                            w[(j1 + 1) % 3] = u;
                            w[(j1 + 2) % 3] = v - u;
                            op = {f1, 0, w[1], w[2]};
                        }
                        if (op.u + op.v > 1.0f) op.v = 1.0f - op.u;
                        const std::vector<float> b = evaluate(mc, Span<const FacePoint>(&op, 1));
                        for (size_t k = 0; k < a.size(); ++k)
                            EXPECT_NEAR(a[k], b[k], 1e-5f) << what << " at " << u << ", " << v;
                    }
                }
            }
        }
    }
    EXPECT_GT(merged, 20u);
}

TEST(Edit, TagsFollowTheirElements) {
    std::mt19937 rng(10);
    uint32_t creased = 0;
    for (const LoadedCage* c : strict_cages()) {
        for (const CageTag& tag : c->cage.tags) {
            if (tag.name != "crease" || tag.ints.size() < 2) continue;
            const uint32_t e = c->topology->find_edge(uint32_t(tag.ints[0]), uint32_t(tag.ints[1]));
            if (e == kInvalidIndex) continue;
            const MeshColors mc = colors_for(*c, rng, false, false);
            const EditResult r = split_edge(c->cage, mc, e, 0.5f);
            const uint32_t mid = c->topology->num_vertices();
            const double w = tag.floats[0];
            // Both halves carry the crease, with its sharpness.
            uint32_t halves = 0;
            for (const CageTag& nt : r.cage.tags) {
                if (nt.name != "crease") continue;
                for (size_t j = 0; j + 1 < nt.ints.size(); j += 2) {
                    const bool touches_mid = nt.ints[j] == mid || nt.ints[j + 1] == mid;
                    const bool touches_old =
                        nt.ints[j] == tag.ints[0] || nt.ints[j + 1] == tag.ints[0] ||
                        nt.ints[j] == tag.ints[1] || nt.ints[j + 1] == tag.ints[1];
                    if (touches_mid && touches_old) {
                        ++halves;
                        EXPECT_EQ(nt.floats[j / 2], w) << c->name;
                    }
                }
            }
            EXPECT_EQ(halves, 2u) << c->name;
            ++creased;
            break;
        }
        for (const CageTag& tag : c->cage.tags) {
            if (tag.name != "hole") continue;
            const uint32_t f = uint32_t(tag.ints[0]);
            const MeshColors mc = colors_for(*c, rng, false, false);
            const EditResult r = subdivide_faces(c->cage, mc, Span<const uint32_t>(&f, 1));
            std::set<int64_t> holes;
            for (const CageTag& nt : r.cage.tags)
                if (nt.name == "hole") holes.insert(nt.ints.begin(), nt.ints.end());
            for (uint32_t child : r.map.faces[f]) EXPECT_TRUE(holes.count(child)) << c->name;
            break;
        }
    }
    EXPECT_GT(creased, 5u);
}

TEST(Edit, UvsFollowTheFaces) {
    std::mt19937 rng(11);
    for (const LoadedCage* c : strict_cages()) {
        if (!c->cage.has_uvs()) continue;
        const MeshColors mc = colors_for(*c, rng, false, false);
        const uint32_t f = 0;
        const EditResult r = subdivide_faces(c->cage, mc, Span<const uint32_t>(&f, 1));
        ASSERT_EQ(r.cage.uv_indices.size(), r.cage.face_vertices.size()) << c->name;
        // Kept faces keep their UV indices.
        const Topology& t = *c->topology;
        const Topology nt = r.cage.topology();
        for (uint32_t g = 1; g < t.num_faces(); ++g) {
            bool same_corners = t.face_size(g) == nt.face_size(g);
            for (uint32_t k = 0; same_corners && k < t.face_size(g); ++k)
                same_corners = t.face_vertex(g, k) == nt.face_vertex(g, k);
            if (!same_corners) continue;
            for (uint32_t k = 0; k < t.face_size(g); ++k)
                EXPECT_EQ(c->cage.uvs[c->cage.uv_indices[t.face_offset(g) + k]],
                          r.cage.uvs[r.cage.uv_indices[nt.face_offset(g) + k]])
                    << c->name;
        }
    }
}

TEST(Edit, BadEditsAreRefusedWithTheirElement) {
    const LoadedCage* cube = nullptr;
    for (const LoadedCage* c : strict_cages())
        if (c->name == "catmark_cube") cube = c;
    ASSERT_NE(cube, nullptr);
    const MeshColors mc(
        ColorLayout::uniform(cube->topology, 2, Positioning::quad, FaceDivision::quads), 3,
        ColorType::u8);
    auto message = [&](auto fn) -> std::string {
        try {
            fn();
        } catch (const Error& e) {
            return e.what();
        }
        return "accepted";
    };
    const uint32_t nine = 9;
    EXPECT_NE(message([&] { split_edge(cube->cage, mc, 99); }).find("edge 99"), std::string::npos);
    EXPECT_NE(message([&] { split_edge(cube->cage, mc, 0, 1.0f); }).find("parameter"),
              std::string::npos);
    EXPECT_NE(message([&] { split_edge(cube->cage, mc, 0, NAN); }).find("parameter"),
              std::string::npos);
    EXPECT_NE(message([&] {
                  subdivide_faces(cube->cage, mc, Span<const uint32_t>(&nine, 1));
              }).find("face 9"),
              std::string::npos);
    EXPECT_NE(message([&] { merge_triangles(cube->cage, mc, 0); }).find("not a triangle"),
              std::string::npos);
    EXPECT_NE(message([&] { split_face(cube->cage, mc, {}, FaceSplit::u); }).find("no faces"),
              std::string::npos);
    Cage other = cube->cage;
    other.face_vertices[0] = other.face_vertices[1];
    EXPECT_NE(message([&] { split_edge(other, mc, 0); }).find("not for this cage"),
              std::string::npos);
}

}  // namespace
}  // namespace meshcolors
