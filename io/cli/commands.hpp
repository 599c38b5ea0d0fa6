#pragma once
/// @file commands.hpp
/// Registration of every subcommand. Each `add_*` adds its options to `parent` and sets a callback that
/// fills `ctx.report`; main() prints the report and maps exceptions to exit codes.

#include "cli/report.hpp"

#include <CLI/CLI.hpp>

namespace auvgrav::cli {

struct Context {
  Report report;
  bool json = false;
  int exit_code = 0;  ///< set by a command whose checks failed (the report is still printed)
};

// `auvgrav calc ...` — one subcommand per physical model.
void add_calc_normal_gravity(CLI::App& calc, Context& ctx);  // calc_normal_gravity.cpp
void add_calc_eotvos(CLI::App& calc, Context& ctx);          // calc_eotvos.cpp
void add_calc_tide(CLI::App& calc, Context& ctx);            // calc_tide.cpp
void add_calc_tilt(CLI::App& calc, Context& ctx);            // calc_orientation.cpp
void add_calc_level(CLI::App& calc, Context& ctx);           // calc_orientation.cpp
void add_calc_rotation(CLI::App& calc, Context& ctx);        // calc_orientation.cpp
void add_calc_prism(CLI::App& calc, Context& ctx);           // calc_prism.cpp

// `auvgrav simulate` — synthetic missions with known truth.
void add_simulate(CLI::App& app, Context& ctx);  // simulate.cpp

// Reprocessing from files.
void add_process(CLI::App& app, Context& ctx);   // process.cpp
void add_fit(CLI::App& app, Context& ctx);       // process.cpp
void add_evaluate(CLI::App& app, Context& ctx);  // process.cpp
// `auvgrav calibrate tumble` — the sensor's multi-position calibration.
void add_calibrate(CLI::App& app, Context& ctx);  // calibrate.cpp
void add_convert(CLI::App& app, Context& ctx);   // convert.cpp: CSV → AUVGRAV1 binary input

// Onboard over DDS, and its identical replay.
void add_live(CLI::App& app, Context& ctx);    // live.cpp
void add_replay(CLI::App& app, Context& ctx);  // live.cpp

// `auvgrav scenario run`.
void add_scenario(CLI::App& app, Context& ctx);  // scenario.cpp

// `auvgrav config keys` — the key reference, from the schema.
void add_config(CLI::App& app, Context& ctx);  // config.cpp

// `auvgrav psd` — Welch PSD of the gravity vector or an axis; `auvgrav report` — the HTML QC report.
void add_psd(CLI::App& app, Context& ctx);     // psd.cpp
void add_report(CLI::App& app, Context& ctx);  // qc_report.cpp
// `auvgrav crossovers` — crossover errors and the line adjustment.
void add_crossovers(CLI::App& app, Context& ctx);  // crossovers.cpp

// `auvgrav bench` — throughput per stage.
void add_bench(CLI::App& app, Context& ctx);  // bench.cpp

}  // namespace auvgrav::cli
