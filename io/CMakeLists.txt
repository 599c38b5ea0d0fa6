# auvgrav::io — every file format, Fast DDS, the mission and onboard layers, and the command line.
# Depends on everything above it.
add_subdirectory(dds)  # auvgrav_dds_types: fastddsgen-generated DDS types (private to io)
# io/ is split into rooms by concern, each with its own include folder (auvgrav/io/<room>/…) and
# sources: formats (files in and out), config (the schema and the strict YAML readers), recording
# (rosbag2 recordings), dds (Fast DDS; the generated types stay in dds/ and private), mission (two-pass
# processing, scenario run, evaluation), onboard (the live node as a library). They build into one
# library, auvgrav::io, because the rooms use each other both ways at the edges (the mission layer
# reads recordings and formats; the recorder writes the formats' samples); cli/ is the front end.
set(AUVGRAV_IO_ROOMS formats config recording dds mission onboard)
auvgrav_add_module(io
  SOURCES
    config/src/scenario_file.cpp
    config/src/yaml_strict.cpp
    config/src/process_config.cpp
    config/src/config_schema.cpp
    formats/src/calibration_file.cpp
    formats/src/tumble_file.cpp
    formats/src/csv_writer.cpp
    formats/src/mission_files.cpp
    dds/src/dds.cpp
    recording/src/recording.cpp
    recording/src/recording_sources.cpp
    formats/src/csv_reader.cpp
    formats/src/binary.cpp
    formats/src/staged_file.cpp
    mission/src/input_checks.cpp
    formats/src/track_writers.cpp
    mission/src/mission_processing.cpp
    onboard/src/live_tie.cpp
    mission/src/evaluation.cpp
    mission/src/scenario_run.cpp
    onboard/src/onboard_support.cpp
    onboard/src/onboard_node.cpp
  PUBLIC_DEPS auvgrav::models auvgrav::engine auvgrav::scenarios auvgrav::drift auvgrav::tumble
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json auvgrav_dds_types SQLite::SQLite3)
foreach(room ${AUVGRAV_IO_ROOMS})
  target_include_directories(auvgrav_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${room}/include>)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${room}/include/ DESTINATION include)
endforeach()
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
  cli/calibrate.cpp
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
