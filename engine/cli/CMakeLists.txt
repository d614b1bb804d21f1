add_executable(mathchan
  main.cpp
  commands.cpp
  operators_command.cpp
  run_command.cpp
  info_command.cpp
  convert_command.cpp
  eval_command.cpp
  graph_command.cpp
)
target_link_libraries(mathchan PRIVATE mathchan::engine mathchan::signal fmt::fmt CLI11::CLI11
                                       nlohmann_json::nlohmann_json mathchan_warnings)
