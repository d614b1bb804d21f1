# Each operator group: a STATIC library with register_<group>(Registry&) that the CLI links, plus
# a MODULE shim exporting the same function for dlopen (see mathchan/plugin.hpp).
function(mathchan_plugin_group group)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(mathchan_${group} STATIC ${ARG_SOURCES})
  add_library(mathchan::${group} ALIAS mathchan_${group})
  set_target_properties(mathchan_${group} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(mathchan_${group} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(mathchan_${group} PUBLIC mathchan::engine PRIVATE fmt::fmt mathchan_warnings)
  add_library(mathchan_${group}_module MODULE module.cpp)
  target_link_libraries(mathchan_${group}_module PRIVATE mathchan_${group} mathchan_warnings)
  set_target_properties(mathchan_${group}_module PROPERTIES
    OUTPUT_NAME mathchan-${group} PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
endfunction()

add_subdirectory(signal)
add_subdirectory(example)
add_subdirectory(vehicle)
