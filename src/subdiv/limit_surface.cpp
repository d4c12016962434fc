#include "meshcolors/subdiv/limit_surface.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/nurbs/cage.hpp"
#include "meshcolors/nurbs/surface.hpp"

namespace meshcolors::subdiv {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

// Primvar types for Far's stencil tables (Clear / AddWithWeight).
struct Point3 {
    double x = 0, y = 0, z = 0;
    void Clear(void* = nullptr) { x = y = z = 0; }
    void AddWithWeight(const Point3& p, double w) {
        x += w * p.x;
        y += w * p.y;
        z += w * p.z;
    }
};
struct Point2 {
    double u = 0, v = 0;
    void Clear(void* = nullptr) { u = v = 0; }
    void AddWithWeight(const Point2& p, double w) {
        u += w * p.u;
        v += w * p.v;
    }
};

// Far reports refusals through a global callback: collect them while a build runs.
std::mutex g_far_mutex;
std::string* g_far_messages = nullptr;
void far_error(Far::ErrorType, const char* message) {
    if (g_far_messages) {
        if (!g_far_messages->empty()) *g_far_messages += "; ";
        *g_far_messages += message;
    }
}
void far_warning(const char* message) { far_error(Far::FAR_RUNTIME_ERROR, message); }

constexpr int kMaxPatchPoints = 64;
// Colors per task of color_positions (as core's fills).
constexpr uint64_t kPositionGrain = uint64_t(1) << 14;

}  // namespace

struct LimitSurface::Impl {
    Scheme scheme = Scheme::catmark;
    std::shared_ptr<const Topology> topology;
    SubdivisionRules rules;
    std::vector<glm::vec3> cage_positions;
    Cage cage_geometry;  // positions and faces only, for cage_position fall-backs
    std::unique_ptr<Far::PatchTable> patches;
    std::unique_ptr<Far::PatchMap> patch_map;
    std::vector<uint32_t> ptex_base;  // first Ptex face of each face
    uint32_t num_ptex = 0;
    std::vector<uint8_t> hole;
    std::vector<Point3> points;  // control + local points
    bool uvs = false;
    std::vector<Point2> uv_points;  // face-varying values + local points
    // The NURBS part (null for a polygon cage): faces [num_polygon_faces, ...) are span
    // faces, evaluated on their patches; the faces before them go through Far.
    std::shared_ptr<const NurbsModel> nurbs;
    uint32_t num_polygon_faces = 0;
    // Resolution-1 layout of the cage, for the canonical face points of shared span
    // borders (ColorLayout::corner_point, edge_point), so they follow layout.hpp's rules.
    ColorLayout borders;

    bool is_span(uint32_t f) const { return f >= num_polygon_faces; }
    uint32_t subfaces(uint32_t f) const {
        if (is_span(f)) return 1;
        const uint32_t n = topology->face_size(f);
        return (n == 4 || (n == 3 && scheme == Scheme::loop)) ? 1 : n;
    }

    // The span face's patch and its parameters at face point (u, v).
    const NurbsPatch& patch_at(uint32_t f, double u, double v, double& pu, double& pv) const {
        const NurbsSpanFace& sf = nurbs->span_face(f);
        const glm::dvec2 q = nurbs::face_parameters(sf, u, v);
        pu = q.x;
        pv = q.y;
        return nurbs->patches[sf.patch];
    }
    // Where a point of a span face is evaluated for its position: a point of a shared edge
    // on the edge's lowest-index face, a cage vertex (and every point of a degenerate edge,
    // which is its vertex) on the lowest-index face around it, other points where they are.
    // Joined patches evaluate their common border from different control points: this
    // makes the position the same bits from every face (GL tessellation, Embree scenes and
    // the crack test stay watertight).
    FacePoint canonical(const FacePoint& p) const;
    void evaluate_span(const FacePoint& p, LimitPoint& out) const;
    // The limit point of a polygon face's point at Ptex point q; `sub_face`: the point is on
    // a sub-face of a divided face (its derivatives are halved, see there).
    void evaluate_polygon(const PtexPoint& q, bool sub_face, LimitPoint& out) const;
    // Throws unless `layout` is of this cage and divides its polygon faces as the scheme.
    void check_layout(const ColorLayout& layout) const;
};

