# p2m_render: the OpenGL 3.3 core renderer (scene description, camera, meshes, shaders, PNG).
# It knows no context: whoever owns one makes it current and calls load_gl with its loader.

# glad: a GL 3.3 core loader generated at configure/build time from python3-glad's bundled spec,
# with GL_MESA_framebuffer_flip_y: the studio's viewport framebuffers store their rows the way a
# window's do, so llvmpipe copies them to the window instead of drawing them (app/studio/ui_blit.h).
find_program(P2M_GLAD_EXECUTABLE glad REQUIRED)
set(P2M_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${P2M_GLAD_DIR}/src/gl.c ${P2M_GLAD_DIR}/include/glad/gl.h
  COMMAND ${P2M_GLAD_EXECUTABLE} --api gl:core=3.3 --extensions=GL_MESA_framebuffer_flip_y,GL_ARB_framebuffer_no_attachments --out-path ${P2M_GLAD_DIR} --reproducible --quiet c
  COMMENT "Generating the glad GL 3.3 core loader"
  VERBATIM)
add_library(p2m_glad STATIC ${P2M_GLAD_DIR}/src/gl.c)
target_include_directories(p2m_glad SYSTEM PUBLIC ${P2M_GLAD_DIR}/include)
set_target_properties(p2m_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Shaders: every shaders/*.vert|frag becomes a constant in p2m_shaders.h.
set(P2M_SHADER_DIR ${CMAKE_SOURCE_DIR}/shaders)
file(GLOB P2M_SHADER_FILES CONFIGURE_DEPENDS ${P2M_SHADER_DIR}/*.vert ${P2M_SHADER_DIR}/*.frag)
set(P2M_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/render/p2m_shaders.h)
add_custom_command(
  OUTPUT ${P2M_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${P2M_SHADER_DIR} -DOUT=${P2M_SHADER_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${P2M_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/ into p2m_shaders.h"
  VERBATIM)

file(GLOB P2M_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_render STATIC ${P2M_RENDER_SOURCES} ${P2M_SHADER_HEADER})
target_include_directories(p2m_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(p2m_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
# meshoptimizer (mesh levels of detail) is opened with dlopen on first use: meshopt_library.h.
target_link_libraries(p2m_render PUBLIC p2m_engine p2m_glad PRIVATE ${CMAKE_DL_LIBS} p2m_warnings)
