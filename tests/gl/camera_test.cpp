// The GL camera follows the rt layer's view convention (rt/camera.hpp) pixel for pixel.

#include "meshcolors/gl/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "meshcolors/core/error.hpp"

namespace meshcolors::gl {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The primary ray of pixel position (px, py) as rt/camera.hpp defines it.
glm::dvec3 convention_ray(const Camera& c, uint32_t w, uint32_t h, double px, double py) {
    const double t = std::tan(20.0 * kPi / 180.0);
    const double nx = (2.0 * px / w - 1.0) * t * double(w) / double(h);
    const double ny = (1.0 - 2.0 * py / h) * t;
    return glm::normalize(c.forward + nx * c.right + ny * c.up);
}

TEST(Camera, RaysThroughPixelCentresProjectOntoThem) {
    const uint32_t w = 320, h = 200;
    for (const View view : {View{}, View{-75.0, 60.0, 4.0}, View{180.0, -30.0, 2.0}}) {
        const Camera c = make_camera({-1, -2, -3}, {3, 1, 2}, view, w, h);
        for (const auto& [x, y] : {std::pair{0u, 0u}, {319u, 0u}, {160u, 100u}, {7u, 199u}}) {
            const double px = x + 0.5, py = y + 0.5;
            const glm::dvec3 point = c.eye + 3.0 * c.radius * convention_ray(c, w, h, px, py);
            const glm::vec4 clip =
                c.projection_matrix * c.view_matrix * glm::vec4(glm::vec3(point), 1.0f);
            const double wx = (clip.x / clip.w * 0.5 + 0.5) * w;
            const double wy_gl = (clip.y / clip.w * 0.5 + 0.5) * h;  // bottom-up
            EXPECT_NEAR(wx, px, 2e-3);
            EXPECT_NEAR(h - wy_gl, py, 2e-3);  // top-down pixel rows
            EXPECT_GT(clip.w, 0.0f);
            EXPECT_LT(std::fabs(clip.z / clip.w), 1.0f);  // inside near and far
        }
    }
}

TEST(Camera, ConventionFacts) {
    const Camera c = make_camera({-1, -1, -1}, {1, 1, 1}, View{0.0, 0.0, 2.6}, 100, 100);
    EXPECT_NEAR(c.eye.z, 2.6 * std::sqrt(3.0), 1e-9);  // azimuth 0: the eye on +Z
    const Camera side = make_camera({-1, -1, -1}, {1, 1, 1}, View{90.0, 0.0, 2.6}, 100, 100);
    EXPECT_NEAR(side.eye.x, 2.6 * std::sqrt(3.0), 1e-9);  // azimuth 90: on +X
    const Camera framed = make_camera({-1, -1, -1}, {1, 1, 1}, View{}, 100, 50);
    EXPECT_NEAR(framed.distance, framing_distance(100, 50) * std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(framing_distance(100, 100), 1.0 / std::sin(20.0 * kPi / 180.0), 1e-12);
    EXPECT_THROW(make_camera({0, 0, 0}, {1, 1, 1}, View{0.0, 91.0, 3.0}, 10, 10), Error);
    EXPECT_THROW(make_camera({0, 0, 0}, {1, 1, 1}, View{}, 0, 10), Error);
}

}  // namespace
}  // namespace meshcolors::gl
