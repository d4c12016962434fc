// Face areas and resolutions from a density of colors per unit area: the limit surface's
// area agrees with a fine tessellation of it, the bilinear surface of a planar quad has the
// cage's area, quadrupling the density doubles the resolution, and the areas do not depend
// on the thread count.

#include "meshcolors/subdiv/density.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::subdiv {
namespace {

struct Built {
    std::string name;
    Cage cage;
    LimitSurface surface;
    ColorLayout layout;
};

SurfaceOptions options_for(Scheme s) {
    SurfaceOptions o;
    o.scheme = s;
    o.topology.allow_non_manifold_edges = true;
    o.topology.allow_inconsistent_orientation = true;
    return o;
}

// Every bundled shape whose surface builds (pole360 shapes left out: 360-valent poles
// make the reference tessellation below needlessly slow), with a resolution-1 layout.
const std::vector<Built>& built() {
    static const std::vector<Built> all = [] {
        std::vector<Built> out;
        for (const std::string& path : testing::opensubdiv_shapes()) {
            const std::string name = testing::shape_name(path);
            if (name.find("pole360") != std::string::npos) continue;
            Cage cage = io::read_cage(path);
            try {
                LimitSurface s =
                    LimitSurface::build(cage, options_for(scheme_from_file_name(path)));
                ColorLayout l =
                    ColorLayout::uniform(s.topology(), 1, Positioning::quad, s.division());
                out.push_back({name, std::move(cage), std::move(s), std::move(l)});
            } catch (const Error&) {
            }
        }
        return out;
    }();
    return all;
}

std::vector<uint32_t> all_faces(const Cage& c) {
    std::vector<uint32_t> f(c.num_faces());
    for (uint32_t i = 0; i < c.num_faces(); ++i) f[i] = i;
    return f;
}

// Area of a face's limit surface from a 32 x 32 triangulated grid per sub-face.
double tessellated_area(const LimitSurface& s, const ColorLayout& l, uint32_t f) {
    if (s.is_hole(f)) return 0.0;
    constexpr int n = 32;
    const bool triangle = l.face_shape(f) == FaceShape::triangle;
    double area = 0.0;
    for (uint32_t sub = 0; sub < s.num_subfaces(f); ++sub) {
        std::vector<FacePoint> pts;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) pts.push_back({f, sub, float(i) / n, float(j) / n});
        if (triangle)
            for (auto& p : pts)
                if (p.u + p.v > 1.0f) p = {f, sub, 0.0f, 0.0f};  // unused below
        const std::vector<LimitPoint> lp = s.evaluate(pts);
        auto at = [&](int i, int j) { return lp[size_t(j) * (n + 1) + i].position; };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (triangle && i + j + 1 > n) continue;
                area +=
                    0.5 * glm::length(glm::cross(at(i + 1, j) - at(i, j), at(i, j + 1) - at(i, j)));
                if (triangle && i + j + 2 > n) continue;
                area += 0.5 * glm::length(glm::cross(at(i + 1, j) - at(i + 1, j + 1),
                                                     at(i, j + 1) - at(i + 1, j + 1)));
            }
    }
    return area;
}

TEST(FaceAreas, LimitSurfaceAgreesWithAFineTessellation) {
    size_t faces = 0;
    for (const Built& b : built()) {
        SCOPED_TRACE(b.name);
        const std::vector<uint32_t> all = all_faces(b.cage);
        const std::vector<double> areas = face_areas(&b.surface, b.cage, b.layout, all);
        ASSERT_EQ(areas.size(), all.size());
        for (uint32_t f = 0; f < std::min<uint32_t>(b.cage.num_faces(), 16); ++f) {
            const double ref = tessellated_area(b.surface, b.layout, f);
            // A chordal tessellation underestimates a curved surface a little.
            EXPECT_NEAR(areas[f], ref, 0.02 * ref + 1e-12) << "face " << f;
            ++faces;
        }
    }
    EXPECT_GT(faces, 1000u);
}

