// Embree scenes of limit surfaces: subdivision geometry for Catmull-Clark, triangle grids
// for the other schemes, and the canonical displacement callback (scene.hpp).

#include "meshcolors/rt/scene.hpp"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "grid_points.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::rt {
namespace {

constexpr uint32_t kMaxEmbreeFaceSize = 15;
// What Embree's subdivision geometry takes (docs/performance.md, "A billion colors"):
// renders of closed quad tori of 65,536 and 262,144 faces at levels 2 to 32 grow by 29-32
// bytes of peak RSS per tessellated grid point, and by about 1.3 kB per face beside them;
// on 1,048,576 faces at level 16 (303M points) Embree ran out of a 12 GiB address space
// with 10.5 GB resident, so what it maps is more: the estimate takes 48 bytes a point.
constexpr uint64_t kEmbreeSubdivisionBytesPerFace = 1280;
constexpr uint64_t kEmbreeSubdivisionBytesPerPoint = 48;
constexpr float kEmbreeInfiniteSharpness = std::numeric_limits<float>::infinity();
// OpenSubdiv treats sharpness >= 10 as infinitely sharp.
constexpr float kOsdInfiniteSharpness = 10.0f;

float embree_sharpness(float s) {
    return s >= kOsdInfiniteSharpness ? kEmbreeInfiniteSharpness : s;
}

RTCSubdivisionMode embree_mode(subdiv::BoundaryRule rule) {
    switch (rule) {
        case subdiv::BoundaryRule::none:
            return RTC_SUBDIVISION_MODE_NO_BOUNDARY;
        case subdiv::BoundaryRule::edge_and_corner:
            return RTC_SUBDIVISION_MODE_PIN_CORNERS;
        default:
            return RTC_SUBDIVISION_MODE_SMOOTH_BOUNDARY;
    }
}

uint32_t snap(float x, uint32_t n) {
    const long k = std::lround(double(x) * double(n));
    return uint32_t(std::clamp<long>(k, 0, long(n)));
}

}  // namespace

FacePoint embree_face_point(uint32_t face_size, uint32_t face, float u, float v) {
    FacePoint p;
    p.face = face;
    if (face_size == 4) {
        p.u = std::clamp(u, 0.0f, 1.0f);
        p.v = std::clamp(v, 0.0f, 1.0f);
        return p;
    }
    const float l = std::floor(0.5f * u), h = std::floor(0.5f * v);
    const uint32_t sub = uint32_t(std::max(0.0f, 4.0f * h + l));
    p.sub = std::min(sub, face_size - 1);
    p.u = std::clamp(u - 2.0f * l - 0.5f, 0.0f, 1.0f);
    p.v = std::clamp(v - 2.0f * h - 0.5f, 0.0f, 1.0f);
    return p;
}

