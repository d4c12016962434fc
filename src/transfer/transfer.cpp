#include "meshcolors/transfer/transfer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <sstream>
#include <string>

#include "closest_point.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"

namespace meshcolors::transfer {

namespace {

void fail(const std::string& message) { throw Error(ErrorCode::invalid_argument, message); }

void check_pair(const char* which, const Cage& cage, const ColorLayout& layout,
                const subdiv::LimitSurface* surface) {
    const std::string name =
        std::string(which) + " cage" + (cage.name.empty() ? std::string() : " " + cage.name);
    if (cage.num_faces() != layout.topology().num_faces())
        fail(name + " has " + std::to_string(cage.num_faces()) + " faces but its colors " +
             std::to_string(layout.topology().num_faces()));
    if (cage.num_vertices() != layout.topology().num_vertices())
        fail(name + " has " + std::to_string(cage.num_vertices()) + " vertices but its colors " +
             std::to_string(layout.topology().num_vertices()));
    if (!surface) return;
    if (surface->topology()->num_faces() != cage.num_faces())
        fail(name + ": its surface has " + std::to_string(surface->topology()->num_faces()) +
             " faces");
    if (!divisions_agree(layout.topology(), surface->division(), layout.division()))
        fail(name + ": the colors' face division is " + std::string(to_string(layout.division())) +
             " but the surface's " + to_string(surface->division()));
}

double bounding_diagonal(const Cage& cage) {
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const glm::vec3& p : cage.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    return cage.positions.empty() ? 0.0 : glm::length(hi - lo);
}

/// Evaluates the old surface (limit or cage) with first derivatives.
class OldSurface {
  public:
    OldSurface(const Cage& cage, const ColorLayout& layout, const subdiv::LimitSurface* surface)
        : cage_(cage), layout_(layout), surface_(surface) {}

    bool on_surface(uint32_t face) const { return !surface_ || !surface_->is_hole(face); }

    void evaluate(Span<const FacePoint> points, subdiv::LimitPoint* out) const {
        if (surface_) {
            surface_->evaluate(points, out);
            return;
        }
        // The cage polygons are (bi)linear in (u, v): one-sided differences are exact up
        // to the float rounding of cage_position.
        constexpr float h = 1.0f / 1024.0f;
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, points.size(), 256),
            [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    const FacePoint& p = points[i];
                    const glm::dvec3 x(cage_position(cage_, layout_, p));
                    FacePoint pu = p, pv = p;
                    const float su = p.u + h <= 1.0f ? h : -h;
                    const float sv = p.v + h <= 1.0f ? h : -h;
                    pu.u += su;
                    pv.v += sv;
                    out[i].position = x;
                    out[i].du = (glm::dvec3(cage_position(cage_, layout_, pu)) - x) / double(su);
                    out[i].dv = (glm::dvec3(cage_position(cage_, layout_, pv)) - x) / double(sv);
                }
            });
    }

  private:
    const Cage& cage_;
    const ColorLayout& layout_;
    const subdiv::LimitSurface* surface_;
};

/// Puts (u, v) back into the face's domain: [0, 1]^2, and u + v <= 1 on triangles.
void clamp_to_domain(FacePoint& p, bool triangle) {
    p.u = std::clamp(p.u, 0.0f, 1.0f);
    p.v = std::clamp(p.v, 0.0f, 1.0f);
    if (triangle && p.u + p.v > 1.0f) {
        const float excess = 0.5f * (p.u + p.v - 1.0f);
        p.u = std::clamp(p.u - excess, 0.0f, 1.0f);
        p.v = std::clamp(1.0f - p.u, 0.0f, 1.0f);
    }
}

/// The seed tessellation: an n x n grid on every (sub-)face of the old surface.
struct Seeds {
    std::vector<FacePoint> points;  ///< grid points (face, sub, u, v)
    std::vector<uint32_t> triangles;
    std::vector<uint32_t> groups;  ///< per triangle: its (sub-)face, numbered in order
};

