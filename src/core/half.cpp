#include "meshcolors/core/half.hpp"

#include <cstring>

namespace meshcolors {

uint16_t float_to_half(float value) noexcept {
    uint32_t x;
    std::memcpy(&x, &value, 4);
    const uint32_t sign = (x >> 16) & 0x8000u;
    const uint32_t abs = x & 0x7fffffffu;
    if (abs >= 0x7f800000u) {  // infinity or NaN (keep NaN quiet and non-zero)
        return uint16_t(sign | 0x7c00u | (abs > 0x7f800000u ? 0x200u | ((abs >> 13) & 0x3ffu) : 0));
    }
    if (abs >= 0x477ff000u) return uint16_t(sign | 0x7c00u);  // rounds to >= 65520: infinity
    if (abs < 0x38800000u) {                                   // subnormal half or zero
        if (abs < 0x33000000u) return uint16_t(sign);          // below half of the smallest
        const uint32_t exponent = abs >> 23;
        const uint32_t mantissa = (abs & 0x7fffffu) | 0x800000u;
        const uint32_t shift = 126u - exponent;  // 14 + (112 - exponent) ... in [14, 24]
        const uint32_t half_mantissa = mantissa >> shift;
        const uint32_t rest = mantissa & ((1u << shift) - 1u);
        const uint32_t halfway = 1u << (shift - 1u);
        uint32_t h = half_mantissa;
        if (rest > halfway || (rest == halfway && (h & 1u))) ++h;
        return uint16_t(sign | h);
    }
    // Normal: rebias the exponent, round the mantissa to nearest even.
    uint32_t h = ((abs - 0x38000000u) >> 13);
    const uint32_t rest = abs & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;
    return uint16_t(sign | h);
}

}  // namespace meshcolors
