// Texture filters (texture_filter.hpp).

#include "meshcolors/core/texture_filter.hpp"

namespace meshcolors {

const char* to_string(TextureFilter filter) noexcept {
    switch (filter) {
        case TextureFilter::nearest:
            return "nearest";
        case TextureFilter::bilinear:
            return "bilinear";
        case TextureFilter::trilinear:
            return "trilinear";
    }
    return "unknown";
}

std::optional<TextureFilter> parse_texture_filter(const std::string& name) noexcept {
    if (name == "nearest") return TextureFilter::nearest;
    if (name == "bilinear") return TextureFilter::bilinear;
    if (name == "trilinear") return TextureFilter::trilinear;
    return std::nullopt;
}

bool reads_mip_levels(TextureFilter filter) noexcept {
    switch (filter) {
        case TextureFilter::nearest:
        case TextureFilter::bilinear:
            return false;
        case TextureFilter::trilinear:
            return true;
    }
    return false;
}

}  // namespace meshcolors
