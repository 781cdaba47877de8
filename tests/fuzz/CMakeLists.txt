# libFuzzer targets; nothing at all unless -DP2M_BUILD_FUZZ=ON with clang.
# Run: p2m_fuzz_bvh -max_total_time=60 NEW_CORPUS_DIR tests/data/bvh
#      p2m_fuzz_gltf -max_total_time=45 NEW_CORPUS_DIR tests/data/gltf
# (libFuzzer writes new inputs into the FIRST folder it is given.)
if(NOT P2M_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "P2M_BUILD_FUZZ needs clang (found ${CMAKE_CXX_COMPILER_ID}); no fuzz targets built")
  return()
endif()

# The BVH code and what it needs, compiled here with coverage instrumentation; p2m_engine
# itself stays uninstrumented so the unit tests of this build are unaffected.
set(P2M_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
add_executable(p2m_fuzz_bvh fuzz_bvh.cpp
  ${CMAKE_SOURCE_DIR}/engine/bvh_reader.cpp ${CMAKE_SOURCE_DIR}/engine/bvh_writer.cpp
  ${CMAKE_SOURCE_DIR}/engine/skeleton.cpp ${CMAKE_SOURCE_DIR}/engine/motion.cpp
  ${CMAKE_SOURCE_DIR}/engine/math.cpp ${CMAKE_SOURCE_DIR}/engine/status.cpp ${CMAKE_SOURCE_DIR}/engine/text_escape.cpp
  ${CMAKE_SOURCE_DIR}/engine/check.cpp ${CMAKE_SOURCE_DIR}/engine/atomic_file.cpp)
target_compile_options(p2m_fuzz_bvh PRIVATE ${P2M_FUZZ_FLAGS})
target_link_options(p2m_fuzz_bvh PRIVATE ${P2M_FUZZ_FLAGS})
target_link_libraries(p2m_fuzz_bvh PRIVATE p2m_warnings)
set_target_properties(p2m_fuzz_bvh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The glTF readers (tinygltf compiled in, instrumented too: its JSON and GLB handling is what
# the mutations reach first).
find_path(P2M_FUZZ_TINYGLTF_DIR tiny_gltf.h REQUIRED)
find_path(P2M_FUZZ_STB_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
add_executable(p2m_fuzz_gltf fuzz_gltf.cpp
  ${CMAKE_SOURCE_DIR}/engine/gltf_reader.cpp ${CMAKE_SOURCE_DIR}/engine/gltf_mesh.cpp
  ${CMAKE_SOURCE_DIR}/engine/tinygltf_impl.cpp ${CMAKE_SOURCE_DIR}/engine/image_decode.cpp
  ${CMAKE_SOURCE_DIR}/engine/skinning.cpp ${CMAKE_SOURCE_DIR}/engine/kinematics.cpp
  ${CMAKE_SOURCE_DIR}/engine/skeleton.cpp ${CMAKE_SOURCE_DIR}/engine/motion.cpp
  ${CMAKE_SOURCE_DIR}/engine/math.cpp ${CMAKE_SOURCE_DIR}/engine/status.cpp ${CMAKE_SOURCE_DIR}/engine/text_escape.cpp
  ${CMAKE_SOURCE_DIR}/engine/check.cpp)
target_include_directories(p2m_fuzz_gltf SYSTEM PRIVATE ${P2M_FUZZ_TINYGLTF_DIR} ${P2M_FUZZ_STB_DIR})
target_compile_options(p2m_fuzz_gltf PRIVATE ${P2M_FUZZ_FLAGS})
target_link_options(p2m_fuzz_gltf PRIVATE ${P2M_FUZZ_FLAGS})
target_link_libraries(p2m_fuzz_gltf PRIVATE p2m_warnings)
set_target_properties(p2m_fuzz_gltf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
