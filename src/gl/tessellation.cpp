// The render mesh: a grid per face (sub-face) that follows its color lattice.

#include "meshcolors/gl/tessellation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/span.hpp"

namespace meshcolors::gl {
namespace {

/// The cage's face-varying UV at p, interpolated like cage_position interpolates positions.
glm::vec2 cage_uv(const Cage& cage, const ColorLayout& layout, const FacePoint& p) {
    const Topology& topology = layout.topology();
    const uint32_t n = topology.face_size(p.face);
    const uint32_t offset = topology.face_offset(p.face);
    auto corner = [&](uint32_t k) { return cage.uvs[cage.uv_indices[offset + (k % n)]]; };
    const float u = p.u, v = p.v;
    switch (layout.face_shape(p.face)) {
        case FaceShape::triangle:
            return (1.0f - u - v) * corner(0) + u * corner(1) + v * corner(2);
        case FaceShape::quad:
            return (1.0f - u) * (1.0f - v) * corner(0) + u * (1.0f - v) * corner(1) +
                   u * v * corner(2) + (1.0f - u) * v * corner(3);
        case FaceShape::divided:
            break;
    }
    glm::vec2 centroid(0.0f);
    for (uint32_t k = 0; k < n; ++k) centroid += corner(k);
    centroid /= float(n);
    const uint32_t k = p.sub;
    const glm::vec2 c0 = corner(k);
    const glm::vec2 c1 = 0.5f * (corner(k) + corner(k + 1));
    const glm::vec2 c3 = 0.5f * (corner(k + n - 1) + corner(k));
    return (1.0f - u) * (1.0f - v) * c0 + u * (1.0f - v) * c1 + u * v * centroid +
           (1.0f - u) * v * c3;
}

uint32_t log2_floor(uint32_t x) {
    uint32_t l = 0;
    while (x > 1) {
        x >>= 1;
        ++l;
    }
    return l;
}

/// Whether faces f and g share at least two corner vertices (an edge, for the faces the
/// packer chains), or are one face (its sub-faces).
bool neighbours(const Topology& topology, uint32_t f, uint32_t g) {
    if (f == g) return true;
    uint32_t shared = 0;
    for (uint32_t i = 0; i < topology.face_size(f); ++i)
        for (uint32_t j = 0; j < topology.face_size(g); ++j)
            shared += topology.face_vertex(f, i) == topology.face_vertex(g, j);
    return shared >= 2;
}

/// Per block, the sides of its texel square (bits 1, 2, 4, 8: x low, x high, y low, y high)
/// beyond which the neighbouring face continues in the atlas: a block of the same
/// resolution, of a neighbouring face, that shares the side's texel column (row) at every
/// level (origin_s one resolution apart, the same origin_d), as the packer chains blocks
/// across shared edges. Lone triangles have none and continue none (beyond their diagonal
/// lie interpolated texels, and their twin). O(blocks log blocks).
std::vector<uint8_t> continuing_sides(const atlas::MeshColorAtlas& atlas,
                                      const Topology& topology) {
    using Key = std::array<uint32_t, 4>;  // origin_s, origin_d
    auto lone = [](const atlas::AtlasBlock& b) {
        return b.shape == FaceShape::triangle && b.partner == kInvalidIndex;
    };
    // The blocks by origin (sorted (key, block) pairs: where two share an origin, the
    // first block), looked up on TBB.
    std::vector<std::pair<Key, uint32_t>> at;
    at.reserve(atlas.blocks.size());
    for (uint32_t i = 0; i < atlas.blocks.size(); ++i) {
        const atlas::AtlasBlock& b = atlas.blocks[i];
        if (!lone(b))
            at.push_back({Key{b.origin_s.x, b.origin_s.y, b.origin_d.x, b.origin_d.y}, i});
    }
    tbb::parallel_sort(at.begin(), at.end());
    std::vector<uint8_t> open(atlas.blocks.size(), 0);
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, uint32_t(atlas.blocks.size()), 1024),
        [&](const tbb::blocked_range<uint32_t>& r) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) {
                const atlas::AtlasBlock& b = atlas.blocks[i];
                if (lone(b)) continue;
                const uint32_t B = b.resolution;
                const int64_t x = b.origin_s.x, y = b.origin_s.y;
                const int64_t steps[4][2] = {{-int64_t(B), 0}, {B, 0}, {0, -int64_t(B)}, {0, B}};
                for (uint32_t side = 0; side < 4; ++side) {
                    const int64_t nx = x + steps[side][0], ny = y + steps[side][1];
                    if (nx < 0 || ny < 0) continue;
                    const Key key{uint32_t(nx), uint32_t(ny), b.origin_d.x, b.origin_d.y};
                    const auto it = std::lower_bound(at.begin(), at.end(), key,
                                                     [](const std::pair<Key, uint32_t>& e,
                                                        const Key& k) { return e.first < k; });
                    if (it == at.end() || it->first != key) continue;
                    const atlas::AtlasBlock& n = atlas.blocks[it->second];
                    if (n.resolution == B && neighbours(topology, b.face, n.face))
                        open[i] |= uint8_t(1u << side);
                }
            }
        });
    return open;
}

