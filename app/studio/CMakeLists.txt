# p2m-studio: the GLFW + Dear ImGui desktop app, also --headless into OSMesa. Everything but the
# window (platform_glfw, windowed, main) is the p2m_studio_core library, so tests drive it headless.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

set(P2M_STUDIO_CORE_SOURCES
    contact_strips.cpp document.cpp file_load.cpp frame_pacer.cpp frame_stats.cpp frontend.cpp headless.cpp imgui_renderer.cpp layout.cpp
    options.cpp pairing_info.cpp playback.cpp scene_views.cpp settings.cpp startup.cpp studio.cpp theme.cpp
    training_session.cpp ui_main.cpp viewport.cpp
    panel_files.cpp panel_inspector.cpp panel_log.cpp panel_pairing.cpp panel_timeline.cpp panel_training.cpp
    panel_viewports.cpp pixel_rects.cpp ui_blit.cpp ui_canvas.cpp ui_damage.cpp)
add_library(p2m_studio_core STATIC ${P2M_STUDIO_CORE_SOURCES})
# The embedded shaders (shaders/imgui.*) come from engine/render's generated header.
add_dependencies(p2m_studio_core p2m_render)
target_include_directories(p2m_studio_core PRIVATE ${CMAKE_BINARY_DIR}/engine/render/generated)
target_link_libraries(p2m_studio_core PUBLIC p2m_retarget p2m_offscreen p2m_render p2m_engine PkgConfig::IMGUI
                      Threads::Threads PRIVATE p2m_cli nlohmann_json::nlohmann_json p2m_warnings)

add_executable(p2m-studio studio_main.cpp windowed.cpp platform_glfw.cpp)
target_link_libraries(p2m-studio PRIVATE p2m_studio_core PkgConfig::GLFW3 p2m_warnings)
set_target_properties(p2m-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
