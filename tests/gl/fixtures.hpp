#pragma once
// Shared set-up of the gl tests: a cage with mesh colors, its atlas and render mesh, and
// the comparison of a GPU render with the CPU evaluation at every pixel's face point.

#include <memory>
#include <optional>
#include <string>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::testing {

/// A cage, its mesh colors (filled with a built-in fill), atlas and render mesh.
struct Scene {
    Cage cage;
    std::shared_ptr<const Topology> topology;
    std::optional<subdiv::LimitSurface> surface;
    MeshColors colors;
    atlas::MeshColorAtlas atlas;
    gl::RenderMesh mesh;
};

/// `path` under the limit surface of `scheme` (none: the cage polygons), every face at
/// `resolution`, u8 RGB colors from builtin fill `fill_name`.
Scene make_scene(const std::string& path, std::optional<subdiv::Scheme> scheme, uint32_t resolution,
                 const std::string& fill_name);
/// The same for a cage made in the test (e.g. bench::torus_cage).
Scene make_scene(Cage cage, std::optional<subdiv::Scheme> scheme, uint32_t resolution,
                 const std::string& fill_name);
/// Rebuilds the atlas and the render mesh after scene.colors changed.
void repack(Scene& scene, const atlas::AtlasOptions& options = {});

/// The one renderer of a test process (creating it fails the test with EGL's message).
gl::Renderer& test_renderer();

/// `mesh` with `atlas` (rgba8) through the test renderer: size x size pixels, unlit, with
/// the ID pass.
gl::RenderResult render_with_atlas(const gl::RenderMesh& mesh, const atlas::MeshColorAtlas& atlas,
                                   TextureFilter filter, const View& view, uint32_t size);

/// Pixels whose 3x3 neighbourhood lies on one (face, sub): no silhouette or edge aliasing.
bool interior_pixel(const gl::RenderImage& id, uint32_t x, uint32_t y);

/// The face point an ID pixel names (clamped into the face's domain).
FacePoint pixel_point(const Scene& scene, const gl::RenderImage& id, uint32_t x, uint32_t y);

/// GPU colors against the CPU at every interior covered pixel.
struct CpuComparison {
    uint64_t covered = 0;         ///< pixels with a face
    uint64_t compared = 0;        ///< interior pixels compared
    double worst_evaluate = 0.0;  ///< largest |GPU - evaluate(colors, p)| over RGB
    double worst_atlas = 0.0;     ///< largest |GPU - sample_atlas(atlas, p, level)|
    uint64_t over_tolerance = 0;  ///< pixels beyond `tolerance` against evaluate
    /// Included above and also counted apart: pixels on triangles that share a block with
    /// a partner triangle (their lattices share the block's diagonal texels, so between
    /// lattice points the bilinear filter departs from linear interpolation by up to a
    /// quarter of the cell's twist, docs/atlas.md: zero for locally linear colors) ...
    uint64_t paired_triangle_pixels = 0;
    double worst_paired_evaluate = 0.0;
    /// ... and on lone triangles of a unit-range (8-bit) atlas (where c3 = c1 + c2 - c0
    /// leaves [0, 1] the atlas shifts c0; the diagonal is chosen to need the least).
    uint64_t shifted_triangle_pixels = 0;
    double worst_shifted_evaluate = 0.0;
};
/// `unit_range`: the atlas was packed with TexelRange::unit (8-bit textures).
CpuComparison compare_with_cpu(const Scene& scene, const gl::RenderResult& render, uint32_t level,
                               double tolerance, bool unit_range = false);

}  // namespace meshcolors::testing
