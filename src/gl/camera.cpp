// GL cameras: the shared view frame (core/view.hpp) and OpenGL matrices.

#include "meshcolors/gl/camera.hpp"

#include <cmath>
#include <glm/geometric.hpp>

namespace meshcolors::gl {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace

Camera make_camera(const glm::vec3& box_min, const glm::vec3& box_max, const View& view,
                   uint32_t width, uint32_t height) {
    const ViewFrame frame =
        make_view_frame(glm::dvec3(box_min), glm::dvec3(box_max), view, width, height);
    Camera c;
    c.eye = frame.eye;
    c.target = frame.target;
    c.forward = frame.forward;
    c.right = frame.right;
    c.up = frame.up;
    c.radius = frame.radius;
    c.distance = frame.distance;
    c.near_plane = frame.near_plane;
    c.far_plane = frame.far_plane;

    // World to eye: rows right, up, -forward (eye looks down -Z), translated by -eye.
    glm::dmat4 v(1.0);
    for (int i = 0; i < 3; ++i) {
        v[i][0] = c.right[i];
        v[i][1] = c.up[i];
        v[i][2] = -c.forward[i];
    }
    v[3][0] = -glm::dot(c.right, c.eye);
    v[3][1] = -glm::dot(c.up, c.eye);
    v[3][2] = glm::dot(c.forward, c.eye);
    c.view_matrix = glm::mat4(v);

    // Eye to clip: x_ndc = x / (-z tan(vfov/2) aspect), y_ndc = y / (-z tan(vfov/2)).
    const double t = std::tan(radians(kFieldOfViewDegrees) / 2.0);
    const double aspect = double(width) / double(height);
    const double n = c.near_plane, f = c.far_plane;
    glm::dmat4 p(0.0);
    p[0][0] = 1.0 / (t * aspect);
    p[1][1] = 1.0 / t;
    p[2][2] = -(f + n) / (f - n);
    p[2][3] = -1.0;
    p[3][2] = -2.0 * f * n / (f - n);
    c.projection_matrix = glm::mat4(p);
    return c;
}

}  // namespace meshcolors::gl
