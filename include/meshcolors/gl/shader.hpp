#pragma once
/// \file shader.hpp
/// The GLSL sources of shaders/ (GLSL 450 core), compiled into the library at build time so
/// that an installed library finds them without a path.

#include <string>
#include <vector>

namespace meshcolors::gl {

/// File names of the embedded shaders ("mesh_color_texture.frag", ...), sorted.
std::vector<std::string> shader_names();
/// The text of shader `name`; throws invalid_argument listing the known names otherwise.
const char* shader_source(const std::string& name);

}  // namespace meshcolors::gl
