# p2m-bench: every bench_*.cpp here is a subcommand. Benchmarks are not CTest tests
# except a smoke run that checks each prints its JSON line.
file(GLOB P2M_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(p2m-bench ${P2M_BENCH_SOURCES})
target_link_libraries(p2m-bench PRIVATE p2m_engine p2m_warnings Threads::Threads)
foreach(lib p2m_nn p2m_retarget p2m_render p2m_offscreen)
  if(TARGET ${lib})
    target_link_libraries(p2m-bench PRIVATE ${lib})
    string(TOUPPER ${lib} upper)
    target_compile_definitions(p2m-bench PRIVATE ${upper}_AVAILABLE=1)
  endif()
endforeach()
set_target_properties(p2m-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# `p2m-bench NAME --help` describes every benchmark without running it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME bench:help_describes_each_benchmark
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_help.py $<TARGET_FILE:p2m-bench>)
set_tests_properties(bench:help_describes_each_benchmark PROPERTIES LABELS cli TIMEOUT 120)
