// 4D texture coordinates: a face point's texel coordinate at level l is ts / 2^l + td, with
// ts = origin_s + B (x, y) (lattice intervals: they halve with the level) and
// td = origin_d + 0.5 (extra texels and the texel-centre offset: constant), on the block's
// page.

#include <cmath>

#include "block_geometry.hpp"

namespace meshcolors::atlas {

uint32_t MeshColorAtlas::width(uint32_t level) const {
    return level < levels.size() ? levels[level].width : 0;
}

uint32_t MeshColorAtlas::height(uint32_t level) const {
    return level < levels.size() ? levels[level].height : 0;
}

TexCoord4 MeshColorAtlas::coordinate(const FacePoint& p) const {
    const AtlasBlock& b = blocks[face_block[p.face] + p.sub];
    float X, Y;
    detail::face_to_canonical(b, p.u, p.v, X, Y);
    const float a = b.transpose ? Y : X, c = b.transpose ? X : Y;
    const float x = b.mirror_x ? 1.0f - a : a, y = b.mirror_y ? 1.0f - c : c;
    const float B = float(b.resolution);
    TexCoord4 t;
    t.ts = glm::vec2(float(b.origin_s.x) + B * x, float(b.origin_s.y) + B * y);
    t.td = glm::vec2(float(b.origin_d.x) + 0.5f, float(b.origin_d.y) + 0.5f);
    t.page = b.page;
    return t;
}

namespace detail {

void texel_position(const MeshColorAtlas& atlas, const FacePoint& p, uint32_t level, double& x,
                    double& y) {
    const AtlasBlock& b = atlas.blocks[atlas.face_block[p.face] + p.sub];
    double X, Y;
    if (b.shape != FaceShape::triangle) {
        X = p.u;
        Y = p.v;
    } else {
        const double w[3] = {1.0 - double(p.u) - double(p.v), p.u, p.v};
        X = b.half == 0 ? w[b.corners[1]] : 1.0 - w[b.corners[2]];
        Y = b.half == 0 ? w[b.corners[2]] : 1.0 - w[b.corners[1]];
    }
    const double a = b.transpose ? Y : X, c = b.transpose ? X : Y;
    const double fx = b.mirror_x ? 1.0 - a : a, fy = b.mirror_y ? 1.0 - c : c;
    const double scale = std::ldexp(1.0, -int(level));
    x = (double(b.origin_s.x) + double(b.resolution) * fx) * scale + b.origin_d.x + 0.5;
    y = (double(b.origin_s.y) + double(b.resolution) * fy) * scale + b.origin_d.y + 0.5;
}

}  // namespace detail

}  // namespace meshcolors::atlas
