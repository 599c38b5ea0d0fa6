# auvgrav::io — every file format, Fast DDS and the command line. Depends on everything above it.
add_subdirectory(dds)  # auvgrav_dds_types: fastddsgen-generated DDS types (private to io)
auvgrav_add_module(io
  SOURCES
    src/scenario_file.cpp
    src/yaml_strict.cpp
    src/process_config.cpp
    src/config_schema.cpp
    src/calibration_file.cpp
    src/csv_writer.cpp
    src/mission_files.cpp
    src/dds.cpp
    src/recording.cpp
    src/recording_sources.cpp
    src/csv_reader.cpp
    src/binary.cpp
    src/staged_file.cpp
    src/input_checks.cpp
    src/track_writers.cpp
    src/mission_processing.cpp
    src/live_tie.cpp
    src/evaluation.cpp
    src/scenario_run.cpp
    src/onboard_support.cpp
    src/onboard_node.cpp
  PUBLIC_DEPS auvgrav::models auvgrav::engine auvgrav::scenarios auvgrav::drift
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json auvgrav_dds_types SQLite::SQLite3)
target_compile_definitions(auvgrav_io PRIVATE AUVGRAV_VERSION="${PROJECT_VERSION}")

# The command-line front end: one executable, `auvgrav`, with subcommands (CLI11).
add_library(auvgrav_cli STATIC
  cli/report.cpp
  cli/args.cpp
  cli/calc_normal_gravity.cpp
  cli/calc_eotvos.cpp
  cli/calc_tide.cpp
  cli/calc_orientation.cpp
  cli/calc_prism.cpp
  cli/progress.cpp
  cli/simulate.cpp
  cli/process.cpp
  cli/scenario.cpp
  cli/onboard_args.cpp
  cli/live.cpp
  cli/replay.cpp
  cli/bench.cpp
  cli/convert.cpp
  cli/config.cpp
)
target_include_directories(auvgrav_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auvgrav_cli PUBLIC auvgrav::io auvgrav::models auvgrav::engine auvgrav::scenarios
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(auvgrav_cli PUBLIC AUVGRAV_VERSION="${PROJECT_VERSION}")
auvgrav_warnings(auvgrav_cli)

add_executable(auvgrav cli/main.cpp)
target_link_libraries(auvgrav PRIVATE auvgrav_cli)
auvgrav_warnings(auvgrav)
install(TARGETS auvgrav RUNTIME DESTINATION bin)
