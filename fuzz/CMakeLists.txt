# libFuzzer targets (ELLIPSIS_FUZZ=ON with clang++; see docs/reliability.md and .ci/fuzz). The
# whole project is then compiled with AddressSanitizer and UndefinedBehaviorSanitizer (set in the
# top-level CMakeLists.txt); the targets add -fsanitize=fuzzer for libFuzzer's main.
add_library(ellipsis_fuzz_support STATIC capture_builder.cpp)
target_link_libraries(ellipsis_fuzz_support PUBLIC ellipsis::hdf5 PkgConfig::MATIO)
ellipsis_warnings(ellipsis_fuzz_support)

function(ellipsis_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  ellipsis_warnings(${name})
endfunction()

ellipsis_fuzz_target(fuzz_config ellipsis_scene)
ellipsis_fuzz_target(fuzz_mesh ellipsis_scene)
ellipsis_fuzz_target(fuzz_capture ellipsis_io ellipsis_fuzz_support)
ellipsis_fuzz_target(fuzz_exr ellipsis_io OpenEXR::OpenEXR)

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE ellipsis_io ellipsis_fuzz_support)
target_compile_definitions(make_seeds PRIVATE ELLIPSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ellipsis_warnings(make_seeds)
