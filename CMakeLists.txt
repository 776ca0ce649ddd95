cmake_minimum_required(VERSION 3.25)
project(wetgran VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 without -ffast-math: the engine must stay bit-reproducible and NaN-aware.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(WETGRAN_SANITIZE "Build with AddressSanitizer and UBSan (UBSan halts on the first error)" OFF)
option(WETGRAN_FUZZ "Build the libFuzzer targets in fuzz/ and instrument our code for them (clang only)" OFF)
option(WETGRAN_WERROR "Treat warnings as errors on our code" ON)
option(WETGRAN_SERVER "Build the daemon and the client" ON)
# CTest's own switch: OFF builds the programs alone and needs none of the test tooling (GoogleTest, Python,
# node, Chromium, Slurm); the container image builds that way (docker/Dockerfile).
option(BUILD_TESTING "Build and register the test suites (tests/)" ON)

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Boost 1.81 REQUIRED CONFIG)
find_package(CLI11 CONFIG REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
find_package(benchmark QUIET)

# Warnings for our own targets only (third-party headers are included as SYSTEM by their targets).
add_library(wetgran_warnings INTERFACE)
target_compile_options(wetgran_warnings INTERFACE -Wall -Wextra $<$<BOOL:${WETGRAN_WERROR}>:-Werror>)
# In a unity build (-DCMAKE_UNITY_BUILD=ON) gcc takes a chunk's included sources for headers and warns of each
# test fixture kept in a source's anonymous namespace (-Wsubobject-linkage), which is that source's own by design.
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wetgran_warnings INTERFACE -Wno-subobject-linkage)
endif()
if(WETGRAN_SANITIZE)
  target_compile_options(wetgran_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
  target_link_options(wetgran_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(WETGRAN_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "WETGRAN_FUZZ needs clang (libFuzzer): the fuzz targets are not built with ${CMAKE_CXX_COMPILER_ID}")
  set(WETGRAN_FUZZ OFF)
endif()
if(WETGRAN_FUZZ)
  # Coverage feedback for libFuzzer in our code but the engine's numerics (fuzz/coverage-ignorelist.txt);
  # only the fuzz targets link the libFuzzer runtime.
  target_compile_options(wetgran_warnings INTERFACE -fsanitize=fuzzer-no-link
                         -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/coverage-ignorelist.txt)
endif()

if(BUILD_TESTING)
  enable_testing()
endif()

add_subdirectory(common)
foreach(dir server client)
  if(WETGRAN_SERVER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(WETGRAN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
