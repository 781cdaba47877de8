# p2m_nn (tensors + autodiff, no skeletons) and p2m_retarget (the method on top of it).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nn/CMakeLists.txt)
  add_subdirectory(nn)
endif()
file(GLOB P2M_RETARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(P2M_RETARGET_SOURCES)
  add_library(p2m_retarget STATIC ${P2M_RETARGET_SOURCES})
  target_link_libraries(p2m_retarget PUBLIC p2m_nn p2m_engine PRIVATE p2m_warnings)
endif()
