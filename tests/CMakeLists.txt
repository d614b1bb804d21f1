include(GoogleTest)

# Folder of the real logs and reference numbers beside the checkout (read-only; tests that need
# it say so and skip when it is absent).
set(MATHCHAN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder with data and reference")

add_library(mathchan_test_support STATIC support/test_paths.cpp support/run_cli.cpp
                                         support/image_check.cpp support/browser_check.cpp
                                         support/sim_logs.cpp)
# The report is tested in a real headless browser (Debian's chromium), driven from node.
find_program(MATHCHAN_NODE_PROGRAM node REQUIRED)
find_program(MATHCHAN_CHROMIUM_PROGRAM chromium REQUIRED)
target_include_directories(mathchan_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mathchan_test_support PRIVATE
  MATHCHAN_SHARED_DIR="${MATHCHAN_SHARED_DIR}"
  MATHCHAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MATHCHAN_CLI="$<TARGET_FILE:mathchan>"
  MATHCHAN_NODE="${MATHCHAN_NODE_PROGRAM}"
  MATHCHAN_CHROMIUM="${MATHCHAN_CHROMIUM_PROGRAM}"
  MATHCHAN_PLUGIN_BUILD_DIR="${CMAKE_BINARY_DIR}/plugins")
target_link_libraries(mathchan_test_support PUBLIC mathchan::engine GTest::gtest GTest::gmock
                                                   nlohmann_json::nlohmann_json
                                             PRIVATE fmt::fmt PkgConfig::PNG mathchan_warnings)
add_dependencies(mathchan_test_support mathchan)

# mathchan_test(NAME SOURCES... [LIBS ...]): one executable per unit, discovered by ctest.
function(mathchan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mathchan_test_support GTest::gtest_main fmt::fmt
                                        mathchan_warnings ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

mathchan_test(time_base_test SOURCES unit/time_base_test.cpp)
mathchan_test(channel_test SOURCES unit/channel_test.cpp)
mathchan_test(dataset_test SOURCES unit/dataset_test.cpp)
mathchan_test(registry_test SOURCES unit/registry_test.cpp)
mathchan_test(error_test SOURCES unit/error_test.cpp)
mathchan_test(units_test SOURCES unit/units_test.cpp)
mathchan_test(expression_test SOURCES unit/expression_test.cpp)
mathchan_test(channel_file_test SOURCES unit/channel_file_test.cpp)
mathchan_test(graph_test SOURCES unit/graph_test.cpp LIBS mathchan::signal)
mathchan_test(racelogic_radius_of_turn_test SOURCES channels/racelogic_radius_of_turn_test.cpp)
mathchan_test(radius_of_turn_test SOURCES channels/radius_of_turn_test.cpp LIBS mathchan::vehicle)
mathchan_test(atomic_file_test SOURCES unit/atomic_file_test.cpp)
mathchan_test(plot_test SOURCES unit/plot_test.cpp)
mathchan_test(report_test SOURCES unit/report_test.cpp)
mathchan_test(measure_cli_test SOURCES cli/measure_cli_test.cpp)
mathchan_test(plot_cli_test SOURCES cli/plot_cli_test.cpp)
mathchan_test(report_cli_test SOURCES cli/report_cli_test.cpp)
mathchan_test(batch_cli_test SOURCES cli/batch_cli_test.cpp)
mathchan_test(run_batch_cli_test SOURCES cli/run_batch_cli_test.cpp)
# The batch scheduling rules of the command line (header-only, engine/cli/parallel.hpp).
mathchan_test(parallel_test SOURCES cli/parallel_test.cpp)
target_include_directories(parallel_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/cli)
add_subdirectory(plugin_fixtures)
if(NOT MATHCHAN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
mathchan_test(plugin_loader_test SOURCES unit/plugin_loader_test.cpp)
add_dependencies(plugin_loader_test mathchan_signal_module mathchan_example_plugin
                 ${MATHCHAN_TEST_PLUGIN_TARGETS})
target_compile_definitions(plugin_loader_test PRIVATE
  MATHCHAN_TEST_PLUGIN_DIR="${MATHCHAN_TEST_PLUGIN_DIR}")
mathchan_test(derivative_test SOURCES plugins/derivative_test.cpp LIBS mathchan::signal)
mathchan_test(savgol_test SOURCES plugins/savgol_test.cpp LIBS mathchan::signal)
mathchan_test(integral_test SOURCES plugins/integral_test.cpp LIBS mathchan::signal)
mathchan_test(unwrap_test SOURCES plugins/unwrap_test.cpp LIBS mathchan::signal)
mathchan_test(butter_test SOURCES plugins/butter_test.cpp LIBS mathchan::signal)
mathchan_test(lfilter_test SOURCES plugins/lfilter_test.cpp LIBS mathchan::signal)
mathchan_test(filtfilt_test SOURCES plugins/filtfilt_test.cpp LIBS mathchan::signal)
mathchan_test(resample_test SOURCES plugins/resample_test.cpp LIBS mathchan::signal)
mathchan_test(moving_average_test SOURCES plugins/moving_average_test.cpp LIBS mathchan::signal)
mathchan_test(sample_hold_test SOURCES plugins/sample_hold_test.cpp LIBS mathchan::signal)
mathchan_test(validity_masks_test SOURCES plugins/validity_masks_test.cpp LIBS mathchan::signal)
mathchan_test(steady_state_test SOURCES plugins/steady_state_test.cpp LIBS mathchan::signal)
mathchan_test(window_stats_test SOURCES plugins/window_stats_test.cpp LIBS mathchan::signal)
mathchan_test(simulated_log_test SOURCES plugins/simulated_log_test.cpp LIBS mathchan::signal)
mathchan_test(cli_test SOURCES cli/cli_test.cpp)
mathchan_test(graph_command_test SOURCES cli/graph_command_test.cpp)
mathchan_test(eval_command_test SOURCES cli/eval_command_test.cpp)
mathchan_test(plugin_cli_test SOURCES cli/plugin_cli_test.cpp)
add_dependencies(plugin_cli_test mathchan_example_plugin ${MATHCHAN_TEST_PLUGIN_TARGETS})
target_compile_definitions(plugin_cli_test PRIVATE
  MATHCHAN_TEST_PLUGIN_DIR="${MATHCHAN_TEST_PLUGIN_DIR}")
mathchan_test(simulator_test SOURCES unit/simulator_test.cpp)
mathchan_test(simulator_scenarios_test SOURCES unit/simulator_scenarios_test.cpp)
mathchan_test(measure_test SOURCES unit/measure_test.cpp)
mathchan_test(script_sandbox_test SOURCES lua/script_sandbox_test.cpp)
mathchan_test(lua_api_test SOURCES lua/lua_api_test.cpp LIBS mathchan::signal)
mathchan_test(run_command_test SOURCES cli/run_command_test.cpp)
mathchan_test(vbo_reader_test SOURCES io/vbo_reader_test.cpp)
mathchan_test(csv_reader_test SOURCES io/csv_reader_test.cpp)
mathchan_test(log_writer_test SOURCES io/log_writer_test.cpp)
mathchan_test(log_commands_test SOURCES cli/log_commands_test.cpp)

foreach(vehicle_test radius_of_turn curvature path_radius lateral_acceleration radius_at_point
        radius_cosine_rule sideslip_gps radius_at_point_one_antenna sideslip_dual_antenna
        sideslip_optical local_position circle_fit)
  mathchan_test(${vehicle_test}_operator_test SOURCES plugins/${vehicle_test}_test.cpp
                LIBS mathchan::vehicle)
endforeach()
mathchan_test(vehicle_simulation_test SOURCES plugins/vehicle_simulation_test.cpp
              LIBS mathchan::vehicle)

mathchan_test(channel_file_bad_input_test SOURCES bad_input/channel_file_bad_input_test.cpp)
mathchan_test(expression_bad_input_test SOURCES bad_input/expression_bad_input_test.cpp)
mathchan_test(script_bad_input_test SOURCES bad_input/script_bad_input_test.cpp)
mathchan_test(cli_bad_input_test SOURCES bad_input/cli_bad_input_test.cpp)
mathchan_test(output_safety_test SOURCES cli/output_safety_test.cpp)
mathchan_test(sandbox_escape_test SOURCES lua/sandbox_escape_test.cpp)

if(MATHCHAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
mathchan_test(shipped_scripts_cli_test SOURCES cli/shipped_scripts_cli_test.cpp)
mathchan_test(simulate_cli_test SOURCES cli/simulate_cli_test.cpp)
mathchan_test(simulated_log_round_trip_test SOURCES unit/simulated_log_round_trip_test.cpp)
