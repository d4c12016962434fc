// UvMap: face-varying UVs at face points, from the cage's polygons or from a limit surface.

#include "meshcolors/bake/uv_map.hpp"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <string>

#include "cage_uvs.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::bake {

namespace detail {

std::string cage_prefix(const Cage& cage) {
    return (cage.name.empty() ? std::string("cage") : cage.name) + ": ";
}

std::vector<uint32_t> corner_offsets(const Cage& cage) {
    std::vector<uint32_t> offsets(cage.face_sizes.size() + 1, 0);
    for (size_t f = 0; f < cage.face_sizes.size(); ++f)
        offsets[f + 1] = offsets[f] + cage.face_sizes[f];
    return offsets;
}

double uv_polygon_area(const Cage& cage, uint32_t first_corner, uint32_t size) {
    double twice = 0.0;
    for (uint32_t k = 0; k < size; ++k) {
        const glm::vec2 a = cage.uvs[cage.uv_indices[first_corner + k]];
        const glm::vec2 b = cage.uvs[cage.uv_indices[first_corner + (k + 1) % size]];
        twice += double(a.x) * double(b.y) - double(b.x) * double(a.y);
    }
    return 0.5 * twice;
}

void check_cage_uvs(const Cage& cage) {
    const std::string prefix = cage_prefix(cage);
    if (!cage.has_uvs()) throw Error(ErrorCode::invalid_argument, prefix + "the cage has no UVs");
    const std::vector<uint32_t> offsets = corner_offsets(cage);
    if (cage.uv_indices.size() != offsets.back())
        throw Error(ErrorCode::invalid_argument,
                    prefix + "the cage has " + std::to_string(cage.uv_indices.size()) +
                        " UV indices for " + std::to_string(offsets.back()) + " face corners");
    for (size_t i = 0; i < cage.uvs.size(); ++i) {
        if (!std::isfinite(cage.uvs[i].x) || !std::isfinite(cage.uvs[i].y))
            throw Error(ErrorCode::invalid_argument,
                        prefix + "UV " + std::to_string(i) + " is not finite");
    }
    for (uint32_t f = 0; f < cage.num_faces(); ++f) {
        const uint32_t n = cage.face_sizes[f];
        glm::dvec2 lo(INFINITY), hi(-INFINITY);
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t index = cage.uv_indices[offsets[f] + k];
            if (index >= cage.uvs.size())
                throw Error(ErrorCode::invalid_argument,
                            prefix + "face " + std::to_string(f) + " corner " + std::to_string(k) +
                                ": UV index " + std::to_string(index) + " is out of range (" +
                                std::to_string(cage.uvs.size()) + " UVs)");
            const glm::dvec2 uv(cage.uvs[index]);
            lo = glm::min(lo, uv);
            hi = glm::max(hi, uv);
        }
        // Relative to the polygon's size, so that tiny charts are not mistaken for
        // degenerate ones; 1e-12 leaves room for the rounding of nearly collinear corners.
        const glm::dvec2 extent = hi - lo;
        const double scale = std::max(extent.x, extent.y);
        const double area = std::abs(uv_polygon_area(cage, offsets[f], n));
        if (!(scale > 0.0) || area <= 1e-12 * scale * scale)
            throw Error(ErrorCode::invalid_argument,
                        prefix + "face " + std::to_string(f) + " has a zero-area UV polygon");
    }
}

}  // namespace detail

namespace {

/// How a face holds its colors under `division` (ColorLayout::face_shape's rule).
FaceShape shape_of(uint32_t size, FaceDivision division) {
    if (size == 4) return FaceShape::quad;
    if (size == 3 && division == FaceDivision::natural) return FaceShape::triangle;
    return FaceShape::divided;
}

/// Bilinear patch with corners a (0,0), b (1,0), c (1,1), d (0,1) and its derivatives.
UvSample bilinear(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                  const glm::dvec2& d, double u, double v) {
    UvSample s;
    s.uv = a * ((1.0 - u) * (1.0 - v)) + b * (u * (1.0 - v)) + c * (u * v) + d * ((1.0 - u) * v);
    s.duv_du = (b - a) * (1.0 - v) + (c - d) * v;
    s.duv_dv = (d - a) * (1.0 - u) + (c - b) * u;
    return s;
}

}  // namespace