/// Appends the render triangulations of the trimmed patches: each vertex a face point of a
/// span face (appended to `points`, evaluated on the exact surface afterwards), with its
/// span face's block attributes; triangles as the reader made them (counter-clockwise
/// around the patch normal).
void append_trimmed_patches(const Cage& cage, const ColorLayout& layout,
                            const atlas::MeshColorAtlas* atlas,
                            const std::vector<uint8_t>& open_sides, std::vector<FacePoint>& points,
                            RenderMesh& mesh) {
    if (cage.nurbs == nullptr) return;
    const NurbsModel& model = *cage.nurbs;
    for (uint32_t p = 0; p < model.patches.size(); ++p) {
        const NurbsRenderMesh* trimmed = model.render_mesh(p);
        if (trimmed == nullptr) continue;
        const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
        for (const FacePoint& point : trimmed->points) {
            RenderVertex vertex;
            uint32_t block_resolution = layout.lattice_resolution(point.face);
            if (atlas != nullptr) {
                const size_t b = atlas->face_block[point.face];
                block_resolution = atlas->blocks[b].resolution;
                vertex.block_origin = glm::vec2(atlas->blocks[b].origin_s);
                vertex.open_sides = float(open_sides[b]);
            }
            vertex.face_uv = {point.u, point.v};
            vertex.face = point.face;
            vertex.sub = point.sub;
            vertex.max_level = float(log2_floor(block_resolution));
            vertex.block_resolution = float(block_resolution);
            points.push_back(point);
            mesh.vertices.push_back(vertex);
        }
        for (uint32_t index : trimmed->triangles) mesh.indices.push_back(first + index);
    }
}

/// Where each drawn face's grids go in the render mesh: its first vertex and index, and the
/// block resolution and atlas attributes of each of its sub-faces.
struct FaceGrids {
    std::vector<uint64_t> first_vertex, first_index;  // num_faces + 1 offsets
};

/// Vertices and indices of the grid of level n (triangular or square).
uint64_t grid_vertices(bool triangle, uint64_t n) {
    return triangle ? (n + 1) * (n + 2) / 2 : (n + 1) * (n + 1);
}
uint64_t grid_indices(bool triangle, uint64_t n) { return (triangle ? 3 : 6) * n * n; }

/// Cells along each side of the grid of a block of resolution B: B k, at most `cap` (0: no
/// cap).
uint64_t grid_cells(uint32_t block_resolution, uint32_t k, uint32_t cap) {
    const uint64_t n = uint64_t(block_resolution) * k;
    return cap == 0 ? n : std::min<uint64_t>(n, cap);
}

uint32_t block_resolution_of(const ColorLayout& layout, const atlas::MeshColorAtlas* atlas,
                             uint32_t f, uint32_t s) {
    if (atlas == nullptr) return layout.lattice_resolution(f);
    const size_t b = size_t(atlas->face_block[f]) + s;
    if (b >= atlas->blocks.size() || atlas->blocks[b].face != f || atlas->blocks[b].sub != s) {
        throw Error(ErrorCode::invalid_argument, "tessellation: the atlas has no block for face " +
                                                     std::to_string(f) + " sub-face " +
                                                     std::to_string(s));
    }
    return atlas->blocks[b].resolution;
}

