# Studio tests: the model and pure logic (settings, playback, layout, options, strips), the UI drawn
# headless in-process (pixel structure), the training worker (TSan target), and runs of the binary
# (headless screenshot; a real window under Xvfb when xvfb-run exists).
if(TARGET p2m_studio_core)
  file(GLOB P2M_STUDIO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  list(FILTER P2M_STUDIO_TEST_SOURCES EXCLUDE REGEX "worker_test\\.cpp$")
  p2m_add_unit_tests(p2m_studio_tests SOURCES ${P2M_STUDIO_TEST_SOURCES} LIBS p2m_studio_core)
  add_dependencies(p2m_studio_tests p2m-studio)
endif()

# The worker test needs only the trainer, so the ThreadSanitizer build (GUI off) runs it.
p2m_add_unit_tests(p2m_studio_worker_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/worker_test.cpp LIBS p2m_retarget)

if(TARGET p2m-studio)
  set(P2M_STUDIO_SOURCE ${P2M_SHARED_DATA_DIR}/dog/D1_010_KAN01_002.bvh)
  set(P2M_STUDIO_TARGET ${CMAKE_SOURCE_DIR}/samples/trex_poses.bvh)
  set(P2M_STUDIO_TMP ${CMAKE_BINARY_DIR}/test-artifacts/studio)
  file(MAKE_DIRECTORY ${P2M_STUDIO_TMP})
  add_test(NAME studio:headless_screenshot
           COMMAND p2m-studio --headless --config ${P2M_STUDIO_TMP}/headless.json --screenshot ${P2M_STUDIO_TMP}/headless.png
                   --frames 3 ${P2M_STUDIO_SOURCE} ${P2M_STUDIO_TARGET})
  add_test(NAME studio:headless_bad_file
           COMMAND p2m-studio --headless --config ${P2M_STUDIO_TMP}/bad.json --screenshot ${P2M_STUDIO_TMP}/bad.png
                   ${P2M_TEST_DATA_DIR}/bvh/bad_truncated.bvh)
  set_tests_properties(studio:headless_bad_file PROPERTIES WILL_FAIL TRUE)
  add_test(NAME studio:bad_option COMMAND p2m-studio --headless --frames nope --screenshot ${P2M_STUDIO_TMP}/x.png)
  set_tests_properties(studio:bad_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME studio:headless_bad_settings
           COMMAND ${CMAKE_COMMAND} -DSTUDIO=$<TARGET_FILE:p2m-studio> -DDIR=${P2M_STUDIO_TMP} -DCLIP=${P2M_STUDIO_SOURCE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_settings.cmake)
  set_tests_properties(studio:headless_screenshot studio:headless_bad_file studio:bad_option studio:headless_bad_settings
                       PROPERTIES LABELS studio)
  add_test(NAME studio:headless_training
           COMMAND p2m-studio --headless --config ${P2M_STUDIO_TMP}/train.json --screenshot ${P2M_STUDIO_TMP}/train.png
                   --train-steps 3 --batch 4 --window 32 ${P2M_STUDIO_SOURCE} ${P2M_STUDIO_TARGET})
  set_tests_properties(studio:headless_training PROPERTIES LABELS studio PASS_REGULAR_EXPRESSION "ui_frame_ms mean=[0-9.]+ p95=[0-9.]+")
  # The real window: GLX on Xvfb (Mesa llvmpipe), training a few steps, quitting by itself.
  find_program(P2M_XVFB_RUN xvfb-run)
  if(P2M_XVFB_RUN)
    add_test(NAME studio:xvfb_window
             COMMAND ${P2M_XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:p2m-studio> --config ${P2M_STUDIO_TMP}/xvfb.json
                     --exit-after 5 ${P2M_STUDIO_SOURCE} ${P2M_STUDIO_TARGET} --train-steps 3 --batch 4 --window 32)
    set_tests_properties(studio:xvfb_window PROPERTIES LABELS studio TIMEOUT 900)
  endif()
endif()