struct UvMap::Impl {
    FaceDivision division = FaceDivision::natural;
    std::vector<uint32_t> offsets;      // first corner of every face, F + 1 entries
    std::vector<glm::dvec2> corner_uv;  // UV of every corner
    std::vector<glm::dvec2> centroid;   // mean of every face's corner UVs
    const subdiv::LimitSurface* surface = nullptr;
    std::vector<uint8_t> hole;  // surface maps: faces without limit UVs
    bool any_hole = false;

    uint32_t num_faces() const { return uint32_t(offsets.size() - 1); }
    uint32_t size(uint32_t f) const { return offsets[f + 1] - offsets[f]; }
    uint32_t subfaces(uint32_t f) const {
        return shape_of(size(f), division) == FaceShape::divided ? size(f) : 1u;
    }

    void validate(const FacePoint& p, size_t i) const {
        auto fail = [&](const std::string& what) {
            throw Error(ErrorCode::invalid_argument, "point " + std::to_string(i) + " (face " +
                                                         std::to_string(p.face) + ", sub-face " +
                                                         std::to_string(p.sub) + "): " + what);
        };
        if (p.face >= num_faces())
            fail("face is out of range (the cage has " + std::to_string(num_faces()) + " faces)");
        if (p.sub >= subfaces(p.face))
            fail("sub-face is out of range (the face has " + std::to_string(subfaces(p.face)) +
                 ")");
        if (!std::isfinite(p.u) || !std::isfinite(p.v)) fail("u and v must be finite");
        if (p.u < 0.0f || p.u > 1.0f || p.v < 0.0f || p.v > 1.0f) fail("u and v must be in [0, 1]");
    }

    /// The corners of the bilinear patch cage_sample interpolates on face f's sub-face `sub`
    /// (a (0, 0), b (1, 0), c (1, 1), d (0, 1)); false for a triangle.
    bool bilinear_corners(uint32_t f, uint32_t sub, glm::dvec2& a, glm::dvec2& b, glm::dvec2& c,
                          glm::dvec2& d) const {
        const uint32_t n = size(f);
        const glm::dvec2* corner = corner_uv.data() + offsets[f];
        switch (shape_of(n, division)) {
            case FaceShape::triangle:
                return false;
            case FaceShape::quad:
                a = corner[0], b = corner[1], c = corner[2], d = corner[3];
                return true;
            case FaceShape::divided:
                break;
        }
        a = corner[sub];
        b = 0.5 * (corner[sub] + corner[(sub + 1) % n]);
        c = centroid[f];
        d = 0.5 * (corner[(sub + n - 1) % n] + corner[sub]);
        return true;
    }

    /// The cage polygon's UVs at a validated point.
    UvSample cage_sample(const FacePoint& p) const {
        const uint32_t n = size(p.face);
        const glm::dvec2* c = corner_uv.data() + offsets[p.face];
        const double u = p.u, v = p.v;
        switch (shape_of(n, division)) {
            case FaceShape::triangle: {
                UvSample s;
                s.uv = c[0] * (1.0 - u - v) + c[1] * u + c[2] * v;
                s.duv_du = c[1] - c[0];
                s.duv_dv = c[2] - c[0];
                return s;
            }
            case FaceShape::quad:
                return bilinear(c[0], c[1], c[2], c[3], u, v);
            case FaceShape::divided:
                break;
        }
        glm::dvec2 a, b, m, d;
        bilinear_corners(p.face, p.sub, a, b, m, d);
        return bilinear(a, b, m, d, u, v);
    }
};

UvMap::UvMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UvMap::UvMap(UvMap&&) noexcept = default;
UvMap& UvMap::operator=(UvMap&&) noexcept = default;
UvMap::~UvMap() = default;

