# An out-of-tree-style plugin: it uses only mathchan's public headers and the engine library, and
# builds the same way inside this tree (add_subdirectory) or on its own against an installed
# mathchan (cmake -S plugins/example -B build-example -DCMAKE_PREFIX_PATH=<mathchan prefix>).
cmake_minimum_required(VERSION 3.25)
project(mathchan_example_plugin LANGUAGES CXX)

if(NOT TARGET mathchan::engine)
  find_package(mathchan REQUIRED CONFIG)
endif()

add_library(mathchan_example_plugin MODULE example_plugin.cpp)
target_compile_features(mathchan_example_plugin PRIVATE cxx_std_20)
target_link_libraries(mathchan_example_plugin PRIVATE mathchan::engine)
set_target_properties(mathchan_example_plugin PROPERTIES
  OUTPUT_NAME mathchan-example PREFIX "" CXX_VISIBILITY_PRESET hidden)
if(TARGET mathchan_warnings)
  target_link_libraries(mathchan_example_plugin PRIVATE mathchan_warnings)
  set_target_properties(mathchan_example_plugin PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
endif()
