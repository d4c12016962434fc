#pragma once
/// \file texture.hpp
/// An ordinary 2D texture for the comparison renders and texture displacement: float
/// pixels with a box-filtered mip pyramid. The rt layer does not read image files; the
/// caller (the CLI, through io) fills a TextureImage.
///
/// UV convention (OBJ's): (0, 0) is the bottom-left corner of the image, (1, 1) the
/// top-right; texel (x, y) (row y counted from the top) has its centre at
/// uv = ((x + 0.5) / width, 1 - (y + 0.5) / height).

#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

#include "meshcolors/core/texture_filter.hpp"
#include "meshcolors/core/wrap.hpp"

namespace meshcolors::rt {

/// Largest number of channels a Texture may have.
constexpr uint32_t kMaxTextureChannels = 16;

/// Float pixels, rows top to bottom, channels interleaved (like io's Image).
struct TextureImage {
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t channels = 0;
    std::vector<float> pixels;  ///< width * height * channels
};

/// A texture with its mip pyramid (each level a 2x2 box filter of the one above, odd sizes
/// rounded down, down to 1x1) and its wrap mode (core wrap.hpp: what it reads outside
/// [0, 1]^2, texel by texel, on every level). Immutable; sampling is thread-safe and
/// allocation-free.
class Texture {
  public:
    /// Throws Error(invalid_argument) for an empty image, more than kMaxTextureChannels
    /// channels, a pixel count that does not match
    /// width * height * channels, or a non-finite pixel.
    explicit Texture(TextureImage base, WrapMode wrap = WrapMode::repeat);

    uint32_t channels() const { return levels_[0].channels; }
    uint32_t width() const { return levels_[0].width; }
    uint32_t height() const { return levels_[0].height; }
    uint32_t num_levels() const { return static_cast<uint32_t>(levels_.size()); }
    WrapMode wrap() const { return wrap_; }
    const TextureImage& level(uint32_t l) const { return levels_[l]; }
    /// Smallest and largest value of channel c over level 0.
    float min_value(uint32_t c) const { return min_[c]; }
    float max_value(uint32_t c) const { return max_[c]; }

    /// Samples all channels at uv into out[0 .. channels). `lod` is the mip level for
    /// trilinear filtering (log2 of the footprint in level-0 texels; clamped).
    void sample(const glm::dvec2& uv, TextureFilter filter, double lod, float* out) const;
    /// One channel.
    float sample_channel(const glm::dvec2& uv, TextureFilter filter, double lod,
                         uint32_t channel) const;

  private:
    void sample_level(uint32_t l, const glm::dvec2& uv, bool nearest, float* out) const;

    std::vector<TextureImage> levels_;
    std::vector<float> min_, max_;
    WrapMode wrap_;
};

}  // namespace meshcolors::rt
