add_executable(mathchan
  main.cpp
  commands.cpp
  operators_command.cpp
  run_command.cpp
  info_command.cpp
  convert_command.cpp
  simulate_command.cpp
  batch.cpp
  diagnostics.cpp
  input_files.cpp
  log_session.cpp
  read_options.cpp
  measure_command.cpp
  measure_table.cpp
  plot_command.cpp
  report_checks.cpp
  report_command.cpp
  terminal.cpp
  window_selection.cpp
  eval_command.cpp
  graph_command.cpp
)
target_link_libraries(mathchan PRIVATE mathchan::engine mathchan::signal mathchan::vehicle fmt::fmt CLI11::CLI11
                                       nlohmann_json::nlohmann_json mathchan_warnings)

# Example logs for the Quick start and the docs, simulated at build time (docs/simulator.md):
# build/examples/<scenario>.vbo and <scenario>_truth.csv.
set(MATHCHAN_EXAMPLE_DIR ${CMAKE_BINARY_DIR}/examples)
set(MATHCHAN_EXAMPLE_LOGS)
foreach(scenario steady_circle app_note seed_paper un_r79_trailer iso4138_constant_radius
                 iso4138_constant_speed iso7401_step_steer)
  set(log ${MATHCHAN_EXAMPLE_DIR}/${scenario}.vbo)
  set(truth ${MATHCHAN_EXAMPLE_DIR}/${scenario}_truth.csv)
  add_custom_command(OUTPUT ${log} ${truth}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MATHCHAN_EXAMPLE_DIR}
    COMMAND mathchan -q simulate ${scenario} -o ${log} --truth ${truth}
    DEPENDS mathchan
    COMMENT "Simulating the example log ${scenario}.vbo"
    VERBATIM)
  list(APPEND MATHCHAN_EXAMPLE_LOGS ${log} ${truth})
endforeach()
add_custom_target(mathchan_examples ALL DEPENDS ${MATHCHAN_EXAMPLE_LOGS})