void LimitSurface::Impl::evaluate_polygon(const PtexPoint& q, bool sub_face, LimitPoint& o) const {
    o = LimitPoint{};
    const Far::PatchTable::PatchHandle* h = patch_map->FindPatch(int(q.ptex_face), q.s, q.t);
    if (!h) return;  // cannot happen for validated, non-hole points
    double wp[kMaxPatchPoints], wu[kMaxPatchPoints], wv[kMaxPatchPoints];
    patches->EvaluateBasis(*h, q.s, q.t, wp, wu, wv);
    const Far::ConstIndexArray cvs = patches->GetPatchVertices(*h);
    for (int k = 0; k < cvs.size(); ++k) {
        const Point3& c = points[size_t(cvs[k])];
        const glm::dvec3 cv(c.x, c.y, c.z);
        o.position += wp[k] * cv;
        o.du += wu[k] * cv;
        o.dv += wv[k] * cv;
    }
    // Far's derivatives on the sub-faces of a non-quad face are taken with respect to the
    // parent face's parameterisation, in which a sub-face spans half: scale them to the
    // sub-face's own (u, v).
    if (sub_face) {
        o.du *= 0.5;
        o.dv *= 0.5;
    }
    const glm::dvec3 n = glm::cross(o.du, o.dv);
    const double len = glm::length(n);
    o.normal = len > 0.0 ? n / len : glm::dvec3(0.0);
}

void LimitSurface::Impl::check_layout(const ColorLayout& layout) const {
    const Topology& t = layout.topology();
    if (t.fingerprint() != topology->fingerprint())
        throw Error(ErrorCode::invalid_argument, "the color layout belongs to another cage");
    // Span faces are quads under either division: only a polygon part needs the scheme's.
    const FaceDivision wanted = face_division(scheme);
    if (num_polygon_faces > 0 && !divisions_agree(t, layout.division(), wanted))
        throw Error(ErrorCode::invalid_argument,
                    std::string("the color layout divides faces as '") +
                        to_string(layout.division()) + "' but the " + to_string(scheme) +
                        " surface needs '" + to_string(wanted) + "'");
}

FacePoint LimitSurface::Impl::canonical(const FacePoint& p) const {
    const Topology& t = *topology;
    const bool u_end = p.u == 0.0f || p.u == 1.0f, v_end = p.v == 0.0f || p.v == 1.0f;
    if (!u_end && !v_end) return p;
    auto at_vertex = [&](uint32_t vertex) {
        for (const FaceCorner& fc : t.vertex_faces(vertex))
            if (is_span(fc.face)) return borders.corner_point(fc.face, fc.corner);
        return p;
    };
    if (u_end && v_end) {
        const uint32_t corner = p.v == 0.0f ? (p.u == 0.0f ? 0 : 1) : (p.u == 1.0f ? 2 : 3);
        return at_vertex(t.face_vertex(p.face, corner));
    }
    // On side k; s: the parameter along it in the face's direction (corner k to k+1).
    const uint32_t k = v_end ? (p.v == 0.0f ? 0 : 2) : (p.u == 1.0f ? 1 : 3);
    const float x = v_end ? p.u : p.v;
    const float s = canonical_edge_parameter(k < 2 ? x : 1.0f - x);
    const uint32_t e = t.face_edge(p.face, k);
    if (t.is_degenerate_edge(e)) return at_vertex(t.edge_vertices(e)[0]);
    const FaceCorner first = t.edge_faces(e)[0];
    if (!is_span(first.face)) return p;
    return borders.edge_point(first.face, first.corner,
                              t.face_edge_reversed(p.face, k) ? 1.0f - s : s);
}

