# End-to-end checks of p2m train / retarget / eval (tests/cli/check_train.py), on the project's samples.
add_test(NAME cli:train_retarget_eval
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_train.py $<TARGET_FILE:p2m>
                 ${CMAKE_SOURCE_DIR}/samples)
set_tests_properties(cli:train_retarget_eval PROPERTIES LABELS cli TIMEOUT 600)
