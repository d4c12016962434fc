#pragma once
/// \file texture_filter.hpp
/// How a renderer filters a color texture with a mip pyramid: one choice for every layer
/// that renders (the gl renders, the rt shading of mesh colors and 2D textures, the rt
/// texture displacement), so that `--filter` means the same in every command.
///   - nearest: the nearest texel (lattice color) of one level;
///   - bilinear: bilinear between the four texels (lattice colors) around the point, in
///     one level;
///   - trilinear: bilinear in the two levels around the pixel's footprint, blended by the
///     fractional level.
/// The core's Filter (evaluate.hpp) is a different thing and stays: it says how one
/// level's lattice colors are interpolated at a face point (nearest or linear, with no
/// footprint and no mip level), the building block a renderer's nearest and bilinear
/// filters use; a TextureFilter adds the choice of level.

#include <cstdint>
#include <optional>
#include <string>

namespace meshcolors {

enum class TextureFilter : uint8_t { nearest = 0, bilinear = 1, trilinear = 2 };

/// "nearest", "bilinear", "trilinear".
const char* to_string(TextureFilter filter) noexcept;
/// The filter of one of those names; nullopt for anything else.
std::optional<TextureFilter> parse_texture_filter(const std::string& name) noexcept;

/// Whether `filter` reads the coarser mip levels (trilinear; the gl backend's anisotropic
/// filtering is trilinear with more samples, so it does too). Nearest and bilinear read
/// level 0 alone: a renderer need not build, place or hold the other levels for them.
bool reads_mip_levels(TextureFilter filter) noexcept;

}  // namespace meshcolors
