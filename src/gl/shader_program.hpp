#pragma once
// A linked GLSL program built from embedded shaders (shader.cpp). Private to the gl layer;
// needs a current context.

#include <string>

#include "gl_api.hpp"

namespace meshcolors::gl::detail {

class ShaderProgram {
  public:
    /// Compiles and links; `fragment_defines` (e.g. "#define X 1\n") go right after the
    /// fragment shader's #version line. Throws Error(unsupported) with the shader's name and
    /// the driver's log on failure.
    ShaderProgram(const std::string& vertex_name, const std::string& fragment_name,
                  const std::string& fragment_defines = "");
    ~ShaderProgram();
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    GLuint id() const { return program_; }
    /// Location of a uniform (-1 when the compiler removed it; setting -1 is a no-op).
    GLint uniform(const char* name) const { return glGetUniformLocation(program_, name); }

  private:
    GLuint program_ = 0;
};

}  // namespace meshcolors::gl::detail
