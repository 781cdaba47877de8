# Pose2Motion Studio: one library per folder, dependencies app -> retarget -> engine.
cmake_minimum_required(VERSION 3.20)
project(pose2motion VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(P2M_SANITIZE "" CACHE STRING "Sanitizers: '' | address | thread  (address also enables undefined)")
option(P2M_BUILD_TESTS "Build the unit tests and benchmarks" ON)
option(P2M_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(P2M_BUILD_GUI "Build p2m-studio and the renderer" ON)

# Warnings for our own targets only (third-party headers are SYSTEM includes).
add_library(p2m_warnings INTERFACE)
target_compile_options(p2m_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)

if(P2M_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(P2M_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT P2M_SANITIZE STREQUAL "")
  message(FATAL_ERROR "P2M_SANITIZE must be '', 'address' or 'thread'; found '${P2M_SANITIZE}'")
endif()

if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O2)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

# Every include is rooted at the repository: #include "engine/bvh_reader.h".
include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(retarget)
add_subdirectory(app)

if(P2M_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
