#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {

const std::vector<AtlasCage>& atlas_cages() {
    static const std::vector<AtlasCage> cages = [] {
        std::vector<AtlasCage> out;
        for (const std::string& path : all_cages()) {
            const Cage cage = io::read_cage(path);
            if (cage.num_faces() == 0) continue;
            AtlasCage c;
            c.name = shape_name(path);
            try {
                c.topology = std::make_shared<const Topology>(cage.topology());
            } catch (const Error&) {
                continue;  // non-manifold or inconsistent: the strict topology rejects it
            }
            for (uint32_t f = 0; f < cage.num_faces(); ++f)
                c.has_non_quads |= cage.face_sizes[f] != 4;
            out.push_back(std::move(c));
        }
        return out;
    }();
    return cages;
}

const AtlasCage& atlas_cage(const std::string& name) {
    for (const AtlasCage& c : atlas_cages())
        if (c.name == name) return c;
    ADD_FAILURE() << "no bundled cage named " << name;
    static const AtlasCage none;
    return none;
}

std::shared_ptr<const Topology> jittered_torus(uint32_t n, uint32_t m, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint32_t> vertex(size_t(n) * m), face(size_t(n) * m);
    for (uint32_t i = 0; i < vertex.size(); ++i) vertex[i] = face[i] = i;
    std::shuffle(vertex.begin(), vertex.end(), rng);
    std::shuffle(face.begin(), face.end(), rng);
    auto id = [&](uint32_t x, uint32_t y) { return vertex[(y % m) * n + (x % n)]; };
    std::vector<uint32_t> sizes(face.size(), 4), verts;
    for (uint32_t f : face) {
        const uint32_t x = f % n, y = f / n;
        const uint32_t c[4] = {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)};
        const uint32_t r = rng() % 4;
        for (uint32_t k = 0; k < 4; ++k) verts.push_back(c[(k + r) % 4]);
    }
    return std::make_shared<const Topology>(Topology::build(uint32_t(vertex.size()), sizes, verts));
}

MeshColors random_mesh_colors(const ColorLayout& layout, uint32_t channels, ColorType type,
                              std::mt19937& rng, float lo, float hi) {
    MeshColors mc(layout, channels, type);
    std::uniform_real_distribution<float> dist(lo, hi);
    for (uint64_t i = 0; i < mc.num_colors(); ++i)
        for (uint32_t c = 0; c < channels; ++c) mc.colors().set(i, c, dist(rng));
    return mc;
}

}  // namespace meshcolors::testing
