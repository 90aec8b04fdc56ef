cmake_minimum_required(VERSION 3.25)
project(guidesim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GUIDESIM_WERROR "Treat warnings as errors" OFF)
option(GUIDESIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GUIDESIM_TESTS "Build the tests" ON)
option(GUIDESIM_BENCHMARKS "Build the benchmarks" ON)

# Warnings on for our own code only (added per target through guidesim_warnings).
add_library(guidesim_warnings INTERFACE)
target_compile_options(guidesim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict warnings on inlined std::string concatenation at -O2
# (GCC bug 105329); they say nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(guidesim_warnings INTERFACE -Wno-restrict)
endif()
if(GUIDESIM_WERROR)
  target_compile_options(guidesim_warnings INTERFACE -Werror)
endif()
option(GUIDESIM_FUZZ "Build the libFuzzer targets under tests/fuzz (clang only)" OFF)
# Sanitizers: ASan + UBSan, every UBSan report fatal so that a test fails on it. Clang also
# checks float-to-int conversions out of range (float-cast-overflow; GCC's -fsanitize=undefined
# leaves it out, so it is named). CI builds this with clang (scripts/test.sh). Run the sanitized
# binaries with the options scripts/test.sh exports: LSAN_OPTIONS names tests/lsan.supp, the
# suppression of libOSMesa's known leak.
set(GUIDESIM_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
  -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer -g1)
if(GUIDESIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GUIDESIM_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The fuzz targets are built in the sanitized folder, beside the tests (CI compiles lib/ once
  # for both): the files that parse what they fuzz are instrumented for coverage
  # (GUIDESIM_FUZZ_COVERAGE below), and only the fuzz executables link libFuzzer's main
  # (tests/fuzz/CMakeLists.txt). The rest of lib/ runs under the sanitizers, not guided.
  set(GUIDESIM_SANITIZE ON)
endif()
if(GUIDESIM_SANITIZE)
  add_compile_options(${GUIDESIM_SANITIZER_FLAGS})
  add_link_options(${GUIDESIM_SANITIZER_FLAGS})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fcl 0.7 REQUIRED)      # not fcl.pc: it forces -std=c++11 (deps-probe.md)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(PkgConfig REQUIRED)
# Link only OSMesa: linking libGL next to it breaks GL silently (deps-probe.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Version string baked into the binary.
configure_file(lib/core/version.h.in ${CMAKE_BINARY_DIR}/generated/guidesim/version.h @ONLY)

# lib/ modules, one-way dependencies from top to bottom:
#   core -> math -> snapshot -> io -> scene -> collision -> control -> sim -> cache -> render
#   -> shot -> app
add_subdirectory(lib/core)
add_subdirectory(lib/math)
add_subdirectory(lib/snapshot)
add_subdirectory(lib/io)
add_subdirectory(lib/scene)
add_subdirectory(lib/collision)
add_subdirectory(lib/control)
add_subdirectory(lib/sim)
add_subdirectory(lib/deform)
add_subdirectory(lib/cache)
add_subdirectory(lib/render)
add_subdirectory(lib/gltf)
add_subdirectory(lib/shot)
add_subdirectory(lib/report)
add_subdirectory(app)
if(GUIDESIM_FUZZ)
  # What the fuzz targets parse, instrumented for coverage: the scene reader, the mesh reader,
  # the cache's reader and codec. Only these files: with whole libraries instrumented (lib/math
  # and the PNG writer among them) the counters and comparison hooks slowed every sanitized
  # test that simulates or draws.
  set(GUIDESIM_FUZZ_COVERAGE)
  foreach(f scene/loader.cpp scene/yaml_reader.cpp scene/model.cpp io/mesh.cpp
      io/mesh_isolation.cpp cache/cache.cpp cache/snapshot_codec.cpp cache/bytes.cpp
      core/diagnostics.cpp)
    list(APPEND GUIDESIM_FUZZ_COVERAGE ${PROJECT_SOURCE_DIR}/lib/${f})
  endforeach()
  set_source_files_properties(${GUIDESIM_FUZZ_COVERAGE} DIRECTORY lib/scene lib/io lib/cache
    lib/core PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

if(GUIDESIM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(GUIDESIM_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
if(GUIDESIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