struct Scene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    const subdiv::LimitSurface* surface = nullptr;
    std::shared_ptr<const Topology> topology;
    ColorLayout layout;  // resolution 1: face shapes and edge points for GridPoints
    std::unique_ptr<GridPoints> grid;
    SceneOptions options;
    uint32_t level = 0;
    bool subdivision = false;
    double orientation = 1.0;  // -1 when the cage's faces wind clockwise seen from outside
    glm::dvec3 box_min{0.0}, box_max{0.0};
    SceneStats stats;
    // Triangle grids: the face point of every vertex, three vertices per triangle.
    std::vector<FacePoint> grid_points;
    std::vector<uint32_t> grid_triangles;
    std::atomic<uint64_t> displaced{0};
    std::mutex error_mutex;
    std::string error;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }

    void record_error(const std::string& message) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = message;
    }
    void check(const char* what) {
        const RTCError code = rtcGetDeviceError(device);
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty() && code != RTC_ERROR_NONE)
            error = std::string("Embree error ") + std::to_string(int(code));
        if (!error.empty()) throw Error(ErrorCode::backend, std::string(what) + ": " + error);
    }

    // Grid points to displace: each point's own face point (for d; on the canonical
    // edge-parameter grid, GridPoints::own), canonical point (for the position)
    // and, on cage vertices and edges, the points of every face sharing it
    // (for the normal).
    struct Batch {
        std::vector<FacePoint> own, canonical, shared;
        std::vector<uint32_t> shared_begin;  // own.size() + 1 offsets into shared
        std::vector<subdiv::LimitPoint> limit, shared_limit;
        std::vector<float> d;
        void clear() {
            own.clear();
            canonical.clear();
            shared.clear();
            shared_begin.assign(1, 0);
        }
    };

    // A point that is not on a face lattice (a vertex of a trimmed CAD patch's render
    // triangulation, io/cad.hpp): evaluated where it is, with its own face's normal.
    void add_free_point(Batch& b, const FacePoint& p) const {
        b.own.push_back(p);
        b.canonical.push_back(p);
        b.shared_begin.push_back(uint32_t(b.shared.size()));
    }

    void add_point(Batch& b, uint32_t f, uint32_t sub, uint32_t i, uint32_t j, uint32_t n) const {
        if (!options.canonical_borders) {
            b.own.push_back(grid->own(f, sub, i, j, n));
            b.canonical.push_back(b.own.back());
            b.shared_begin.push_back(uint32_t(b.shared.size()));
            return;
        }
        b.own.push_back(grid->own(f, sub, i, j, n));
        b.canonical.push_back(grid->canonical(f, sub, i, j, n));
        // Every face around the point, whatever the valence (the batch's vectors are reused,
        // so this allocates only while they grow); holes take no part in the normal.
        const size_t first = b.shared.size();
        grid->shared_points(f, sub, i, j, n, b.shared);
        b.shared.erase(
            std::remove_if(b.shared.begin() + first, b.shared.end(),
                           [this](const FacePoint& p) { return surface->is_hole(p.face); }),
            b.shared.end());
        b.shared_begin.push_back(uint32_t(b.shared.size()));
    }

    // Limit position at the canonical point, moved by scale * d(own point) along the
    // normal: the canonical point's, or on cage vertices and edges the normalised sum of
    // the normals of every face there (the same from every side; between the faces where
    // the normal jumps).
    void displace(Batch& b, glm::dvec3* out) const {
        const size_t count = b.own.size();
        b.limit.resize(count);
        surface->evaluate(b.canonical, b.limit.data());
        b.shared_limit.resize(b.shared.size());
        if (!b.shared.empty()) surface->evaluate(b.shared, b.shared_limit.data());
        b.d.assign(count, 0.0f);
        if (options.displacement) options.displacement->evaluate(b.own, b.d.data());
        const double scale = options.displacement ? options.displacement_scale : 0.0;
        for (size_t k = 0; k < count; ++k) {
            glm::dvec3 normal = b.limit[k].normal;
            if (b.shared_begin[k + 1] > b.shared_begin[k]) {
                glm::dvec3 sum(0.0);
                for (uint32_t s = b.shared_begin[k]; s < b.shared_begin[k + 1]; ++s)
                    sum += b.shared_limit[s].normal;
                const double len = glm::length(sum);
                if (len > 0.0) normal = sum / len;
            }
            out[k] = b.limit[k].position + normal * (scale * double(b.d[k]));
        }
    }
};

