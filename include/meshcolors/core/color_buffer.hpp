#pragma once
/// \file color_buffer.hpp
/// Storage for N-channel colors: count x channels values of one scalar type, interleaved
/// (color 0 channel 0, color 0 channel 1, ...). Values are read and written as float:
/// u8 maps [0, 255] to [0, 1] (writes round to nearest and clamp), f16 is IEEE binary16,
/// f32 is stored as given.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace meshcolors {

enum class ColorType : uint8_t { u8 = 0, f16 = 1, f32 = 2 };
const char* to_string(ColorType t) noexcept;
/// Bytes of one channel value.
size_t bytes_per_channel(ColorType t) noexcept;

/// Largest number of channels a buffer may have.
constexpr uint32_t kMaxChannels = 64;

namespace detail {

constexpr std::array<float, 256> make_u8_table() {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = float(i) / 255.0f;
    return t;
}
/// i / 255 for every u8 value, computed at compile time (correctly rounded).
inline constexpr std::array<float, 256> kU8ToFloat = make_u8_table();

}  // namespace detail

class ColorBuffer {
public:
    ColorBuffer() = default;
    /// `count` colors of `channels` channels, zero-initialised. Throws invalid_argument for
    /// channels outside [1, kMaxChannels].
    ColorBuffer(uint64_t count, uint32_t channels, ColorType type);

    uint64_t count() const { return count_; }
    uint32_t channels() const { return channels_; }
    ColorType type() const { return type_; }
    size_t bytes_per_color() const { return channels_ * bytes_per_channel(type_); }
    size_t size_bytes() const { return bytes_.size(); }
    uint8_t* data() { return bytes_.data(); }
    const uint8_t* data() const { return bytes_.data(); }

    /// Channel c of color i as float.
    float get(uint64_t i, uint32_t c) const {
        const size_t k = size_t(i) * channels_ + c;
        switch (type_) {
            case ColorType::u8: return u8_to_float(bytes_[k]);
            case ColorType::f16: return half_at(k);
            default: return float_at(k);
        }
    }
    void set(uint64_t i, uint32_t c, float value);
    /// All channels of color i into out[0 .. channels).
    void get_color(uint64_t i, float* out) const {
        for (uint32_t c = 0; c < channels_; ++c) out[c] = get(i, c);
    }
    /// Sets all channels of color i from values[0 .. channels).
    void set_color(uint64_t i, const float* values) {
        for (uint32_t c = 0; c < channels_; ++c) set(i, c, values[c]);
    }
    /// Sets colors [first, first + count) from values[0 .. count * channels): set_color for
    /// each, the type chosen once for the whole run.
    void set_colors(uint64_t first, uint64_t count, const float* values);
    bool operator==(const ColorBuffer& o) const {
        return count_ == o.count_ && channels_ == o.channels_ && type_ == o.type_ &&
               bytes_ == o.bytes_;
    }

    /// value / 255, correctly rounded (a table, so that u8 colors decode exactly; inline,
    /// so that decoding costs one load per channel).
    static float u8_to_float(uint8_t value) { return detail::kU8ToFloat[value]; }

private:
    float half_at(size_t k) const;
    float float_at(size_t k) const;

    uint64_t count_ = 0;
    uint32_t channels_ = 0;
    ColorType type_ = ColorType::f32;
    std::vector<uint8_t> bytes_;
};

}  // namespace meshcolors
