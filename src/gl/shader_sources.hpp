#pragma once
// The GLSL files of shaders/, compiled into the library (see embed_shaders.cmake).
// Private to the gl layer.

#include <vector>

namespace meshcolors::gl::detail {

struct EmbeddedShader {
    const char* name;  ///< file name ("render_mesh.vert")
    const char* text;
};

/// Every shader of shaders/, in file-name order.
const std::vector<EmbeddedShader>& embedded_shaders();

}  // namespace meshcolors::gl::detail
