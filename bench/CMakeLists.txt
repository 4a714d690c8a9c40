find_package(benchmark REQUIRED)
# Google Benchmark micro-benchmarks: every bench/*.cpp is in one program, ellipsis_microbench.
file(GLOB _bench_srcs CONFIGURE_DEPENDS *.cpp)
if(_bench_srcs)
  add_executable(ellipsis_microbench ${_bench_srcs})
  ellipsis_warnings(ellipsis_microbench)
  target_link_libraries(ellipsis_microbench PRIVATE ellipsis_sim ellipsis_recon ellipsis_geometry
                                                    benchmark::benchmark benchmark::benchmark_main)
endif()
