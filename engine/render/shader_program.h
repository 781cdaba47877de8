// Compiling and linking a GLSL program; compile errors come back as a Status naming the shader.
#pragma once

#include <string>

#include "engine/status.h"

namespace p2m::render {

// Needs a current context with GL loaded. The program id is owned by the caller.
Result<unsigned> link_program(const std::string& name, const char* vertex_source, const char* fragment_source);

}  // namespace p2m::render
