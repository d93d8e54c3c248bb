cmake_minimum_required(VERSION 3.25)
project(Acumen VERSION 0.1.0 DESCRIPTION "Acumen in C++: modelling and simulation of cyber-physical systems" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ACUMEN_BUILD_IDE "Build the Qt6 IDE" ON)
option(ACUMEN_BUILD_TESTS "Build the tests" ON)
option(ACUMEN_BUILD_BENCH "Build the benchmarks" ON)
# The OpenSceneGraph layer (render/, `acumen-cli render`); the IDE and the benchmarks need it.
# The sanitizer build (debug preset) leaves it out: OSMesa under ASan is slow and leaks.
option(ACUMEN_BUILD_RENDER "Build render/ and acumen-cli-render (OpenSceneGraph, OSMesa)" ON)
option(ACUMEN_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; the debug preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Warnings)
include(Dependencies)
include(AcumenTesting)

# Simulation results must match Acumen 2013 bit for bit: IEEE doubles, no fused multiply-add.
add_compile_options(-ffp-contract=off)
# The fuzz targets need coverage feedback from the code they fuzz, so everything is compiled
# with it (the debug preset also adds ASan + UBSan through CMAKE_CXX_FLAGS).
if(ACUMEN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ACUMEN_BUILD_FUZZ needs clang (libFuzzer): use the debug preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(core)
if(ACUMEN_BUILD_RENDER)
  add_subdirectory(render)
elseif(ACUMEN_BUILD_IDE OR ACUMEN_BUILD_BENCH)
  message(FATAL_ERROR "ACUMEN_BUILD_IDE and ACUMEN_BUILD_BENCH need ACUMEN_BUILD_RENDER")
endif()
add_subdirectory(app)
if(ACUMEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(ACUMEN_BUILD_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()
if(ACUMEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Install rules and the .deb (cpack): packaging/CMakeLists.txt.
add_subdirectory(packaging)