namespace {

void embree_error(void* user, RTCError code, const char* message) {
    static_cast<Scene::Impl*>(user)->record_error(std::string(message ? message : "") + " (code " +
                                                  std::to_string(int(code)) + ")");
}

void displacement_callback(const RTCDisplacementFunctionNArguments* args) {
    auto* m = static_cast<Scene::Impl*>(args->geometryUserPtr);
    const uint32_t f = args->primID;
    if (m->surface->is_hole(f)) return;
    const uint32_t size = m->topology->face_size(f);
    const uint32_t n = size == 4 ? m->level : m->level / 2;
    thread_local Scene::Impl::Batch batch;
    thread_local std::vector<glm::dvec3> positions;
    const size_t count = args->N;
    batch.clear();
    positions.resize(count);
    for (size_t k = 0; k < count; ++k) {
        const FacePoint q = embree_face_point(size, f, args->u[k], args->v[k]);
        m->add_point(batch, f, q.sub, snap(q.u, n), snap(q.v, n), n);
    }
    try {
        m->displace(batch, positions.data());
    } catch (const std::exception& e) {
        m->record_error(std::string("displacement of face ") + std::to_string(f) + ": " + e.what());
        return;
    }
    for (size_t k = 0; k < count; ++k) {
        args->P_x[k] = float(positions[k].x);
        args->P_y[k] = float(positions[k].y);
        args->P_z[k] = float(positions[k].z);
    }
    m->displaced.fetch_add(count, std::memory_order_relaxed);
}

template <typename T>
T* new_buffer(RTCGeometry g, RTCBufferType type, unsigned slot, RTCFormat format, size_t count) {
    return static_cast<T*>(rtcSetNewGeometryBuffer(g, type, slot, format, sizeof(T), count));
}

}  // namespace

namespace {

double signed_volume(const Cage& cage) {
    double volume = 0.0;
    uint32_t offset = 0;
    for (uint32_t f = 0; f < cage.num_faces(); ++f) {
        const uint32_t n = cage.face_sizes[f];
        const glm::dvec3 a(cage.positions[cage.face_vertices[offset]]);
        for (uint32_t k = 1; k + 1 < n; ++k) {
            const glm::dvec3 b(cage.positions[cage.face_vertices[offset + k]]);
            const glm::dvec3 c(cage.positions[cage.face_vertices[offset + k + 1]]);
            volume += glm::dot(a, glm::cross(b, c));
        }
        offset += n;
    }
    return volume;
}

}  // namespace

double cage_orientation(const Cage& cage) { return signed_volume(cage) < 0.0 ? -1.0 : 1.0; }

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

glm::dvec3 Scene::box_min() const { return impl_->box_min; }
glm::dvec3 Scene::box_max() const { return impl_->box_max; }
const subdiv::LimitSurface& Scene::surface() const { return *impl_->surface; }
const SceneStats& Scene::stats() const { return impl_->stats; }
bool Scene::is_displaced() const { return impl_->options.displacement != nullptr; }
double Scene::orientation() const { return impl_->orientation; }

