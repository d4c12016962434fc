#pragma once
/// \file wrap.hpp
/// What a 2D texture reads outside [0, 1]: one choice for every layer that samples
/// textures (bake's OpenImageIO lookups, the rt textures of displacement and shading, the
/// GL 2D textures), so that the same texture means the same surface in every command.
///   - repeat: the texture tiles the plane (u and u + 1 read the same texel), as
///     renderers do by default;
///   - clamp: coordinates are clamped to the border (the border texels extend outwards);
///   - mirror: the texture is reflected at every integer (u and 2 - u read the same).
/// Filters treat the texels the same way: a bilinear tap across the border reads the
/// texel the wrapped coordinate names (the opposite border under repeat, the border
/// texel itself under clamp, its mirror image under mirror).

#include <cstdint>
#include <optional>
#include <string>

namespace meshcolors {

enum class WrapMode : uint8_t { repeat = 0, clamp = 1, mirror = 2 };

/// "repeat", "clamp", "mirror".
const char* to_string(WrapMode mode) noexcept;
/// The mode of one of those names; nullopt for anything else.
std::optional<WrapMode> parse_wrap_mode(const std::string& name) noexcept;

/// A texture coordinate mapped into [0, 1]: repeat x - floor(x) (so 1 maps to 0), clamp
/// min(max(x, 0), 1), mirror the distance to the nearest even integer (0 at even, 1 at
/// odd integers). Non-finite x maps to 0.
double wrap_coordinate(double x, WrapMode mode) noexcept;

/// A texel index i of a row of n texels (n >= 1) mapped into [0, n): repeat i mod n, clamp
/// to [0, n - 1], mirror reflected so that -1 reads 0 and n reads n - 1 (texel edges are
/// the mirror lines, as for wrap_coordinate and GL_MIRRORED_REPEAT).
uint32_t wrap_texel(int64_t i, uint32_t n, WrapMode mode) noexcept;

}  // namespace meshcolors
