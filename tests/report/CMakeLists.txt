# io/report: `auvgrav psd` against scipy's Welch values (through the CLI), display decimation, the HTML
# report's content, and the report opened in headless Chromium with the network off (label unit: < 1 min).
auvgrav_add_test(report_psd_cli_test SOURCES psd_cli_test.cpp LIBS auvgrav_test_cli)
auvgrav_add_test(report_decimate_test SOURCES decimate_test.cpp LIBS auvgrav::io)
auvgrav_add_test(report_cli_test SOURCES report_cli_test.cpp LIBS auvgrav_test_cli)
auvgrav_add_test(report_netcdf_test SOURCES report_netcdf_test.cpp LIBS auvgrav_test_cli)  # a folder with anomaly.nc only
# The report in headless Chromium, network off: no console errors, every plot drawn, a screenshot of each
# section (build/tests/report/browser/report-<section>.png). About 25 s on 2 shared cores.
find_package(Python3 COMPONENTS Interpreter)
find_program(AUVGRAV_CHROMIUM chromium)
if(Python3_Interpreter_FOUND AND AUVGRAV_CHROMIUM)
  add_test(NAME report_browser_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py $<TARGET_FILE:auvgrav>
                   ${PROJECT_SOURCE_DIR}/scenarios/survey_lawnmower.yaml ${CMAKE_CURRENT_BINARY_DIR}/browser
                   --chromium ${AUVGRAV_CHROMIUM})
  set_tests_properties(report_browser_test PROPERTIES LABELS unit TIMEOUT 120)
else()
  # Not skipped silently: a test that fails and says what to install.
  add_test(NAME report_browser_test COMMAND ${CMAKE_COMMAND} -E echo
           "report_browser_test needs python3 and chromium (tools/install-deps.sh)")
  set_tests_properties(report_browser_test PROPERTIES LABELS unit WILL_FAIL TRUE)
endif()
auvgrav_sanitizer_test_environment()  # sanitizer builds: ASan/LSan/UBSan options of these tests
