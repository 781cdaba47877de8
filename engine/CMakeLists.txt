# p2m_engine: skeletons, motions, rotation math, BVH / glTF I/O, kinematics and analysis.
file(GLOB P2M_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_engine STATIC ${P2M_ENGINE_SOURCES})
target_link_libraries(p2m_engine PRIVATE p2m_warnings)
target_include_directories(p2m_engine SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})

if(P2M_BUILD_GUI)
  add_subdirectory(render)
  add_subdirectory(offscreen)
endif()
