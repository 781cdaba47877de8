// Shader compilation with the driver's log folded into the project's one-line error format.
#include "engine/render/shader_program.h"

#include <glad/gl.h>

namespace p2m::render {

namespace {
std::string one_line(std::string log) {
  for (char& c : log)
    if (c == '\n' || c == '\r') c = ' ';
  while (!log.empty() && log.back() == ' ') log.pop_back();
  return log;
}

Result<GLuint> compile(const std::string& name, GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok) return s;
  GLint len = 0;
  glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
  glGetShaderInfoLog(s, len, nullptr, log.data());
  glDeleteShader(s);
  return Status::error(format_error(name + (type == GL_VERTEX_SHADER ? ".vert" : ".frag"), 0, "shader does not compile",
                                    "valid GLSL 330 core", one_line(log.c_str())));
}
}  // namespace

Result<unsigned> link_program(const std::string& name, const char* vertex_source, const char* fragment_source) {
  auto vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  if (!vs) return vs.status();
  auto fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  if (!fs) {
    glDeleteShader(*vs);
    return fs.status();
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, *vs);
  glAttachShader(p, *fs);
  glLinkProgram(p);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok) return static_cast<unsigned>(p);
  GLint len = 0;
  glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
  glGetProgramInfoLog(p, len, nullptr, log.data());
  glDeleteProgram(p);
  return Status::error(format_error(name, 0, "shader program does not link", "matching stages", one_line(log.c_str())));
}

}  // namespace p2m::render
