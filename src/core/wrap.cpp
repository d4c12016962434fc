// Texture wrap modes (wrap.hpp).

#include "meshcolors/core/wrap.hpp"

#include <algorithm>
#include <cmath>

namespace meshcolors {

const char* to_string(WrapMode mode) noexcept {
    switch (mode) {
        case WrapMode::clamp:
            return "clamp";
        case WrapMode::mirror:
            return "mirror";
        default:
            return "repeat";
    }
}

std::optional<WrapMode> parse_wrap_mode(const std::string& name) noexcept {
    if (name == "repeat") return WrapMode::repeat;
    if (name == "clamp") return WrapMode::clamp;
    if (name == "mirror") return WrapMode::mirror;
    return std::nullopt;
}

double wrap_coordinate(double x, WrapMode mode) noexcept {
    if (!std::isfinite(x)) return 0.0;
    switch (mode) {
        case WrapMode::clamp:
            return std::clamp(x, 0.0, 1.0);
        case WrapMode::mirror: {
            const double m = x - 2.0 * std::floor(0.5 * x);  // [0, 2)
            return m <= 1.0 ? m : 2.0 - m;
        }
        default:
            return x - std::floor(x);
    }
}

uint32_t wrap_texel(int64_t i, uint32_t n, WrapMode mode) noexcept {
    const int64_t size = std::max<int64_t>(1, n);
    switch (mode) {
        case WrapMode::clamp:
            return uint32_t(std::clamp<int64_t>(i, 0, size - 1));
        case WrapMode::mirror: {
            int64_t m = i % (2 * size);
            if (m < 0) m += 2 * size;
            return uint32_t(m < size ? m : 2 * size - 1 - m);
        }
        default: {
            const int64_t m = i % size;
            return uint32_t(m < 0 ? m + size : m);
        }
    }
}

}  // namespace meshcolors