void LimitSurface::Impl::evaluate_span(const FacePoint& p, LimitPoint& out) const {
    const NurbsSpanFace& sf = nurbs->span_face(p.face);
    double pu, pv;
    const NurbsPatch& patch = patch_at(p.face, p.u, p.v, pu, pv);
    const nurbs::SurfacePoint sp = nurbs::evaluate(patch, pu, pv, 1);
    // Derivatives with respect to the face's (u, v): the span widths times the patch's.
    out.du = sp.du * (sf.u1 - sf.u0);
    out.dv = sp.dv * (sf.v1 - sf.v0);
    out.normal = sp.normal;
    const FacePoint q = canonical(p);
    if (q.face == p.face && q.u == p.u && q.v == p.v) {
        out.position = sp.position;
        return;
    }
    double qu, qv;
    const NurbsPatch& qpatch = patch_at(q.face, q.u, q.v, qu, qv);
    out.position = nurbs::evaluate(qpatch, qu, qv, 0).position;
}

LimitSurface::LimitSurface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LimitSurface::LimitSurface(LimitSurface&&) noexcept = default;
LimitSurface& LimitSurface::operator=(LimitSurface&&) noexcept = default;
LimitSurface::~LimitSurface() = default;

Scheme LimitSurface::scheme() const { return impl_->scheme; }
const std::shared_ptr<const Topology>& LimitSurface::topology() const { return impl_->topology; }
const SubdivisionRules& LimitSurface::rules() const { return impl_->rules; }
bool LimitSurface::has_uvs() const { return impl_->uvs; }
bool LimitSurface::is_hole(uint32_t face) const { return impl_->hole[face] != 0; }
bool LimitSurface::is_span_face(uint32_t face) const { return impl_->is_span(face); }
bool LimitSurface::has_span_faces() const {
    return impl_->num_polygon_faces < impl_->topology->num_faces();
}
uint32_t LimitSurface::num_ptex_faces() const { return impl_->num_ptex; }
uint32_t LimitSurface::num_subfaces(uint32_t face) const { return impl_->subfaces(face); }

