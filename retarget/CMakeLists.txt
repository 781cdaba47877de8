# p2m_nn (tensors + autodiff, no skeletons) and p2m_retarget (the method on top of it).
add_subdirectory(nn)
file(GLOB P2M_RETARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_retarget STATIC ${P2M_RETARGET_SOURCES})
target_link_libraries(p2m_retarget PUBLIC p2m_nn p2m_engine PRIVATE p2m_warnings)
