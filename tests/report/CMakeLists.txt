# io/report: `auvgrav psd` against scipy's Welch values (through the CLI), display decimation, the HTML
# report's content, and the report opened in headless Chromium with the network off (label unit: < 1 min).
auvgrav_add_test(report_psd_cli_test SOURCES psd_cli_test.cpp LIBS auvgrav_test_cli)
auvgrav_add_test(report_decimate_test SOURCES decimate_test.cpp LIBS auvgrav::io)
