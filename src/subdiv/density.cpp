#include "meshcolors/subdiv/density.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/resample.hpp"

namespace meshcolors::subdiv {

namespace {

// Composite quadrature per sub-face: kCells x kCells cells, each with the 2 x 2 Gauss-
// Legendre rule (exact for bicubics). Cells, not one high-order rule, because the limit
// surface is piecewise polynomial: adaptive patches split a face towards its
// extraordinary vertices, creases and corners, and the Jacobian has kinks there.
constexpr int kCells = 8;
constexpr int kPerSide = 2 * kCells;
constexpr int kPerSubface = kPerSide * kPerSide;
constexpr double kGaussX[2] = {0.2113248654051871, 0.7886751345948129};

void fail(const std::string& message) { throw Error(ErrorCode::invalid_argument, message); }

double cage_polygon_area(const Cage& cage, uint32_t first_corner, uint32_t n) {
    glm::dvec3 centroid(0.0);
    for (uint32_t k = 0; k < n; ++k)
        centroid += glm::dvec3(cage.positions[cage.face_vertices[first_corner + k]]);
    centroid /= double(n);
    double area = 0.0;
    for (uint32_t k = 0; k < n; ++k) {
        const glm::dvec3 a(cage.positions[cage.face_vertices[first_corner + k]]);
        const glm::dvec3 b(cage.positions[cage.face_vertices[first_corner + (k + 1) % n]]);
        area += 0.5 * glm::length(glm::cross(a - centroid, b - centroid));
    }
    return area;
}

}  // namespace

std::vector<double> face_areas(const LimitSurface* surface, const Cage& cage,
                               const ColorLayout& layout, Span<const uint32_t> faces) {
    const Topology& t = layout.topology();
    if (cage.num_faces() != t.num_faces())
        fail("the cage has " + std::to_string(cage.num_faces()) + " faces but the layout " +
             std::to_string(t.num_faces()));
    if (surface && surface->topology()->num_faces() != t.num_faces())
        fail("the surface has " + std::to_string(surface->topology()->num_faces()) +
             " faces but the layout " + std::to_string(t.num_faces()));
    if (surface && !divisions_agree(t, surface->division(), layout.division()))
        fail(std::string("the layout's face division is ") + to_string(layout.division()) +
             " but the surface's " + to_string(surface->division()));
    for (uint32_t f : faces)
        if (f >= t.num_faces())
            fail("face " + std::to_string(f) + " is out of range (the cage has " +
                 std::to_string(t.num_faces()) + " faces)");
    std::vector<double> areas(faces.size(), 0.0);
    if (!surface) {
        std::vector<uint32_t> first(cage.num_faces() + 1, 0);
        for (uint32_t f = 0; f < cage.num_faces(); ++f)
            first[f + 1] = first[f] + cage.face_sizes[f];
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, faces.size()), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i != r.end(); ++i)
                    areas[i] = cage_polygon_area(cage, first[faces[i]], cage.face_sizes[faces[i]]);
            });
        return areas;
    }
    // Quadrature points of every listed face in one batch (LimitSurface::evaluate is
    // parallel), then per-face sums in a fixed order: the same areas for any thread count.
    std::vector<size_t> first_point(faces.size() + 1, 0);
    for (size_t i = 0; i < faces.size(); ++i)
        first_point[i + 1] =
            first_point[i] + (surface->is_hole(faces[i])
                                  ? 0
                                  : size_t(surface->num_subfaces(faces[i])) * kPerSubface);
    std::vector<FacePoint> points(first_point.back());
    std::vector<double> weights(points.size());
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, faces.size()), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const uint32_t f = faces[i];
                const bool triangle = layout.face_shape(f) == FaceShape::triangle;
                const size_t subfaces = (first_point[i + 1] - first_point[i]) / kPerSubface;
                size_t q = first_point[i];
                for (uint32_t sub = 0; sub < subfaces; ++sub)
                    for (int a = 0; a < kPerSide; ++a)
                        for (int b = 0; b < kPerSide; ++b, ++q) {
                            double u = (a / 2 + kGaussX[a % 2]) / kCells;
                            double v = (b / 2 + kGaussX[b % 2]) / kCells;
                            double w = 1.0 / kPerSubface;
                            if (triangle) {  // Duffy: the square onto u + v <= 1
                                v *= 1.0 - u;
                                w *= 1.0 - u;
                            }
                            points[q] = {f, sub, float(u), float(v)};
                            weights[q] = w;
                        }
            }
        });
    std::vector<LimitPoint> limit(points.size());
    surface->evaluate(points, limit.data());
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, faces.size()), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                double area = 0.0;
                for (size_t q = first_point[i]; q < first_point[i + 1]; ++q)
                    area += weights[q] * glm::length(glm::cross(limit[q].du, limit[q].dv));
                areas[i] = area;
            }
        });
    return areas;
}

std::vector<uint32_t> resolutions_for_density(const LimitSurface* surface, const Cage& cage,
                                              const ColorLayout& layout, Span<const uint32_t> faces,
                                              double colors_per_unit_area) {
    if (!std::isfinite(colors_per_unit_area) || colors_per_unit_area <= 0.0) {
        std::ostringstream s;
        s << "density " << colors_per_unit_area
          << " colors per unit area: it must be finite and positive";
        fail(s.str());
    }
    const std::vector<double> areas = face_areas(surface, cage, layout, faces);
    std::vector<uint32_t> res(faces.size());
    for (size_t i = 0; i < faces.size(); ++i)
        res[i] = resolution_for_color_count(layout.topology().face_size(faces[i]),
                                            layout.division(), colors_per_unit_area * areas[i]);
    return res;
}

}  // namespace meshcolors::subdiv