bool drawn_as_grid(const Cage& cage, const subdiv::LimitSurface* surface, uint32_t f) {
    if (surface != nullptr && surface->is_hole(f)) return false;
    // A trimmed patch's span faces: append_trimmed_patches draws them.
    return !(cage.nurbs && cage.nurbs->in_trimmed_patch(f));
}

/// The vertices and indices of the trimmed patches' render triangulations.
RenderMeshSize trimmed_patches_size(const Cage& cage) {
    RenderMeshSize size;
    if (cage.nurbs == nullptr) return size;
    for (uint32_t p = 0; p < cage.nurbs->patches.size(); ++p) {
        if (const NurbsRenderMesh* trimmed = cage.nurbs->render_mesh(p)) {
            size.vertices += trimmed->points.size();
            size.indices += trimmed->triangles.size();
        }
    }
    return size;
}

/// The drawn grids by shape and uncapped cells per side (how many of each), and the
/// trimmed patches: the mesh size for any cap without visiting the faces again.
struct GridCensus {
    std::map<std::pair<bool, uint64_t>, uint64_t> grids;  // (triangle, B k) -> count
    RenderMeshSize trimmed;
    uint64_t largest_cells = 0;

    GridCensus(const Cage& cage, const ColorLayout& layout, const subdiv::LimitSurface* surface,
               const atlas::MeshColorAtlas* atlas, uint32_t k) {
        const Topology& topology = layout.topology();
        for (uint32_t f = 0; f < topology.num_faces(); ++f) {
            if (!drawn_as_grid(cage, surface, f)) continue;
            const bool triangle = layout.face_shape(f) == FaceShape::triangle;
            for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
                const uint64_t n = grid_cells(block_resolution_of(layout, atlas, f, s), k, 0);
                ++grids[{triangle, n}];
                largest_cells = std::max(largest_cells, n);
            }
        }
        trimmed = trimmed_patches_size(cage);
    }

    RenderMeshSize size(uint32_t cap) const {
        RenderMeshSize size = trimmed;
        for (const auto& [grid, count] : grids) {
            const uint64_t n = cap == 0 ? grid.second : std::min<uint64_t>(grid.second, cap);
            size.vertices += count * grid_vertices(grid.first, n);
            size.indices += count * grid_indices(grid.first, n);
        }
        size.max_cells = cap;
        return size;
    }

    /// cells_for_vertex_budget's answer (header).
    uint32_t budget_cap(uint32_t cap, uint64_t max_vertices) const {
        if (size(cap).vertices <= max_vertices) return 0;
        uint64_t lo = 1, hi = cap == 0 ? largest_cells : cap;  // size(hi) exceeds the budget
        if (size(1).vertices > max_vertices) return 1;
        while (hi - lo > 1) {  // size(lo) within the budget, size(hi) beyond it
            const uint64_t mid = lo + (hi - lo) / 2;
            (size(uint32_t(mid)).vertices <= max_vertices ? lo : hi) = mid;
        }
        return uint32_t(lo);
    }
};

/// The cap on cells per side that `options` resolve to (RenderMeshSize::max_cells).
uint32_t resolved_cap(const Cage& cage, const ColorLayout& layout,
                      const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas* atlas,
                      const TessellationOptions& options) {
    if (options.max_vertices == 0) return options.max_cells;
    const uint32_t k = std::max<uint32_t>(options.subdivisions, 1);
    const uint32_t budget = GridCensus(cage, layout, surface, atlas, k)
                                .budget_cap(options.max_cells, options.max_vertices);
    return budget == 0 ? options.max_cells : budget;
}

