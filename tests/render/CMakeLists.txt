# Renderer tests: pure scene/camera/mesh maths, plus offscreen renders of real files (OSMesa).
file(GLOB P2M_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET p2m_render AND TARGET p2m_offscreen)
  p2m_add_unit_tests(p2m_render_tests SOURCES ${P2M_RENDER_TEST_SOURCES} LIBS p2m_offscreen p2m_render)
  # The `p2m render` end-to-end tests run the built CLI.
  add_dependencies(p2m_render_tests p2m)
endif()
# The CLI's start-up libraries: no GL, OSMesa or LLVM (render opens them on first use).
if(TARGET p2m)
  add_test(NAME render:p2m_loads_no_gl_at_startup
           COMMAND ${CMAKE_COMMAND} -DP2M=$<TARGET_FILE:p2m> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_p2m_links_no_gl.cmake)
  set_tests_properties(render:p2m_loads_no_gl_at_startup PROPERTIES LABELS cli)
endif()

# Our skinning against an independent numpy implementation reading the glTF itself. Debian's
# python3 (with python3-numpy) rather than whatever python3 comes first on the PATH.
add_executable(p2m_skin_dump skin_dump.cpp)
target_link_libraries(p2m_skin_dump PRIVATE p2m_engine p2m_warnings)
set_target_properties(p2m_skin_dump PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
find_program(P2M_NUMPY_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(P2M_NUMPY_PYTHON)
  add_test(NAME render:skinning_matches_numpy
           COMMAND ${P2M_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/skinning_reference_test.py $<TARGET_FILE:p2m_skin_dump>
                   ${P2M_SHARED_DATA_DIR}/gltf)
  set_tests_properties(render:skinning_matches_numpy PROPERTIES LABELS cli TIMEOUT 300)
endif()
