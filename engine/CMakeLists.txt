# Warnings for every target of the project, linked privately.
add_library(mathchan_warnings INTERFACE)
target_compile_options(mathchan_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference)

configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

# The report's charting library comes from the npm registry (engine/report/package.json;
# setup.sh runs `npm ci`) and is inlined into the binary with the report's own script and style.
set(report_dir ${CMAKE_CURRENT_SOURCE_DIR}/report)
set(uplot_dir ${report_dir}/node_modules/uplot/dist)
if(NOT EXISTS ${uplot_dir}/uPlot.iife.min.js)
  message(FATAL_ERROR "uPlot is missing from ${report_dir}/node_modules: run `npm ci` there "
                      "(setup.sh does it)")
endif()
set(report_assets
  uplot_js=${uplot_dir}/uPlot.iife.min.js
  uplot_css=${uplot_dir}/uPlot.min.css
  report_js=${report_dir}/report.js
  report_css=${report_dir}/report.css)
set(report_asset_files)
foreach(asset IN LISTS report_assets)
  string(REGEX REPLACE "^[^=]*=" "" file ${asset})
  list(APPEND report_asset_files ${file})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
          "-DASSETS=${report_assets}" -P ${report_dir}/embed_assets.cmake
  DEPENDS ${report_asset_files} ${report_dir}/embed_assets.cmake
  COMMENT "Embedding the report's scripts and styles"
  VERBATIM)

add_library(mathchan_engine SHARED
  src/atomic_file.cpp
  src/channel.cpp
  src/channel_file.cpp
  src/dataset.cpp
  src/error.cpp
  src/expression.cpp
  src/expression_functions.cpp
  src/graph.cpp
  src/block_program.cpp
  src/block_runner_baseline.cpp
  src/block_runner_avx2.cpp
  src/plot.cpp
  src/report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  src/io/csv_reader.cpp
  src/io/log_builder.cpp
  src/io/mapped_file.cpp
  src/io/producer_profile.cpp
  src/io/row_parser.cpp
  src/io/text.cpp
  src/io/time_policy.cpp
  src/io/vbo_reader.cpp
  src/io/vbo_writer.cpp
  src/log_io.cpp
  src/plugin.cpp
  src/registry.cpp
  src/simulator/car_scenarios.cpp
  src/simulator/ground_truth.cpp
  src/simulator/motion.cpp
  src/simulator/normal_source.cpp
  src/simulator/profile.cpp
  src/simulator/rig.cpp
  src/simulator/scenario_params.cpp
  src/simulator/scenario_support.cpp
  src/simulator/scenarios.cpp
  src/simulator/sensor_suite.cpp
  src/simulator/single_track.cpp
  src/simulator/trailer_scenario.cpp
  src/measure.cpp
  src/script.cpp
  src/lua/channel_binding.cpp
  src/lua/library_limits.cpp
  src/lua/mathchan_module.cpp
  src/time_base.cpp
  src/units.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
)
add_library(mathchan::engine ALIAS mathchan_engine)
target_include_directories(mathchan_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(mathchan_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(mathchan_engine PRIVATE MATHCHAN_BUILDING_ENGINE)
target_link_libraries(mathchan_engine
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt FastFloat::fast_float PkgConfig::MUPARSER PkgConfig::LUA PkgConfig::PLPLOT OpenSSL::Crypto nlohmann_json::nlohmann_json
          ${CMAKE_DL_LIBS} Threads::Threads mathchan_warnings)
# xsimd's exported target names xtl (its optional complex-number support), which Debian ships
# separately; only the headers are needed.
target_include_directories(mathchan_engine SYSTEM PRIVATE
  $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
# The AVX2 copy of the block interpreter; block_program.cpp picks it at run time.
set_source_files_properties(src/block_runner_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_target_properties(mathchan_engine PROPERTIES OUTPUT_NAME mathchan EXPORT_NAME engine)

# Installed engine and headers, so that a plugin can be built out of tree with
# find_package(mathchan) (see plugins/example/).
install(TARGETS mathchan_engine EXPORT mathchan-targets LIBRARY DESTINATION lib)
install(DIRECTORY include/mathchan DESTINATION include)
install(EXPORT mathchan-targets NAMESPACE mathchan:: DESTINATION lib/cmake/mathchan)
install(FILES mathchan-config.cmake DESTINATION lib/cmake/mathchan)

add_subdirectory(cli)
