# p2m_nn: float32 tensors and reverse-mode autodiff (with double backward) on Eigen; no skeletons here.
file(GLOB P2M_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_nn STATIC ${P2M_NN_SOURCES})
target_link_libraries(p2m_nn PUBLIC Threads::Threads PRIVATE Eigen3::Eigen p2m_warnings)

# Every Layout index (layout.h) checked against its extent, aborting like P2M_NN_CHECK; always on in
# Debug builds. PUBLIC so that every file including layout.h sees the same Layout.
option(P2M_NN_CHECK_LAYOUTS "Check the nn kernels' layout indices against their extents" OFF)
target_compile_definitions(p2m_nn PUBLIC P2M_NN_CHECK_LAYOUTS=$<IF:$<OR:$<BOOL:${P2M_NN_CHECK_LAYOUTS}>,$<CONFIG:Debug>>,1,0>)

# The kernels are the hot path of training; let the compiler use the host's vector units (AVX2/AVX-512).
# Eigen appears only inside p2m_nn's .cpp files (never in its headers), so other targets are unaffected.
option(P2M_NN_NATIVE "Compile p2m_nn kernels with -march=native" ON)
if(P2M_NN_NATIVE)
  target_compile_options(p2m_nn PRIVATE -march=native)
  # GCC 12 (bug 105593) reports false "uninitialized" inside its own AVX-512 intrinsics headers when Eigen inlines them.
  target_compile_options(p2m_nn PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
# -O3 lets GCC vectorise the elementwise loops; no -ffast-math: results stay IEEE and reproducible.
# -fno-math-errno: sqrt/exp need not set errno, so they vectorise too (nothing here reads errno).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(p2m_nn PRIVATE -O3)
endif()
target_compile_options(p2m_nn PRIVATE -fno-math-errno)
# Eigen stays single-threaded: p2m_nn partitions work itself, deterministically.
target_compile_definitions(p2m_nn PRIVATE EIGEN_DONT_PARALLELIZE)
# The bfloat16 kernels (vdpbf16ps) alone are compiled for AVX-512 BF16, whatever P2M_NN_NATIVE says; they
# run only where the CPU reports it at run time (precision.h), so the library still runs elsewhere.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bf16_kernels.cpp PROPERTIES
  COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512bf16")
