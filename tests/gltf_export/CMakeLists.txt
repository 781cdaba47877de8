# glTF export: our own read-back (unit), then real consumers on exports p2m writes in a fixture
# (make_exports.py: retargets with models trained a few steps, and conversions): the Khronos
# glTF-Validator (node + the npm package .ci/deps installs here from package-lock.json) and
# Blender's glTF importer. Each consumer test is skipped, with a note, when its tool is absent.
p2m_add_unit_tests(p2m_gltf_export_tests SOURCES gltf_export_test.cpp LIBS p2m_engine)
target_include_directories(p2m_gltf_export_tests SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})

if(NOT TARGET p2m OR NOT TARGET p2m_retarget)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(P2M_EXPORTS_DIR ${CMAKE_CURRENT_BINARY_DIR}/exports)
set(P2M_EXPORTS ${P2M_EXPORTS_DIR}/exports.json)
add_test(NAME gltf_export:make_exports
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_exports.py $<TARGET_FILE:p2m>
                 ${P2M_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR}/samples ${P2M_EXPORTS_DIR})
set_tests_properties(gltf_export:make_exports PROPERTIES FIXTURES_SETUP gltf_exports LABELS gltf_export TIMEOUT 300)
set(P2M_EXPORT_CASES fox trex cesiumman brainstem)
add_test(NAME gltf_export:cli_batches_and_targets
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_export_cli.py $<TARGET_FILE:p2m> ${P2M_SHARED_DATA_DIR})
set_tests_properties(gltf_export:cli_batches_and_targets PROPERTIES LABELS "gltf_export;cli" TIMEOUT 300)

find_program(P2M_NODE node)
if(P2M_NODE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/gltf-validator)
  foreach(c ${P2M_EXPORT_CASES})
    add_test(NAME gltf_export:validator_${c}
             COMMAND ${P2M_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.js --case ${c} ${P2M_EXPORTS})
    set_tests_properties(gltf_export:validator_${c} PROPERTIES FIXTURES_REQUIRED gltf_exports LABELS gltf_export TIMEOUT 120)
  endforeach()
else()
  message(STATUS "node or tests/gltf_export/node_modules/gltf-validator missing (run .ci/deps): no glTF-Validator tests")
endif()

find_program(P2M_BLENDER blender)
if(P2M_BLENDER)
  foreach(c ${P2M_EXPORT_CASES})
    add_test(NAME gltf_export:blender_${c}
             COMMAND ${P2M_BLENDER} -b --factory-startup --python-exit-code 1
                     --python ${CMAKE_CURRENT_SOURCE_DIR}/check_gltf_import.py -- --case ${c} ${P2M_EXPORTS})
    set_tests_properties(gltf_export:blender_${c} PROPERTIES FIXTURES_REQUIRED gltf_exports LABELS "gltf_export;blender" TIMEOUT 300)
  endforeach()
else()
  message(STATUS "blender not found: no Blender glTF import tests")
endif()
