#pragma once
/// \file tessellation.hpp
/// The render mesh (docs/design.md section 1): triangles that follow every face's color
/// lattice. Each face (each sub-face of a divided face) of block resolution B (its atlas
/// block's, or its lattice resolution without an atlas) becomes a grid of n x n cells,
/// n = B * k with k >= 1 per lattice cell, or fewer where TessellationOptions caps n
/// (max_cells, max_vertices): a quad grid split into triangles for quads and sub-faces, a
/// triangular grid for triangles.
///
/// A coarser grid than the lattice draws the same texels: the 4D coordinates
/// (MeshColorAtlas::coordinate) are affine in (u, v) on each block (each triangle of a
/// triangle pair), so interpolating them across a larger render triangle gives what the
/// lattice's triangles give, and the shader filters per fragment. What a coarse grid loses
/// is geometry: its triangles are chords of the limit surface (or of a non-planar cage
/// quad) between fewer surface points, which moves silhouettes and shading by up to the
/// surface's deviation from those chords (the gl layer does not displace, so no
/// displacement detail is lost). Vertices are evaluated on the limit surface
/// (LimitSurface::evaluate) or, without a surface, on the cage polygons (cage_position),
/// and carry their face point, their 4D mesh color texture coordinate
/// (MeshColorAtlas::coordinate) and a face-varying UV for ordinary 2D textures.
///
/// Faces do not share vertices (each carries its own face point). Where neighbouring
/// faces have different block resolutions their grids meet in T-junctions, which can leave
/// pixel-sized gaps on a curved surface; uniform resolutions have none.

#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/core/uninitialized.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::gl {

/// UV of a face point, for 2D textures (e.g. a bake layer's UvMap, wrapped by the caller).
using UvFunction = std::function<glm::vec2(const FacePoint& point)>;

struct TessellationOptions {
    /// Grid cells per lattice cell along each face direction (>= 1).
    uint32_t subdivisions = 2;
    /// At most this many grid cells along each side of a face (sub-face): n = min(B *
    /// subdivisions, max_cells). 0: no cap.
    uint32_t max_cells = 0;
    /// At most this many vertices in all (0: no budget): where B * subdivisions cells per
    /// side would make more, n is capped at the largest cap that keeps within the budget
    /// (cells_for_vertex_budget; at least 1 cell, even when that still exceeds it), and at
    /// max_cells if that is lower.
    uint64_t max_vertices = 0;
    /// Where vertex UVs come from: this function when set; otherwise the limit surface's
    /// face-varying UVs when it has them, the cage's UVs (interpolated like cage_position)
    /// when there is no surface; otherwise (0, 0).
    /// Called from several threads at once (the vertices are made in parallel): it must
    /// be safe to call concurrently (UvMap's lookups are).
    UvFunction uvs;
    /// Progress over the faces (their grids made, evaluated and textured), reported
    /// between steps of 16,384 faces; returning false cancels (Error(cancelled)).
    ProgressFunction progress;
};

/// One render-mesh vertex, laid out for a vertex buffer (the renderer's attribute
/// locations follow this order).
struct RenderVertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};   ///< unit (limit normal, or the cage polygon's)
    glm::vec2 ts{0.0f};       ///< TexCoord4::ts
    glm::vec2 td{0.0f};       ///< TexCoord4::td
    glm::vec2 uv{0.0f};       ///< face-varying UV
    glm::vec2 face_uv{0.0f};  ///< FacePoint u, v
    uint32_t face = 0;        ///< FacePoint face
    uint32_t sub = 0;         ///< FacePoint sub
    /// Coarsest mip level the vertex's block has (log2 B); the shader clamps to it.
    float max_level = 0.0f;
    /// Where anisotropic filtering may place its samples (in ts): the vertex's block
    /// [block_origin, block_origin + block_resolution]^2 (AtlasBlock::origin_s and
    /// resolution; a triangle pair's whole block), beyond the sides flagged in open_sides
    /// (bits 1, 2, 4, 8: x = low, x = high, y = low, y = high), where the neighbour across
    /// that edge continues in the atlas (it shares the side's texel column or row).
    glm::vec2 block_origin{0.0f};
    float block_resolution = 0.0f;
    float open_sides = 0.0f;
    /// 1 on a triangle without a partner (its samples also stay in u, v >= 0, u + v <= 1:
    /// beyond its diagonal lie interpolated texels), 0 otherwise.
    float lone_triangle = 0.0f;
};

struct RenderMesh {
    /// Allocated without being written and filled by the TBB workers (core/uninitialized.hpp).
    UninitializedVector<RenderVertex> vertices;
    UninitializedVector<uint32_t> indices;  ///< triangles, counter-clockwise seen from outside
    /// Bounding box of the cage positions (what every camera frames; see camera.hpp).
    glm::vec3 box_min{0.0f}, box_max{0.0f};
    bool has_uvs = false;  ///< vertices carry real UVs (not the (0, 0) fallback)

    uint32_t num_triangles() const { return static_cast<uint32_t>(indices.size() / 3); }
};

/// How large tessellate()'s mesh would be, counted without making it.
struct RenderMeshSize {
    uint64_t vertices = 0;
    uint64_t indices = 0;
    /// The cap on cells per face side that the options resolve to (max_cells and
    /// max_vertices together; 0: none, every grid follows the lattice). Passing it back as
    /// max_cells, with max_vertices = 0, tessellates the same mesh without resolving the
    /// budget again.
    uint32_t max_cells = 0;
    /// The mesh's own bytes: its vertices and indices.
    uint64_t bytes() const;
};
RenderMeshSize render_mesh_size(const Cage& cage, const ColorLayout& layout,
                                const subdiv::LimitSurface* surface,
                                const atlas::MeshColorAtlas* atlas,
                                const TessellationOptions& options = {});

/// The largest cap on cells per face side (TessellationOptions::max_cells) for which the
/// mesh of `options` (its subdivisions and max_cells) has at most `max_vertices` vertices;
/// 0 when it has that few without a further cap, 1 when even one cell per face exceeds
/// the budget. O(faces) once, then O(log n) counts over the distinct grid sizes.
uint32_t cells_for_vertex_budget(const Cage& cage, const ColorLayout& layout,
                                 const subdiv::LimitSurface* surface,
                                 const atlas::MeshColorAtlas* atlas,
                                 const TessellationOptions& options, uint64_t max_vertices);

/// Tessellates `layout`'s faces. `surface` (may be null: the cage polygons) must have the
/// layout's division; `atlas` (may be null: no 4D coordinates, B = lattice resolution)
/// must be packed from mesh colors on `layout`. Hole faces are left out; span faces of
/// trimmed CAD patches (NurbsModel::render_meshes, io/cad.hpp) are drawn through their
/// patch's render triangulation instead of a grid, its vertices evaluated on the surface at
/// their face points like all others. Throws
/// invalid_argument for subdivisions == 0, a mismatched division, or an atlas of another
/// layout; throws unsupported (before allocating) when the mesh would not fit in the memory
/// this process may use (core/memory.hpp) or would need indices beyond 32 bits.
/// O(sum of n^2) vertices, made on TBB face by face at offsets counted beforehand:
/// the same bytes for any number of threads. Each worker takes a run of faces through
/// every step (grids, surface points, 4D coordinates, UVs, missing normals) with its own
/// scratch, and is the first to touch its part of the mesh's arrays.
RenderMesh tessellate(const Cage& cage, const ColorLayout& layout,
                      const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas* atlas,
                      const TessellationOptions& options = {});

}  // namespace meshcolors::gl