/// Writes face f's grids (vertices, face points and triangles) at their offsets; the face
/// point of vertex v goes to points[v - points_base].
void write_face_grids(const ColorLayout& layout, const atlas::MeshColorAtlas* atlas,
                      const std::vector<uint8_t>& open_sides, uint32_t k, uint32_t cap, uint32_t f,
                      uint64_t first_vertex, uint64_t first_index, FacePoint* points,
                      uint64_t points_base, RenderVertex* vertices, uint32_t* indices) {
    const bool triangle = layout.face_shape(f) == FaceShape::triangle;
    const bool half = layout.face_shape(f) == FaceShape::divided;
    uint64_t v = first_vertex;
    uint32_t* out = indices + first_index;
    for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
        const uint32_t block_resolution = block_resolution_of(layout, atlas, f, s);
        glm::vec2 block_origin(0.0f);
        uint32_t open = 0;
        bool lone = triangle;
        if (atlas != nullptr) {
            const size_t b = size_t(atlas->face_block[f]) + s;
            block_origin = glm::vec2(atlas->blocks[b].origin_s);
            open = open_sides[b];
            lone = triangle && atlas->blocks[b].partner == kInvalidIndex;
        }
        const uint32_t n = uint32_t(grid_cells(block_resolution, k, cap));
        const float max_level = float(log2_floor(block_resolution));
        const uint32_t first = static_cast<uint32_t>(v);
        // Vertex (i, j) of the grid; triangles keep i + j <= n.
        for (uint32_t j = 0; j <= n; ++j) {
            for (uint32_t i = 0; i <= (triangle ? n - j : n); ++i) {
                FacePoint p;
                p.face = f;
                p.sub = s;
                // On the canonical edge-parameter grid (layout.hpp), as the tracer's grid
                // points: a neighbour along a shared edge holds exactly 1 - x (sub-faces
                // of a divided face span half an edge: 2 * (i / 2n)), and u + v is exactly
                // 1 on a triangle's diagonal.
                const uint64_t steps = half ? 2 * uint64_t(n) : n;
                const float scale = half ? 2.0f : 1.0f;
                p.u = scale * canonical_edge_parameter(i, steps);
                p.v = scale * canonical_edge_parameter(j, steps);
                points[v - points_base] = p;
                RenderVertex vertex;
                vertex.face_uv = {p.u, p.v};
                vertex.face = f;
                vertex.sub = s;
                vertex.max_level = max_level;
                vertex.block_origin = block_origin;
                vertex.block_resolution = float(block_resolution);
                vertex.open_sides = float(open);
                vertex.lone_triangle = lone ? 1.0f : 0.0f;
                vertices[v++] = vertex;
            }
        }
        auto put = [&](uint32_t a, uint32_t b, uint32_t c) {
            out[0] = a;
            out[1] = b;
            out[2] = c;
            out += 3;
        };
        if (triangle) {
            // Row j starts at first + sum_{r < j} (n - r + 1).
            auto index = [&](uint32_t i, uint32_t j) {
                return first + j * (n + 1) - j * (j - 1) / 2 + i;
            };
            for (uint32_t j = 0; j < n; ++j) {
                for (uint32_t i = 0; i + j < n; ++i) {
                    put(index(i, j), index(i + 1, j), index(i, j + 1));
                    if (i + j + 1 < n) put(index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
                }
            }
        } else {
            auto index = [&](uint32_t i, uint32_t j) { return first + j * (n + 1) + i; };
            for (uint32_t j = 0; j < n; ++j) {
                for (uint32_t i = 0; i < n; ++i) {
                    // Split along the cell's (0,0)-(1,1) diagonal, like triangle-pair
                    // positioning splits a quad.
                    put(index(i, j), index(i + 1, j), index(i + 1, j + 1));
                    put(index(i, j), index(i + 1, j + 1), index(i, j + 1));
                }
            }
        }
    }
}

/// Where the surface has no normal (degenerate derivatives) or there is no surface: the
/// area-weighted normals of the triangles [first_index, end_index), which use only the
/// vertices [first_vertex, end_vertex) (a face's own grids, or the trimmed patches).
/// `accumulated`: the caller's scratch. Nothing to do where every vertex has its normal.
void fill_missing_normals(RenderMesh& mesh, uint64_t first_vertex, uint64_t end_vertex,
                          uint64_t first_index, uint64_t end_index,
                          std::vector<glm::vec3>& accumulated) {
    auto missing = [](const glm::vec3& normal) { return !(glm::dot(normal, normal) > 0.0f); };
    uint64_t first_missing = first_vertex;
    while (first_missing < end_vertex && !missing(mesh.vertices[first_missing].normal))
        ++first_missing;
    if (first_missing == end_vertex) return;
    accumulated.assign(end_vertex - first_vertex, glm::vec3(0.0f));
    for (uint64_t t = first_index; t + 2 < end_index; t += 3) {
        const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        const glm::vec3 n = glm::cross(mesh.vertices[b].position - mesh.vertices[a].position,
                                       mesh.vertices[c].position - mesh.vertices[a].position);
        accumulated[a - first_vertex] += n;
        accumulated[b - first_vertex] += n;
        accumulated[c - first_vertex] += n;
    }
    for (uint64_t i = first_missing; i < end_vertex; ++i) {
        glm::vec3& normal = mesh.vertices[i].normal;
        if (missing(normal)) {
            const float length = glm::length(accumulated[i - first_vertex]);
            normal = length > 0.0f ? accumulated[i - first_vertex] / length
                                   : glm::vec3(0.0f, 0.0f, 1.0f);
        }
    }
}

