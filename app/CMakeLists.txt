# Executables: p2m (CLI) and, with P2M_BUILD_GUI, p2m-studio (GUI).
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB P2M_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/p2m_main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/args.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cpp)
add_executable(p2m ${P2M_CLI_SOURCES})
target_compile_definitions(p2m PRIVATE P2M_VERSION="${PROJECT_VERSION}")
target_link_libraries(p2m PRIVATE p2m_retarget p2m_engine nlohmann_json::nlohmann_json p2m_warnings Threads::Threads)
if(TARGET p2m_render AND TARGET p2m_offscreen)
  target_link_libraries(p2m PRIVATE p2m_render p2m_offscreen)
  target_compile_definitions(p2m PRIVATE P2M_HAVE_RENDER=1)
endif()
set_target_properties(p2m PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(P2M_BUILD_GUI)
  add_subdirectory(studio)
endif()
