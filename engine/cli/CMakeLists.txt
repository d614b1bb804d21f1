add_executable(mathchan
  main.cpp
  commands.cpp
  operators_command.cpp
  run_command.cpp
  info_command.cpp
  convert_command.cpp
  input_files.cpp
  log_session.cpp
  measure_command.cpp
  measure_table.cpp
  plot_command.cpp
  report_checks.cpp
  report_command.cpp
  terminal.cpp
  window_selection.cpp
)
target_link_libraries(mathchan PRIVATE mathchan::engine mathchan::signal fmt::fmt CLI11::CLI11
                                       nlohmann_json::nlohmann_json mathchan_warnings)