Seeds seed_grid(const ColorLayout& layout, const OldSurface& surface, uint32_t n) {
    Seeds s;
    uint32_t group = 0;
    const Topology& t = layout.topology();
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (!surface.on_surface(f)) continue;
        const bool triangle = layout.face_shape(f) == FaceShape::triangle;
        for (uint32_t sub = 0; sub < layout.num_subfaces(f); ++sub) {
            const uint32_t base = uint32_t(s.points.size());
            for (uint32_t j = 0; j <= n; ++j)
                for (uint32_t i = 0; i <= n; ++i)
                    s.points.push_back({f, sub, float(i) / float(n), float(j) / float(n)});
            if (triangle)
                for (auto it = s.points.begin() + base; it != s.points.end(); ++it)
                    clamp_to_domain(*it, true);  // corners past the diagonal: never used
            auto at = [&](uint32_t i, uint32_t j) { return base + j * (n + 1) + i; };
            for (uint32_t j = 0; j < n; ++j)
                for (uint32_t i = 0; i < n; ++i) {
                    if (triangle && i + j + 1 > n) continue;
                    s.triangles.insert(s.triangles.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
                    if (triangle && i + j + 2 > n) continue;
                    s.triangles.insert(s.triangles.end(),
                                       {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
                }
            s.groups.resize(s.triangles.size() / 3, group);
            ++group;
        }
    }
    return s;
}

}  // namespace

TransferResult transfer_colors(const MeshColors& old_colors, const Cage& old_cage,
                               const subdiv::LimitSurface* old_surface,
                               const ColorLayout& new_layout, const Cage& new_cage,
                               const subdiv::LimitSurface* new_surface,
                               const TransferOptions& options) {
    const ColorLayout& old_layout = old_colors.layout();
    check_pair("old", old_cage, old_layout, old_surface);
    check_pair("new", new_cage, new_layout, new_surface);
    const uint32_t C = old_colors.channels();
    if (!options.unmatched_value.empty() && options.unmatched_value.size() != C)
        fail(std::to_string(options.unmatched_value.size()) + " unmatched values for " +
             std::to_string(C) + " channels");
    if (options.seed_tessellation < 1 || options.seed_tessellation > 64)
        fail("seed tessellation " + std::to_string(options.seed_tessellation) +
             " is outside [1, 64]");
    if (options.candidates < 1 || options.candidates > 4)
        fail("candidates " + std::to_string(options.candidates) + " is outside [1, 4]");
    if (options.refinement_steps > 32)
        fail("refinement steps " + std::to_string(options.refinement_steps) +
             " is outside [0, 32]");
    if (!std::isfinite(options.max_distance) || !std::isfinite(options.relative_max_distance) ||
        (options.max_distance <= 0.0 && options.relative_max_distance <= 0.0)) {
        std::ostringstream m;
        m << "maximum distance " << options.max_distance << " (relative "
          << options.relative_max_distance << "): give a finite, positive limit";
        fail(m.str());
    }

    TransferReport report;
    report.colors = new_layout.num_colors();
    report.max_distance = options.max_distance > 0.0
                              ? options.max_distance
                              : options.relative_max_distance * bounding_diagonal(old_cage);

    // Where the new colors are, and the old surface's seed index.
    const std::vector<glm::vec3> targets = new_surface ? new_surface->color_positions(new_layout)
                                                       : color_positions(new_cage, new_layout);
    const OldSurface surface(old_cage, old_layout, old_surface);
    const Seeds seeds = seed_grid(old_layout, surface, options.seed_tessellation);
    std::vector<subdiv::LimitPoint> grid(seeds.points.size());
    surface.evaluate(seeds.points, grid.data());
    std::vector<glm::vec3> grid_positions(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) grid_positions[i] = glm::vec3(grid[i].position);
    // Search radius: a point of the old surface within the distance limit has a
    // tessellation triangle within the limit plus the chord error, which is below the
    // longest triangle edge; nothing farther can match, so the queries need not look.
    double longest = 0.0;
    for (size_t t = 0; t < seeds.triangles.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            longest =
                std::max(longest, glm::length(grid[seeds.triangles[t + k]].position -
                                              grid[seeds.triangles[t + (k + 1) % 3]].position));
    const float search_radius = float(report.max_distance + longest) * 1.01f;
    const detail::ClosestPointIndex index(std::move(grid_positions), seeds.triangles, seeds.groups);

    MeshColors out(new_layout, C, old_colors.type());
    const std::vector<float> unmatched_value =
        options.unmatched_value.empty() ? std::vector<float>(C, 0.0f) : options.unmatched_value;
    std::vector<uint8_t> unmatched(new_layout.num_colors(), 0);
    double distance_sum = 0.0;

    // Chunks of colors: parallel inside, progress and cancellation between them.
    constexpr size_t kChunk = 1 << 14;
    const size_t total = size_t(new_layout.num_colors());
    const uint32_t K = options.candidates;
    std::vector<FacePoint> current, next, best;
    std::vector<double> best_d2;
    std::vector<subdiv::LimitPoint> limit;
    std::vector<float> values;
    const double limit2 = report.max_distance * report.max_distance;
    for (size_t begin = 0; begin < total; begin += kChunk) {
        if (options.progress && !options.progress(begin, total))
            throw Error(ErrorCode::cancelled, "transfer cancelled");
        const size_t n = std::min(kChunk, total - begin);
        // Seeds: the closest points of the tessellation on K distinct (sub-)faces, mapped
        // back to (face, sub, u, v); a color near a face border may belong to the
        // neighbour, whose chords lie further away than the face's own.
        current.resize(n * K);
        best.resize(n);
        best_d2.assign(n, std::numeric_limits<double>::infinity());
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
                detail::ClosestPointIndex::Hit hits[detail::ClosestPointIndex::kMaxCandidates];
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    const int found =
                        index.closest(targets[begin + i], hits, int(K), search_radius);
                    if (found == 0) {  // nothing near: unmatched; any valid point will do
                        for (uint32_t c = 0; c < K; ++c) current[i * K + c] = seeds.points[0];
                        continue;
                    }
                    for (uint32_t c = 0; c < K; ++c) {
                        const auto& hit = hits[std::min<int>(int(c), found - 1)];
                        const uint32_t* tri = seeds.triangles.data() + 3 * hit.triangle;
                        const FacePoint& a = seeds.points[tri[0]];
                        const FacePoint& b = seeds.points[tri[1]];
                        const FacePoint& cc = seeds.points[tri[2]];
                        FacePoint p = a;
                        p.u = float(a.u + hit.s * (b.u - a.u) + hit.t * (cc.u - a.u));
                        p.v = float(a.v + hit.s * (b.v - a.v) + hit.t * (cc.v - a.v));
                        clamp_to_domain(p, old_layout.face_shape(p.face) == FaceShape::triangle);
                        current[i * K + c] = p;
                    }
                }
            });
        // Refinement: Gauss-Newton on |S(u, v) - target|^2 within each seed's face; the
        // best point seen over every candidate wins (ties: the nearer seed).
        limit.resize(n * K);
        for (uint32_t step = 0; step <= options.refinement_steps; ++step) {
            surface.evaluate(current, limit.data());
            const bool last = step == options.refinement_steps;
            // Score the points just evaluated, per color over its K candidates.
            tbb::parallel_for(
                tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
                    for (size_t i = r.begin(); i != r.end(); ++i)
                        for (uint32_t c = 0; c < K; ++c) {
                            const size_t j = i * K + c;
                            const glm::dvec3 d = glm::dvec3(targets[begin + i]) - limit[j].position;
                            const double d2 = glm::dot(d, d);
                            if (d2 < best_d2[i]) {
                                best_d2[i] = d2;
                                best[i] = current[j];
                            }
                        }
                });
            if (last) break;
            next.resize(n * K);
            tbb::parallel_for(
                tbb::blocked_range<size_t>(0, n * K, 256),
                [&](const tbb::blocked_range<size_t>& r) {
                    for (size_t j = r.begin(); j != r.end(); ++j) {
                        const size_t i = j / K;
                        const glm::dvec3 d = glm::dvec3(targets[begin + i]) - limit[j].position;
                        const glm::dvec3& du = limit[j].du;
                        const glm::dvec3& dv = limit[j].dv;
                        const double a = glm::dot(du, du), b = glm::dot(du, dv),
                                     c = glm::dot(dv, dv);
                        const double ru = glm::dot(du, d), rv = glm::dot(dv, d);
                        const double det = a * c - b * b;
                        next[j] = current[j];
                        if (!(det > 1e-24 * (a * c + 1e-300))) continue;
                        double su = (c * ru - b * rv) / det, sv = (a * rv - b * ru) / det;
                        const double len = std::sqrt(su * su + sv * sv);
                        if (len > 0.25) su *= 0.25 / len, sv *= 0.25 / len;  // stay near the seed
                        next[j].u = float(double(current[j].u) + su);
                        next[j].v = float(double(current[j].v) + sv);
                        clamp_to_domain(next[j],
                                        old_layout.face_shape(next[j].face) == FaceShape::triangle);
                    }
                });
            std::swap(current, next);
        }
        // The old colors at the closest points.
        values.resize(n * C);
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
                evaluate(old_colors, Span<const FacePoint>(&best[r.begin()], r.size()),
                         Filter::linear, values.data() + r.begin() * C);
            });
        for (size_t i = 0; i < n; ++i) {
            const uint64_t q = begin + i;
            if (best_d2[i] <= limit2) {
                out.colors().set_color(q, values.data() + i * C);
                const double d = std::sqrt(best_d2[i]);
                ++report.matched;
                distance_sum += d;
                report.largest_distance = std::max(report.largest_distance, d);
            } else {
                out.colors().set_color(q, unmatched_value.data());
                unmatched[q] = 1;
                ++report.unmatched;
            }
        }
    }
    if (options.progress) options.progress(total, total);
    report.mean_distance = report.matched ? distance_sum / double(report.matched) : 0.0;

    // Faces with unmatched colors: their own, their edges' and their corners'.
    if (report.unmatched) {
        const Topology& t = new_layout.topology();
        for (uint32_t f = 0; f < t.num_faces(); ++f) {
            uint64_t count = 0;
            for (uint64_t q = new_layout.face_color_offset(f);
                 q < new_layout.face_color_offset(f) + new_layout.face_color_count(f); ++q)
                count += unmatched[q];
            for (uint32_t k = 0; k < t.face_size(f); ++k) {
                count += unmatched[t.face_vertex(f, k)];
                const uint32_t e = t.face_edge(f, k);
                for (uint32_t s = 0; s + 1 < new_layout.edge_resolution(e); ++s)
                    count += unmatched[new_layout.edge_color_index(e, s)];
            }
            if (count) {
                report.unmatched_faces.push_back(f);
                report.unmatched_face_colors.push_back(count);
            }
        }
    }
    return {std::move(out), std::move(report)};
}

}  // namespace meshcolors::transfer