LimitSurface LimitSurface::build(const Cage& cage, const SurfaceOptions& options) {
    auto impl = std::make_unique<Impl>();
    impl->scheme = options.scheme;
    const std::string prefix = cage.name.empty() ? std::string() : cage.name + ": ";
    auto fail = [&](ErrorCode code, const std::string& what) { throw Error(code, prefix + what); };
    if (options.isolation < 1 || options.isolation > 10)
        fail(ErrorCode::invalid_argument,
             "isolation level " + std::to_string(options.isolation) + " is outside [1, 10]");
    if (cage.num_faces() == 0) fail(ErrorCode::invalid_topology, "the cage has no faces");
    for (uint32_t v = 0; v < cage.num_vertices(); ++v) {
        const glm::vec3& p = cage.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail(ErrorCode::invalid_argument, "vertex " + std::to_string(v) + " has a non-finite position");
    }
    impl->topology = std::make_shared<const Topology>(cage.topology(options.topology));
    const Topology& t = *impl->topology;
    impl->nurbs = cage.nurbs;
    impl->num_polygon_faces = cage.has_nurbs() ? cage.nurbs->first_face : t.num_faces();
    if (cage.has_nurbs()) {
        const NurbsModel& model = *cage.nurbs;
        if (size_t(model.first_face) + model.faces.size() != t.num_faces())
            fail(ErrorCode::invalid_argument,
                 "the NURBS model lists " + std::to_string(model.faces.size()) +
                     " span faces from face " + std::to_string(model.first_face) +
                     " but the cage has " + std::to_string(t.num_faces()) + " faces");
        for (const NurbsPatch& patch : model.patches) nurbs::validate(patch);
        if (options.scheme == Scheme::loop && !model.faces.empty())
            fail(ErrorCode::invalid_topology,
                 "face " + std::to_string(model.first_face) +
                     " is a NURBS span face (a quad): the Loop scheme needs triangles (a cage "
                     "with NURBS takes catmark or bilinear for its polygon faces)");
        impl->borders = ColorLayout::uniform(impl->topology, 1);
    }
    const uint32_t num_polygons = impl->num_polygon_faces;
    if (options.scheme == Scheme::loop)
        for (uint32_t f = 0; f < num_polygons; ++f)
            if (t.face_size(f) != 3)
                fail(ErrorCode::invalid_topology,
                     "face " + std::to_string(f) + " has " + std::to_string(t.face_size(f)) +
                         " corners: the Loop scheme needs triangles");
    impl->rules = options.use_tags ? rules_from_tags(cage, t, options.scheme) : SubdivisionRules{};
    const SubdivisionRules& rules = impl->rules;
    impl->cage_positions = cage.positions;
    impl->cage_geometry.positions = cage.positions;
    impl->cage_geometry.face_sizes = cage.face_sizes;
    impl->cage_geometry.face_vertices = cage.face_vertices;
    impl->hole.assign(t.num_faces(), 0);
    for (uint32_t f : rules.holes) impl->hole[f] = 1;
    impl->uvs = options.uvs && (cage.has_uvs() || num_polygons == 0);
    impl->ptex_base.assign(t.num_faces(), kInvalidIndex);
    if (num_polygons == 0) return LimitSurface(std::move(impl));  // NURBS only: no Far
    for (uint32_t f = num_polygons; f < t.num_faces(); ++f)
        if (impl->hole[f])
            fail(ErrorCode::invalid_argument,
                 "face " + std::to_string(f) + " is a NURBS span face: it cannot be a hole");

    // Far gets the polygon faces only (span faces come after them, on vertices of their
    // own: nurbs/cage.hpp), and the vertices up to the last one they use.
    const size_t polygon_corners = t.face_offset(num_polygons);
    uint32_t far_vertices = 0;
    for (size_t k = 0; k < polygon_corners; ++k)
        far_vertices = std::max(far_vertices, cage.face_vertices[k] + 1);
    if (!cage.has_nurbs()) far_vertices = t.num_vertices();

    // Topology descriptor (Far reads these arrays during Create only).
    std::vector<int> verts_per_face(cage.face_sizes.begin(),
                                    cage.face_sizes.begin() + num_polygons);
    std::vector<int> face_verts(cage.face_vertices.begin(),
                                cage.face_vertices.begin() + polygon_corners);
    std::vector<int> crease_pairs, corner_verts, hole_faces(rules.holes.begin(), rules.holes.end());
    std::vector<float> crease_weights, corner_weights;
    for (const auto& c : rules.creases) {
        crease_pairs.push_back(int(c.v0));
        crease_pairs.push_back(int(c.v1));
        crease_weights.push_back(c.sharpness);
    }
    for (const auto& c : rules.corners) {
        corner_verts.push_back(int(c.vertex));
        corner_weights.push_back(c.sharpness);
    }
    Far::TopologyDescriptor desc;
    desc.numVertices = int(far_vertices);
    desc.numFaces = int(num_polygons);
    desc.numVertsPerFace = verts_per_face.data();
    desc.vertIndicesPerFace = face_verts.data();
    desc.numCreases = int(rules.creases.size());
    desc.creaseVertexIndexPairs = crease_pairs.data();
    desc.creaseWeights = crease_weights.data();
    desc.numCorners = int(rules.corners.size());
    desc.cornerVertexIndices = corner_verts.data();
    desc.cornerWeights = corner_weights.data();
    desc.numHoles = int(hole_faces.size());
    desc.holeIndices = hole_faces.data();
    std::vector<int> uv_indices(cage.uv_indices.begin(),
                                cage.uv_indices.begin() + (cage.has_uvs() ? polygon_corners : 0));
    Far::TopologyDescriptor::FVarChannel channel;
    uint32_t far_uvs = 0;  // the UV values the polygon faces use
    for (int k : uv_indices) far_uvs = std::max(far_uvs, uint32_t(k) + 1);
    if (impl->uvs) {
        channel.numValues = int(far_uvs);
        channel.valueIndices = uv_indices.data();
        desc.numFVarChannels = 1;
        desc.fvarChannels = &channel;
    }

    Sdc::Options sdc;
    switch (rules.boundary) {
        case BoundaryRule::none: sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_NONE); break;
        case BoundaryRule::edge_only: sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY); break;
        case BoundaryRule::edge_and_corner:
            sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
            break;
    }
    sdc.SetFVarLinearInterpolation(Sdc::Options::FVarLinearInterpolation(int(rules.uvs)));
    sdc.SetCreasingMethod(rules.chaikin_creases ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    sdc.SetTriangleSubdivision(rules.smooth_triangles ? Sdc::Options::TRI_SUB_SMOOTH : Sdc::Options::TRI_SUB_CATMARK);
    const Sdc::SchemeType type = options.scheme == Scheme::catmark ? Sdc::SCHEME_CATMARK
                                 : options.scheme == Scheme::loop  ? Sdc::SCHEME_LOOP
                                                                   : Sdc::SCHEME_BILINEAR;

    Far::PatchTableFactory::Options patch_options(options.isolation);
    patch_options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    patch_options.SetPatchPrecision<double>();
    patch_options.SetFVarPatchPrecision<double>();
    patch_options.useInfSharpPatch = true;
    patch_options.generateLegacySharpCornerPatches = false;
    patch_options.generateVaryingTables = false;
    patch_options.generateFVarTables = impl->uvs;
    patch_options.generateFVarLegacyLinearPatches = false;
    // Only the build needs the refiner: evaluation reads the patch table and its points,
    // so the surface does not keep it (with `new --scheme` building the surface before
    // the colors, that took 192 MiB off the peak on a 1M-quad torus).
    std::unique_ptr<Far::TopologyRefiner> refiner_owner;
    {
        std::lock_guard<std::mutex> lock(g_far_mutex);
        std::string messages;
        g_far_messages = &messages;
        Far::SetErrorCallback(far_error);
        Far::SetWarningCallback(far_warning);
        refiner_owner.reset(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(
            desc, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(type, sdc)));
        if (refiner_owner) {
            refiner_owner->RefineAdaptive(patch_options.GetRefineAdaptiveOptions());
            impl->patches.reset(Far::PatchTableFactory::Create(*refiner_owner, patch_options));
        }
        Far::SetErrorCallback(nullptr);
        Far::SetWarningCallback(nullptr);
        g_far_messages = nullptr;
        if (!refiner_owner || !impl->patches)
            fail(ErrorCode::invalid_topology,
                 "OpenSubdiv refuses the cage" + (messages.empty() ? std::string() : ": " + messages));
    }

    Far::PtexIndices ptex(*refiner_owner);
    impl->num_ptex = uint32_t(ptex.GetNumFaces());
    for (uint32_t f = 0; f < num_polygons; ++f)
        impl->ptex_base[f] = uint32_t(ptex.GetFaceId(int(f)));
    impl->patch_map = std::make_unique<Far::PatchMap>(*impl->patches);
    // Faces without a limit surface: holes, and boundary faces under boundary rule "none".
    for (uint32_t f = 0; f < num_polygons; ++f)
        for (uint32_t k = 0; k < impl->subfaces(f); ++k)
            if (!impl->patch_map->FindPatch(int(impl->ptex_base[f] + k), 0.5, 0.5)) impl->hole[f] = 1;

    // Points the patches use, in double: every refined vertex (adaptive patches sit on
    // refined levels), interpolated level by level, followed by the local end-cap points.
    const Far::TopologyRefiner& refiner = *refiner_owner;
    const auto* local = impl->patches->GetLocalPointStencilTable<double>();
    const size_t num_refined = size_t(refiner.GetNumVerticesTotal());
    const size_t num_local = local ? size_t(local->GetNumStencils()) : 0;
    impl->points.resize(num_refined + num_local);
    for (uint32_t v = 0; v < far_vertices; ++v)
        impl->points[v] = {cage.positions[v].x, cage.positions[v].y, cage.positions[v].z};
    Far::PrimvarRefinerReal<double> primvar(refiner);
    {
        Point3* src = impl->points.data();
        for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
            Point3* dst = src + refiner.GetLevel(level - 1).GetNumVertices();
            primvar.Interpolate(level, src, dst);
            src = dst;
        }
    }
    if (num_local) local->UpdateValues(impl->points.data(), impl->points.data() + num_refined);
    if (impl->uvs) {
        const auto* fvar = impl->patches->GetLocalPointFaceVaryingStencilTable<double>(0);
        size_t num_values = 0;
        for (int level = 0; level <= refiner.GetMaxLevel(); ++level)
            num_values += size_t(refiner.GetLevel(level).GetNumFVarValues(0));
        const size_t num_fvar_local = fvar ? size_t(fvar->GetNumStencils()) : 0;
        impl->uv_points.resize(num_values + num_fvar_local);
        for (size_t k = 0; k < far_uvs; ++k) impl->uv_points[k] = {cage.uvs[k].x, cage.uvs[k].y};
        Point2* src = impl->uv_points.data();
        for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
            Point2* dst = src + refiner.GetLevel(level - 1).GetNumFVarValues(0);
            primvar.InterpolateFaceVarying(level, src, dst, 0);
            src = dst;
        }
        if (num_fvar_local) fvar->UpdateValues(impl->uv_points.data(), impl->uv_points.data() + num_values);
    }
    return LimitSurface(std::move(impl));
}

