# Tests mirror the source: tests/<module>/<unit>_test.cpp becomes the ctest test <module>_<unit>_test.
# Labels: unit (fast, default), scenario (simulated missions), dds (Fast DDS), fuzz (tests/fuzz).
find_package(GTest REQUIRED)
# Reference data from outside the project (copied from shared/reference/test-vectors with their headers).
set(AUVGRAV_REFERENCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data/reference)

# auvgrav_add_test_dir(DIR LIBS ...): one test executable per DIR/*_test.cpp.
function(auvgrav_add_test_dir dir)
  cmake_parse_arguments(D "" "" "LIBS;EXTRA_SOURCES;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${sources})
    get_filename_component(unit ${src} NAME_WE)
    set(name ${dir}_${unit})
    auvgrav_add_test(${name} SOURCES ${src} ${D_EXTRA_SOURCES} LIBS ${D_LIBS} LABELS ${D_LABELS})
  endforeach()
endfunction()

auvgrav_add_test_dir(models LIBS auvgrav::models)
auvgrav_add_test_dir(thermal LIBS auvgrav::thermal)
# drift tests also check the private residual functors with ceres::GradientChecker.
auvgrav_add_test_dir(drift LIBS auvgrav::drift Ceres::ceres)
auvgrav_add_test_dir(scenarios LIBS auvgrav::scenarios)
auvgrav_add_test_dir(io LIBS auvgrav::io)
# The live node's loss accounting and checkpoint writer (private headers of io/onboard).
target_include_directories(io_stream_tracker_test PRIVATE ${PROJECT_SOURCE_DIR}/io/onboard/src)
target_include_directories(io_checkpoint_writer_test PRIVATE ${PROJECT_SOURCE_DIR}/io/onboard/src)
auvgrav_add_test_dir(dds LIBS auvgrav::io LABELS dds)
# The 10 000-sample burst (dds_process_test, TenThousandBurst*) was a known issue until issue #5: Fast DDS
# 2.9's KEEP_ALL write() returned false long before max_blocking_time (io/dds/src/dds.cpp now offers the sample
# again until then), and foreign readers on a shared domain id held the writer back (the test now has its
# own domain ids). It runs in the normal dds label again, as its own ctest test so its time shows.
set_tests_properties(dds_dds_process_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-*TenThousandBurst*")
add_test(NAME dds_dds_process_burst_test COMMAND dds_dds_process_test --gtest_filter=*TenThousandBurst*)
set_tests_properties(dds_dds_process_burst_test PROPERTIES LABELS dds TIMEOUT 120)
auvgrav_add_test_dir(engine LIBS auvgrav::engine)
auvgrav_add_test_dir(crossovers LIBS auvgrav::crossovers)
# Tumble calibration (issue 12): the fit on synthetic positions (unit) and on the simulated tumble (scenario).
auvgrav_add_test_dir(tumble LIBS auvgrav::tumble)
auvgrav_add_test_dir(tumble_scenario LIBS auvgrav::tumble auvgrav::io auvgrav::scenarios LABELS scenario)
# Simulator → engine round trips (the engine recovers known truth).
auvgrav_add_test_dir(roundtrip LIBS auvgrav::engine auvgrav::scenarios)
# The Welch test reads scipy_welch_reference.json.
target_link_libraries(engine_psd_test PRIVATE nlohmann_json::nlohmann_json)

# CLI tests run the real binary (AUVGRAV_BIN) and parse its JSON.
add_library(auvgrav_test_cli STATIC cli/run_cli.cpp)
target_link_libraries(auvgrav_test_cli PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(auvgrav_test_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_definitions(auvgrav_test_cli PUBLIC AUVGRAV_BIN="$<TARGET_FILE:auvgrav>")
add_dependencies(auvgrav_test_cli auvgrav)
auvgrav_add_test_dir(cli LIBS auvgrav_test_cli)
target_link_libraries(cli_calibrate_tumble_test PRIVATE auvgrav::io)  # reads the file back
auvgrav_add_test_dir(dds_cli LIBS auvgrav_test_cli auvgrav::io LABELS dds)
# DDS-Security against live: the intruders and the gravity monitor are this small participant program.
add_executable(auvgrav_security_peer dds_cli/security_peer.cpp)
target_link_libraries(auvgrav_security_peer PRIVATE auvgrav::io)
# Its time() (--clock-offset-s, the expired-certificate intruder) must be what libcrypto and Fast DDS call.
target_link_options(auvgrav_security_peer PRIVATE "LINKER:--export-dynamic-symbol=time")
auvgrav_warnings(auvgrav_security_peer)
target_compile_definitions(dds_cli_security_live_test PRIVATE
  AUVGRAV_SECURITY_PEER="$<TARGET_FILE:auvgrav_security_peer>")
add_dependencies(dds_cli_security_live_test auvgrav_security_peer)
# RUN_SERIAL: under a parallel ctest the secured handshakes of the authorised simulate took more than
# 30 s once in a fresh-clone CI (live was also answering the intruders); alone it passes in 35 s.
set_tests_properties(dds_cli_security_live_test PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# The field's own tools on `process` outputs (label tools): GMT mgd77, GDAL ogr2ogr, ncdump + xarray
# (tests/tools/field_tools_test.py; Debian's /usr/bin/python3 for its modules).
foreach(tool gmt gdal netcdf)
  add_test(NAME tools_field_${tool}_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/field_tools_test.py $<TARGET_FILE:auvgrav>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tools-out/${tool} ${tool})
  set_tests_properties(tools_field_${tool}_test PROPERTIES LABELS tools TIMEOUT 300)
endforeach()
# Under the sanitizers its pace follows AUVGRAV_TEST_TIME_SCALE (x50 / 4: three missions of ~140 s each).
set_tests_properties(dds_cli_live_resume_test PROPERTIES TIMEOUT 900)
# The CMake package: install to a temporary prefix, build and run a consumer with find_package(auvgrav).
add_test(NAME package_consumer_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/package-consumer)
set_tests_properties(package_consumer_test PROPERTIES LABELS package TIMEOUT 600)
# Issue #11 loss: the network-namespace partition is its own ctest test, reported as skipped (not passed)
# where `ip netns` is unavailable (not root, or a container without the permission).
set_tests_properties(dds_cli_live_loss_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-*NetworkNamespaces*")
add_test(NAME dds_cli_live_loss_netns_test COMMAND dds_cli_live_loss_test --gtest_filter=*NetworkNamespaces*)
# (Under the sanitizers its pace follows AUVGRAV_TEST_TIME_SCALE: 40 s of stream per case at x25.)
set_tests_properties(dds_cli_live_loss_test PROPERTIES TIMEOUT 900)
set_tests_properties(dds_cli_live_loss_netns_test PROPERTIES LABELS dds TIMEOUT 300
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# `auvgrav crossovers` against GMT's x2sys_cross (gmt from Debian, tools/install-deps.sh).
auvgrav_add_test_dir(gmt LIBS auvgrav_test_cli auvgrav::io LABELS "unit;gmt")
# scenarios/survey_crosslines.yaml twice (a repeat mission), then `auvgrav crossovers` against bounds.
auvgrav_add_test(scenario_survey_crosslines SOURCES scenario_crosslines/survey_crosslines_test.cpp
                 LIBS auvgrav_test_cli LABELS scenario TIMEOUT 1200)
target_compile_definitions(scenario_survey_crosslines PRIVATE AUVGRAV_BINARY_DIR="${CMAKE_BINARY_DIR}")
# survey_lawnmower with one tie over 16 seeds, the change since the bench drawn from the prior: sigma's
# coverage over missions (issue 9 item 5).
auvgrav_add_test(scenario_ensemble_coverage SOURCES scenario_ensemble/ensemble_coverage_test.cpp
                 LIBS auvgrav_test_cli LABELS scenario TIMEOUT 1800)
target_compile_definitions(scenario_ensemble_coverage PRIVATE AUVGRAV_BINARY_DIR="${CMAKE_BINARY_DIR}")
# Interoperability: Cyclone DDS against `auvgrav live` (label dds), the ROS 2 .msg files against the IDL (unit).
add_subdirectory(dds_interop)
# Fuzz harnesses of every reader (label fuzz): libFuzzer with -DAUVGRAV_FUZZ=ON, else a replay of the seed corpus.
add_subdirectory(fuzz)

# io_bench: CSV/binary triax read rates (not a ctest test): build-*/tests/io_bench [lines] [folder]
add_executable(io_bench bench/io_bench.cpp)
target_link_libraries(io_bench PRIVATE auvgrav::io)
auvgrav_warnings(io_bench)
if(AUVGRAV_SANITIZE)  # no test runs it; not built by default in the sanitizer build (tools/test.sh --sanitize)
  set_target_properties(io_bench PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# Scenario tests (label `scenario`): `auvgrav scenario run` on the shipped scenarios, each checking its
# own expected bounds, with several seeds where the result is statistical.
set(AUVGRAV_SCENARIO_SEEDS_bench_calibration 1 2 3)
set(AUVGRAV_SCENARIO_SEEDS_survey_lawnmower 20260601 2 3)
set(AUVGRAV_SCENARIO_SEEDS_transit_eotvos 1975 2)
set(AUVGRAV_SCENARIO_SEEDS_seafloor_tilt 7)
set(AUVGRAV_SCENARIO_SEEDS_strong_motion 20110311 2)
set(AUVGRAV_SCENARIO_SEEDS_seafloor_rests 20260415 2)
set(AUVGRAV_SCENARIO_SEEDS_demo_live 42 1)
set(AUVGRAV_SCENARIO_SEEDS_survey_deep_3000m 3001 3002)  # issue 12: seeds no other test uses
foreach(s bench_calibration survey_lawnmower transit_eotvos seafloor_tilt strong_motion seafloor_rests demo_live
          survey_deep_3000m)
  foreach(seed ${AUVGRAV_SCENARIO_SEEDS_${s}})
    add_test(NAME scenario_${s}_seed${seed}
             COMMAND auvgrav scenario run ${PROJECT_SOURCE_DIR}/scenarios/${s}.yaml --seed ${seed}
                     --out ${CMAKE_BINARY_DIR}/scenario-out/${s}-${seed})
    set_tests_properties(scenario_${s}_seed${seed} PROPERTIES LABELS scenario TIMEOUT 1200)
  endforeach()
endforeach()

# Stress suite (label `scenario`, issue 9 "never silently wrong"): the survey off its tuned path, on seeds
# used nowhere else, each against the survey's own bounds (RMS and the sigma coverage in
# survey_lawnmower.yaml). Each entry: name, seed, then the --set overrides.
function(auvgrav_stress name seed)
  set(sets)
  foreach(kv ${ARGN})
    list(APPEND sets --set ${kv})
  endforeach()
  add_test(NAME scenario_stress_${name}_seed${seed}
           COMMAND auvgrav scenario run ${PROJECT_SOURCE_DIR}/scenarios/survey_lawnmower.yaml --seed ${seed} ${sets}
                   --out ${CMAKE_BINARY_DIR}/scenario-out/stress-${name}-${seed})
  set_tests_properties(scenario_stress_${name}_seed${seed} PROPERTIES LABELS scenario TIMEOUT 1200)
endfunction()
auvgrav_stress(nav_dropout_1pct 518 navigation.dropout_probability=0.01)
auvgrav_stress(nav_dropout_30pct 8 navigation.dropout_probability=0.3)
auvgrav_stress(nav_jitter_20ms 9 navigation.time_jitter_s=0.02)
auvgrav_stress(nav_dropout_jitter 10 navigation.dropout_probability=0.05 navigation.time_jitter_s=0.02)
# One tie: b1 comes from the bench prior, whose σ includes a change of 0.3 mGal/day between bench and
# mission that the simulator does not make by default, so sigma over-covers (92-96 % within 1σ): the
# 1σ upper bound is relaxed there, and a third case does change b1 by that 0.3 (84 % within 1σ until the
# lever arm's acceleration stopped rectifying the attitude noise: its error fell from 0.50 to 0.28 mGal
# RMS, 93 % within 1σ; on one mission the calibration's error is one draw, so its 1σ bound is relaxed
# too, and scenario_ensemble_coverage checks that term over seeds).
auvgrav_stress(end_tie_lost 517 plan.4.static.tie=false expect.1.max=0.99)
auvgrav_stress(end_tie_lost_no_drift_rate 516 plan.4.static.tie=false process.calibration.drift_rate=false
               expect.1.max=0.99)
auvgrav_stress(end_tie_lost_b1_changed 515 plan.4.static.tie=false "sensor.drift_mgal_per_day=[0.5,-0.4,1.1]"
               expect.1.max=0.99)
auvgrav_stress(clock_offset_500ms 11 navigation.time_offset_s=0.5)
auvgrav_stress(unseen_seed 44)
auvgrav_stress(multi_day_4_7d 12345 plan.2.lawnmower.lines=100)
auvgrav_stress(dvl_noise_5x 519 navigation.velocity_noise_mps=0.05)
# Harsher attitude motion: a roll of 5° (the scenario's is 0.5°). Its sigma covered 41 % / 75 % within
# 1σ / 2σ before the up vector's IIR model followed the arc and sigma carried the attitude noise while
# turning (README, Known limitations, "Attitude motion").
auvgrav_stress(roll_5deg 95 motion.roll.amplitude_deg=5)
# A roll of 10° and a pitch of 5°: the clock-offset check's estimator took the IIR's shortening of the
# turning up vector for heave, found 60 ms where there was none, and `process` applied it (10° roll,
# seed 93: 0.92 mGal RMS, 29 % / 62 % within 1σ / 2σ; 0.41, 64 % / 94 % since V's prediction has the
# rotation's term, engine/src/time_offset.cpp).
auvgrav_stress(roll_10deg 96 motion.roll.amplitude_deg=10)
auvgrav_stress(pitch_5deg 96 motion.pitch.amplitude_deg=5)
# Pitch/roll noise of 0.05° (the scenario's is 0.01°): on the 0.5 m lever arm the three-point second
# derivative of the noisy attitude, times the node's equally noisy rotation, was rectified (seed 94: 0.355
# mGal RMS, 50 % / 81 %; 0.21, 71 % / 97 % with the quadratic fit over ±0.5 s, engine/src/pipeline.cpp).
auvgrav_stress(attitude_noise_0_05deg 94 navigation.pitch_roll_noise_deg=0.05)
# Navigation at 1 Hz: the noise estimates took the motion's curvature for noise (depth 0.020 m, attitude
# 0.041° for a true 0.010 of each), sigma covered 99.9 % within 1σ; 70 % / 97 % with the fourth
# differences' estimates beside the three-point ones (engine/src/pipeline.cpp, observe_noise).
auvgrav_stress(nav_1hz 206 navigation.rate_hz=1)
# The navigation's pitch/roll bias (0.01° in the scenario, one draw per mission) tilts the up direction as a
# mount error does: in each turn (900 mGal of centripetal acceleration) it moved gravity by up to 0.43 mGal
# on seed 325 at 20 Hz, and sigma, told the mount angles exactly, did not carry it (74 % / 89.5 % within
# 1σ / 2σ, errors up to 9σ in the turns). noise.attitude_bias_deg now enters sigma with mount_sigma_deg
# (engine/src/output_stage.cpp). A 20-Hz triax log (the scenario's is 1 Hz, where the sensor noise hid
# it) and a bias five times the scenario's.
auvgrav_stress(triax_20hz 325 sensor.log_rate_hz=20)
auvgrav_stress(attitude_bias_0_05deg 338 navigation.pitch_roll_bias_deg=0.05)
# Navigation at 1 Hz under a 10-Hz triax log: sigma's depth-noise gain sampled the IIR model's response
# without the interpolation's ramp before the impulse's node and was 7.3× too large (27.7 for 3.76
# mGal/m): 97.9 % within 1σ, over the survey's 0.92 (engine/src/pipeline.cpp, compute_depth_noise_gain).
auvgrav_stress(nav_1hz_triax_10hz 407 navigation.rate_hz=1 sensor.log_rate_hz=10)

# The HTML QC report and `auvgrav psd` (io/report): unit tests, and the browser test (headless Chromium).
add_subdirectory(report)
auvgrav_sanitizer_test_environment()  # sanitizer builds: ASan/LSan/UBSan options of these tests
# Input profiles end to end (issue 14): the test writes a real logger's layouts from the simulated CSV.
target_link_libraries(cli_input_profile_cli_test PRIVATE auvgrav::io)
target_link_libraries(cli_crossovers_netcdf_test PRIVATE auvgrav::io)  # read_track on both files

# The output filter's 22-channel sweep without AVX2 (lowpass.cpp): the same bits as the plain sums.
add_test(NAME engine_lowpass_test_no_avx2 COMMAND engine_lowpass_test --gtest_filter=*SweepOfCompleteWindows*)
set_tests_properties(engine_lowpass_test_no_avx2 PROPERTIES ENVIRONMENT "AUVGRAV_NO_AVX2=1" LABELS unit)
# The sensor-IIR model's 20-channel sweep without AVX2 (engine/src/iir_model.hpp): the same bits.
add_test(NAME engine_iir_model_test_no_avx2 COMMAND engine_iir_model_test)
set_tests_properties(engine_iir_model_test_no_avx2 PROPERTIES ENVIRONMENT "AUVGRAV_NO_AVX2=1" LABELS unit)
