#pragma once
// Private: closest points on a triangle mesh through Embree's point queries (the seed of
// the transfer's closest-point search).

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace meshcolors::transfer::detail {

/// Closest point on triangle (a, b, c) to p, as barycentrics of b and c (point =
/// a + s (b - a) + t (c - a)); returns the squared distance. Degenerate triangles work.
double closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                 const glm::dvec3& c, double& s, double& t);

/// A static triangle mesh with closest-point queries. Thread-safe queries after
/// construction; not copyable.
class ClosestPointIndex {
  public:
    /// `indices`: three vertex indices per triangle; `groups`: one id per triangle (the
    /// patch it belongs to: candidates come from distinct groups). Throws Error(backend)
    /// when Embree fails, invalid_argument when there are no triangles.
    ClosestPointIndex(std::vector<glm::vec3> vertices, std::vector<uint32_t> indices,
                      std::vector<uint32_t> groups);
    ~ClosestPointIndex();
    ClosestPointIndex(const ClosestPointIndex&) = delete;
    ClosestPointIndex& operator=(const ClosestPointIndex&) = delete;

    struct Hit {
        uint32_t triangle = UINT32_MAX;  ///< UINT32_MAX: none
        double s = 0.0, t = 0.0;         ///< barycentrics of the triangle's 2nd and 3rd corner
        double distance2 = 0.0;
    };
    /// Most candidates closest() returns.
    static constexpr int kMaxCandidates = 4;
    /// The closest points of the mesh to p within `radius` in up to `count` (<=
    /// kMaxCandidates) distinct groups, nearest first (ties: the lower triangle index);
    /// returns how many (0: nothing within the radius).
    int closest(const glm::vec3& p, Hit* out, int count, float radius) const;

    size_t num_triangles() const { return indices_.size() / 3; }

  private:
    std::vector<glm::vec3> vertices_;
    std::vector<uint32_t> indices_;
    std::vector<uint32_t> groups_;
    void* device_ = nullptr;
    void* scene_ = nullptr;
};

}  // namespace meshcolors::transfer::detail