/// One worker's scratch for a run of vertices: their face points, and the limit points
/// and UVs evaluated at them.
struct VertexScratch {
    std::vector<FacePoint> points;
    std::vector<subdiv::LimitPoint> limit;
    std::vector<glm::dvec2> uvs;
};

/// Positions, normals, 4D coordinates and UVs of the vertices [begin, end), whose face
/// points are scratch.points[0, end - begin).
struct VertexFinish {
    const Cage& cage;
    const ColorLayout& layout;
    const subdiv::LimitSurface* surface;
    const atlas::MeshColorAtlas* atlas;
    const TessellationOptions& options;
    bool cage_uvs, surface_uvs;

    void operator()(uint64_t begin, uint64_t end, VertexScratch& scratch, RenderMesh& mesh) const {
        const uint64_t n = end - begin;
        if (n == 0) return;
        const Span<const FacePoint> points(scratch.points.data(), n);
        RenderVertex* vertices = mesh.vertices.data() + begin;
        if (surface != nullptr) {
            scratch.limit.resize(n);
            surface->evaluate(points, scratch.limit.data());
            for (uint64_t i = 0; i < n; ++i) {
                vertices[i].position = glm::vec3(scratch.limit[i].position);
                vertices[i].normal = glm::vec3(scratch.limit[i].normal);
            }
            if (surface_uvs) {
                scratch.uvs.resize(n);
                surface->evaluate_uv(points, scratch.uvs.data());
                for (uint64_t i = 0; i < n; ++i) vertices[i].uv = glm::vec2(scratch.uvs[i]);
            }
        } else {
            for (uint64_t i = 0; i < n; ++i)
                vertices[i].position = cage_position(cage, layout, points[i]);
        }
        for (uint64_t i = 0; i < n; ++i) {
            RenderVertex& vertex = vertices[i];
            if (atlas != nullptr) {
                const atlas::TexCoord4 t = atlas->coordinate(points[i]);
                vertex.ts = t.ts;
                vertex.td = t.td;
            }
            if (options.uvs)
                vertex.uv = options.uvs(points[i]);
            else if (cage_uvs)
                vertex.uv = cage_uv(cage, layout, points[i]);
        }
    }
};

/// Faces per step of the tessellation: each step runs on TBB, progress between steps.
constexpr uint32_t kFacesPerStep = 1u << 14;
/// Faces a worker takes through every step at once (its scratch: their vertices).
constexpr uint32_t kFacesPerRun = 64;

}  // namespace

RenderMeshSize render_mesh_size(const Cage& cage, const ColorLayout& layout,
                                const subdiv::LimitSurface* surface,
                                const atlas::MeshColorAtlas* atlas,
                                const TessellationOptions& options) {
    const uint32_t k = std::max<uint32_t>(options.subdivisions, 1);
    const GridCensus census(cage, layout, surface, atlas, k);
    uint32_t cap = options.max_cells;
    if (options.max_vertices != 0) {
        const uint32_t budget = census.budget_cap(cap, options.max_vertices);
        if (budget != 0) cap = budget;
    }
    return census.size(cap);
}

uint32_t cells_for_vertex_budget(const Cage& cage, const ColorLayout& layout,
                                 const subdiv::LimitSurface* surface,
                                 const atlas::MeshColorAtlas* atlas,
                                 const TessellationOptions& options, uint64_t max_vertices) {
    const uint32_t k = std::max<uint32_t>(options.subdivisions, 1);
    return GridCensus(cage, layout, surface, atlas, k).budget_cap(options.max_cells, max_vertices);
}