void LimitSurface::validate(const FacePoint& p, size_t i) const {
    const Topology& t = *impl_->topology;
    auto fail = [&](const std::string& what) {
        throw Error(ErrorCode::invalid_argument,
                    "point " + std::to_string(i) + " (face " + std::to_string(p.face) + ", sub-face " +
                        std::to_string(p.sub) + ", u " + std::to_string(p.u) + ", v " +
                        std::to_string(p.v) + "): " + what);
    };
    if (p.face >= t.num_faces())
        fail("face is out of range (the cage has " + std::to_string(t.num_faces()) + " faces)");
    if (p.sub >= impl_->subfaces(p.face))
        fail("sub-face is out of range (face has " + std::to_string(impl_->subfaces(p.face)) + ")");
    if (!std::isfinite(p.u) || !std::isfinite(p.v)) fail("u and v must be finite");
    if (p.u < 0.0f || p.u > 1.0f || p.v < 0.0f || p.v > 1.0f) fail("u and v must be in [0, 1]");
    if (impl_->hole[p.face]) fail("the face is a hole");
}

PtexPoint LimitSurface::to_ptex(const FacePoint& p) const {
    if (impl_->is_span(p.face))
        throw Error(ErrorCode::invalid_argument,
                    "face " + std::to_string(p.face) +
                        " is a NURBS span face: it has no Ptex face (its (u, v) are the span's, "
                        "nurbs_model.hpp)");
    return {impl_->ptex_base[p.face] + (impl_->subfaces(p.face) > 1 ? p.sub : 0u), double(p.u),
            double(p.v)};
}

