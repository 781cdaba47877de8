# The paired ground-truth benchmark's own tests (Python + numpy, independent of the C++): the metric code
# scores a copy of the ground truth 0 and hand-computable perturbations by the expected amount.
# Debian's interpreter, which has python3-numpy (a pyenv shim first on PATH may not).
find_program(P2M_EVAL_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT P2M_EVAL_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(P2M_EVAL_PYTHON ${Python3_EXECUTABLE})
endif()
foreach(mode copy perturbed)
  add_test(NAME eval:gt_metrics_${mode}
           COMMAND ${P2M_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_gt_metrics.py ${P2M_SHARED_DATA_DIR} ${mode})
  set_tests_properties(eval:gt_metrics_${mode} PROPERTIES LABELS eval TIMEOUT 120)
endforeach()
add_test(NAME eval:train_ablate_weights
         COMMAND ${P2M_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ablate.py $<TARGET_FILE:p2m>
                 ${CMAKE_SOURCE_DIR}/samples)
set_tests_properties(eval:train_ablate_weights PROPERTIES LABELS eval TIMEOUT 300)
# measure_feet.py's slide decomposition (by stance position, after a root that follows the feet) on
# synthetic files with a hand-computed answer.
add_test(NAME eval:measure_feet_slide_parts
         COMMAND ${P2M_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_measure_feet.py ${CMAKE_CURRENT_BINARY_DIR}/measure_feet)
set_tests_properties(eval:measure_feet_slide_parts PROPERTIES LABELS eval TIMEOUT 120)
# The dog pair's pose-set floor under other held-out splits (a diagnostic): it builds the split it is asked
# for and refuses one whose held-out frames are trained on.
add_test(NAME eval:split_floor_temporal
         COMMAND ${P2M_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/split_floor.py ${CMAKE_CURRENT_BINARY_DIR}/split_floor
                 --split temporal --data ${P2M_SHARED_DATA_DIR})
set_tests_properties(eval:split_floor_temporal PROPERTIES LABELS eval TIMEOUT 120)
# cut_clip.py (run_acceptance.sh's temporal split) on a real clip, read back by bvh.py.
add_test(NAME eval:cut_clip_real_file
         COMMAND ${P2M_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cut_clip.py ${P2M_SHARED_DATA_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cut_clip)
set_tests_properties(eval:cut_clip_real_file PROPERTIES LABELS eval TIMEOUT 120)