uint64_t RenderMeshSize::bytes() const {
    return vertices * (sizeof(RenderVertex) + sizeof(FacePoint)) + indices * sizeof(uint32_t);
}

RenderMesh tessellate(const Cage& cage, const ColorLayout& layout,
                      const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas* atlas,
                      const TessellationOptions& options) {
    const Topology& topology = layout.topology();
    if (options.subdivisions == 0) {
        throw Error(ErrorCode::invalid_argument, "tessellation: subdivisions must be >= 1");
    }
    if (cage.num_faces() != topology.num_faces() ||
        cage.num_vertices() != topology.num_vertices()) {
        throw Error(ErrorCode::invalid_argument,
                    "tessellation: the layout is not of cage " + cage.name);
    }
    if (surface != nullptr && !divisions_agree(topology, surface->division(), layout.division())) {
        throw Error(ErrorCode::invalid_argument,
                    std::string("tessellation: the layout divides faces as '") +
                        to_string(layout.division()) + "' but the " + to_string(surface->scheme()) +
                        " surface needs '" + to_string(surface->division()) + "'");
    }
    if (atlas != nullptr && atlas->face_block.size() != topology.num_faces()) {
        throw Error(ErrorCode::invalid_argument,
                    "tessellation: the atlas has " + std::to_string(atlas->face_block.size()) +
                        " faces, the layout " + std::to_string(topology.num_faces()));
    }

    RenderMesh mesh;
    if (!cage.positions.empty()) {
        mesh.box_min = mesh.box_max = cage.positions[0];
        for (const auto& p : cage.positions) {
            mesh.box_min = glm::min(mesh.box_min, p);
            mesh.box_max = glm::max(mesh.box_max, p);
        }
    }

    // Where every face's grids go: counted first (checking the atlas's blocks), so that
    // the faces can then be written in parallel, each at its own offsets, giving the same
    // bytes for any number of threads.
    const uint32_t k = options.subdivisions;
    const uint32_t cap = resolved_cap(cage, layout, surface, atlas, options);
    const uint32_t num_faces = topology.num_faces();
    FaceGrids grids;
    grids.first_vertex.assign(size_t(num_faces) + 1, 0);
    grids.first_index.assign(size_t(num_faces) + 1, 0);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, num_faces, 1024),
                      [&](const tbb::blocked_range<uint32_t>& r) {
                          for (uint32_t f = r.begin(); f != r.end(); ++f) {
                              uint64_t vertices = 0, indices = 0;
                              if (drawn_as_grid(cage, surface, f)) {
                                  const bool triangle = layout.face_shape(f) == FaceShape::triangle;
                                  for (uint32_t s = 0; s < layout.num_subfaces(f); ++s) {
                                      const uint64_t n = grid_cells(
                                          block_resolution_of(layout, atlas, f, s), k, cap);
                                      vertices += grid_vertices(triangle, n);
                                      indices += grid_indices(triangle, n);
                                  }
                              }
                              grids.first_vertex[f + 1] = vertices;
                              grids.first_index[f + 1] = indices;
                          }
                      });
    // The counts to offsets (a few ms for a million faces).
    std::partial_sum(grids.first_vertex.begin(), grids.first_vertex.end(),
                     grids.first_vertex.begin());
    std::partial_sum(grids.first_index.begin(), grids.first_index.end(), grids.first_index.begin());
    const uint64_t grid_vertex_count = grids.first_vertex[num_faces];
    const uint64_t grid_index_count = grids.first_index[num_faces];
    // The whole mesh: the grids counted above and the trimmed patches.
    RenderMeshSize size = trimmed_patches_size(cage);
    size.vertices += grid_vertex_count;
    size.indices += grid_index_count;
    if (size.vertices >= (uint64_t(1) << 32)) {
        throw Error(ErrorCode::unsupported,
                    "tessellation: " + std::to_string(size.vertices) +
                        " vertices do not fit 32-bit indices; cap the cells per face (--cells)");
    }
    // The mesh itself (allocated here, first written by the workers), and per worker the
    // scratch of one run of faces: their face points, limit points and UVs.
    uint64_t run_vertices = 0;  // the most vertices a run of kFacesPerRun faces has
    for (uint64_t f = 0; f < num_faces; f += kFacesPerRun) {
        const uint64_t end = std::min<uint64_t>(num_faces, f + kFacesPerRun);
        run_vertices = std::max(run_vertices, grids.first_vertex[end] - grids.first_vertex[f]);
    }
    const uint64_t scratch_bytes =
        run_vertices * (sizeof(FacePoint) + sizeof(subdiv::LimitPoint) + sizeof(glm::dvec2)) *
        uint64_t(tbb::this_task_arena::max_concurrency());
    check_memory("GL tessellation (" + std::to_string(size.vertices) + " vertices, " +
                     std::to_string(size.indices / 3) + " triangles)",
                 size.bytes() + scratch_bytes);

    const std::vector<uint8_t> open_sides =
        atlas != nullptr ? continuing_sides(*atlas, topology) : std::vector<uint8_t>();
    mesh.vertices.resize(grid_vertex_count);
    mesh.indices.resize(grid_index_count);
    std::vector<FacePoint> trimmed_points;  // of vertices grid_vertex_count onwards
    append_trimmed_patches(cage, layout, atlas, open_sides, trimmed_points, mesh);
    const uint64_t total_vertices = mesh.vertices.size();

    const bool cage_uvs = !options.uvs && surface == nullptr && cage.has_uvs();
    const bool surface_uvs = !options.uvs && surface != nullptr && surface->has_uvs();
    const VertexFinish finish{cage, layout, surface, atlas, options, cage_uvs, surface_uvs};

    // Face by face in steps of kFacesPerStep (progress between steps), each worker taking
    // runs of kFacesPerRun faces through every step: their grids, positions and normals,
    // 4D coordinates and UVs, and the normals the surface left out. Each face is
    // independent of the others and written at its own offsets.
    const uint64_t steps = (uint64_t(num_faces) + kFacesPerStep - 1) / kFacesPerStep;
    for (uint64_t step = 0; step < steps; ++step) {
        const uint32_t f0 = uint32_t(step * kFacesPerStep);
        const uint32_t f1 = uint32_t(std::min<uint64_t>(num_faces, f0 + uint64_t(kFacesPerStep)));
        tbb::parallel_for(
            tbb::blocked_range<uint32_t>(f0, f1, kFacesPerRun),
            [&](const tbb::blocked_range<uint32_t>& r) {
                VertexScratch scratch;  // on this task's stack: nested TBB loops may steal
                std::vector<glm::vec3> accumulated;
                for (uint32_t a = r.begin(); a < r.end(); a += kFacesPerRun) {
                    const uint32_t b = std::min<uint32_t>(r.end(), a + kFacesPerRun);
                    const uint64_t v0 = grids.first_vertex[a], v1 = grids.first_vertex[b];
                    scratch.points.resize(v1 - v0);
                    for (uint32_t f = a; f != b; ++f) {
                        if (grids.first_vertex[f + 1] == grids.first_vertex[f]) continue;
                        write_face_grids(layout, atlas, open_sides, k, cap, f,
                                         grids.first_vertex[f], grids.first_index[f],
                                         scratch.points.data(), v0, mesh.vertices.data(),
                                         mesh.indices.data());
                    }
                    finish(v0, v1, scratch, mesh);
                    for (uint32_t f = a; f != b; ++f)
                        fill_missing_normals(mesh, grids.first_vertex[f], grids.first_vertex[f + 1],
                                             grids.first_index[f], grids.first_index[f + 1],
                                             accumulated);
                }
            });
        if (options.progress && !options.progress(f1, uint64_t(num_faces) + 1))
            throw Error(ErrorCode::cancelled, "tessellation cancelled");
    }
    // The trimmed patches' vertices, after the grids.
    {
        VertexScratch scratch;
        scratch.points = std::move(trimmed_points);
        std::vector<glm::vec3> accumulated;
        finish(grid_vertex_count, total_vertices, scratch, mesh);
        fill_missing_normals(mesh, grid_vertex_count, total_vertices, grid_index_count,
                             mesh.indices.size(), accumulated);
    }
    if (options.progress && !options.progress(uint64_t(num_faces) + 1, uint64_t(num_faces) + 1))
        throw Error(ErrorCode::cancelled, "tessellation cancelled");
    mesh.has_uvs = options.uvs || surface_uvs || cage_uvs;
    return mesh;
}

}  // namespace meshcolors::gl