UvMap UvMap::from_cage(const Cage& cage, FaceDivision division) {
    detail::check_cage_uvs(cage);
    auto impl = std::make_unique<Impl>();
    impl->division = division;
    impl->offsets = detail::corner_offsets(cage);
    impl->corner_uv.resize(cage.uv_indices.size());
    for (size_t i = 0; i < cage.uv_indices.size(); ++i)
        impl->corner_uv[i] = glm::dvec2(cage.uvs[cage.uv_indices[i]]);
    impl->centroid.resize(cage.num_faces());
    for (uint32_t f = 0; f < cage.num_faces(); ++f) {
        glm::dvec2 sum(0.0);
        for (uint32_t k = impl->offsets[f]; k < impl->offsets[f + 1]; ++k)
            sum += impl->corner_uv[k];
        impl->centroid[f] = sum / double(cage.face_sizes[f]);
    }
    impl->hole.assign(cage.num_faces(), 0);
    return UvMap(std::move(impl));
}

UvMap UvMap::from_surface(const Cage& cage, const subdiv::LimitSurface& surface) {
    const std::string prefix = detail::cage_prefix(cage);
    UvMap map = from_cage(cage, surface.division());
    if (!surface.has_uvs())
        throw Error(ErrorCode::invalid_argument,
                    prefix + "the surface has no UVs (built without SurfaceOptions::uvs)");
    const Topology& t = *surface.topology();
    if (t.num_faces() != cage.num_faces())
        throw Error(ErrorCode::invalid_argument,
                    prefix + "the surface has " + std::to_string(t.num_faces()) +
                        " faces but the cage has " + std::to_string(cage.num_faces()));
    for (uint32_t f = 0; f < cage.num_faces(); ++f) {
        if (t.face_size(f) != cage.face_sizes[f])
            throw Error(ErrorCode::invalid_argument, prefix + "face " + std::to_string(f) +
                                                         " of the surface differs from the cage's");
        map.impl_->hole[f] = surface.is_hole(f) ? 1 : 0;
        map.impl_->any_hole = map.impl_->any_hole || surface.is_hole(f);
    }
    map.impl_->surface = &surface;
    return map;
}

FaceDivision UvMap::division() const { return impl_->division; }
uint32_t UvMap::num_faces() const { return impl_->num_faces(); }
uint32_t UvMap::face_size(uint32_t f) const { return impl_->size(f); }
bool UvMap::has_face(uint32_t f) const { return f < impl_->num_faces() && !impl_->hole[f]; }

bool UvMap::is_affine(uint32_t f, uint32_t sub) const {
    const Impl& m = *impl_;
    if (m.surface && !m.hole[f]) return false;
    glm::dvec2 a, b, c, d;
    if (!m.bilinear_corners(f, sub, a, b, c, d)) return true;
    // The bilinear term's coefficient, a - b + c - d, is zero exactly.
    return a + c == b + d;
}

void UvMap::sample(Span<const FacePoint> points, UvSample* out) const {
    const Impl& m = *impl_;
    for (size_t i = 0; i < points.size(); ++i) m.validate(points[i], i);
    if (!m.surface) {
        for (size_t i = 0; i < points.size(); ++i) out[i] = m.cage_sample(points[i]);
        return;
    }
    // Limit UVs for the points on the surface; cage UVs on holes.
    std::vector<FacePoint> on_surface;
    std::vector<size_t> where;
    const bool all = !m.any_hole;
    if (!all) {
        for (size_t i = 0; i < points.size(); ++i) {
            if (m.hole[points[i].face]) {
                out[i] = m.cage_sample(points[i]);
            } else {
                on_surface.push_back(points[i]);
                where.push_back(i);
            }
        }
    }
    const Span<const FacePoint> query = all ? points : Span<const FacePoint>(on_surface);
    std::vector<glm::dvec2> uv(query.size()), du(query.size()), dv(query.size());
    m.surface->evaluate_uv(query, uv.data(), du.data(), dv.data());
    for (size_t q = 0; q < query.size(); ++q) {
        UvSample& s = out[all ? q : where[q]];
        s.uv = uv[q];
        s.duv_du = du[q];
        s.duv_dv = dv[q];
    }
}

std::vector<UvSample> UvMap::sample(Span<const FacePoint> points) const {
    std::vector<UvSample> out(points.size());
    sample(points, out.data());
    return out;
}

}  // namespace meshcolors::bake
