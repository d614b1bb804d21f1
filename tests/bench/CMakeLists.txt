# Benchmarks: built only with -DMATHCHAN_BUILD_BENCHMARKS=ON, never run by ctest.
add_executable(signal_bench signal_bench.cpp)
target_link_libraries(signal_bench PRIVATE mathchan::signal benchmark::benchmark mathchan_warnings)

# numpy side of the comparison; point Python3_EXECUTABLE at an interpreter with numpy if the
# first python3 on PATH has none.
find_package(Python3 COMPONENTS Interpreter)

add_executable(expression_bench expression_bench.cpp fused_radius_baseline.cpp
                                fused_radius_avx2.cpp)
set_source_files_properties(fused_radius_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
target_link_libraries(expression_bench PRIVATE mathchan::engine fmt::fmt mathchan_warnings)
target_include_directories(expression_bench SYSTEM PRIVATE
  $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(expression_bench PRIVATE
  MATHCHAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MATHCHAN_PYTHON3="${Python3_EXECUTABLE}"
  MATHCHAN_NUMPY_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/radius_numpy.py")

# .vbo load speed and peak memory (tests/bench/compare_pandas.sh compares the whole process
# with pandas.read_csv on the same file).
add_executable(log_read_bench log_read_bench.cpp)
target_link_libraries(log_read_bench PRIVATE mathchan::engine benchmark::benchmark fmt::fmt
                                             mathchan_warnings)

# Expression evaluation (both paths beside a fused C++ loop) and the graph evaluation of the
# radius channel sets, ns/sample on one core.
add_executable(graph_bench graph_bench.cpp)
target_link_libraries(graph_bench PRIVATE mathchan::engine mathchan::signal mathchan::vehicle
                                          benchmark::benchmark mathchan_warnings)
target_compile_definitions(graph_bench PRIVATE MATHCHAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
