# p2m_offscreen: an OSMesa OpenGL 3.3 core context (llvmpipe) and a one-call offscreen renderer.
# OSMesa is not linked but opened with dlopen on first use (osmesa_library.cpp): linking it would
# load LLVM, z3, ICU and libxml2 into every p2m process, rendering or not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED osmesa)
# The soname to dlopen, from the library found here: libOSMesa.so -> libOSMesa.so.8.0.0 -> ".so.8".
find_library(P2M_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
get_filename_component(P2M_OSMESA_REAL ${P2M_OSMESA_LIBRARY} REALPATH)
get_filename_component(P2M_OSMESA_REAL_NAME ${P2M_OSMESA_REAL} NAME)
string(REGEX MATCH "^libOSMesa\\.so\\.[0-9]+" P2M_OSMESA_SONAME "${P2M_OSMESA_REAL_NAME}")
if(NOT P2M_OSMESA_SONAME)
  set(P2M_OSMESA_SONAME libOSMesa.so)
endif()
file(GLOB P2M_OFFSCREEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(p2m_offscreen STATIC ${P2M_OFFSCREEN_SOURCES})
target_include_directories(p2m_offscreen SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(p2m_offscreen PRIVATE P2M_OSMESA_SONAME="${P2M_OSMESA_SONAME}")
target_link_libraries(p2m_offscreen PUBLIC p2m_render PRIVATE ${CMAKE_DL_LIBS} p2m_warnings)
