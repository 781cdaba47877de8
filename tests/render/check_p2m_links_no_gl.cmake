# Start-up cost: the p2m CLI must not load OSMesa, libGL or LLVM before main (they are opened
# with dlopen by `p2m render` only). Reads what the dynamic loader would load: `ldd P2M`.
execute_process(COMMAND ldd ${P2M} OUTPUT_VARIABLE deps ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${P2M} failed (${rc}): ${err}")
endif()
foreach(lib OSMesa libGL libEGL libLLVM libglapi libz3 libicu libxml2 libglfw libX11)
  string(FIND "${deps}" "${lib}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${P2M} loads ${lib} at start-up; expected it to be opened only when rendering:\n${deps}")
  endif()
endforeach()
message(STATUS "p2m's start-up libraries:\n${deps}")
