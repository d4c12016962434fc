// Surface colors: mesh colors (with their mesh mip-maps) or a 2D texture (shading.hpp).

#include "meshcolors/rt/shading.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::rt {
namespace {

glm::vec3 color_of(const MeshColors& colors, const FacePoint& p, Filter filter) {
    ColorWeights w;
    color_weights(colors.layout(), p, filter, w);
    const ColorBuffer& buffer = colors.colors();
    const uint32_t channels = std::min(colors.channels(), 3u);
    float c[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t k = 0; k < w.count; ++k)
        for (uint32_t ch = 0; ch < channels; ++ch)
            c[ch] += w.weight[k] * buffer.get(w.index[k], ch);
    if (channels < 3) return glm::vec3(c[0]);
    return glm::vec3(c[0], c[1], c[2]);
}

glm::vec3 rgb_of(const float* values, uint32_t channels) {
    if (channels < 3) return glm::vec3(values[0]);
    return glm::vec3(values[0], values[1], values[2]);
}

}  // namespace

ColorSource ColorSource::from_mesh_colors(std::shared_ptr<const MeshColors> colors, bool mip_chain,
                                          const ProgressFunction& progress) {
    if (!colors) throw Error(ErrorCode::invalid_argument, "shading: no mesh colors");
    ColorSource s;
    if (mip_chain && colors->layout().is_power_of_two()) s.chain_ = MipChain(colors, progress);
    s.colors_ = std::move(colors);
    return s;
}

ColorSource ColorSource::from_texture(std::shared_ptr<const Texture> texture,
                                      const subdiv::LimitSurface& surface) {
    if (!texture) throw Error(ErrorCode::invalid_argument, "shading: no texture");
    if (!surface.has_uvs())
        throw Error(ErrorCode::invalid_argument, "a texture needs UVs, and the cage has none");
    ColorSource s;
    s.texture_ = std::move(texture);
    s.surface_ = &surface;
    return s;
}

ColorSource ColorSource::constant(const glm::vec3& rgb) {
    ColorSource s;
    s.constant_ = rgb;
    return s;
}

uint32_t ColorSource::num_levels() const {
    if (is_mesh_colors()) return uint32_t(std::max<size_t>(chain_.size(), 1));
    if (texture_) return texture_->num_levels();
    return 1;
}

void ColorSource::albedo(const FacePoint* points, const glm::dvec2* duv_dx,
                         const glm::dvec2* duv_dy, size_t count, TextureFilter filter,
                         glm::vec3* out) const {
    const bool want_lod = reads_mip_levels(filter) && duv_dx && duv_dy;
    if (is_mesh_colors()) {
        const Filter f = filter == TextureFilter::nearest ? Filter::nearest : Filter::linear;
        const bool tri = want_lod && chain_.size() > 1;
        const double top = double(chain_.size() - 1);
        for (size_t i = 0; i < count; ++i) {
            if (!tri) {
                out[i] = color_of(*colors_, points[i], f);
                continue;
            }
            // Footprint in level-0 lattice intervals: R per unit of (u, v).
            const double r = double(colors_->layout().lattice_resolution(points[i].face));
            const double rho = r * std::max(glm::length(duv_dx[i]), glm::length(duv_dy[i]));
            const double lod = rho > 0.0 ? std::log2(rho) : 0.0;
            const double level = std::clamp(std::isfinite(lod) ? lod : 0.0, 0.0, top);
            const size_t l0 = size_t(std::floor(level));
            const size_t l1 = std::min(l0 + 1, chain_.size() - 1);
            const float a = float(level - double(l0));
            const glm::vec3 c0 = color_of(chain_[l0], points[i], f);
            out[i] =
                (a > 0.0f && l1 != l0) ? c0 + (color_of(chain_[l1], points[i], f) - c0) * a : c0;
        }
        return;
    }
    if (texture_) {
        std::vector<glm::dvec2> uv(count), du(want_lod ? count : 0), dv(want_lod ? count : 0);
        surface_->evaluate_uv({points, count}, uv.data(), want_lod ? du.data() : nullptr,
                              want_lod ? dv.data() : nullptr);
        const glm::dvec2 size(texture_->width(), texture_->height());
        float values[kMaxTextureChannels];
        for (size_t i = 0; i < count; ++i) {
            double lod = 0.0;
            if (want_lod) {
                // Texel derivatives along the image axes, through the UV mapping.
                const glm::dvec2 tx = (du[i] * duv_dx[i].x + dv[i] * duv_dx[i].y) * size;
                const glm::dvec2 ty = (du[i] * duv_dy[i].x + dv[i] * duv_dy[i].y) * size;
                const double rho = std::max(glm::length(tx), glm::length(ty));
                lod = rho > 0.0 ? std::log2(rho) : 0.0;
            }
            texture_->sample(uv[i], filter, lod, values);
            out[i] = rgb_of(values, texture_->channels());
        }
        return;
    }
    std::fill(out, out + count, constant_);
}

}  // namespace meshcolors::rt