void LimitSurface::evaluate(Span<const FacePoint> points, LimitPoint* out) const {
    for (size_t i = 0; i < points.size(); ++i) validate(points[i], i);
    const Impl& m = *impl_;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                              if (m.is_span(points[i].face)) {
                                  out[i] = LimitPoint{};
                                  m.evaluate_span(points[i], out[i]);
                              } else {
                                  m.evaluate_polygon(to_ptex(points[i]),
                                                     m.subfaces(points[i].face) > 1, out[i]);
                              }
                          }
                      });
}

std::vector<LimitPoint> LimitSurface::evaluate(Span<const FacePoint> points) const {
    std::vector<LimitPoint> out(points.size());
    evaluate(points, out.data());
    return out;
}

void LimitSurface::evaluate_uv(Span<const FacePoint> points, glm::dvec2* uv, glm::dvec2* duv_du,
                               glm::dvec2* duv_dv) const {
    const Impl& m = *impl_;
    for (size_t i = 0; i < points.size(); ++i) {
        validate(points[i], i);
        if (!m.uvs && !m.is_span(points[i].face))
            throw Error(ErrorCode::invalid_argument, "the cage has no UVs");
    }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        double wp[kMaxPatchPoints], wu[kMaxPatchPoints], wv[kMaxPatchPoints];
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (m.is_span(points[i].face)) {  // the patch's exact texture coordinate
                const NurbsSpanFace& sf = m.nurbs->span_face(points[i].face);
                double pu, pv;
                const NurbsPatch& patch =
                    m.patch_at(points[i].face, points[i].u, points[i].v, pu, pv);
                glm::dvec2 du, dv;
                uv[i] = nurbs::evaluate_texture(patch, pu, pv, &du, &dv);
                if (duv_du) duv_du[i] = du * (sf.u1 - sf.u0);
                if (duv_dv) duv_dv[i] = dv * (sf.v1 - sf.v0);
                continue;
            }
            const PtexPoint q = to_ptex(points[i]);
            const Far::PatchTable::PatchHandle* h = m.patch_map->FindPatch(int(q.ptex_face), q.s, q.t);
            glm::dvec2 p(0.0), du(0.0), dv(0.0);
            if (h) {
                m.patches->EvaluateBasisFaceVarying(*h, q.s, q.t, wp, wu, wv, nullptr, nullptr, nullptr, 0);
                const Far::ConstIndexArray cvs = m.patches->GetPatchFVarValues(*h, 0);
                for (int k = 0; k < cvs.size(); ++k) {
                    const Point2& c = m.uv_points[size_t(cvs[k])];
                    const glm::dvec2 cv(c.u, c.v);
                    p += wp[k] * cv;
                    du += wu[k] * cv;
                    dv += wv[k] * cv;
                }
            }
            if (m.subfaces(points[i].face) > 1) {  // as in evaluate(): per sub-face (u, v)
                du *= 0.5;
                dv *= 0.5;
            }
            uv[i] = p;
            if (duv_du) duv_du[i] = du;
            if (duv_dv) duv_dv[i] = dv;
        }
    });
}

