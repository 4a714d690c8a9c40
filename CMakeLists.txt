cmake_minimum_required(VERSION 3.22)
project(ellipsis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Our code never reads errno after a math call; without -fno-math-errno every std::sqrt is a
# sqrt instruction plus a branch to the libm call that would set errno for a negative argument
# (on the per-pair setup's hot loops that branch was ~8 % of the samples). IEEE sqrt is exactly
# rounded either way: the results are the same bits.
add_compile_options(-fno-math-errno)
# Nor does it read the floating-point exception flags: with -ftrapping-math (GCC's default) a
# comparison may not be evaluated where the source did not ask for it, so loops whose selects
# compare doubles (the tent's CDF over a triangle's bins) stay scalar with a branch per select.
# The arithmetic is the same IEEE operations, rounded the same: the same bits.
add_compile_options(-fno-trapping-math)

option(ELLIPSIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ELLIPSIS_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
# Sanitized builds (docs/reliability.md): ELLIPSIS_SANITIZE compiles everything of ours with
# AddressSanitizer + UndefinedBehaviorSanitizer; ELLIPSIS_FUZZ adds the libFuzzer targets under
# fuzz/ (needs clang++; .ci/fuzz runs them, .ci/sanitize runs the test suite in that build).
option(ELLIPSIS_SANITIZE "Compile with -fsanitize=address,undefined" OFF)
option(ELLIPSIS_FUZZ "Build the libFuzzer targets (clang++; implies ELLIPSIS_SANITIZE)" OFF)
if(ELLIPSIS_FUZZ OR ELLIPSIS_SANITIZE)
  # -fno-sanitize-recover: a UBSan finding aborts like an ASan one, so tests and fuzzers fail.
  # -g1: line tables are all the sanitizers' stack traces need, and build much faster than -g.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ELLIPSIS_FUZZ)
  # libFuzzer's coverage instrumentation in every library of ours, not only in the targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EllipsisDependencies)
include(EllipsisWarnings)

# Rooms bottom to top: the engine (simulator/), reconstruction, the tools (bench/, datasets/) and
# the program (apps/ellipsis). docs/architecture.md draws the house.
add_subdirectory(simulator)
add_subdirectory(reconstruction)
add_subdirectory(bench)
add_subdirectory(datasets)
add_subdirectory(plot)
add_subdirectory(apps/ellipsis)

if(ELLIPSIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ELLIPSIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ELLIPSIS_FUZZ=ON needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(fuzz)
endif()
