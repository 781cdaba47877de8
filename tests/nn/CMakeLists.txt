# p2m_nn unit tests: gradient checks of every op (first and second order), oracles, I/O, end-to-end.
file(GLOB P2M_NN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
p2m_add_unit_tests(p2m_nn_tests SOURCES ${P2M_NN_TEST_SOURCES} LIBS p2m_nn)
