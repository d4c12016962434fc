#include "meshcolors/core/color_buffer.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/half.hpp"
#include "meshcolors/core/memory.hpp"

namespace meshcolors {

const char* to_string(ColorType t) noexcept {
    switch (t) {
        case ColorType::u8: return "u8";
        case ColorType::f16: return "f16";
        case ColorType::f32: return "f32";
    }
    return "?";
}

size_t bytes_per_channel(ColorType t) noexcept {
    switch (t) {
        case ColorType::u8: return 1;
        case ColorType::f16: return 2;
        case ColorType::f32: return 4;
    }
    return 4;
}

ColorBuffer::ColorBuffer(uint64_t count, uint32_t channels, ColorType type)
    : count_(count), channels_(channels), type_(type) {
    if (channels < 1 || channels > kMaxChannels)
        throw Error(ErrorCode::invalid_argument,
                    "channel count " + std::to_string(channels) + " is outside [1, " +
                        std::to_string(kMaxChannels) + "]");
    if (type != ColorType::u8 && type != ColorType::f16 && type != ColorType::f32)
        throw Error(ErrorCode::invalid_argument, "unknown color type");
    // Zeroed in huge pages where the system has them: evaluation reads colors at random.
    assign_in_huge_pages(bytes_, size_t(count) * bytes_per_color());
}

namespace {

/// The u8 a float in [0, 1] stores: NaN stores 0; everything else rounds to nearest and
/// clamps to [0, 255].
uint8_t to_u8(float value) {
    float s = value * 255.0f;
    s = std::isnan(s) ? 0.0f : (s < 0.0f ? 0.0f : (s > 255.0f ? 255.0f : s));
    // Round half away from zero, as std::lround, inline: s + 0.5 is exact in double for s
    // in [0, 255] (checked against lround for every such float).
    return uint8_t(int(double(s) + 0.5));
}

}  // namespace

void ColorBuffer::set(uint64_t i, uint32_t c, float value) {
    const size_t k = size_t(i) * channels_ + c;
    switch (type_) {
        case ColorType::u8:
            bytes_[k] = to_u8(value);
            break;
        case ColorType::f16: {
            const uint16_t h = float_to_half(value);
            std::memcpy(&bytes_[k * 2], &h, 2);
            break;
        }
        case ColorType::f32: std::memcpy(&bytes_[k * 4], &value, 4); break;
    }
}

void ColorBuffer::set_colors(uint64_t first, uint64_t count, const float* values) {
    const size_t n = size_t(count) * channels_;
    uint8_t* out = data() + size_t(first) * bytes_per_color();
    switch (type_) {
        case ColorType::u8:
            for (size_t k = 0; k < n; ++k) out[k] = to_u8(values[k]);
            break;
        case ColorType::f16:
            for (size_t k = 0; k < n; ++k) {
                const uint16_t h = float_to_half(values[k]);
                std::memcpy(out + k * 2, &h, 2);
            }
            break;
        case ColorType::f32:
            std::memcpy(out, values, n * 4);
            break;
    }
}

float ColorBuffer::half_at(size_t k) const {
    uint16_t h;
    std::memcpy(&h, &bytes_[k * 2], 2);
    return half_to_float(h);
}

float ColorBuffer::float_at(size_t k) const {
    float f;
    std::memcpy(&f, &bytes_[k * 4], 4);
    return f;
}

}  // namespace meshcolors
