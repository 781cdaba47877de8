# End-to-end checks of p2m train / retarget / eval (tests/cli/check_train.py), on the project's samples.
add_test(NAME cli:train_retarget_eval
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_train.py $<TARGET_FILE:p2m>
                 ${CMAKE_SOURCE_DIR}/samples)
set_tests_properties(cli:train_retarget_eval PROPERTIES LABELS cli TIMEOUT 600)
# The foot lock end to end: --cleanup off vs on, the written files measured by tests/eval/measure_feet.py.
add_test(NAME cli:cleanup_pins_feet
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/eval/check_cleanup.py $<TARGET_FILE:p2m>
                 ${CMAKE_SOURCE_DIR}/samples)
set_tests_properties(cli:cleanup_pins_feet PROPERTIES LABELS cli TIMEOUT 300)
