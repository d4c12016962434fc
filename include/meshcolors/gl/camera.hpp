#pragma once
/// \file camera.hpp
/// GL cameras for the shared view convention of include/meshcolors/core/view.hpp: the
/// same frame as every other renderer, plus OpenGL's view and projection matrices. GL and
/// Embree renders of the same View line up pixel for pixel.

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "meshcolors/core/view.hpp"

namespace meshcolors::gl {

/// Vertical field of view of every render, degrees (view.hpp).
constexpr double kFieldOfViewDegrees = kVerticalFovDegrees;

/// A camera for one image.
struct Camera {
    glm::dvec3 eye{0.0}, target{0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0};
    double radius = 1.0;    ///< bounding radius, world units
    double distance = 0.0;  ///< eye to target, world units
    double near_plane = 0.01, far_plane = 100.0;
    glm::mat4 view_matrix{1.0f};        ///< world to eye (looking down -Z)
    glm::mat4 projection_matrix{1.0f};  ///< eye to clip, OpenGL conventions
};

/// The camera of `view` for the box [box_min, box_max] and a width x height image (core
/// make_view_frame plus the matrices). Throws invalid_argument for an empty image, a
/// non-finite view or an elevation outside [-90, 90].
Camera make_camera(const glm::vec3& box_min, const glm::vec3& box_max, const View& view,
                   uint32_t width, uint32_t height);

}  // namespace meshcolors::gl
