# Tests: doctest unit tests per library, CLI end-to-end tests, fuzz targets and benchmarks.
find_package(doctest REQUIRED)
include(doctest)

# Real data lives beside the checkout; tests locate it through this definition.
get_filename_component(P2M_SHARED_DATA_DIR ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
set(P2M_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_library(p2m_test_main STATIC test_main.cpp)
target_link_libraries(p2m_test_main PUBLIC doctest::doctest)
target_compile_definitions(p2m_test_main PUBLIC P2M_SHARED_DATA_DIR="${P2M_SHARED_DATA_DIR}"
                           P2M_TEST_DATA_DIR="${P2M_TEST_DATA_DIR}" P2M_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           P2M_BINARY_DIR="${CMAKE_BINARY_DIR}")

# p2m_add_unit_tests(NAME SOURCES... LIBS ...): one doctest executable, every TEST_CASE a CTest test.
function(p2m_add_unit_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE p2m_test_main ${T_LIBS} p2m_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  doctest_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS unit)
endfunction()

foreach(dir engine nn retarget render studio cli blender gltf_export fuzz bench eval)
  add_subdirectory(${dir})
endforeach()
