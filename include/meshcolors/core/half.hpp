#pragma once
/// \file half.hpp
/// IEEE 754 binary16 conversion (round to nearest even; NaN and infinity preserved).

#include <cstdint>
#include <cstring>

namespace meshcolors {

uint16_t float_to_half(float value) noexcept;

/// Exact (every binary16 value is a float). Inline, so that decoding half colors in a hot
/// loop costs a few integer operations, not a call per channel.
inline float half_to_float(uint16_t bits) noexcept {
    const uint32_t sign = uint32_t(bits & 0x8000u) << 16;
    const uint32_t exponent = (bits >> 10) & 0x1fu;
    uint32_t mantissa = bits & 0x3ffu;
    uint32_t x;
    if (exponent == 0) {
        if (mantissa == 0) {
            x = sign;
        } else {  // subnormal: normalise
            int e = -1;
            do {
                ++e;
                mantissa <<= 1;
            } while (!(mantissa & 0x400u));
            x = sign | (uint32_t(112 - e) << 23) | ((mantissa & 0x3ffu) << 13);
        }
    } else if (exponent == 31) {
        x = sign | 0x7f800000u | (mantissa << 13);
    } else {
        x = sign | ((exponent + 112u) << 23) | (mantissa << 13);
    }
    float f;
    std::memcpy(&f, &x, 4);
    return f;
}

}  // namespace meshcolors