Scene Scene::build(const Cage& cage, const subdiv::LimitSurface& surface,
                   const SceneOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const std::string name = cage.name.empty() ? std::string("cage") : cage.name;
    if (options.tessellation_level < 1 || options.tessellation_level > 256)
        throw Error(ErrorCode::invalid_argument, "tessellation level " +
                                                     std::to_string(options.tessellation_level) +
                                                     " is outside [1, 256]");
    if (options.displacement && !std::isfinite(options.displacement_scale))
        throw Error(ErrorCode::invalid_argument, "displacement scale is not finite");
    auto m = std::make_unique<Impl>();
    m->surface = &surface;
    m->topology = surface.topology();
    m->options = options;
    m->level = options.tessellation_level + (options.tessellation_level & 1u);
    m->layout = ColorLayout::uniform(m->topology, 1, Positioning::quad, surface.division());
    m->grid = std::make_unique<GridPoints>(m->layout);
    m->orientation = cage_orientation(cage);
    const Topology& topo = *m->topology;
    if (cage.num_vertices() != topo.num_vertices() || cage.num_faces() != topo.num_faces())
        throw Error(ErrorCode::invalid_argument,
                    name + ": the surface was built from another cage");
    m->box_min = glm::dvec3(std::numeric_limits<double>::infinity());
    m->box_max = -m->box_min;
    for (const glm::vec3& p : cage.positions) {
        m->box_min = glm::min(m->box_min, glm::dvec3(p));
        m->box_max = glm::max(m->box_max, glm::dvec3(p));
    }
    if (cage.positions.empty()) m->box_min = m->box_max = glm::dvec3(0.0);

    m->device = rtcNewDevice(nullptr);
    if (!m->device) throw Error(ErrorCode::backend, "cannot create an Embree device");
    rtcSetDeviceErrorFunction(m->device, embree_error, m.get());
    m->scene = rtcNewScene(m->device);
    rtcSetSceneBuildQuality(m->scene, RTC_BUILD_QUALITY_MEDIUM);
    // Robust mode: watertight ray-triangle tests, so that rays cannot slip between two
    // triangles that share an edge bit for bit (the crack test depends on it).
    rtcSetSceneFlags(m->scene, RTC_SCENE_FLAG_ROBUST);

    // NURBS span faces are not Catmull-Clark patches: triangle grids of their exact points.
    m->subdivision = surface.scheme() == subdiv::Scheme::catmark && options.embree_subdivision &&
                     !surface.has_span_faces();
    const uint32_t num_faces = topo.num_faces();
    RTCGeometry g = nullptr;
    if (m->subdivision) {
        for (uint32_t f = 0; f < num_faces; ++f)
            if (topo.face_size(f) > kMaxEmbreeFaceSize)
                throw Error(ErrorCode::unsupported,
                            name + ": face " + std::to_string(f) + " has " +
                                std::to_string(topo.face_size(f)) +
                                " corners; Embree subdivision takes at most 15");
        // Embree tessellates every face into grids as it builds the scene: (L + 1)^2 points
        // per quad, (L/2 + 1)^2 per sub-face of another face.
        uint64_t grid_points = 0;
        for (uint32_t f = 0; f < num_faces; ++f) {
            const uint64_t n = topo.face_size(f) == 4 ? m->level : m->level / 2;
            grid_points += (topo.face_size(f) == 4 ? 1 : topo.face_size(f)) * (n + 1) * (n + 1);
        }
        check_memory(name + ": Embree subdivision scene of " + std::to_string(num_faces) +
                         " faces and " + std::to_string(grid_points) +
                         " grid points (tessellation level " + std::to_string(m->level) + ")",
                     num_faces * kEmbreeSubdivisionBytesPerFace +
                         grid_points * kEmbreeSubdivisionBytesPerPoint);
        g = rtcNewGeometry(m->device, RTC_GEOMETRY_TYPE_SUBDIVISION);
        // rtcInterpolate wants a 16-byte stride: pad every vertex to 4 floats.
        auto* v4 = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 4 * sizeof(float),
                                                               cage.num_vertices()));
        for (uint32_t i = 0; i < cage.num_vertices(); ++i) {
            v4[4 * i + 0] = cage.positions[i].x;
            v4[4 * i + 1] = cage.positions[i].y;
            v4[4 * i + 2] = cage.positions[i].z;
            v4[4 * i + 3] = 0.0f;
        }
        auto* faces = new_buffer<uint32_t>(g, RTC_BUFFER_TYPE_FACE, 0, RTC_FORMAT_UINT, num_faces);
        auto* indices =
            new_buffer<uint32_t>(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, topo.num_corners());
        auto* levels =
            new_buffer<float>(g, RTC_BUFFER_TYPE_LEVEL, 0, RTC_FORMAT_FLOAT, topo.num_corners());
        for (uint32_t f = 0; f < num_faces; ++f) faces[f] = topo.face_size(f);
        for (uint32_t c = 0; c < topo.num_corners(); ++c) {
            indices[c] = topo.corner_vertices()[c];
            levels[c] = float(m->level);  // the same on both sides of every edge
        }
        const subdiv::SubdivisionRules& rules = surface.rules();
        if (!rules.creases.empty()) {
            auto* ci = static_cast<uint32_t*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_EDGE_CREASE_INDEX, 0, RTC_FORMAT_UINT2,
                                        2 * sizeof(uint32_t), rules.creases.size()));
            auto* cw = new_buffer<float>(g, RTC_BUFFER_TYPE_EDGE_CREASE_WEIGHT, 0, RTC_FORMAT_FLOAT,
                                         rules.creases.size());
            for (size_t k = 0; k < rules.creases.size(); ++k) {
                ci[2 * k] = rules.creases[k].v0;
                ci[2 * k + 1] = rules.creases[k].v1;
                cw[k] = embree_sharpness(rules.creases[k].sharpness);
            }
        }
        if (!rules.corners.empty()) {
            auto* vi = new_buffer<uint32_t>(g, RTC_BUFFER_TYPE_VERTEX_CREASE_INDEX, 0,
                                            RTC_FORMAT_UINT, rules.corners.size());
            auto* vw = new_buffer<float>(g, RTC_BUFFER_TYPE_VERTEX_CREASE_WEIGHT, 0,
                                         RTC_FORMAT_FLOAT, rules.corners.size());
            for (size_t k = 0; k < rules.corners.size(); ++k) {
                vi[k] = rules.corners[k].vertex;
                vw[k] = embree_sharpness(rules.corners[k].sharpness);
            }
        }
        if (!rules.holes.empty()) {
            auto* h = new_buffer<uint32_t>(g, RTC_BUFFER_TYPE_HOLE, 0, RTC_FORMAT_UINT,
                                           rules.holes.size());
            std::copy(rules.holes.begin(), rules.holes.end(), h);
        }
        rtcSetGeometrySubdivisionMode(g, 0, embree_mode(rules.boundary));
        if (options.displacement || options.exact_limit) {
            rtcSetGeometryUserData(g, m.get());
            rtcSetGeometryDisplacementFunction(g, displacement_callback);
        }
    } else {
        // One independent grid per face (per sub-face of a divided face); the span faces of
        // trimmed CAD patches are drawn through the patch's render triangulation instead.
        // Every face's points and triangles are counted first, so that the faces can be
        // written and displaced in parallel, each at its own offsets: the same bytes for
        // any number of threads.
        std::vector<uint32_t>& tris = m->grid_triangles;
        std::vector<FacePoint>& own = m->grid_points;
        const NurbsModel* nurbs = cage.nurbs.get();
        auto grid_level = [&](uint32_t f) {
            return m->layout.face_shape(f) == FaceShape::divided ? m->level / 2 : m->level;
        };
        std::vector<uint64_t> first_point(size_t(num_faces) + 1, 0);
        std::vector<uint64_t> first_index(size_t(num_faces) + 1, 0);
        for (uint32_t f = 0; f < num_faces; ++f) {
            uint64_t points = 0, indices = 0;
            // Trimmed patches' span faces are drawn below, through their render triangulation.
            if (!surface.is_hole(f) && !(nurbs != nullptr && nurbs->in_trimmed_patch(f))) {
                const uint64_t n = grid_level(f), subs = m->layout.num_subfaces(f);
                const bool triangle = m->grid->is_triangle(f);
                points = subs * (triangle ? (n + 1) * (n + 2) / 2 : (n + 1) * (n + 1));
                indices = subs * 3 * (triangle ? n * n : 2 * n * n);
            }
            first_point[f + 1] = first_point[f] + points;
            first_index[f + 1] = first_index[f] + indices;
        }
        uint64_t free_points = 0, free_indices = 0;
        for (uint32_t p = 0; nurbs != nullptr && p < nurbs->patches.size(); ++p) {
            if (const NurbsRenderMesh* trimmed = nurbs->render_mesh(p)) {
                free_points += trimmed->points.size();
                free_indices += trimmed->triangles.size();
            }
        }
        const uint64_t grid_points = first_point[num_faces], grid_indices = first_index[num_faces];
        const uint64_t total_points = grid_points + free_points;
        const uint64_t total_indices = grid_indices + free_indices;
        if (total_points >= (uint64_t(1) << 32) || total_indices / 3 >= (uint64_t(1) << 32))
            throw Error(ErrorCode::invalid_argument,
                        name + ": tessellation too large; lower the tessellation level");
        // Face points, positions and Embree's copies (vertices padded to 16 bytes,
        // indices), and Embree's BVH over the triangles (about 96 bytes each, measured).
        check_memory(name + ": Embree scene of " + std::to_string(total_points) + " points and " +
                         std::to_string(total_indices / 3) + " triangles (tessellation level " +
                         std::to_string(m->level) + ")",
                     total_points * (sizeof(FacePoint) + sizeof(glm::dvec3) + 4 * sizeof(float)) +
                         total_indices * 2 * sizeof(uint32_t) + total_indices / 3 * 96);
        own.resize(total_points);
        tris.resize(total_indices);
        std::vector<glm::dvec3> positions(total_points);
        auto write_faces = [&](uint32_t f0, uint32_t f1) {
            for (uint32_t f = f0; f < f1; ++f) {
                if (first_point[f + 1] == first_point[f]) continue;
                const bool triangle = m->grid->is_triangle(f);
                const uint32_t n = grid_level(f);
                uint32_t* t = tris.data() + first_index[f];
                uint64_t next = first_point[f];
                for (uint32_t s = 0; s < m->layout.num_subfaces(f); ++s) {
                    const uint32_t first = uint32_t(next);
                    for (uint32_t j = 0; j <= n; ++j)
                        for (uint32_t i = 0; i <= (triangle ? n - j : n); ++i)
                            own[next++] = m->grid->own(f, s, i, j, n);
                    // Point (i, j) of the sub-face's grid; triangles keep i + j <= n.
                    auto at = [&](uint32_t i, uint32_t j) {
                        return triangle ? first + j * (n + 1) - j * (j - 1) / 2 + i
                                        : first + j * (n + 1) + i;
                    };
                    auto put = [&](uint32_t x, uint32_t y, uint32_t z) {
                        t[0] = x;
                        t[1] = y;
                        t[2] = z;
                        t += 3;
                    };
                    for (uint32_t j = 0; j < n; ++j)
                        for (uint32_t i = 0; i < n; ++i) {
                            const uint32_t a = at(i, j), b = at(i + 1, j), d = at(i, j + 1);
                            if (triangle) {
                                if (i + j + 1 > n) continue;
                                put(a, b, d);
                                if (i + j + 2 <= n) put(b, at(i + 1, j + 1), d);
                            } else {
                                const uint32_t c = at(i + 1, j + 1);
                                put(a, b, c);
                                put(a, c, d);
                            }
                        }
                }
                // Displaced where the face's batch puts them (each point on its own).
                Impl::Batch batch;
                batch.clear();
                for (uint32_t s = 0; s < m->layout.num_subfaces(f); ++s)
                    for (uint32_t j = 0; j <= n; ++j)
                        for (uint32_t i = 0; i <= (triangle ? n - j : n); ++i)
                            m->add_point(batch, f, s, i, j, n);
                m->displace(batch, positions.data() + first_point[f]);
            }
        };
        // Steps of faces (progress between them), each on TBB.
        constexpr uint32_t kFacesPerStep = 1u << 14;
        const uint64_t steps = (uint64_t(num_faces) + kFacesPerStep - 1) / kFacesPerStep;
        for (uint64_t step = 0; step < steps; ++step) {
            const uint32_t f0 = uint32_t(step * kFacesPerStep);
            const uint32_t f1 =
                uint32_t(std::min<uint64_t>(num_faces, f0 + uint64_t(kFacesPerStep)));
            tbb::parallel_for(
                tbb::blocked_range<uint32_t>(f0, f1, 16),
                [&](const tbb::blocked_range<uint32_t>& r) { write_faces(r.begin(), r.end()); });
            if (options.progress && !options.progress(f1, uint64_t(num_faces) + 1))
                throw Error(ErrorCode::cancelled, name + ": scene build cancelled");
        }
        // Trimmed CAD patches: every vertex a face point of one of the patch's span faces,
        // every triangle within one span face (so hits map back through its vertices).
        uint64_t next_point = grid_points, next_index = grid_indices;
        for (uint32_t p = 0; nurbs != nullptr && p < nurbs->patches.size(); ++p) {
            const NurbsRenderMesh* trimmed = nurbs->render_mesh(p);
            if (trimmed == nullptr) continue;
            const uint64_t first = next_point;
            for (const FacePoint& point : trimmed->points) own[next_point++] = point;
            for (uint32_t index : trimmed->triangles) tris[next_index++] = uint32_t(first + index);
        }
        tbb::parallel_for(tbb::blocked_range<uint64_t>(grid_points, total_points, 4096),
                          [&](const tbb::blocked_range<uint64_t>& r) {
                              Impl::Batch batch;
                              batch.clear();
                              for (uint64_t k = r.begin(); k != r.end(); ++k)
                                  m->add_free_point(batch, own[k]);
                              m->displace(batch, positions.data() + r.begin());
                          });
        g = rtcNewGeometry(m->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v4 = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 4 * sizeof(float), positions.size()));
        tbb::parallel_for(tbb::blocked_range<size_t>(0, positions.size(), 1u << 16),
                          [&](const tbb::blocked_range<size_t>& r) {
                              for (size_t i = r.begin(); i != r.end(); ++i) {
                                  v4[4 * i + 0] = float(positions[i].x);
                                  v4[4 * i + 1] = float(positions[i].y);
                                  v4[4 * i + 2] = float(positions[i].z);
                                  v4[4 * i + 3] = 0.0f;
                              }
                          });
        std::vector<glm::dvec3>().swap(positions);  // before Embree builds its BVH
        auto* t3 = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), tris.size() / 3));
        std::copy(tris.begin(), tris.end(), t3);
        m->stats.grid_vertices = own.size();
    }
    m->check((name + ": Embree geometry").c_str());
    rtcCommitGeometry(g);
    rtcAttachGeometry(m->scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(m->scene);
    m->check((name + ": Embree scene build").c_str());
    if (options.progress && !options.progress(uint64_t(num_faces) + 1, uint64_t(num_faces) + 1))
        throw Error(ErrorCode::cancelled, name + ": scene build cancelled");
    m->stats.embree_subdivision = m->subdivision;
    m->stats.tessellation_level = m->level;
    m->stats.displaced_points = m->displaced.load();
    m->stats.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return Scene(std::move(m));
}

