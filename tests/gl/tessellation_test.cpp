// Render tessellation on TBB (faces counted, then written face by face at their own
// offsets) gives the same mesh bytes for any thread count: every bundled cage, with and
// without its limit surface and atlas, and a torus of enough faces for several steps,
// each with 1, 2 and 4 threads and again; render_mesh_size counts what tessellate makes;
// progress and cancellation; grids capped by max_cells and a vertex budget (the largest
// cap within it, counted as made, the same bytes for any thread count).

#include "meshcolors/gl/tessellation.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <optional>
#include <string>

#include "../../bench/bench_torus.hpp"
#include "fixtures.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "meshcolors/subdiv/scheme.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

struct Model {
    Cage cage;
    std::shared_ptr<const Topology> topology;
    std::optional<subdiv::LimitSurface> surface;
};

bool same_mesh(const gl::RenderMesh& a, const gl::RenderMesh& b) {
    return a.vertices.size() == b.vertices.size() && a.indices == b.indices &&
           a.has_uvs == b.has_uvs &&
           std::memcmp(a.vertices.data(), b.vertices.data(),
                       a.vertices.size() * sizeof(gl::RenderVertex)) == 0;
}

gl::RenderMesh tessellate_with(size_t threads, const Model& m, const ColorLayout& layout,
                               const atlas::MeshColorAtlas* atlas,
                               const gl::TessellationOptions& options = {}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return gl::tessellate(m.cage, layout, m.surface ? &*m.surface : nullptr, atlas, options);
}

/// 1 thread against 2, 4, 2 and 4 threads; and render_mesh_size against the mesh.
void expect_same_for_any_thread_count(const Model& m, const ColorLayout& layout,
                                      const atlas::MeshColorAtlas* atlas,
                                      const gl::TessellationOptions& options = {}) {
    const gl::RenderMesh one = tessellate_with(1, m, layout, atlas, options);
    ASSERT_GT(one.num_triangles(), 0u);
    const gl::RenderMeshSize size =
        gl::render_mesh_size(m.cage, layout, m.surface ? &*m.surface : nullptr, atlas, options);
    EXPECT_EQ(size.vertices, one.vertices.size());
    EXPECT_EQ(size.indices, one.indices.size());
    for (size_t threads : {2, 4, 2, 4}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        ASSERT_TRUE(same_mesh(tessellate_with(threads, m, layout, atlas, options), one));
    }
}

/// Calls test(scene, model) for every bundled cage under the scheme its name implies (the
/// spot cow: Loop), R = 4, checker colors, with its atlas; returns how many it tested.
template <typename Test>
uint32_t for_each_bundled_cage(const Test& test) {
    uint32_t tested = 0;
    for (const std::string& path : testing::all_cages()) {
        const std::string name = testing::shape_name(path);
        SCOPED_TRACE(name);
        testing::Scene scene;
        try {
            scene = testing::make_scene(
                path, name == "cow" ? subdiv::Scheme::loop : subdiv::scheme_from_file_name(path),
                4, "checker");
        } catch (const Error&) {
            continue;  // a cage the strict topology or OpenSubdiv refuses
        }
        Model m{scene.cage, scene.topology, std::move(scene.surface)};
        test(scene, m);
        ++tested;
    }
    return tested;
}

TEST(Tessellation, MeshesAreTheSameForAnyThreadCount) {
    const uint32_t tested = for_each_bundled_cage([](const testing::Scene& scene, const Model& m) {
        expect_same_for_any_thread_count(m, scene.colors.layout(), &scene.atlas);
        expect_same_for_any_thread_count(m, scene.colors.layout(), nullptr);
        // The cage polygons too (cage positions and UVs).
        Model polygons{m.cage, std::make_shared<const Topology>(m.cage.topology()), {}};
        expect_same_for_any_thread_count(polygons, ColorLayout::uniform(polygons.topology, 2),
                                         nullptr);
    });
    EXPECT_GT(tested, 30u);
}

TEST(Tessellation, CappedGridsFollowTheVertexBudget) {
    const uint32_t tested = for_each_bundled_cage([](const testing::Scene& scene, const Model& m) {
        const ColorLayout& layout = scene.colors.layout();
        const subdiv::LimitSurface* surface = m.surface ? &*m.surface : nullptr;
        const gl::RenderMeshSize lattice =
            gl::render_mesh_size(m.cage, layout, surface, &scene.atlas);
        EXPECT_EQ(lattice.max_cells, 0u);
        // A cap at or above every grid's B k (4 x 2) is the lattice mesh itself.
        gl::TessellationOptions wide;
        wide.max_cells = 8;
        ASSERT_TRUE(same_mesh(tessellate_with(2, m, layout, &scene.atlas, wide),
                              tessellate_with(2, m, layout, &scene.atlas)));
        // A budget that the lattice mesh meets needs no cap.
        EXPECT_EQ(gl::cells_for_vertex_budget(m.cage, layout, surface, &scene.atlas, {},
                                              lattice.vertices),
                  0u);
        // A third of the lattice's vertices: the largest cap within it.
        const uint64_t budget = lattice.vertices / 3;
        const uint32_t cap =
            gl::cells_for_vertex_budget(m.cage, layout, surface, &scene.atlas, {}, budget);
        ASSERT_GE(cap, 1u);
        ASSERT_LT(cap, 8u);
        gl::TessellationOptions capped;
        capped.max_cells = cap;
        EXPECT_LE(gl::render_mesh_size(m.cage, layout, surface, &scene.atlas, capped).vertices,
                  budget);
        capped.max_cells = cap + 1;
        EXPECT_GT(gl::render_mesh_size(m.cage, layout, surface, &scene.atlas, capped).vertices,
                  budget);
        // The budget as an option resolves to that cap; tessellate makes what is counted,
        // the same bytes for any thread count, and the same mesh as the cap given directly.
        gl::TessellationOptions budgeted;
        budgeted.max_vertices = budget;
        EXPECT_EQ(gl::render_mesh_size(m.cage, layout, surface, &scene.atlas, budgeted).max_cells,
                  cap);
        expect_same_for_any_thread_count(m, layout, &scene.atlas, budgeted);
        capped.max_cells = cap;
        ASSERT_TRUE(same_mesh(tessellate_with(2, m, layout, &scene.atlas, budgeted),
                              tessellate_with(2, m, layout, &scene.atlas, capped)));
    });
    EXPECT_GT(tested, 30u);
}

TEST(Tessellation, ManyFacesTakeSeveralStepsAndReportProgress) {
    // 192 x 128 quads under Catmull-Clark: two steps of 16,384 faces.
    testing::Scene scene =
        testing::make_scene(bench::torus_cage(192, 128), subdiv::Scheme::catmark, 1, "checker");
    const Model m{scene.cage, scene.topology, std::move(scene.surface)};
    const ColorLayout& layout = scene.colors.layout();
    const atlas::MeshColorAtlas& atlas = scene.atlas;
    expect_same_for_any_thread_count(m, layout, &atlas);

    gl::TessellationOptions options;
    testing::ProgressRecord record;
    options.progress = record.callback();
    tessellate_with(2, m, layout, &atlas, options);
    EXPECT_TRUE(record.increasing);
    EXPECT_EQ(record.last, record.total);
    EXPECT_GE(record.calls, 3u);
    options.progress = [](uint64_t, uint64_t) { return false; };
    try {
        tessellate_with(2, m, layout, &atlas, options);
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
    }
}

}  // namespace
}  // namespace meshcolors
