# Tests of the method: topology, pairing, features, networks, FK, losses, trainer, model file, metrics.
file(GLOB P2M_RETARGET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
p2m_add_unit_tests(p2m_retarget_tests SOURCES ${P2M_RETARGET_TEST_SOURCES} LIBS p2m_retarget)
