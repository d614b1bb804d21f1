# Fuzz targets. Each <target>_fuzzer.cpp defines LLVMFuzzerTestOneInput.
# - With MATHCHAN_BUILD_FUZZERS (clang, preset `fuzz`): <target>_fuzzer, linked with libFuzzer;
#   tests/fuzz/run_fuzzers.sh runs them, grows corpus/<target>/ and keeps crashes/<target>/.
# - In the normal build: <target>_replay, linked with replay_main.cpp; ctest runs it over
#   corpus/<target>/ and crashes/<target>/ (the regression cases), so every input that ever
#   crashed keeps being checked, under the sanitizers too with the `asan` preset.
if(MATHCHAN_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MATHCHAN_BUILD_FUZZERS needs clang (libFuzzer): use the 'fuzz' preset")
endif()
set(MATHCHAN_FUZZ_TARGETS log_reader channel_file expression lua_script)
set(MATHCHAN_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_library(mathchan_fuzz_input STATIC fuzz_input.cpp)
target_include_directories(mathchan_fuzz_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mathchan_fuzz_input PUBLIC mathchan::engine mathchan::signal
                                                 mathchan::vehicle
                                          PRIVATE mathchan_warnings)

foreach(target IN LISTS MATHCHAN_FUZZ_TARGETS)
  if(MATHCHAN_BUILD_FUZZERS)
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target}_fuzzer PRIVATE mathchan_fuzz_input mathchan_warnings)
  else()
    add_executable(${target}_replay ${target}_fuzzer.cpp replay_main.cpp)
    target_link_libraries(${target}_replay PRIVATE mathchan_fuzz_input mathchan_warnings)
    # ctest name e.g. FuzzReplay.LogReader
    string(REPLACE "_" ";" words ${target})
    set(name "")
    foreach(word IN LISTS words)
      string(SUBSTRING ${word} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${word} 1 -1 rest)
      string(APPEND name ${first}${rest})
    endforeach()
    add_test(NAME FuzzReplay.${name}
             COMMAND ${target}_replay ${MATHCHAN_FUZZ_DIR}/corpus/${target}
                     ${MATHCHAN_FUZZ_DIR}/crashes/${target})
    set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 300)
  endif()
endforeach()
