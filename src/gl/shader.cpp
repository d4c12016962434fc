// Embedded GLSL sources and their compilation.

#include "meshcolors/gl/shader.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "shader_program.hpp"
#include "shader_sources.hpp"

namespace meshcolors::gl {

std::vector<std::string> shader_names() {
    std::vector<std::string> names;
    for (const auto& shader : detail::embedded_shaders()) names.emplace_back(shader.name);
    std::sort(names.begin(), names.end());
    return names;
}

const char* shader_source(const std::string& name) {
    for (const auto& shader : detail::embedded_shaders()) {
        if (name == shader.name) return shader.text;
    }
    std::string known;
    for (const auto& n : shader_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error(ErrorCode::invalid_argument,
                "no shader named '" + name + "' (embedded: " + known + ")");
}

namespace detail {
namespace {

// `defines` go right after the #version line (GLSL wants it first).
GLuint compile(GLenum stage, const std::string& name, const std::string& defines) {
    const char* text = shader_source(name);
    const char* body = std::strchr(text, '\n');
    body = body ? body + 1 : text + std::strlen(text);
    const std::string version(text, body);
    const char* parts[3] = {version.c_str(), defines.c_str(), body};
    const GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 3, parts, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(size_t(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader, length, nullptr, log.data());
        glDeleteShader(shader);
        throw Error(ErrorCode::backend,
                    "shaders/" + name + " does not compile: " + std::string(log.c_str()));
    }
    return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::string& vertex_name, const std::string& fragment_name,
                             const std::string& fragment_defines) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_name, "");
    GLuint fs = 0;
    try {
        fs = compile(GL_FRAGMENT_SHADER, fragment_name, fragment_defines);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program_, GL_INFO_LOG_LENGTH, &length);
        std::string log(size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program_, length, nullptr, log.data());
        glDeleteProgram(program_);
        throw Error(ErrorCode::backend, "shaders/" + vertex_name + " + shaders/" + fragment_name +
                                            " do not link: " + std::string(log.c_str()));
    }
}

ShaderProgram::~ShaderProgram() {
    if (program_ != 0) glDeleteProgram(program_);
}

}  // namespace detail
}  // namespace meshcolors::gl
