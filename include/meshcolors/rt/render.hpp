#pragma once
/// \file render.hpp
/// Ray-traced reference images of a Scene: one primary ray per pixel through its centre
/// (camera.hpp), or S x S rays on a regular sub-pixel grid averaged (a supersampled
/// reference for filtering), shaded by a ColorSource (shading.hpp), multithreaded over
/// tiles with TBB (the same image for any thread count), with an optional ID pass (face,
/// sub-face, u, v and a hit mask per pixel).

#include <cstdint>
#include <functional>
#include <glm/vec4.hpp>
#include <vector>

#include "meshcolors/core/progress.hpp"
#include "meshcolors/rt/camera.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/rt/shading.hpp"

namespace meshcolors::rt {

struct RenderOptions {
    uint32_t width = 512;   ///< pixels
    uint32_t height = 512;  ///< pixels
    View view;              ///< camera.hpp
    TextureFilter filter = TextureFilter::bilinear;
    Lighting lighting;
    /// RGBA of pixels whose ray misses (alpha 0: transparent).
    glm::vec4 background{0.0f, 0.0f, 0.0f, 0.0f};
    /// Shade undisplaced surfaces with OpenSubdiv's limit normal (smooth) instead of the
    /// tessellation's geometric normal. Displaced surfaces always use the geometric one.
    bool smooth_normals = true;
    /// Fill RenderResult::id (from the pixel's sample nearest its centre).
    bool id_pass = false;
    /// S: S x S primary rays per pixel through the centres of an S x S sub-pixel grid, their
    /// colors (the background where a ray misses) averaged with equal weights. 1: one ray
    /// through the pixel centre. Trilinear ray differentials then span one sub-pixel.
    uint32_t samples_per_axis = 1;
    /// Square tiles of this many pixels are the unit of parallel work.
    uint32_t tile_size = 16;
    /// Tiles done of all tiles (core/progress.hpp); returning false cancels the render.
    ProgressFunction progress;
};

/// Per-pixel hit data, rows top to bottom. Missed pixels: hit 0, face kInvalidIndex,
/// sub 0, u = v = 0.
struct IdPass {
    std::vector<uint32_t> face;
    std::vector<uint32_t> sub;
    std::vector<float> u;
    std::vector<float> v;
    std::vector<uint8_t> hit;
};

struct RenderResult {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> rgba;  ///< width * height * 4, rows top to bottom, linear, not premultiplied
    IdPass id;                ///< filled when RenderOptions::id_pass
    uint64_t rays = 0;        ///< primary rays (pixels * samples_per_axis^2)
    uint64_t hits = 0;
    double seconds = 0.0;  ///< tracing and shading (no scene build)
};

/// Renders `scene` colored by `colors`. Throws Error(invalid_argument) for an empty
/// image, samples_per_axis 0 or above 64, trilinear filtering of mesh colors without a mip chain
/// (resolutions that are not powers of two), or a cancelled render.
RenderResult render(const Scene& scene, const ColorSource& colors, const RenderOptions& options);

}  // namespace meshcolors::rt
