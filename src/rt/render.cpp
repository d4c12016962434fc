// Tiled, multithreaded primary-ray renders (render.hpp).

#include "meshcolors/rt/render.hpp"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <mutex>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::rt {
namespace {

// Derivative of the hit's face parameters along one image axis: the neighbouring pixel's
// ray meets the tangent plane at P + dP; (du, dv) solves [dPdu dPdv] (du, dv) = dP in the
// least-squares sense.
glm::dvec2 param_differential(const subdiv::LimitPoint& lp, const glm::dvec3& normal,
                              const glm::dvec3& eye, const glm::dvec3& neighbour_dir,
                              const glm::dvec3& position) {
    const double denom = glm::dot(normal, neighbour_dir);
    if (std::abs(denom) < 1e-12) return glm::dvec2(0.0);
    const double t = glm::dot(normal, position - eye) / denom;
    const glm::dvec3 dp = eye + t * neighbour_dir - position;
    const double a = glm::dot(lp.du, lp.du), b = glm::dot(lp.du, lp.dv), c = glm::dot(lp.dv, lp.dv);
    const double det = a * c - b * b;
    if (!(std::abs(det) > 0.0)) return glm::dvec2(0.0);
    const double pu = glm::dot(lp.du, dp), pv = glm::dot(lp.dv, dp);
    return glm::dvec2((c * pu - b * pv) / det, (a * pv - b * pu) / det);
}

}  // namespace

