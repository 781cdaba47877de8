// glad behind one function, so no other header of ours needs to know about the loader.
#include "engine/render/gl_loader.h"

#include <glad/gl.h>

namespace p2m::render {

Status load_gl(GlProcLoader loader) {
  if (!loader) return Status::error(format_error("gl", 0, "no GL loader function", "a get-proc-address function", "null"));
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(loader));
  if (version == 0)
    return Status::error(format_error("gl", 0, "could not load OpenGL entry points", "a current OpenGL context", "none (is a context current?)"));
  const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
  if (major * 10 + minor < 33)
    return Status::error(format_error("gl", 0, "OpenGL context too old", "3.3 core or newer",
                                      std::to_string(major) + "." + std::to_string(minor)));
  return Status::ok();
}

std::string gl_description() {
  if (!glGetString) return {};
  auto text = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return text(GL_VERSION) + ", " + text(GL_RENDERER);
}

}  // namespace p2m::render
