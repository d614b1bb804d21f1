# Benchmarks: built only with -DMATHCHAN_BUILD_BENCHMARKS=ON, never run by ctest.
add_executable(signal_bench signal_bench.cpp)
target_link_libraries(signal_bench PRIVATE mathchan::signal benchmark::benchmark mathchan_warnings)
