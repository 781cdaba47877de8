# Tests of the skeleton side of the method: topology, pairing, features, metrics.
file(GLOB P2M_RETARGET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET p2m_nn AND TARGET p2m_retarget)
  p2m_add_unit_tests(p2m_retarget_tests SOURCES ${P2M_RETARGET_TEST_SOURCES} LIBS p2m_retarget)
else()
  # Until p2m_nn exists, compile the skeleton-side sources (which need no nn) directly.
  set(P2M_SKELETON_SIDE_SOURCES)
  foreach(name topology pairing pairing_roles features metrics)
    if(EXISTS ${CMAKE_SOURCE_DIR}/retarget/${name}.cpp)
      list(APPEND P2M_SKELETON_SIDE_SOURCES ${CMAKE_SOURCE_DIR}/retarget/${name}.cpp)
    endif()
  endforeach()
  p2m_add_unit_tests(p2m_retarget_tests SOURCES ${P2M_RETARGET_TEST_SOURCES} ${P2M_SKELETON_SIDE_SOURCES}
                     LIBS p2m_engine)
endif()
