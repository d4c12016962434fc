// The geometric and image crack tests (crack_check.hpp).

#include "meshcolors/rt/crack_check.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>

#include "meshcolors/core/error.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::rt {
namespace {

// Reports progress (core/progress.hpp); throws Error(cancelled) when the caller asks to stop.
void report_progress(const ProgressFunction& progress, uint64_t done, uint64_t total) {
    if (progress && !progress(done, total))
        throw Error(ErrorCode::cancelled, "crack check cancelled");
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double box_diagonal(const Cage& cage) {
    if (cage.positions.empty()) return 0.0;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::vec3& p : cage.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    return glm::length(hi - lo);
}

// The UV index of vertex `vertex` in face f.
uint32_t face_uv_index(const Cage& cage, const Topology& t, uint32_t f, uint32_t vertex) {
    for (uint32_t k = 0; k < t.face_size(f); ++k)
        if (t.face_vertex(f, k) == vertex) return cage.uv_indices[t.face_offset(f) + k];
    return kInvalidIndex;
}

// A UV seam, as OpenSubdiv's face-varying topology sees it: the faces of the edge use
// different UV indices at one of its vertices (even where the UV values coincide, the
// two sides are then interpolated separately).
bool is_uv_seam(const Cage& cage, const Topology& t, uint32_t e) {
    if (!cage.has_uvs()) return false;
    const auto faces = t.edge_faces(e);
    const auto ev = t.edge_vertices(e);
    for (uint32_t end = 0; end < 2; ++end) {
        const uint32_t first = face_uv_index(cage, t, faces[0].face, ev[end]);
        for (size_t k = 1; k < faces.size(); ++k)
            if (face_uv_index(cage, t, faces[k].face, ev[end]) != first) return true;
    }
    return false;
}

// How many crossings one ray may count before it gives up (a ray through a model crosses
// its surface a few times; folds add a few more).
constexpr uint32_t kMaxCrossings = 256;

/// Gap, displacement mismatch and normal angle of edge e between its faces, from the
/// points its faces put at k / steps along it (`base`: the first of them in `limit` and
/// `d`, face after face, as check_edges lays them out).
EdgeCrack measure_edge(const Cage& cage, const Topology& t, uint32_t e, size_t base, uint32_t steps,
                       double scale, const std::vector<subdiv::LimitPoint>& limit,
                       const std::vector<float>& d, double sharp_angle_degrees) {
    const size_t nf = t.edge_face_count(e);
    EdgeCrack c;
    c.edge = e;
    c.v0 = t.edge_vertices(e)[0];
    c.v1 = t.edge_vertices(e)[1];
    for (uint32_t k = 0; k <= steps; ++k) {
        const size_t a = base + k;
        const glm::dvec3 pa = limit[a].position + limit[a].normal * (scale * double(d[a]));
        for (size_t f = 1; f < nf; ++f) {
            const size_t b = base + f * (steps + 1) + k;
            const glm::dvec3 pb = limit[b].position + limit[b].normal * (scale * double(d[b]));
            c.gap = std::max(c.gap, glm::length(pa - pb));
            c.displacement_mismatch =
                std::max(c.displacement_mismatch, std::abs(double(d[a]) - double(d[b])));
            const double cosine = glm::dot(limit[a].normal, limit[b].normal);
            c.normal_angle_degrees =
                std::max(c.normal_angle_degrees,
                         std::acos(std::clamp(cosine, -1.0, 1.0)) * 57.29577951308232);
        }
    }
    c.uv_seam = is_uv_seam(cage, t, e);
    c.sharp = c.normal_angle_degrees > sharp_angle_degrees;
    return c;
}

// The signed crossings of `scene`'s surface along origin + t * dir, t > 0: +1 where the
// ray enters (front face), -1 where it leaves (back face). Hits are taken one after the
// other, each search starting one float step (Embree traces in float) past the last hit,
// so that the same hit is not counted twice. Every hit counts, however close to the last:
// near the curve where a fold passes through itself two sheets are crossed within a few
// float steps of each other.
int signed_crossings(const Scene& scene, const glm::dvec3& origin, const glm::dvec3& dir) {
    int sum = 0;
    double t_min = 0.0;
    for (uint32_t k = 0; k < kMaxCrossings; ++k) {
        const Hit h = scene.intersect(origin, dir, t_min);
        if (!h.hit) break;
        sum += h.front_face ? 1 : -1;
        t_min = double(std::nextafter(float(h.t), std::numeric_limits<float>::infinity()));
    }
    return sum;
}

// Whether the primary ray through pixel (x, y) went through an opening: its signed
// crossings do not add up to zero, and neither do those of one of four rays a hundredth
// of a pixel away (diagonally). A ray may slip between two tessellation triangles where a
// fold distorts them (an odd count on a closed surface: 2 of the 62,455 fold pixels of
// catmark_lefthanded at --scale 0.05, one of them through a slit about 1/500 pixel
// wide); rays a little off that spot do not, while an opening a hundredth of a pixel wide
// or more lets a neighbour through as well. Narrower openings are left to the geometric
// test, which measures the map exactly.
bool through_opening(const Scene& scene, const Camera& camera, uint32_t x, uint32_t y) {
    if (signed_crossings(scene, camera.eye, camera.ray_direction(x + 0.5, y + 0.5)) == 0)
        return false;
    constexpr double d = 1e-2;
    const double offsets[4][2] = {{d, d}, {-d, d}, {d, -d}, {-d, -d}};
    for (const auto& o : offsets)
        if (signed_crossings(scene, camera.eye,
                             camera.ray_direction(x + 0.5 + o[0], y + 0.5 + o[1])) != 0)
            return true;
    return false;
}

// Whether `point` lies inside `scene`'s closed surface: the signed crossings from it
// outwards are non-zero in most of seven directions (`normal` and the six axes), so that
// one direction that leaves through an opening does not decide it.
bool is_inside(const Scene& scene, const glm::dvec3& point, const glm::dvec3& normal) {
    const glm::dvec3 directions[7] = {normal,     {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    int inside = 0;
    for (const glm::dvec3& d : directions) inside += signed_crossings(scene, point, d) != 0 ? 1 : 0;
    return inside >= 4;
}

}  // namespace

const char* to_string(DisplacementDirection direction) noexcept {
    switch (direction) {
        case DisplacementDirection::none:
            return "none";
        case DisplacementDirection::outward:
            return "outward";
        case DisplacementDirection::inward:
            return "inward";
        default:
            return "both";
    }
}

DisplacementDirection displacement_direction(const DisplacementMap& displacement, double scale,
                                             double orientation) {
    // Offsets along the limit normal, turned into offsets along the outward normal.
    const double a = orientation * scale * double(displacement.min_value());
    const double b = orientation * scale * double(displacement.max_value());
    const double lo = std::min(a, b), hi = std::max(a, b);
    if (lo == 0.0 && hi == 0.0) return DisplacementDirection::none;
    if (lo >= 0.0) return DisplacementDirection::outward;
    if (hi <= 0.0) return DisplacementDirection::inward;
    return DisplacementDirection::both;
}

EdgeCrackReport check_edges(const Cage& cage, const subdiv::LimitSurface& surface,
                            const DisplacementMap& displacement, double scale,
                            const EdgeCrackOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    if (options.samples_per_edge < 1 || options.samples_per_edge > 65536)
        throw Error(ErrorCode::invalid_argument, "samples per edge must be in [1, 65536]");
    if (!std::isfinite(scale)) throw Error(ErrorCode::invalid_argument, "scale is not finite");
    if (!(options.sharp_angle_degrees >= 0.0))
        throw Error(ErrorCode::invalid_argument, "sharp angle must be >= 0 degrees");
    const Topology& t = *surface.topology();
    if (t.num_faces() != cage.num_faces())
        throw Error(ErrorCode::invalid_argument, "check_edges: the surface is not the cage's");
    const ColorLayout layout =
        ColorLayout::uniform(surface.topology(), 1, Positioning::quad, surface.division());
    EdgeCrackReport report;
    report.bbox_diagonal = box_diagonal(cage);
    const uint32_t steps = options.samples_per_edge;

    std::vector<uint32_t> edges;
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        const auto faces = t.edge_faces(e);
        if (faces.size() < 2) continue;
        bool hole = false;
        for (const FaceCorner& fc : faces) hole = hole || surface.is_hole(fc.face);
        if (!hole) edges.push_back(e);
    }
    report.edges_checked = edges.size();
    report.points_checked = uint64_t(edges.size()) * (steps + 1);

    std::vector<EdgeCrack> cracks;  // every edge with a non-zero gap or mismatch
    const size_t chunk = std::max<size_t>(1, (size_t(1) << 20) / (steps + 1));
    // Edges a worker takes through every step at once: their points, limit points and
    // displacements are its own scratch (no array of the whole chunk's points to allocate
    // and zero on the calling thread).
    const size_t run = std::max<size_t>(1, (size_t(1) << 13) / (steps + 1));
    std::vector<EdgeCrack> measured;  // per chunk edge, in edge order
    for (size_t begin = 0; begin < edges.size(); begin += chunk) {
        report_progress(options.progress, begin, edges.size());
        const size_t end = std::min(edges.size(), begin + chunk);
        // Each edge's points are its faces' points in face order, and each edge is measured
        // from its own points alone, so the measures and the report are the same for any
        // thread count; the report is summed in edge order afterwards.
        measured.resize(end - begin);
        tbb::parallel_for(
            tbb::blocked_range<size_t>(begin, end, run), [&](const tbb::blocked_range<size_t>& r) {
                // On this task's stack: the nested TBB loops of evaluate() may steal.
                std::vector<FacePoint> points;
                std::vector<uint64_t> first;  // per run edge: offset of its points
                std::vector<subdiv::LimitPoint> limit;
                std::vector<float> d;
                for (size_t a = r.begin(); a < r.end(); a += run) {
                    const size_t b = std::min(r.end(), a + run);
                    first.assign(1, 0);
                    points.clear();
                    for (size_t i = a; i < b; ++i) {
                        for (const FaceCorner& fc : t.edge_faces(edges[i]))
                            for (uint32_t k = 0; k <= steps; ++k)
                                points.push_back(layout.edge_point(fc.face, fc.corner, k, steps));
                        first.push_back(points.size());
                    }
                    limit.resize(points.size());
                    surface.evaluate(points, limit.data());
                    d.resize(points.size());
                    displacement.evaluate(points, d.data());
                    for (size_t i = a; i < b; ++i)
                        measured[i - begin] =
                            measure_edge(cage, t, edges[i], first[i - a], steps, scale, limit, d,
                                         options.sharp_angle_degrees);
                }
            });
        for (const EdgeCrack& c : measured) {
            if (c.sharp) {
                ++report.sharp_edges;
                if (report.sharp_edge_ids.size() < options.listed_sharp_edges)
                    report.sharp_edge_ids.push_back(c.edge);  // edges go in ascending order
            } else {
                report.max_smooth_gap = std::max(report.max_smooth_gap, c.gap);
            }
            report.uv_seam_edges += c.uv_seam ? 1 : 0;
            report.mismatched_edges += c.displacement_mismatch > 0.0 ? 1 : 0;
            report.max_gap = std::max(report.max_gap, c.gap);
            report.max_normal_angle_degrees =
                std::max(report.max_normal_angle_degrees, c.normal_angle_degrees);
            report.max_displacement_mismatch =
                std::max(report.max_displacement_mismatch, c.displacement_mismatch);
            if (c.gap > 0.0 || c.displacement_mismatch > 0.0) cracks.push_back(c);
        }
    }
    report_progress(options.progress, edges.size(), edges.size());
    report.max_gap_relative =
        report.bbox_diagonal > 0.0 ? report.max_gap / report.bbox_diagonal : 0.0;
    report.max_smooth_gap_relative =
        report.bbox_diagonal > 0.0 ? report.max_smooth_gap / report.bbox_diagonal : 0.0;
    const size_t keep = std::min<size_t>(options.worst_edges, cracks.size());
    std::partial_sort(cracks.begin(), cracks.begin() + keep, cracks.end(),
                      [](const EdgeCrack& a, const EdgeCrack& b) {
                          if (a.gap != b.gap) return a.gap > b.gap;
                          return a.edge < b.edge;
                      });
    report.worst_edges.assign(cracks.begin(), cracks.begin() + keep);
    report.seconds = seconds_since(start);
    return report;
}

ImageCrackReport check_images(const Cage& cage, const subdiv::LimitSurface& surface,
                              std::shared_ptr<const DisplacementMap> displacement, double scale,
                              const ImageCrackOptions& options) {
    if (!displacement)
        throw Error(ErrorCode::invalid_argument, "image crack test: no displacement");
    if (options.size < 1 || options.size > 8192)
        throw Error(ErrorCode::invalid_argument, "image crack test: size must be in [1, 8192]");
    const Topology& t = *surface.topology();
    bool closed = t.is_closed();
    for (uint32_t f = 0; f < t.num_faces() && closed; ++f) closed = !surface.is_hole(f);
    if (!closed)
        throw Error(ErrorCode::invalid_argument,
                    (cage.name.empty() ? std::string("cage") : cage.name) +
                        ": the image crack test needs a closed cage (no boundary edges, no holes)");
    const std::vector<View> views =
        options.custom_views.empty() ? orbit_views(options.views) : options.custom_views;
    if (views.empty()) throw Error(ErrorCode::invalid_argument, "image crack test: no views");

    const auto build_start = std::chrono::steady_clock::now();
    SceneOptions so;
    so.tessellation_level = options.tessellation_level;
    so.displacement = displacement;
    so.displacement_scale = scale;
    so.canonical_borders = options.canonical_borders;
    // Each build reports over its faces: the displaced scene the first half, the reference
    // the second.
    auto half = [&](uint64_t first) -> ProgressFunction {
        if (!options.build_progress) return {};
        return [&options, first](uint64_t done, uint64_t total) {
            return options.build_progress(first * total + done, 2 * total);
        };
    };
    so.progress = half(0);
    const Scene displaced = Scene::build(cage, surface, so);
    const double lo = scale * double(displacement->min_value());
    const double hi = scale * double(displacement->max_value());
    // The innermost offset along the outward normal: the limit normal points outwards for
    // orientation +1 and inwards for -1.
    // Never outside the undisplaced surface: at sharp creases the canonical normal is one
    // face's, and offsets along it are not nested the way smooth offsets are.
    // A small margin keeps it strictly inside where the displaced surface only touches
    // the undisplaced one (along sharp creases, whose border points move along the other
    // face's normal).
    const double margin = options.reference_margin * box_diagonal(cage);
    const double inner = displaced.orientation() > 0.0 ? std::min(0.0, std::min(lo, hi)) - margin
                                                       : std::max(0.0, std::max(lo, hi)) + margin;
    SceneOptions ro = so;
    ro.canonical_borders = true;
    ro.displacement =
        std::make_shared<const DisplacementMap>(DisplacementMap::constant(float(inner)));
    ro.displacement_scale = 1.0;
    ro.progress = half(1);
    const Scene reference = Scene::build(cage, surface, ro);
    ImageCrackReport report;
    report.size = options.size;
    report.orientation = displaced.orientation();
    report.build_seconds = seconds_since(build_start);

    const auto trace_start = std::chrono::steady_clock::now();
    const uint32_t n = options.size;
    const uint64_t all_rows = uint64_t(n) * views.size();
    for (const View& view : views) {
        report_progress(options.progress, uint64_t(n) * report.views.size(), all_rows);
        const Camera camera = make_camera(displaced.box_min(), displaced.box_max(), view, n, n);
        ViewCracks vc;
        vc.view = view;
        std::atomic<uint64_t> back{0}, holes{0}, folds{0}, on{0};
        std::vector<float> overlay(options.overlays ? size_t(n) * n * 4 : 0, 0.0f);
        tbb::parallel_for(
            tbb::blocked_range<uint32_t>(0, n, 4), [&](const tbb::blocked_range<uint32_t>& rows) {
                uint64_t b = 0, h = 0, s = 0, o = 0;
                for (uint32_t y = rows.begin(); y != rows.end(); ++y)
                    for (uint32_t x = 0; x < n; ++x) {
                        const glm::dvec3 dir = camera.ray_direction(x + 0.5, y + 0.5);
                        const Hit hd = displaced.intersect(camera.eye, dir);
                        float rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
                        bool counted_on = false;
                        if (hd.hit) {
                            counted_on = true;
                            const double c = std::abs(glm::dot(hd.normal, dir));
                            if (!hd.front_face && c >= options.grazing_cosine) {
                                if (through_opening(displaced, camera, x, y)) {
                                    ++b;  // through an opening
                                    rgba[0] = 1.0f;
                                } else {
                                    ++s;  // the surface is closed along the ray: a fold
                                    rgba[0] = rgba[2] = 1.0f;
                                }
                            } else {
                                const float g = 0.15f + 0.7f * float(c);
                                rgba[0] = rgba[1] = rgba[2] = g;
                            }
                        } else {
                            const Hit hr = reference.intersect(camera.eye, dir);
                            if (hr.hit) {
                                counted_on = true;
                                const double c = std::abs(glm::dot(hr.normal, dir));
                                if (hr.front_face && c >= options.grazing_cosine) {
                                    if (is_inside(displaced, hr.position, hr.normal)) {
                                        ++h;  // inside the displaced surface: an opening
                                        rgba[0] = rgba[1] = 1.0f;
                                    } else {
                                        ++s;  // the displaced surface folded inside it
                                        rgba[0] = rgba[2] = 1.0f;
                                    }
                                }
                            }
                        }
                        o += counted_on ? 1 : 0;
                        if (options.overlays)
                            std::copy(rgba, rgba + 4, &overlay[(size_t(y) * n + x) * 4]);
                    }
                back += b;
                holes += h;
                folds += s;
                on += o;
            });
        vc.back_face_pixels = back;
        vc.hole_pixels = holes;
        vc.self_intersection_pixels = folds;
        vc.crack_pixels = vc.back_face_pixels + vc.hole_pixels;
        vc.pixels_on_surface = on;
        report.back_face_pixels += vc.back_face_pixels;
        report.hole_pixels += vc.hole_pixels;
        report.self_intersection_pixels += vc.self_intersection_pixels;
        report.crack_pixels += vc.crack_pixels;
        report.pixels_on_surface += vc.pixels_on_surface;
        report.views.push_back(vc);
        if (options.overlays) report.overlays.push_back(std::move(overlay));
    }
    report_progress(options.progress, all_rows, all_rows);
    report.trace_seconds = seconds_since(trace_start);
    return report;
}

CrackVerdict crack_verdict(const EdgeCrackReport& edges, const ImageCrackReport& images,
                           double gap_tolerance) {
    CrackVerdict verdict;
    verdict.cracks = images.crack_pixels > 0 || edges.max_displacement_mismatch > 0.0 ||
                     edges.max_smooth_gap_relative > gap_tolerance;
    verdict.self_intersections = images.self_intersection_pixels > 0;
    return verdict;
}

}  // namespace meshcolors::rt
