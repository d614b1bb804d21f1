# Deliberately broken plugins for the loader tests, built into their own folder so that they never
# sit beside the real plugin modules.
set(MATHCHAN_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins PARENT_SCOPE)
set(fixtures wrong_abi missing_symbol throwing duplicate non_standard_throw)
set(MATHCHAN_TEST_PLUGIN_TARGETS "" PARENT_SCOPE)
foreach(fixture IN LISTS fixtures)
  add_library(test_plugin_${fixture} MODULE ${fixture}_plugin.cpp)
  target_link_libraries(test_plugin_${fixture} PRIVATE mathchan::engine mathchan_warnings)
  set_target_properties(test_plugin_${fixture} PROPERTIES
    OUTPUT_NAME ${fixture} PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
  list(APPEND targets test_plugin_${fixture})
endforeach()
set(MATHCHAN_TEST_PLUGIN_TARGETS ${targets} PARENT_SCOPE)