Hit Scene::intersect(const glm::dvec3& origin, const glm::dvec3& direction, double t_min,
                     double t_max) const {
    const Impl& m = *impl_;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = float(origin.x);
    rh.ray.org_y = float(origin.y);
    rh.ray.org_z = float(origin.z);
    rh.ray.dir_x = float(direction.x);
    rh.ray.dir_y = float(direction.y);
    rh.ray.dir_z = float(direction.z);
    rh.ray.tnear = float(t_min);
    rh.ray.tfar = float(std::min(t_max, double(std::numeric_limits<float>::max())));
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m.scene, &context, &rh);
    Hit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.hit = true;
    hit.t = double(rh.ray.tfar);
    hit.position = origin + hit.t * direction;
    glm::dvec3 ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    if (m.subdivision) {
        hit.point = embree_face_point(m.topology->face_size(rh.hit.primID), rh.hit.primID, rh.hit.u,
                                      rh.hit.v);
    } else {
        const uint32_t* t = &m.grid_triangles[size_t(rh.hit.primID) * 3];
        const FacePoint& a = m.grid_points[t[0]];
        const FacePoint& b = m.grid_points[t[1]];
        const FacePoint& c = m.grid_points[t[2]];
        const float w0 = 1.0f - rh.hit.u - rh.hit.v;
        hit.point = a;
        hit.point.u = std::clamp(w0 * a.u + rh.hit.u * b.u + rh.hit.v * c.u, 0.0f, 1.0f);
        hit.point.v = std::clamp(w0 * a.v + rh.hit.u * b.v + rh.hit.v * c.v, 0.0f, 1.0f);
        if (m.grid->is_triangle(a.face) && hit.point.u + hit.point.v > 1.0f) {
            const float s = hit.point.u + hit.point.v;
            hit.point.u /= s;
            hit.point.v /= s;
        }
    }
    const double len = glm::length(ng);
    hit.normal = len > 0.0 ? ng * (m.orientation / len) : glm::dvec3(0.0);
    hit.front_face = glm::dot(hit.normal, direction) < 0.0;
    return hit;
}

}  // namespace meshcolors::rt
