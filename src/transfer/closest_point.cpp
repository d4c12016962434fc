#include "closest_point.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "meshcolors/core/error.hpp"

namespace meshcolors::transfer::detail {

double closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                 const glm::dvec3& c, double& s, double& t) {
    // Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi regions of the corners and
    // edges, then the face.
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    auto result = [&](double ss, double tt) {
        s = ss;
        t = tt;
        const glm::dvec3 d = a + ss * ab + tt * ac - p;
        return glm::dot(d, d);
    };
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return result(0.0, 0.0);
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return result(1.0, 0.0);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) return result(d1 / (d1 - d3), 0.0);
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return result(0.0, 1.0);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) return result(0.0, d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return result(1.0 - w, w);
    }
    const double sum = va + vb + vc;
    if (!(std::abs(sum) > 0.0)) {
        // Degenerate (collinear) triangle: the best of its three edges.
        double best = result(0.0, 0.0), bs = 0.0, bt = 0.0;
        auto segment = [&](const glm::dvec3& x, const glm::dvec3& y, double& f) {
            const glm::dvec3 xy = y - x;
            const double l2 = glm::dot(xy, xy);
            f = l2 > 0.0 ? std::clamp(glm::dot(p - x, xy) / l2, 0.0, 1.0) : 0.0;
            const glm::dvec3 d = x + f * xy - p;
            return glm::dot(d, d);
        };
        double f;
        double d = segment(a, b, f);
        if (d < best) best = d, bs = f, bt = 0.0;
        d = segment(a, c, f);
        if (d < best) best = d, bs = 0.0, bt = f;
        d = segment(b, c, f);
        if (d < best) best = d, bs = 1.0 - f, bt = f;
        return result(bs, bt);
    }
    return result(vb / sum, vc / sum);
}

namespace {

struct Query {
    const glm::vec3* vertices;
    const uint32_t* indices;
    const uint32_t* groups;
    glm::dvec3 p;
    int wanted;
    int count = 0;
    ClosestPointIndex::Hit best[ClosestPointIndex::kMaxCandidates];
};

bool before(const ClosestPointIndex::Hit& a, const ClosestPointIndex::Hit& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.triangle < b.triangle);
}

// Keeps the `wanted` best hits of distinct groups, sorted; the query radius shrinks to the
// worst of them once there are enough.
bool query_triangle(RTCPointQueryFunctionArguments* args) {
    Query& q = *static_cast<Query*>(args->userPtr);
    const uint32_t tri = args->primID;
    const uint32_t* ix = q.indices + size_t(tri) * 3;
    ClosestPointIndex::Hit h;
    h.triangle = tri;
    h.distance2 =
        closest_point_on_triangle(q.p, glm::dvec3(q.vertices[ix[0]]), glm::dvec3(q.vertices[ix[1]]),
                                  glm::dvec3(q.vertices[ix[2]]), h.s, h.t);
    if (h.distance2 > double(args->query->radius) * double(args->query->radius)) return false;
    const uint32_t group = q.groups[tri];
    int same = -1;
    for (int i = 0; i < q.count; ++i)
        if (q.groups[q.best[i].triangle] == group) same = i;
    if (same >= 0) {
        if (!before(h, q.best[same])) return false;
        q.best[same] = h;
    } else if (q.count < q.wanted) {
        q.best[q.count++] = h;
    } else if (before(h, q.best[q.count - 1])) {
        q.best[q.count - 1] = h;
    } else {
        return false;
    }
    std::sort(q.best, q.best + q.count, before);
    if (q.count < q.wanted) return false;
    // A little above the worst kept distance, so that ties are still visited.
    const float r = float(std::sqrt(q.best[q.count - 1].distance2)) * 1.0001f + 1e-30f;
    if (r < args->query->radius) {
        args->query->radius = r;
        return true;
    }
    return false;
}

void embree_error(void*, RTCError, const char*) {}

}  // namespace

ClosestPointIndex::ClosestPointIndex(std::vector<glm::vec3> vertices, std::vector<uint32_t> indices,
                                     std::vector<uint32_t> groups)
    : vertices_(std::move(vertices)), indices_(std::move(indices)), groups_(std::move(groups)) {
    if (indices_.empty())
        throw Error(ErrorCode::invalid_argument, "the old surface has no triangles to match");
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw Error(ErrorCode::backend, "cannot create an Embree device");
    device_ = device;
    rtcSetDeviceErrorFunction(device, embree_error, nullptr);
    RTCScene scene = rtcNewScene(device);
    scene_ = scene;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree may read 16 bytes at the last vertex: pad the copy by one.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          vertices_.size() + 1));
    auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), num_triangles()));
    if (!v || !ix) {
        rtcReleaseGeometry(geom);
        throw Error(ErrorCode::backend, "Embree cannot allocate the seed tessellation (" +
                                            std::to_string(num_triangles()) + " triangles)");
    }
    for (size_t i = 0; i < vertices_.size(); ++i)
        for (int c = 0; c < 3; ++c) v[i * 3 + c] = vertices_[i][c];
    for (int c = 0; c < 3; ++c) v[vertices_.size() * 3 + c] = 0.0f;
    std::copy(indices_.begin(), indices_.end(), ix);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    const RTCError code = rtcGetDeviceError(device);
    if (code != RTC_ERROR_NONE)
        throw Error(ErrorCode::backend,
                    "Embree error " + std::to_string(int(code)) + " building the seed index");
}

ClosestPointIndex::~ClosestPointIndex() {
    if (scene_) rtcReleaseScene(static_cast<RTCScene>(scene_));
    if (device_) rtcReleaseDevice(static_cast<RTCDevice>(device_));
}

int ClosestPointIndex::closest(const glm::vec3& p, Hit* out, int count, float radius) const {
    Query q;
    q.vertices = vertices_.data();
    q.indices = indices_.data();
    q.groups = groups_.data();
    q.p = glm::dvec3(p);
    q.wanted = std::clamp(count, 1, kMaxCandidates);
    RTCPointQuery query;
    query.x = p.x;
    query.y = p.y;
    query.z = p.z;
    query.time = 0.0f;
    query.radius = radius;  // shrinks to the worst kept candidate once there are enough
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(static_cast<RTCScene>(scene_), &query, &context, query_triangle, &q);
    std::copy(q.best, q.best + q.count, out);
    return q.count;
}

}  // namespace meshcolors::transfer::detail
