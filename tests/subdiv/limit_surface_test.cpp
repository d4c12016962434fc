// Limit surfaces: agreement with OpenSubdiv's own limit stencils (a separate path through
// Far) on every shape OpenSubdiv accepts, clean errors for those it refuses, positions that
// agree from both faces of every edge, and the sub-face convention.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <glm/geometric.hpp>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "test_data.hpp"

namespace meshcolors::subdiv {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct Shape {
    std::string name;
    Cage cage;
    Scheme scheme;
};

// The default isolation of SurfaceOptions.
constexpr uint32_t kIsolation = 6;

SurfaceOptions options_for(Scheme s) {
    SurfaceOptions o;
    o.scheme = s;
    o.isolation = kIsolation;
    o.topology.allow_non_manifold_edges = true;
    o.topology.allow_inconsistent_orientation = true;
    return o;
}

const std::vector<Shape>& shapes() {
    static const std::vector<Shape> all = [] {
        std::vector<Shape> out;
        for (const std::string& path : testing::opensubdiv_shapes())
            out.push_back(
                {testing::shape_name(path), io::read_cage(path), scheme_from_file_name(path)});
        return out;
    }();
    return all;
}

// Shapes whose surfaces build, with their surfaces.
struct Built {
    const Shape* shape;
    LimitSurface surface;
};
const std::vector<Built>& built() {
    static const std::vector<Built> all = [] {
        std::vector<Built> out;
        for (const Shape& s : shapes()) {
            try {
                out.push_back({&s, LimitSurface::build(s.cage, options_for(s.scheme))});
            } catch (const Error&) {
            }
        }
        return out;
    }();
    return all;
}

// Random valid points on non-hole faces.
std::vector<FacePoint> random_points(const LimitSurface& s, std::mt19937& rng, size_t count) {
    const Topology& t = *s.topology();
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    std::vector<FacePoint> pts;
    for (size_t k = 0; pts.size() < count && k < count * 20; ++k) {
        const uint32_t f = uint32_t(rng() % t.num_faces());
        if (s.is_hole(f)) continue;
        FacePoint p{f, uint32_t(rng() % s.num_subfaces(f)), d(rng), d(rng)};
        if (s.division() == FaceDivision::natural && t.face_size(f) == 3 && p.u + p.v > 1.0f) {
            p.u = 1.0f - p.u;
            p.v = 1.0f - p.v;
        }
        pts.push_back(p);
    }
    return pts;
}

TEST(LimitSurface, EveryShapeBuildsOrGivesAClearError) {
    size_t ok = 0;
    for (const Shape& s : shapes()) {
        SCOPED_TRACE(s.name);
        try {
            (void)LimitSurface::build(s.cage, options_for(s.scheme));
            ++ok;
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(s.cage.name), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
            // The data's refusals are its hierarchical edits and its degenerate faces.
            EXPECT_TRUE(m.find("hierarchical edits") != std::string::npos ||
                        m.find("degenerate") != std::string::npos)
                << m;
        }
    }
    EXPECT_GE(ok, 110u);
}

TEST(LimitSurface, AgreesWithOpenSubdivLimitStencils) {
    std::mt19937 rng(42);
    size_t compared = 0;
    for (const Built& b : built()) {
        SCOPED_TRACE(b.shape->name);
        // Valence-360 poles: Far's factorised limit stencils take over 30 s per shape there;
        // these shapes are covered by the edge-agreement test instead.
        if (b.shape->name.find("pole360") != std::string::npos) continue;
        const Cage& cage = b.shape->cage;
        const SubdivisionRules& rules = b.surface.rules();
        // Reference: a refiner of our own, refined adaptively, and Far's limit stencil
        // table evaluated at the same Ptex locations.
        std::vector<int> vpf(cage.face_sizes.begin(), cage.face_sizes.end());
        std::vector<int> fv(cage.face_vertices.begin(), cage.face_vertices.end());
        std::vector<int> cp, cv, holes(rules.holes.begin(), rules.holes.end());
        std::vector<float> cw, vw;
        for (const auto& c : rules.creases) { cp.push_back(int(c.v0)); cp.push_back(int(c.v1)); cw.push_back(c.sharpness); }
        for (const auto& c : rules.corners) { cv.push_back(int(c.vertex)); vw.push_back(c.sharpness); }
        Far::TopologyDescriptor desc;
        desc.numVertices = int(cage.num_vertices());
        desc.numFaces = int(cage.num_faces());
        desc.numVertsPerFace = vpf.data();
        desc.vertIndicesPerFace = fv.data();
        desc.numCreases = int(cw.size());
        desc.creaseVertexIndexPairs = cp.data();
        desc.creaseWeights = cw.data();
        desc.numCorners = int(vw.size());
        desc.cornerVertexIndices = cv.data();
        desc.cornerWeights = vw.data();
        desc.numHoles = int(holes.size());
        desc.holeIndices = holes.data();
        Sdc::Options sdc;
        sdc.SetVtxBoundaryInterpolation(rules.boundary == BoundaryRule::none ? Sdc::Options::VTX_BOUNDARY_NONE
                                        : rules.boundary == BoundaryRule::edge_only
                                            ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                            : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
        sdc.SetCreasingMethod(rules.chaikin_creases ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
        sdc.SetTriangleSubdivision(rules.smooth_triangles ? Sdc::Options::TRI_SUB_SMOOTH : Sdc::Options::TRI_SUB_CATMARK);
        const Sdc::SchemeType type = b.shape->scheme == Scheme::catmark ? Sdc::SCHEME_CATMARK
                                     : b.shape->scheme == Scheme::loop ? Sdc::SCHEME_LOOP
                                                                       : Sdc::SCHEME_BILINEAR;
        std::unique_ptr<Far::TopologyRefiner> refiner(
            Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(
                desc, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(type, sdc)));
        ASSERT_TRUE(refiner);
        Far::PatchTableFactory::Options po(kIsolation);
        po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
        po.useInfSharpPatch = true;
        po.generateLegacySharpCornerPatches = false;
        po.SetPatchPrecision<double>();
        refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
        std::unique_ptr<const Far::PatchTable> table(Far::PatchTableFactory::Create(*refiner, po));

        const auto pts = random_points(b.surface, rng, 64);
        std::vector<double> s(pts.size()), t(pts.size());
        Far::LimitStencilTableFactoryReal<double>::LocationArrayVec locs;
        for (size_t k = 0; k < pts.size(); ++k) {
            const PtexPoint q = b.surface.to_ptex(pts[k]);
            s[k] = q.s;
            t[k] = q.t;
            Far::LimitStencilTableFactoryReal<double>::LocationArray a;
            a.ptexIdx = int(q.ptex_face);
            a.numLocations = 1;
            a.s = &s[k];
            a.t = &t[k];
            locs.push_back(a);
        }
        std::unique_ptr<const Far::LimitStencilTableReal<double>> stencils(
            Far::LimitStencilTableFactoryReal<double>::Create(*refiner, locs, nullptr, table.get()));
        ASSERT_TRUE(stencils);
        ASSERT_EQ(size_t(stencils->GetNumStencils()), pts.size());
        std::vector<double> cvs;
        for (const auto& p : cage.positions) { cvs.push_back(p.x); cvs.push_back(p.y); cvs.push_back(p.z); }
        const auto ours = b.surface.evaluate(pts);
        const double tol = 1e-9 * std::max(1.0, testing::bounding_diagonal(cage));
        for (size_t k = 0; k < pts.size(); ++k) {
            const auto st = stencils->GetLimitStencil(Far::Index(k));
            glm::dvec3 P(0.0), Du(0.0), Dv(0.0);
            for (int j = 0; j < st.GetSize(); ++j) {
                const glm::dvec3 c(cvs[3 * size_t(st.GetVertexIndices()[j])], cvs[3 * size_t(st.GetVertexIndices()[j]) + 1],
                                   cvs[3 * size_t(st.GetVertexIndices()[j]) + 2]);
                P += st.GetWeights()[j] * c;
                Du += st.GetDuWeights()[j] * c;
                Dv += st.GetDvWeights()[j] * c;
            }
            // Far's stencil derivatives on sub-faces of non-quad faces are per parent face
            // parameterisation (a sub-face spans half); ours are per sub-face (u, v).
            if (b.surface.num_subfaces(pts[k].face) > 1) {
                Du *= 0.5;
                Dv *= 0.5;
            }
            ASSERT_LE(glm::length(P - ours[k].position), tol) << "point " << k;
            ASSERT_LE(glm::length(Du - ours[k].du), 100 * tol) << "point " << k;
            ASSERT_LE(glm::length(Dv - ours[k].dv), 100 * tol) << "point " << k;
            ++compared;
        }
    }
    EXPECT_GT(compared, 5000u);
}

// Where canonical edge parameter t of face f's edge k lies on the face (divided faces:
// on a sub-face). Independent of the core's own helper.
FacePoint on_edge(const LimitSurface& s, uint32_t f, uint32_t k, float t) {
    const Topology& topo = *s.topology();
    const uint32_t n = topo.face_size(f);
    const float x = topo.face_edge_reversed(f, k) ? 1.0f - t : t;
    if (s.num_subfaces(f) == 1) {
        if (n == 4) {
            const FacePoint q[4] = {{f, 0, x, 0}, {f, 0, 1, x}, {f, 0, 1 - x, 1}, {f, 0, 0, 1 - x}};
            return q[k];
        }
        const FacePoint q[3] = {{f, 0, x, 0}, {f, 0, 1 - x, x}, {f, 0, 0, 1 - x}};
        return q[k];
    }
    if (x <= 0.5f) return {f, k, 2 * x, 0};
    return {f, (k + 1) % n, 0, 2 * (1 - x)};
}

TEST(LimitSurface, DerivativesMatchFiniteDifferences) {
    // du and dv are derivatives with respect to the face point's own (u, v), on quads,
    // Loop triangles and the sub-faces of divided faces alike.
    std::mt19937 rng(9);
    size_t checked = 0;
    for (const Built& b : built()) {
        SCOPED_TRACE(b.shape->name);
        const double scale = testing::bounding_diagonal(b.shape->cage);
        for (FacePoint p : random_points(b.surface, rng, 16)) {
            const float h = 1e-3f;
            p.u = std::min(std::max(p.u, 2 * h), 1.0f - 2 * h);
            p.v = std::min(std::max(p.v, 2 * h), 1.0f - 2 * h);
            if (b.surface.num_subfaces(p.face) == 1 && b.surface.topology()->face_size(p.face) == 3 &&
                p.u + p.v > 1.0f - 3 * h)
                continue;
            const auto r = b.surface.evaluate(std::vector<FacePoint>{
                p, {p.face, p.sub, p.u + h, p.v}, {p.face, p.sub, p.u - h, p.v}, {p.face, p.sub, p.u, p.v + h},
                {p.face, p.sub, p.u, p.v - h}});
            const glm::dvec3 du = (r[1].position - r[2].position) / (2.0 * double(h));
            const glm::dvec3 dv = (r[3].position - r[4].position) / (2.0 * double(h));
            // Central differences: O(h^2) error; patches with creases have larger second
            // derivatives, hence the loose 1% of the scale.
            ASSERT_LE(glm::length(du - r[0].du), 1e-2 * scale + 1e-2 * glm::length(r[0].du)) << "face " << p.face;
            ASSERT_LE(glm::length(dv - r[0].dv), 1e-2 * scale + 1e-2 * glm::length(r[0].dv)) << "face " << p.face;
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000u);
}

TEST(LimitSurface, EdgesAgreeFromBothFaces) {
    size_t edges = 0;
    for (const Built& b : built()) {
        SCOPED_TRACE(b.shape->name);
        const Topology& t = *b.surface.topology();
        const double tol = 1e-6 * testing::bounding_diagonal(b.shape->cage);
        for (uint32_t e = 0; e < t.num_edges(); ++e) {
            std::vector<FacePoint> pts;
            std::vector<uint32_t> sizes;
            for (const FaceCorner& fc : t.edge_faces(e)) {
                if (b.surface.is_hole(fc.face)) continue;
                for (float x : {0.0f, 0.125f, 0.3f, 0.5f, 0.77f, 1.0f}) pts.push_back(on_edge(b.surface, fc.face, fc.corner, x));
            }
            if (pts.size() < 12) continue;
            ++edges;
            const auto lp = b.surface.evaluate(pts);
            for (size_t k = 6; k < pts.size(); ++k)
                ASSERT_LE(glm::length(lp[k].position - lp[k % 6].position), tol)
                    << "edge " << e << " sample " << k % 6 << " faces " << pts[0].face << " and " << pts[k].face;
        }
    }
    EXPECT_GT(edges, 10000u);
}

TEST(LimitSurface, SubFaceConventionMatchesTheCore) {
    // Bilinear subdivision of a flat pentagon: sub-face k's corners are vertex k, the
    // midpoint of edge k, the centroid and the midpoint of edge k-1.
    Cage c;
    for (int k = 0; k < 5; ++k) {
        const float a = 6.2831853f * float(k) / 5.0f;
        c.positions.push_back({std::cos(a), std::sin(a), 0.0f});
    }
    c.face_sizes = {5};
    c.face_vertices = {0, 1, 2, 3, 4};
    SurfaceOptions o;
    o.scheme = Scheme::bilinear;
    o.topology = {};
    o.use_tags = false;
    const LimitSurface s = LimitSurface::build(c, o);
    ASSERT_EQ(s.num_subfaces(0), 5u);
    glm::dvec3 centroid(0.0);
    for (const auto& p : c.positions) centroid += glm::dvec3(p) / 5.0;
    for (uint32_t k = 0; k < 5; ++k) {
        const glm::dvec3 vk(c.positions[k]), vn(c.positions[(k + 1) % 5]), vp(c.positions[(k + 4) % 5]);
        const auto r = s.evaluate(std::vector<FacePoint>{{0, k, 0, 0}, {0, k, 1, 0}, {0, k, 1, 1}, {0, k, 0, 1}});
        EXPECT_LT(glm::length(r[0].position - vk), 1e-9) << k;
        EXPECT_LT(glm::length(r[1].position - 0.5 * (vk + vn)), 1e-9) << k;
        EXPECT_LT(glm::length(r[2].position - centroid), 1e-9) << k;
        EXPECT_LT(glm::length(r[3].position - 0.5 * (vk + vp)), 1e-9) << k;
        EXPECT_GT(r[1].normal.z, 0.99);  // counter-clockwise face: normal +z
    }
}

TEST(LimitSurface, RefusedCagesGiveClearErrors) {
    Cage quad;
    quad.name = "quad.obj";
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.face_sizes = {4};
    quad.face_vertices = {0, 1, 2, 3};
    SurfaceOptions loop;
    loop.scheme = Scheme::loop;
    auto expect_error = [](const Cage& c, const SurfaceOptions& o, const char* words) {
        try {
            (void)LimitSurface::build(c, o);
            ADD_FAILURE() << words;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
        }
    };
    expect_error(quad, loop, "face 0 has 4 corners: the Loop scheme needs triangles");
    Cage bad = quad;
    bad.tags.push_back({"crease", {0, 2}, {2.0}, {}});
    expect_error(bad, {}, "vertices 0 and 2 share no edge");
    bad.tags = {{"hole", {3}, {}, {}}};
    expect_error(bad, {}, "face 3 does not exist");
    bad.tags = {{"vertexedit", {1}, {}, {}}};
    expect_error(bad, {}, "hierarchical edits");
    bad.tags = {{"interpolateboundary", {7}, {}, {}}};
    expect_error(bad, {}, "value 7");
    bad.tags = {{"frobnicate", {}, {}, {}}};
    expect_error(bad, {}, "unknown tag");
    bad.tags = {};
    bad.positions[2].x = std::nanf("");
    expect_error(bad, {}, "vertex 2 has a non-finite position");
    SurfaceOptions deep;
    deep.isolation = 11;
    expect_error(quad, deep, "isolation level 11");
}

TEST(LimitSurface, InvalidPointsGiveClearErrors) {
    const Built& b = built().front();
    EXPECT_THROW(b.surface.evaluate(std::vector<FacePoint>{{b.surface.topology()->num_faces(), 0, 0.5f, 0.5f}}), Error);
    EXPECT_THROW(b.surface.evaluate(std::vector<FacePoint>{{0, 0, std::nanf(""), 0.5f}}), Error);
    EXPECT_THROW(b.surface.evaluate(std::vector<FacePoint>{{0, 0, 1.5f, 0.5f}}), Error);
}

TEST(LimitSurface, UvsFollowFaceVaryingSeams) {
    // catmark_righthanded carries real UV seams: some edge has different UVs from its two
    // faces, and UVs are continuous across the other edges.
    for (const Built& b : built()) {
        if (b.shape->name != "catmark_righthanded") continue;
        ASSERT_TRUE(b.surface.has_uvs());
        const Topology& t = *b.surface.topology();
        const Cage& c = b.shape->cage;
        size_t seams = 0, smooth = 0;
        for (uint32_t e = 0; e < t.num_edges(); ++e) {
            if (t.edge_face_count(e) != 2) continue;
            const auto faces = t.edge_faces(e);
            // Face-varying topology from the file: an edge is split when its faces use
            // different UV indices at its ends; a vertex is split when its corners do.
            auto uv_at = [&](const FaceCorner& fc, uint32_t vertex) {
                const uint32_t n = t.face_size(fc.face);
                for (uint32_t k = 0; k < n; ++k)
                    if (t.face_vertex(fc.face, k) == vertex) return c.uv_indices[t.face_offset(fc.face) + k];
                return kInvalidIndex;
            };
            auto vertex_split = [&](uint32_t v) {
                const auto around = t.vertex_faces(v);
                for (const FaceCorner& fc : around)
                    if (c.uv_indices[t.face_offset(fc.face) + fc.corner] !=
                        c.uv_indices[t.face_offset(around[0].face) + around[0].corner])
                        return true;
                return false;
            };
            const auto ev = t.edge_vertices(e);
            const bool edge_split = uv_at(faces[0], ev[0]) != uv_at(faces[1], ev[0]) ||
                                    uv_at(faces[0], ev[1]) != uv_at(faces[1], ev[1]);
            const bool near_split = edge_split || vertex_split(ev[0]) || vertex_split(ev[1]);
            const std::vector<FacePoint> pts = {on_edge(b.surface, faces[0].face, faces[0].corner, 0.4f),
                                                on_edge(b.surface, faces[1].face, faces[1].corner, 0.4f)};
            std::vector<glm::dvec2> uv(2);
            b.surface.evaluate_uv(pts, uv.data());
            const bool seam = glm::length(uv[0] - uv[1]) > 1e-6;
            if (seam) EXPECT_TRUE(near_split) << "edge " << e;   // seams only where the file splits
            auto value = [&](uint32_t index) { return index == kInvalidIndex ? glm::vec2(-1) : c.uvs[index]; };
            const bool values_differ = value(uv_at(faces[0], ev[0])) != value(uv_at(faces[1], ev[0])) ||
                                       value(uv_at(faces[0], ev[1])) != value(uv_at(faces[1], ev[1]));
            if (values_differ) EXPECT_TRUE(seam) << "edge " << e;  // real seams do open
            (seam ? seams : smooth)++;
        }
        EXPECT_GT(seams, 0u);
        EXPECT_GT(smooth, 0u);
        return;
    }
    FAIL() << "catmark_righthanded did not build";
}

}  // namespace
}  // namespace meshcolors::subdiv
