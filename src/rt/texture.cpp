// 2D textures with box-filtered mip pyramids (texture.hpp).

#include "meshcolors/rt/texture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/layout.hpp"

namespace meshcolors::rt {
namespace {

TextureImage half_size(const TextureImage& a) {
    TextureImage b;
    b.width = std::max(1u, a.width / 2);
    b.height = std::max(1u, a.height / 2);
    b.channels = a.channels;
    b.pixels.assign(size_t(b.width) * b.height * b.channels, 0.0f);
    const uint32_t sx = a.width > 1 ? 2 : 1, sy = a.height > 1 ? 2 : 1;
    const float w = 1.0f / float(sx * sy);
    for (uint32_t y = 0; y < b.height; ++y)
        for (uint32_t x = 0; x < b.width; ++x)
            for (uint32_t c = 0; c < b.channels; ++c) {
                float s = 0.0f;
                for (uint32_t dy = 0; dy < sy; ++dy)
                    for (uint32_t dx = 0; dx < sx; ++dx)
                        s += a.pixels[((size_t(y) * sy + dy) * a.width + x * sx + dx) * a.channels +
                                      c];
                b.pixels[(size_t(y) * b.width + x) * b.channels + c] = s * w;
            }
    return b;
}

}  // namespace

Texture::Texture(TextureImage base, WrapMode wrap) : wrap_(wrap) {
    if (base.width == 0 || base.height == 0 || base.channels == 0)
        throw Error(ErrorCode::invalid_argument, "texture is empty");
    if (base.channels > kMaxTextureChannels)
        throw Error(ErrorCode::invalid_argument, "texture has " + std::to_string(base.channels) +
                                                     " channels (at most " +
                                                     std::to_string(kMaxTextureChannels) + ")");
    if (base.pixels.size() != size_t(base.width) * base.height * base.channels)
        throw Error(ErrorCode::invalid_argument,
                    "texture has " + std::to_string(base.pixels.size()) + " values, expected " +
                        std::to_string(size_t(base.width) * base.height * base.channels));
    min_.assign(base.channels, INFINITY);
    max_.assign(base.channels, -INFINITY);
    for (size_t i = 0; i < base.pixels.size(); ++i) {
        const float x = base.pixels[i];
        if (!std::isfinite(x))
            throw Error(ErrorCode::invalid_argument,
                        "texture value " + std::to_string(i) + " is not finite");
        const uint32_t c = uint32_t(i % base.channels);
        min_[c] = std::min(min_[c], x);
        max_[c] = std::max(max_[c], x);
    }
    levels_.push_back(std::move(base));
    while (levels_.back().width > 1 || levels_.back().height > 1)
        levels_.push_back(half_size(levels_.back()));
}

void Texture::sample_level(uint32_t l, const glm::dvec2& uv, bool nearest, float* out) const {
    const TextureImage& t = levels_[l];
    const double fx = uv.x * double(t.width) - 0.5;
    const double fy = (1.0 - uv.y) * double(t.height) - 0.5;
    auto wrap = [this](int64_t i, uint32_t n) { return wrap_texel(i, n, wrap_); };
    const uint32_t ch = t.channels;
    if (nearest || !std::isfinite(fx) || !std::isfinite(fy)) {
        const double rx = std::isfinite(fx) ? std::floor(fx + 0.5) : 0.0;
        const double ry = std::isfinite(fy) ? std::floor(fy + 0.5) : 0.0;
        const uint32_t x = wrap(int64_t(rx), t.width), y = wrap(int64_t(ry), t.height);
        for (uint32_t c = 0; c < ch; ++c) out[c] = t.pixels[(size_t(y) * t.width + x) * ch + c];
        return;
    }
    const double x0f = std::floor(fx), y0f = std::floor(fy);
    const float ax = float(fx - x0f), ay = float(fy - y0f);
    const uint32_t x0 = wrap(int64_t(x0f), t.width), x1 = wrap(int64_t(x0f) + 1, t.width);
    const uint32_t y0 = wrap(int64_t(y0f), t.height), y1 = wrap(int64_t(y0f) + 1, t.height);
    const float* p00 = &t.pixels[(size_t(y0) * t.width + x0) * ch];
    const float* p10 = &t.pixels[(size_t(y0) * t.width + x1) * ch];
    const float* p01 = &t.pixels[(size_t(y1) * t.width + x0) * ch];
    const float* p11 = &t.pixels[(size_t(y1) * t.width + x1) * ch];
    for (uint32_t c = 0; c < ch; ++c) {
        const float top = p00[c] + (p10[c] - p00[c]) * ax;
        const float bottom = p01[c] + (p11[c] - p01[c]) * ax;
        out[c] = top + (bottom - top) * ay;
    }
}

void Texture::sample(const glm::dvec2& uv, TextureFilter filter, double lod, float* out) const {
    if (!reads_mip_levels(filter)) {
        sample_level(0, uv, filter == TextureFilter::nearest, out);
        return;
    }
    const double top = double(num_levels() - 1);
    const double level = std::isfinite(lod) ? std::clamp(lod, 0.0, top) : 0.0;
    const uint32_t l0 = uint32_t(std::floor(level));
    const uint32_t l1 = std::min(l0 + 1, num_levels() - 1);
    const float a = float(level - double(l0));
    sample_level(l0, uv, false, out);
    if (a <= 0.0f || l1 == l0) return;
    float other[kMaxTextureChannels];
    sample_level(l1, uv, false, other);
    for (uint32_t c = 0; c < channels(); ++c) out[c] += (other[c] - out[c]) * a;
}

float Texture::sample_channel(const glm::dvec2& uv, TextureFilter filter, double lod,
                              uint32_t channel) const {
    float values[kMaxTextureChannels];
    sample(uv, filter, lod, values);
    return values[channel];
}

}  // namespace meshcolors::rt
