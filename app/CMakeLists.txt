# Executables: p2m (CLI) and, with P2M_BUILD_GUI, p2m-studio (GUI).
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# What every command line of the project shares: the CLI11 set-up and the option-value checks.
add_library(p2m_cli STATIC cli_setup.cpp cli_values.cpp)
target_link_libraries(p2m_cli PUBLIC CLI11::CLI11 p2m_engine PRIVATE p2m_warnings)

file(GLOB P2M_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(p2m p2m_main.cpp cli_pairing_options.cpp cli_retarget_options.cpp ${P2M_COMMAND_SOURCES})
target_compile_definitions(p2m PRIVATE P2M_VERSION="${PROJECT_VERSION}")
target_link_libraries(p2m PRIVATE p2m_cli p2m_retarget p2m_engine nlohmann_json::nlohmann_json p2m_warnings Threads::Threads)
if(TARGET p2m_render AND TARGET p2m_offscreen)
  target_link_libraries(p2m PRIVATE p2m_render p2m_offscreen)
  target_compile_definitions(p2m PRIVATE P2M_HAVE_RENDER=1)
endif()
set_target_properties(p2m PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# libstdc++ linked in: resolving its ~1,400 symbols at every start took about 1 ms of a
# `p2m --version` (issue 15: 5 ms). No C++ object crosses into what is loaded later (OSMesa is a C
# API, opened with dlopen), so its own libstdc++.so does not meet ours. Sanitizer builds keep the
# shared runtime their interceptors expect.
if(P2M_SANITIZE STREQUAL "")
  target_link_options(p2m PRIVATE -static-libstdc++ -static-libgcc)
endif()

if(P2M_BUILD_GUI)
  add_subdirectory(studio)
endif()
