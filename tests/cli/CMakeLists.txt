# End-to-end tests of the p2m executable, written in Python so they share no code with it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli:inspect_matches_independent_fk
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_inspect.py $<TARGET_FILE:p2m>
                 ${P2M_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR}/samples)
add_test(NAME cli:contract_and_bad_input
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.py $<TARGET_FILE:p2m>
                 ${P2M_TEST_DATA_DIR} ${P2M_SHARED_DATA_DIR})
add_test(NAME cli:pair_matrix
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_pair.py $<TARGET_FILE:p2m>
                 ${P2M_TEST_DATA_DIR} ${P2M_SHARED_DATA_DIR})
add_test(NAME cli:option_rules
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_options.py $<TARGET_FILE:p2m> ${CMAKE_SOURCE_DIR}/samples)
set_tests_properties(cli:inspect_matches_independent_fk cli:contract_and_bad_input cli:pair_matrix cli:option_rules
                     PROPERTIES LABELS cli TIMEOUT 600)
if(TARGET p2m_retarget)
  # The fixture (a dog clip turned Z-up, in metres) is generated into the build dir at test time.
  add_test(NAME cli:axes_and_units
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_axes_units.py $<TARGET_FILE:p2m>
                   ${P2M_SHARED_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/axes_and_units)
  set_tests_properties(cli:axes_and_units PROPERTIES LABELS cli TIMEOUT 600)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/train_tests.cmake)
