#include "fixtures.hpp"

#include <glm/geometric.hpp>
#include <limits>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/rt/scene.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {

std::unique_ptr<LoadedSurface> load_surface(const std::string& path) {
    auto s = std::make_unique<LoadedSurface>();
    s->name = shape_name(path);
    s->cage = read_cage(path);
    SurfaceOptions options;
    options.scheme = s->name == "cow" ? Scheme::loop : scheme_from_file_name(path);
    try {
        s->surface = std::make_unique<LimitSurface>(LimitSurface::build(s->cage, options));
    } catch (const Error&) {
        return nullptr;
    }
    return s;
}

bool is_closed(const LoadedSurface& s) {
    const Topology& t = *s.surface->topology();
    if (!t.is_closed()) return false;
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (s.surface->is_hole(f)) return false;
    return true;
}

double diagonal(const Cage& cage) {
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (const glm::vec3& p : cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return double(glm::length(hi - lo));
}

double outward_sign(const Cage& cage) { return rt::cage_orientation(cage); }

std::shared_ptr<const MeshColors> noise_colors(const LoadedSurface& s, uint32_t resolution) {
    const ColorLayout layout = ColorLayout::uniform(s.surface->topology(), resolution,
                                                    Positioning::quad, s.surface->division());
    MeshColors colors(layout, 1, ColorType::f32);
    const std::vector<glm::vec3> positions = s.surface->color_positions(layout);
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (const glm::vec3& p : s.cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    fill(colors, positions, builtin_fill("noise", lo, hi, 1));
    return std::make_shared<const MeshColors>(std::move(colors));
}

std::shared_ptr<const rt::Texture> noise_texture(const LoadedSurface&, uint32_t size) {
    rt::TextureImage image;
    image.width = image.height = size;
    image.channels = 1;
    image.pixels.resize(size_t(size) * size);
    const FillFunction noise = builtin_fill("noise", glm::vec3(0.0f), glm::vec3(1.0f), 1);
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x) {
            const glm::vec3 uv((float(x) + 0.5f) / float(size),
                               1.0f - (float(y) + 0.5f) / float(size), 0.0f);
            noise(uv, &image.pixels[size_t(y) * size + x]);
        }
    return std::make_shared<const rt::Texture>(std::move(image));
}

}  // namespace meshcolors::testing
