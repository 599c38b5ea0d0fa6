# Fuzz harnesses (ctest label `fuzz`; README "Tests", "Fuzzing"). One libFuzzer harness per reader: the CSV
# readers (triax, nav, ties), the AUVGRAV1 binary readers, the time and number fast paths (differential
# against the slow paths), the processing-config and scenario YAML readers, calibration JSON, the live
# checkpoint JSON, and CDR decoding of the DDS types. Seed corpus (and crash regressions) in corpus/<name>/.
#   -DAUVGRAV_FUZZ=ON (clang; tools/test.sh --sanitize and tools/fuzz.sh set it): real libFuzzer
#       programs; the ctest runs each for a fixed number of inputs (AUVGRAV_FUZZ_RUNS_<name> below, about
#       3 s each on the reference 2-core machine) with -seed=1, starting from the seed corpus, new inputs
#       going to <build>/fuzz-corpus/<name> (emptied first), crashes to <build>/fuzz-artifacts/. A fixed
#       count, not a time budget: the same inputs on every machine, so a CI run is reproducible here (with
#       a time budget a faster machine fuzzed further and found what this one had not: stop 22).
#       AUVGRAV_FUZZ_SECONDS > 0 turns back to a time budget (tools/fuzz.sh --long fuzzes for longer).
#   otherwise (the normal build): the same harness linked with replay_main.cpp; the ctest runs it once over
#       the seed corpus, so every regression input is checked by tools/test.sh too.
set(AUVGRAV_FUZZ_HARNESSES csv_triax csv_nav csv_ties binary time number process_config scenario_file calibration
    checkpoint cdr)
set(AUVGRAV_FUZZ_SECONDS 0 CACHE STRING "ctest: seconds of fuzzing per harness instead of a fixed count (AUVGRAV_FUZZ=ON; 0: the counts)")
# Inputs per harness in the ctest (libFuzzer -runs, the seed corpus included): ~1.5× what each ran in 2 s
# under ASan + UBSan on the reference machine.
set(AUVGRAV_FUZZ_RUNS_csv_triax 500)
set(AUVGRAV_FUZZ_RUNS_csv_nav 1000)
set(AUVGRAV_FUZZ_RUNS_csv_ties 1000)
set(AUVGRAV_FUZZ_RUNS_binary 1300)
set(AUVGRAV_FUZZ_RUNS_time 30000)
set(AUVGRAV_FUZZ_RUNS_number 200000)
set(AUVGRAV_FUZZ_RUNS_process_config 6000)
set(AUVGRAV_FUZZ_RUNS_scenario_file 5000)
set(AUVGRAV_FUZZ_RUNS_calibration 16000)
set(AUVGRAV_FUZZ_RUNS_checkpoint 12000)
set(AUVGRAV_FUZZ_RUNS_cdr 180000)
set(corpus_root ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(AUVGRAV_FUZZ)
  # Coverage feedback for libFuzzer where the parsers are (io/, its generated DDS types, models/ for the
  # reference ISO parser); the rest of the build stays uninstrumented for coverage (faster unit/scenario).
  foreach(t auvgrav_io auvgrav_dds_types auvgrav_models)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()

foreach(h ${AUVGRAV_FUZZ_HARNESSES})
  set(exe fuzz_${h})
  if(AUVGRAV_FUZZ)
    add_executable(${exe} fuzz_${h}.cpp)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} fuzz_${h}.cpp replay_main.cpp)
  endif()
  target_link_libraries(${exe} PRIVATE auvgrav::io)
  # The harnesses reach private headers: the fast paths, the checkpoint reader, the CDR conversion.
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/io/formats/src ${PROJECT_SOURCE_DIR}/io/onboard/src)
  auvgrav_warnings(${exe})
  if(AUVGRAV_FUZZ)
    set(work ${CMAKE_BINARY_DIR}/fuzz-corpus/${h})
    file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz-artifacts)
    if(AUVGRAV_FUZZ_SECONDS GREATER 0)
      set(budget -max_total_time=${AUVGRAV_FUZZ_SECONDS})
    else()
      if(NOT DEFINED AUVGRAV_FUZZ_RUNS_${h})
        message(FATAL_ERROR "tests/fuzz: no AUVGRAV_FUZZ_RUNS_${h}")
      endif()
      set(budget -runs=${AUVGRAV_FUZZ_RUNS_${h}})
    endif()
    add_test(NAME fuzz_${h}
             COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" fuzz ${work}
                     $<TARGET_FILE:${exe}> -seed=1 ${budget} -timeout=20
                     -rss_limit_mb=2560 -print_final_stats=1
                     -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-artifacts/${h}- ${work} ${corpus_root}/${h})
  else()
    add_test(NAME fuzz_${h} COMMAND ${exe} ${corpus_root}/${h})
  endif()
  set_tests_properties(fuzz_${h} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
target_link_libraries(fuzz_cdr PRIVATE auvgrav_dds_types)
target_link_libraries(fuzz_calibration PRIVATE nlohmann_json::nlohmann_json)  # the harness compares documents
auvgrav_sanitizer_test_environment()  # sanitizer builds: ASan/LSan/UBSan options of these tests