TEST(FaceAreas, BilinearPlanarQuadsHaveTheirCageArea) {
    size_t checked = 0;
    for (const std::string& path : testing::opensubdiv_shapes()) {
        if (testing::shape_name(path) != "bilinear_cube" &&
            testing::shape_name(path) != "catmark_cube")
            continue;
        const Cage cage = io::read_cage(path);
        const LimitSurface s = LimitSurface::build(cage, options_for(Scheme::bilinear));
        const ColorLayout l =
            ColorLayout::uniform(s.topology(), 1, Positioning::quad, s.division());
        const std::vector<uint32_t> all = all_faces(cage);
        const std::vector<double> limit = face_areas(&s, cage, l, all);
        const std::vector<double> polygon = face_areas(nullptr, cage, l, all);
        for (size_t f = 0; f < all.size(); ++f) {
            EXPECT_NEAR(limit[f], polygon[f], 1e-9 * polygon[f]) << "face " << f;
            ++checked;
        }
    }
    EXPECT_GT(checked, 0u);
}

TEST(ResolutionsForDensity, FourTimesTheDensityDoublesTheResolution) {
    for (const Built& b : built()) {
        SCOPED_TRACE(b.name);
        const std::vector<uint32_t> all = all_faces(b.cage);
        const std::vector<double> areas = face_areas(&b.surface, b.cage, b.layout, all);
        double mean = 0.0;
        for (double a : areas) mean += a / double(areas.size());
        if (!(mean > 0.0)) continue;
        const double density = 64.0 / mean;
        const auto r1 = resolutions_for_density(&b.surface, b.cage, b.layout, all, density);
        const auto r4 = resolutions_for_density(&b.surface, b.cage, b.layout, all, 4 * density);
        for (size_t f = 0; f < all.size(); ++f) {
            if (areas[f] * density < 4.0) continue;  // resolution 1 either way
            EXPECT_EQ(r4[f], 2 * r1[f]) << "face " << f;
            EXPECT_EQ(r1[f] & (r1[f] - 1), 0u) << "face " << f << ": not a power of two";
        }
    }
}

TEST(FaceAreas, SameForAnyThreadCount) {
    for (const Built& b : built()) {
        if (b.cage.num_faces() < 50) continue;
        SCOPED_TRACE(b.name);
        const std::vector<uint32_t> all = all_faces(b.cage);
        std::vector<double> one, two;
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
            one = face_areas(&b.surface, b.cage, b.layout, all);
        }
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
            two = face_areas(&b.surface, b.cage, b.layout, all);
        }
        ASSERT_EQ(one, two);
    }
}

TEST(ResolutionsForDensity, BadArgumentsGiveClearErrors) {
    const Built& b = built().front();
    const std::vector<uint32_t> bad = {b.cage.num_faces()};
    const std::vector<uint32_t> ok = {0};
    EXPECT_THROW(resolutions_for_density(nullptr, b.cage, b.layout, ok, 0.0), Error);
    EXPECT_THROW(resolutions_for_density(nullptr, b.cage, b.layout, ok, NAN), Error);
    try {
        (void)resolutions_for_density(&b.surface, b.cage, b.layout, bad, 1.0);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("face " + std::to_string(b.cage.num_faces())),
                  std::string::npos);
    }
    // A layout of the other face division: refused on a cage with a triangle, where it is
    // another lattice; accepted on one without, where the two are the same (divisions_agree).
    bool refused = false, accepted = false;
    for (const Built& c : built()) {
        const FaceDivision other = c.layout.division() == FaceDivision::quads
                                       ? FaceDivision::natural
                                       : FaceDivision::quads;
        const ColorLayout wrong =
            ColorLayout::uniform(c.surface.topology(), 1, Positioning::quad, other);
        if (divisions_agree(*c.surface.topology(), other, c.layout.division())) {
            EXPECT_EQ(resolutions_for_density(&c.surface, c.cage, wrong, ok, 1.0),
                      resolutions_for_density(&c.surface, c.cage, c.layout, ok, 1.0))
                << c.name;
            accepted = true;
        } else {
            EXPECT_THROW(resolutions_for_density(&c.surface, c.cage, wrong, ok, 1.0), Error)
                << c.name;
            refused = true;
        }
        if (refused && accepted) break;
    }
    EXPECT_TRUE(refused);
    EXPECT_TRUE(accepted);
}

}  // namespace
}  // namespace meshcolors::subdiv
