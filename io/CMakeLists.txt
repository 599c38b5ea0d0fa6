# auvgrav::io — every file format, Fast DDS, the mission and onboard layers, and the command line.
# Depends on everything above it.
add_subdirectory(dds)  # auvgrav_dds_types: fastddsgen-generated DDS types (private to io)
# io/ is split into rooms by concern, each with its own include folder (auvgrav/io/<room>/…) and
# sources: formats (files in and out), config (the schema and the strict YAML readers), recording
# (rosbag2 recordings), dds (Fast DDS; the generated types stay in dds/ and private), mission (two-pass
# processing, scenario run, evaluation), onboard (the live node as a library), report (the HTML QC report
# and the triax PSD). They build into one
# library, auvgrav::io, because the rooms use each other both ways at the edges (the mission layer
# reads recordings and formats; the recorder writes the formats' samples); cli/ is the front end.
set(AUVGRAV_IO_ROOMS formats config recording dds mission onboard report)
auvgrav_add_module(io
  SOURCES
    config/src/scenario_file.cpp
    config/src/yaml_strict.cpp
    config/src/process_config.cpp
    config/src/config_schema.cpp
    config/src/input_profile_file.cpp
    formats/src/calibration_file.cpp
    formats/src/tumble_file.cpp
    formats/src/csv_writer.cpp
    formats/src/mission_files.cpp
    dds/src/dds.cpp
    dds/src/dds_test_faults.cpp
    recording/src/recording.cpp
    recording/src/recording_sources.cpp
    recording/src/ros2_type_hash.cpp
    formats/src/csv_reader.cpp
    formats/src/input_profile.cpp
    formats/src/input_profile_readers.cpp
    formats/src/binary.cpp
    formats/src/staged_file.cpp
    mission/src/input_checks.cpp
    formats/src/track_writers.cpp
    formats/src/netcdf_track.cpp
    formats/src/track_readers.cpp
    mission/src/mission_processing.cpp
    mission/src/track_metadata.cpp
    onboard/src/live_tie.cpp
    mission/src/evaluation.cpp
    mission/src/scenario_run.cpp
    onboard/src/onboard_support.cpp
    onboard/src/onboard_node.cpp
    report/src/triax_psd.cpp
    report/src/decimate.cpp
    report/src/html_report.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  PUBLIC_DEPS auvgrav::models auvgrav::engine auvgrav::scenarios auvgrav::drift auvgrav::crossovers auvgrav::tumble
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json auvgrav_dds_types SQLite::SQLite3 netCDF::netcdf fmt::fmt OpenSSL::Crypto)
# The report's chart and map libraries come from Debian (libjs-chart.js, libjs-leaflet; tools/install-deps.sh)
# and are inlined, with our report script and style, into a generated source at build time (README, "QC report").
set(AUVGRAV_CHARTJS /usr/share/javascript/chart.js/chart.min.js CACHE FILEPATH "Chart.js 3 (UMD, minified) for the HTML report")
set(AUVGRAV_LEAFLET_JS /usr/share/javascript/leaflet/leaflet.min.js CACHE FILEPATH "Leaflet (minified) for the HTML report")
set(AUVGRAV_LEAFLET_CSS /usr/share/javascript/leaflet/leaflet.css CACHE FILEPATH "Leaflet's style sheet")
set(report_assets ${AUVGRAV_CHARTJS} ${AUVGRAV_LEAFLET_JS} ${AUVGRAV_LEAFLET_CSS}
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.js ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.css)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp -DCHARTJS=${AUVGRAV_CHARTJS}
          -DLEAFLET_JS=${AUVGRAV_LEAFLET_JS} -DLEAFLET_CSS=${AUVGRAV_LEAFLET_CSS}
          -DREPORT_JS=${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.js
          -DREPORT_CSS=${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.css
          -P ${PROJECT_SOURCE_DIR}/cmake/embed-report-assets.cmake
  DEPENDS ${report_assets} ${PROJECT_SOURCE_DIR}/cmake/embed-report-assets.cmake
  COMMENT "Vendoring the report's Chart.js and Leaflet")
# The chunks of each asset are concatenated by the compiler into one literal longer than the 65 536
# characters the standard requires compilers to support (GCC and clang take any length); clang's -Wpedantic
# says so (-Woverlength-strings), which -Werror made a build failure of the clang (sanitizer) build.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
target_include_directories(auvgrav_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/report/src)
foreach(room ${AUVGRAV_IO_ROOMS})
  target_include_directories(auvgrav_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${room}/include>)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${room}/include/ DESTINATION include)
endforeach()
target_compile_definitions(auvgrav_io PRIVATE AUVGRAV_VERSION="${PROJECT_VERSION}")
# The ROS 2 message definitions (the .msg files) that every recording stores in rosbag2's
# message_definitions table (io/recording/src/recording.cpp), so that ROS 2 tools decode it unaided.
set(msgdefs "")
foreach(t TriaxSample NavSolution GravityOutput EngineStatus SourceStatus)
  set(msg ${CMAKE_CURRENT_SOURCE_DIR}/dds/msg/${t}.msg)
  file(READ ${msg} text)
  string(APPEND msgdefs "{\"auvgrav_msgs/msg/${t}\", R\"auvgrav_msg(${text})auvgrav_msg\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${msg})
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/msgdefs/auvgrav_msg_definitions.inc.tmp "${msgdefs}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/msgdefs/auvgrav_msg_definitions.inc.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/msgdefs/auvgrav_msg_definitions.inc COPYONLY)
target_include_directories(auvgrav_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/msgdefs)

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
  cli/psd.cpp
  cli/qc_report.cpp
  cli/crossovers.cpp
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
