#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::testing {

Scene make_scene(const std::string& path, std::optional<subdiv::Scheme> scheme, uint32_t resolution,
                 const std::string& fill_name) {
    return make_scene(io::read_cage(path), scheme, resolution, fill_name);
}

Scene make_scene(Cage cage, std::optional<subdiv::Scheme> scheme, uint32_t resolution,
                 const std::string& fill_name) {
    Scene scene;
    scene.cage = std::move(cage);
    const FaceDivision division = scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
    if (scheme) {
        subdiv::SurfaceOptions options;
        options.scheme = *scheme;
        scene.surface.emplace(subdiv::LimitSurface::build(scene.cage, options));
        scene.topology = scene.surface->topology();
    } else {
        scene.topology = std::make_shared<const Topology>(scene.cage.topology());
    }
    const ColorLayout layout =
        ColorLayout::uniform(scene.topology, resolution, Positioning::quad, division);
    scene.colors = MeshColors(layout, 3, ColorType::u8);
    glm::vec3 lo = scene.cage.positions[0], hi = lo;
    for (const auto& p : scene.cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const std::vector<glm::vec3> positions = scene.surface ? scene.surface->color_positions(layout)
                                                           : color_positions(scene.cage, layout);
    fill(scene.colors, positions, builtin_fill(fill_name, lo, hi, 3));
    repack(scene);
    return scene;
}

void repack(Scene& scene, const atlas::AtlasOptions& options) {
    scene.atlas = atlas::pack_atlas(scene.colors, options);
    scene.mesh = gl::tessellate(scene.cage, scene.colors.layout(),
                                scene.surface ? &*scene.surface : nullptr, &scene.atlas);
}

gl::RenderResult render_with_atlas(const gl::RenderMesh& mesh, const atlas::MeshColorAtlas& atlas,
                                   TextureFilter filter, const View& view, uint32_t size) {
    gl::Renderer& renderer = test_renderer();
    renderer.set_mesh(mesh);
    renderer.set_atlas(atlas, gl::TexelFormat::rgba8);
    gl::RenderOptions options;
    options.width = options.height = size;
    options.view = view;
    options.filter = filter;
    options.id_pass = true;
    return renderer.render(options);
}

gl::Renderer& test_renderer() {
    static std::unique_ptr<gl::Renderer> renderer;
    if (!renderer) {
        try {
            renderer = std::make_unique<gl::Renderer>();
        } catch (const std::exception& e) {
            // Fail loudly: these tests need EGL + Mesa (libegl-mesa0, libgl1-mesa-dri).
            ADD_FAILURE() << "no OpenGL context: " << e.what();
            throw;
        }
    }
    return *renderer;
}

bool interior_pixel(const gl::RenderImage& id, uint32_t x, uint32_t y) {
    if (x == 0 || y == 0 || x + 1 >= id.width || y + 1 >= id.height) return false;
    const float face = id.at(x, y, 0), sub = id.at(x, y, 1);
    if (face == 0.0f) return false;
    for (uint32_t yy = y - 1; yy <= y + 1; ++yy) {
        for (uint32_t xx = x - 1; xx <= x + 1; ++xx) {
            if (id.at(xx, yy, 0) != face || id.at(xx, yy, 1) != sub) return false;
        }
    }
    return true;
}

FacePoint pixel_point(const Scene& scene, const gl::RenderImage& id, uint32_t x, uint32_t y) {
    FacePoint p;
    p.face = uint32_t(id.at(x, y, 0)) - 1;
    p.sub = uint32_t(id.at(x, y, 1));
    p.u = std::clamp(id.at(x, y, 2), 0.0f, 1.0f);
    p.v = std::clamp(id.at(x, y, 3), 0.0f, 1.0f);
    if (scene.colors.layout().face_shape(p.face) == FaceShape::triangle && p.u + p.v > 1.0f) {
        const float s = p.u + p.v;
        p.u /= s;
        p.v /= s;
    }
    return p;
}

CpuComparison compare_with_cpu(const Scene& scene, const gl::RenderResult& render, uint32_t level,
                               double tolerance, bool unit_range) {
    CpuComparison result;
    const gl::RenderImage& id = render.id;
    std::vector<MeshColors> chain;
    const MeshColors* colors = &scene.colors;
    if (level > 0) {
        chain = build_mip_chain(scene.colors);
        colors = &chain[level];
    }
    for (uint32_t y = 0; y < id.height; ++y) {
        for (uint32_t x = 0; x < id.width; ++x) {
            if (id.at(x, y, 0) == 0.0f) continue;
            ++result.covered;
            if (!interior_pixel(id, x, y)) continue;
            ++result.compared;
            const FacePoint p = pixel_point(scene, id, x, y);
            float expected[3], atlas[3];
            evaluate(*colors, Span<const FacePoint>(&p, 1), Filter::linear, expected);
            atlas::sample_atlas(scene.atlas, p, level, atlas);
            double worst = 0.0;
            for (uint32_t c = 0; c < 3; ++c) {
                const double gpu = render.color.at(x, y, c);
                worst = std::max(worst, std::fabs(gpu - expected[c]));
                result.worst_atlas = std::max(result.worst_atlas, std::fabs(gpu - atlas[c]));
            }
            // Reported apart as well: triangle pairs (bilinear across the shared diagonal)
            // and lone triangles of 8-bit textures (colors beside the diagonal shifted).
            const atlas::AtlasBlock& block = scene.atlas.blocks[scene.atlas.face_block[p.face]];
            if (block.shape == FaceShape::triangle && block.partner != 0xffffffffu) {
                ++result.paired_triangle_pixels;
                result.worst_paired_evaluate = std::max(result.worst_paired_evaluate, worst);
            } else if (block.shape == FaceShape::triangle && unit_range) {
                ++result.shifted_triangle_pixels;
                result.worst_shifted_evaluate = std::max(result.worst_shifted_evaluate, worst);
            }
            result.worst_evaluate = std::max(result.worst_evaluate, worst);
            if (worst > tolerance) ++result.over_tolerance;
        }
    }
    return result;
}

}  // namespace meshcolors::testing
