# Renderer tests: pure scene/camera/mesh maths, plus offscreen renders of real files (OSMesa).
file(GLOB P2M_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET p2m_render AND TARGET p2m_offscreen)
  p2m_add_unit_tests(p2m_render_tests SOURCES ${P2M_RENDER_TEST_SOURCES} LIBS p2m_offscreen p2m_render)
  # The `p2m render` end-to-end tests run the built CLI.
  add_dependencies(p2m_render_tests p2m)
endif()
