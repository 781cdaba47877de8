# p2m_offscreen: an OSMesa OpenGL 3.3 core context (llvmpipe) and a one-call offscreen renderer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
file(GLOB P2M_OFFSCREEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_offscreen STATIC ${P2M_OFFSCREEN_SOURCES})
target_link_libraries(p2m_offscreen PUBLIC p2m_render PRIVATE PkgConfig::OSMESA p2m_warnings)
