#pragma once
/// \file rt_inputs.hpp
/// Input steps of the rt commands (render, crackcheck): option values, textures and
/// displacement maps loaded through io and handed to the rt layer as plain data.
/// Private to the cli target.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "args.hpp"
#include "commands.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/rt/camera.hpp"
#include "meshcolors/rt/displacement.hpp"
#include "meshcolors/rt/texture.hpp"

namespace meshcolors::cli {

/// "WxH" (or "N" for N x N), each in [1, 16384]. Throws UsageError naming `what`.
std::pair<uint32_t, uint32_t> parse_size(const std::string& what, const std::string& text);
/// "AZ,EL" or "AZ,EL,DIST" (degrees, degrees, bounding radii).
rt::View parse_view(const std::string& text);
/// A finite decimal number.
double parse_double(const std::string& what, const std::string& text);
/// choose_scheme's rule, for commands that need a limit surface: "--scheme none" is
/// refused; where the rule says none by default, the scheme whose face division the
/// mesh colors file `mcol_path` has (natural on an all-triangle cage: loop; quads:
/// catmark), else catmark. The result always holds a scheme.
SchemeChoice rt_scheme(const Args& args, const LoadedCage& cage, const std::string* mcol_path);
/// Throws Error naming `path` when the colors' face division is not the scheme's.
void check_division(const std::string& path, const MeshColors& colors, subdiv::Scheme scheme);
/// io's image as an rt texture that reads outside [0, 1]^2 as `wrap` says.
rt::Texture to_texture(io::Image image, WrapMode wrap = WrapMode::repeat);
/// --channel N of the rt commands (default 0).
OptionSpec displacement_channel_option();
/// Channel `channel` of a .mcol file or of any image (through the surface's UVs, read
/// outside [0, 1]^2 as `wrap` says; mesh colors have no outside). Throws
/// Error(invalid_argument) naming the file and its channel count when it has no such
/// channel. `note` (may be empty) hears which channel of a multi-channel file is used.
std::shared_ptr<const rt::DisplacementMap> load_displacement(
    const std::string& path, const LoadedCage& cage, const subdiv::LimitSurface& surface,
    subdiv::Scheme scheme, uint32_t channel = 0, WrapMode wrap = WrapMode::repeat,
    const std::function<void(const std::string&)>& note = {});
/// The channel --channel names (parse only; load_displacement checks the range).
uint32_t parse_displacement_channel(const Args& args);

}  // namespace meshcolors::cli
