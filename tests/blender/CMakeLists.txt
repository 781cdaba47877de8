# Blender read-back of our BVH writer: exists only when `blender` is installed.
# For each case, p2m_bvh_roundtrip_tool writes OUT.bvh and the values we expect (fixture
# setup), then Blender's own importer loads OUT.bvh and check_bvh_import.py compares.
find_program(P2M_BLENDER blender)
if(NOT P2M_BLENDER)
  message(STATUS "blender not found: no Blender read-back tests")
  return()
endif()

add_executable(p2m_bvh_roundtrip_tool bvh_roundtrip_tool.cpp)
target_link_libraries(p2m_bvh_roundtrip_tool PRIVATE p2m_engine p2m_warnings)
set_target_properties(p2m_bvh_roundtrip_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(P2M_BLENDER_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${P2M_BLENDER_OUT})
# name -> input: real BVH files of different rotation orders / channel styles, a real glTF
# animation (channel-less skeleton, childless leaves) and a synthetic glTF-like clip.
set(P2M_BLENDER_CASES
    "dog=${P2M_SHARED_DATA_DIR}/dog/D1_010_KAN01_002.bvh"
    "chicken=${P2M_SHARED_DATA_DIR}/zoo/truebones_Chicken_Walk.bvh"
    "mixamo=${P2M_SHARED_DATA_DIR}/human/mixamo_Joe_Walk-In-Circle.bvh"
    "fox_glb=${P2M_SHARED_DATA_DIR}/gltf/Fox.glb"
    "gltf_like=synthetic:gltf-like")
foreach(entry ${P2M_BLENDER_CASES})
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 input)
  set(out ${P2M_BLENDER_OUT}/${name}.bvh)
  set(expected ${P2M_BLENDER_OUT}/${name}.json)
  add_test(NAME blender:write_${name} COMMAND p2m_bvh_roundtrip_tool ${input} ${out} ${expected})
  set_tests_properties(blender:write_${name} PROPERTIES FIXTURES_SETUP blender_${name} LABELS blender)
  add_test(NAME blender:import_${name}
           COMMAND ${P2M_BLENDER} -b --factory-startup --python-exit-code 1
                   --python ${CMAKE_CURRENT_SOURCE_DIR}/check_bvh_import.py -- ${out} ${expected})
  set_tests_properties(blender:import_${name} PROPERTIES FIXTURES_REQUIRED blender_${name} LABELS blender TIMEOUT 300)
endforeach()
