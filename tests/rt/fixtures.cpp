#include "fixtures.hpp"

#include <cmath>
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
    s->cage = io::read_cage(path);
    subdiv::SurfaceOptions options;
    options.scheme = s->name == "cow" ? subdiv::Scheme::loop : subdiv::scheme_from_file_name(path);
    try {
        s->surface =
            std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(s->cage, options));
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

std::unique_ptr<LoadedSurface> seamed_torus(uint32_t n, uint32_t m) {
    auto s = std::make_unique<LoadedSurface>();
    s->name = "seamed torus";
    Cage& c = s->cage;
    c.name = s->name;
    const double pi = 3.14159265358979323846;
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < m; ++j) {
            const double a = 2 * pi * i / n, b = 2 * pi * j / m;
            const double r = 1.0 + 0.35 * std::cos(b);
            c.positions.emplace_back(float(r * std::cos(a)), float(0.35 * std::sin(b)),
                                     float(r * std::sin(a)));
        }
    for (uint32_t i = 0; i <= n; ++i)
        for (uint32_t j = 0; j <= m; ++j) c.uvs.emplace_back(float(i) / float(n), float(j) / float(m));
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < m; ++j) {
            const uint32_t i1 = (i + 1) % n, j1 = (j + 1) % m;
            c.face_sizes.push_back(4);
            c.face_vertices.insert(c.face_vertices.end(),
                                   {i * m + j, i * m + j1, i1 * m + j1, i1 * m + j});
            const uint32_t w = m + 1;  // UV grid row length
            c.uv_indices.insert(c.uv_indices.end(), {i * w + j, i * w + j + 1,
                                                     (i + 1) * w + j + 1, (i + 1) * w + j});
        }
    subdiv::SurfaceOptions options;
    options.scheme = subdiv::Scheme::catmark;
    s->surface = std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(c, options));
    return s;
}

std::shared_ptr<const rt::Texture> periodic_texture(uint32_t size, WrapMode wrap) {
    rt::TextureImage image;
    image.width = image.height = size;
    image.channels = 1;
    image.pixels.resize(size_t(size) * size);
    const double pi = 3.14159265358979323846;
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x) {
            const double u = (x + 0.5) / size, v = 1.0 - (y + 0.5) / size;
            image.pixels[size_t(y) * size + x] =
                float(0.5 * std::sin(2 * pi * u) + 0.3 * std::cos(4 * pi * v + 1.0) +
                      0.2 * std::sin(2 * pi * (u + 2 * v)));
        }
    return std::make_shared<const rt::Texture>(std::move(image), wrap);
}

}  // namespace meshcolors::testing
