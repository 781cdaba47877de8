# Renderer tests: pure scene/camera/mesh maths, plus offscreen renders of real files (OSMesa).
file(GLOB P2M_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET p2m_render AND TARGET p2m_offscreen)
  p2m_add_unit_tests(p2m_render_tests SOURCES ${P2M_RENDER_TEST_SOURCES} ${P2M_RENDER_TEST_EXTRA_SOURCES}
                     LIBS p2m_offscreen p2m_render)
endif()
# The `p2m render` end-to-end tests run the built CLI.
if(TARGET p2m_render_tests AND TARGET p2m)
  add_dependencies(p2m_render_tests p2m)
endif()
# The CLI's start-up libraries: no GL, OSMesa or LLVM (render opens them on first use).
if(TARGET p2m)
  add_test(NAME render:p2m_loads_no_gl_at_startup
           COMMAND ${CMAKE_COMMAND} -DP2M=$<TARGET_FILE:p2m> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_p2m_links_no_gl.cmake)
  set_tests_properties(render:p2m_loads_no_gl_at_startup PROPERTIES LABELS cli)
endif()
