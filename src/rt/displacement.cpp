// Scalar displacement maps (displacement.hpp).

#include "meshcolors/rt/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::rt {

const char* to_string(DisplacementKind kind) noexcept {
    switch (kind) {
        case DisplacementKind::mesh_colors:
            return "mesh colors";
        case DisplacementKind::texture:
            return "texture";
        case DisplacementKind::constant:
            return "constant";
        default:
            return "function";
    }
}

DisplacementMap DisplacementMap::from_mesh_colors(std::shared_ptr<const MeshColors> colors,
                                                  Filter filter, uint32_t channel) {
    if (!colors) throw Error(ErrorCode::invalid_argument, "displacement: no mesh colors");
    if (channel >= colors->channels())
        throw Error(ErrorCode::invalid_argument,
                    "displacement: the mesh colors have " + std::to_string(colors->channels()) +
                        " channels, no channel " + std::to_string(channel));
    DisplacementMap m;
    m.kind_ = DisplacementKind::mesh_colors;
    m.name_ = "mesh colors";
    m.filter_ = filter;
    m.channel_ = channel;
    float lo = INFINITY, hi = -INFINITY;
    for (uint64_t i = 0; i < colors->num_colors(); ++i) {
        const float x = colors->colors().get(i, channel);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    if (!(lo <= hi)) lo = hi = 0.0f;
    if (!std::isfinite(lo) || !std::isfinite(hi))
        throw Error(ErrorCode::invalid_argument,
                    "displacement: mesh colors hold non-finite values");
    m.min_ = lo;
    m.max_ = hi;
    m.colors_ = std::move(colors);
    return m;
}

DisplacementMap DisplacementMap::from_texture(std::shared_ptr<const Texture> texture,
                                              const subdiv::LimitSurface& surface, uint32_t channel,
                                              TextureFilter filter) {
    if (!texture) throw Error(ErrorCode::invalid_argument, "displacement: no texture");
    if (!surface.has_uvs())
        throw Error(ErrorCode::invalid_argument,
                    "displacement texture needs UVs, and the cage has none");
    if (channel >= texture->channels())
        throw Error(ErrorCode::invalid_argument,
                    "displacement texture has no channel " + std::to_string(channel));
    DisplacementMap m;
    m.kind_ = DisplacementKind::texture;
    m.name_ = "texture";
    m.channel_ = channel;
    m.texture_filter_ = filter == TextureFilter::trilinear ? TextureFilter::bilinear : filter;
    m.min_ = texture->min_value(channel);
    m.max_ = texture->max_value(channel);
    m.texture_ = std::move(texture);
    m.surface_ = &surface;
    return m;
}

DisplacementMap DisplacementMap::constant(float value) {
    if (!std::isfinite(value))
        throw Error(ErrorCode::invalid_argument, "displacement: constant is not finite");
    DisplacementMap m;
    m.kind_ = DisplacementKind::constant;
    m.name_ = "constant";
    m.min_ = m.max_ = value;
    return m;
}

DisplacementMap DisplacementMap::from_function(Function fn, float min_value, float max_value,
                                               std::string name) {
    if (!fn) throw Error(ErrorCode::invalid_argument, "displacement: empty function");
    if (!(min_value <= max_value))
        throw Error(ErrorCode::invalid_argument, "displacement: min_value > max_value");
    DisplacementMap m;
    m.kind_ = DisplacementKind::function;
    m.function_ = std::move(fn);
    m.min_ = min_value;
    m.max_ = max_value;
    m.name_ = std::move(name);
    return m;
}

void DisplacementMap::evaluate(Span<const FacePoint> points, float* out) const {
    switch (kind_) {
        case DisplacementKind::constant:
            std::fill(out, out + points.size(), min_);
            return;
        case DisplacementKind::function:
            function_(points, out);
            return;
        case DisplacementKind::mesh_colors: {
            const ColorLayout& layout = colors_->layout();
            const ColorBuffer& buffer = colors_->colors();
            ColorWeights w;
            for (size_t i = 0; i < points.size(); ++i) {
                color_weights(layout, points[i], filter_, w);
                float d = 0.0f;
                for (uint32_t k = 0; k < w.count; ++k)
                    d += w.weight[k] * buffer.get(w.index[k], channel_);
                out[i] = d;
            }
            return;
        }
        case DisplacementKind::texture: {
            std::vector<glm::dvec2> uv(points.size());
            surface_->evaluate_uv(points, uv.data());
            for (size_t i = 0; i < points.size(); ++i)
                out[i] = texture_->sample_channel(uv[i], texture_filter_, 0.0, channel_);
            return;
        }
    }
}

}  // namespace meshcolors::rt
