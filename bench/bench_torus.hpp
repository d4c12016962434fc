#pragma once
// The generated model most benchmarks measure: a closed torus of n x m quads. Face (x, y)
// has the corners (x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1) (indices wrap), vertex
// (x, y) sits at ((R + r cos b) cos a, (R + r cos b) sin a, r sin b), a = 2 pi x / n,
// b = 2 pi y / m. Every vertex is regular (valence 4), so a cage of n x n faces measures
// the common case of an all-quad asset of n^2 faces.

#include <cmath>
#include <cstdint>
#include <memory>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/topology.hpp"

namespace meshcolors::bench {

inline Cage torus_cage(uint32_t n, uint32_t m, double major = 2.0, double minor = 1.0) {
    Cage cage;
    cage.name = "torus";
    const double pi = 3.14159265358979323846;
    cage.positions.reserve(size_t(n) * m);
    for (uint32_t y = 0; y < m; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            const double a = 2 * pi * x / n, b = 2 * pi * y / m;
            cage.positions.emplace_back(float((major + minor * std::cos(b)) * std::cos(a)),
                                        float((major + minor * std::cos(b)) * std::sin(a)),
                                        float(minor * std::sin(b)));
        }
    auto id = [n, m](uint32_t x, uint32_t y) { return (y % m) * n + (x % n); };
    cage.face_sizes.assign(size_t(n) * m, 4);
    cage.face_vertices.reserve(size_t(n) * m * 4);
    for (uint32_t y = 0; y < m; ++y)
        for (uint32_t x = 0; x < n; ++x)
            for (uint32_t v : {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)})
                cage.face_vertices.push_back(v);
    return cage;
}

/// The topology of torus_cage(n, n).
inline std::shared_ptr<const Topology> torus_topology(uint32_t n) {
    return std::make_shared<const Topology>(torus_cage(n, n).topology());
}

}  // namespace meshcolors::bench
