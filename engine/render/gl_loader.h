// Loading the GL 3.3 core entry points (glad) from whichever context is current: GLFW's
// glfwGetProcAddress for a window, OSMesaGetProcAddress offscreen. The renderer never knows which.
#pragma once

#include "engine/status.h"

namespace p2m::render {

using GlProc = void (*)();
using GlProcLoader = GlProc (*)(const char* name);

// Call with the context current. Fails when the context is older than 3.3 core.
Status load_gl(GlProcLoader loader);

// "3.3 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"; empty before load_gl.
std::string gl_description();

}  // namespace p2m::render
