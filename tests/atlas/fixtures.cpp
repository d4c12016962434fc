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

void expect_blocks_inside_their_pages(const atlas::MeshColorAtlas& a, const std::string& name) {
    for (uint32_t l = 0; l < a.levels.size(); ++l) {
        const uint32_t W = a.width(l), H = a.height(l);
        std::vector<int64_t> inner(size_t(W) * H * a.pages, -1);
        std::vector<uint8_t> border(size_t(W) * H * a.pages, 0);
        for (size_t k = 0; k < a.blocks.size(); ++k) {
            const atlas::AtlasBlock& b = a.blocks[k];
            ASSERT_LT(b.page, a.pages) << name << " block " << k;
            const bool lone = b.shape == FaceShape::triangle && b.partner == kInvalidIndex;
            if (b.shape == FaceShape::triangle && !lone && b.half == 1) continue;  // painted once
            const uint32_t B = b.resolution >> l;
            const uint32_t ox = (b.origin_s.x >> l) + b.origin_d.x;
            const uint32_t oy = (b.origin_s.y >> l) + b.origin_d.y;
            ASSERT_LE(ox + B, W - 1) << name << " level " << l << " block " << k;
            ASSERT_LE(oy + B, H - 1) << name << " level " << l << " block " << k;
            const size_t page = size_t(b.page) * W * H;
            for (uint32_t j = 0; j <= B; ++j)
                for (uint32_t i = 0; i <= B; ++i) {
                    if (lone && i + j > B + 1) continue;
                    if (lone && i + j == B + 1 && (i == 0 || j == 0)) continue;
                    const uint32_t p = b.transpose ? j : i, q = b.transpose ? i : j;
                    const uint32_t x = b.mirror_x ? B - p : p, y = b.mirror_y ? B - q : q;
                    const size_t t = page + size_t(oy + y) * W + ox + x;
                    const bool on_border =
                        lone ? (i == 0 || j == 0) : (i == 0 || j == 0 || i == B || j == B);
                    ASSERT_EQ(inner[t], -1)
                        << name << " level " << l << " block " << k << " overlaps block "
                        << inner[t] << " on page " << b.page;
                    if (on_border) {
                        border[t] = 1;
                    } else {
                        ASSERT_EQ(border[t], 0) << name << " level " << l << " block " << k;
                        inner[t] = int64_t(k);
                    }
                }
        }
    }
}

}  // namespace meshcolors::testing