std::vector<glm::vec3> LimitSurface::color_positions(const ColorLayout& layout) const {
    impl_->check_layout(layout);
    std::vector<glm::vec3> out(layout.num_colors());
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, out.size(), kPositionGrain),
                      [&](const tbb::blocked_range<uint64_t>& r) {
                          positions_unchecked(layout, r.begin(), r.end(), out.data() + r.begin());
                      });
    return out;
}

void LimitSurface::color_positions(const ColorLayout& layout, uint64_t begin, uint64_t end,
                                   glm::vec3* out) const {
    impl_->check_layout(layout);
    if (begin > end || end > layout.num_colors())
        throw Error(ErrorCode::invalid_argument,
                    "colors [" + std::to_string(begin) + ", " + std::to_string(end) +
                        ") are outside the layout's " + std::to_string(layout.num_colors()));
    positions_unchecked(layout, begin, end, out);
}

void LimitSurface::positions_unchecked(const ColorLayout& layout, uint64_t begin, uint64_t end,
                                       glm::vec3* out) const {
    const Impl& m = *impl_;
    const Topology& t = layout.topology();
    for (uint64_t i = begin; i < end; ++i) {
        const ColorSite s = layout.locate(i);
        // A point on a face that is not a hole, preferring the lowest face index.
        FacePoint p{kInvalidIndex, 0, 0.0f, 0.0f};
        if (s.kind == SiteKind::vertex) {
            for (const FaceCorner& fc : t.vertex_faces(s.element))
                if (!m.hole[fc.face]) { p = layout.corner_point(fc.face, fc.corner); break; }
        } else if (s.kind == SiteKind::edge) {
            for (const FaceCorner& fc : t.edge_faces(s.element))
                if (!m.hole[fc.face]) {
                    p = layout.edge_point(fc.face, fc.corner, s.i, layout.edge_resolution(s.element));
                    break;
                }
        } else if (!m.hole[s.element]) {
            p = layout.site_point(s);
        }
        glm::vec3& o = out[i - begin];
        if (p.face != kInvalidIndex) {  // on the surface
            validate(p, i);
            LimitPoint limit{};
            if (m.is_span(p.face)) {
                m.evaluate_span(p, limit);
            } else {
                m.evaluate_polygon(to_ptex(p), m.subfaces(p.face) > 1, limit);
            }
            o = glm::vec3(limit.position);
            continue;
        }
        // Only on holes, or an unused vertex (whose index is its vertex).
        p = layout.site_point(s);
        o = p.face == kInvalidIndex ? m.cage_positions[i]
                                    : cage_position(m.cage_geometry, layout, p);
    }
}

void LimitSurface::fill(MeshColors& colors, const FillFunction& fn,
                        const ProgressFunction& progress) const {
    const ColorLayout& layout = colors.layout();
    impl_->check_layout(layout);
    fill_from_positions(
        colors,
        [&](uint64_t begin, uint64_t end, glm::vec3* out) {
            positions_unchecked(layout, begin, end, out);
        },
        fn, progress);
}

}  // namespace meshcolors::subdiv