RenderResult render(const Scene& scene, const ColorSource& colors, const RenderOptions& o) {
    const Camera camera = make_camera(scene.box_min(), scene.box_max(), o.view, o.width, o.height);
    if (reads_mip_levels(o.filter) && colors.is_mesh_colors() && !colors.has_mip_chain())
        throw Error(ErrorCode::invalid_argument,
                    "trilinear filtering needs mesh colors whose resolutions are all powers of "
                    "two (for their mip-maps)");
    if (o.samples_per_axis < 1 || o.samples_per_axis > 64)
        throw Error(ErrorCode::invalid_argument,
                    "samples_per_axis " + std::to_string(o.samples_per_axis) + " is not in 1..64");
    const uint32_t S = o.samples_per_axis;
    const double step = 1.0 / S;  // sub-pixel spacing
    const float sample_weight = 1.0f / float(S * S);
    const auto start = std::chrono::steady_clock::now();
    RenderResult result;
    result.width = o.width;
    result.height = o.height;
    const size_t pixels = size_t(o.width) * o.height;
    result.rgba.assign(pixels * 4, 0.0f);
    for (size_t i = 0; i < pixels; ++i)
        for (int c = 0; c < 4; ++c) result.rgba[4 * i + c] = o.background[c];
    if (o.id_pass) {
        result.id.face.assign(pixels, kInvalidIndex);
        result.id.sub.assign(pixels, 0);
        result.id.u.assign(pixels, 0.0f);
        result.id.v.assign(pixels, 0.0f);
        result.id.hit.assign(pixels, 0);
    }
    const uint32_t tile = std::max(4u, o.tile_size);
    const subdiv::LimitSurface& surface = scene.surface();
    const bool displaced = scene.is_displaced();
    const bool need_limit = !displaced || reads_mip_levels(o.filter);
    std::atomic<uint64_t> hits{0}, tiles_done{0};
    std::atomic<bool> cancelled{false};
    std::mutex progress_mutex;
    const uint64_t num_tiles =
        uint64_t((o.width + tile - 1) / tile) * uint64_t((o.height + tile - 1) / tile);

    tbb::parallel_for(
        tbb::blocked_range2d<uint32_t>(0, o.height, tile, 0, o.width, tile),
        [&](const tbb::blocked_range2d<uint32_t>& r) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            auto tile_done = [&] {
                const uint64_t done = tiles_done.fetch_add(1) + 1;
                if (o.progress && (done % 16 == 0 || done == num_tiles)) {
                    std::lock_guard<std::mutex> lock(progress_mutex);
                    if (!o.progress(done, num_tiles)) cancelled = true;
                }
            };
            // Samples of the tile's pixels, pixel after pixel: the sum per pixel is then
            // taken in one fixed order, whatever the thread count.
            const uint32_t tile_width = r.cols().end() - r.cols().begin();
            std::vector<glm::vec4> sum(size_t(tile_width) * (r.rows().end() - r.rows().begin()),
                                       glm::vec4(0.0f));
            std::vector<uint32_t> pixel, slot;
            std::vector<uint8_t> central;  // the sample the ID pass records
            std::vector<glm::dvec2> position;
            std::vector<Hit> hit;
            std::vector<glm::dvec3> dir;
            for (uint32_t y = r.rows().begin(); y != r.rows().end(); ++y)
                for (uint32_t x = r.cols().begin(); x != r.cols().end(); ++x)
                    for (uint32_t sy = 0; sy < S; ++sy)
                        for (uint32_t sx = 0; sx < S; ++sx) {
                            const glm::dvec2 at(x + (sx + 0.5) * step, y + (sy + 0.5) * step);
                            const glm::dvec3 d = camera.ray_direction(at.x, at.y);
                            const Hit h = scene.intersect(camera.eye, d);
                            const uint32_t s =
                                (y - r.rows().begin()) * tile_width + (x - r.cols().begin());
                            if (!h.hit) {
                                sum[s] += o.background;
                                continue;
                            }
                            pixel.push_back(y * o.width + x);
                            slot.push_back(s);
                            central.push_back(sx == S / 2 && sy == S / 2);
                            position.push_back(at);
                            hit.push_back(h);
                            dir.push_back(d);
                        }
            const size_t n = hit.size();
            if (n == 0 && S == 1) {
                tile_done();
                return;
            }
            std::vector<FacePoint> points(n);
            for (size_t k = 0; k < n; ++k) points[k] = hit[k].point;
            std::vector<subdiv::LimitPoint> limit;
            if (need_limit) {
                limit.resize(n);
                surface.evaluate(points, limit.data());
            }
            std::vector<glm::dvec2> ddx, ddy;
            if (reads_mip_levels(o.filter)) {
                ddx.resize(n);
                ddy.resize(n);
                for (size_t k = 0; k < n; ++k) {
                    const glm::dvec2 at = position[k];
                    const glm::dvec3 dx = camera.ray_direction(at.x + step, at.y);
                    const glm::dvec3 dy = camera.ray_direction(at.x, at.y + step);
                    ddx[k] = param_differential(limit[k], hit[k].normal, camera.eye, dx,
                                                hit[k].position);
                    ddy[k] = param_differential(limit[k], hit[k].normal, camera.eye, dy,
                                                hit[k].position);
                }
            }
            std::vector<glm::vec3> albedo(n);
            colors.albedo(points.data(), ddx.empty() ? nullptr : ddx.data(),
                          ddy.empty() ? nullptr : ddy.data(), n, o.filter, albedo.data());
            for (size_t k = 0; k < n; ++k) {
                glm::dvec3 normal = hit[k].normal;
                if (!displaced && o.smooth_normals) {
                    glm::dvec3 ln = limit[k].normal;
                    if (glm::dot(ln, normal) < 0.0) ln = -ln;
                    if (glm::dot(ln, ln) > 0.0) normal = ln;
                }
                const double lambert = std::abs(glm::dot(normal, dir[k]));
                const float shade = o.lighting.ambient + o.lighting.diffuse * float(lambert);
                sum[slot[k]] += glm::vec4(albedo[k] * shade, 1.0f);
                if (o.id_pass && central[k]) {
                    result.id.face[pixel[k]] = points[k].face;
                    result.id.sub[pixel[k]] = points[k].sub;
                    result.id.u[pixel[k]] = points[k].u;
                    result.id.v[pixel[k]] = points[k].v;
                    result.id.hit[pixel[k]] = 1;
                }
            }
            for (uint32_t y = r.rows().begin(); y != r.rows().end(); ++y)
                for (uint32_t x = r.cols().begin(); x != r.cols().end(); ++x) {
                    const glm::vec4 c =
                        sum[(y - r.rows().begin()) * tile_width + (x - r.cols().begin())] *
                        sample_weight;
                    float* out = &result.rgba[(size_t(y) * o.width + x) * 4];
                    for (int ch = 0; ch < 4; ++ch) out[ch] = c[ch];
                }
            hits.fetch_add(n);
            tile_done();
        });
    if (cancelled) throw Error(ErrorCode::cancelled, "render cancelled");
    result.rays = uint64_t(pixels) * S * S;
    result.hits = hits.load();
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace meshcolors::rt
