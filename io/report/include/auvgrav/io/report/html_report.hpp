#pragma once
/// @file html_report.hpp
/// `auvgrav report`: one self-contained HTML file (styles, scripts and data inlined; a Content-Security-
/// Policy that forbids every network request) for a processed mission, opened offline in any browser.
///
/// Input folder (any of):
///   - the output folder of `process` or `live` (anomaly.csv, summary.json, calibration.json, …);
///   - the output folder of `scenario run` (track/ and sim/: the truth is then sim/truth.csv);
///   - the output folder of `scenario run --budget` (all/track, all/sim, without_NAME/track: the error
///     budget is computed as `evaluate --without` does).
/// Sections (each appears when its data is there; a missing one is named in the overview with why):
///   overview, map (track coloured by anomaly, flagged points, ties, static periods, crossings),
///   profile (anomaly ±σ vs time and vs distance, flags, half-wavelength bar), corrections (each term vs
///   time), calibration (parameters ± σ and source, tie and static-period residuals), psd (Welch PSD of
///   the triax axes and V, log-log, noise floor; whole record and the longest rest), evaluation (against
///   truth: error vs time with ±σ, histograms of e and e/σ, 1σ/2σ coverage), budget, crossovers, run
///   (counters, rejected lines, warnings, the full configuration).
///
/// Display decimation (decimate.hpp): a series longer than max_points is cut into max_points/2 buckets of
/// consecutive points and each bucket keeps its minimum and its maximum (and a non-finite value, so gaps
/// stay gaps): every spike stays visible at every zoom of the full view. Flagged points are kept up to
/// max_flag_points, then one per bucket. Values are rounded for display (times 0.1 s, mGal 1e-4, …);
/// the numbers in tables are the files' own.
///
/// Crossovers (the format `auvgrav crossovers` writes): crossovers.csv in DIR, DIR/crossovers/ or given
/// with --crossovers, a header naming at least lat_deg, lon_deg and coe_mgal (line 1 − line 2 at the
/// crossing, before adjustment), optionally coe_after_mgal (after the adjustment; coe_adjusted_mgal is
/// read too); other columns are ignored. A summary.json beside it (not the track's own) is shown as a
/// table of its scalar fields.

#include <cstdint>
#include <string>
#include <vector>

namespace auvgrav::io {

struct HtmlReportOptions {
  std::string dir;                 ///< the mission folder
  std::string out;                 ///< HTML file to write; "" = DIR/report.html
  std::string truth;               ///< truth.csv; "" = DIR/sim/truth.csv or DIR/truth.csv when present
  std::vector<std::string> triax;  ///< triax files for the PSD; empty = summary.json's inputs, else DIR/sim/triax.csv
  std::vector<std::string> config; ///< configuration files to show; the folder's *.yaml are always shown
  std::string prior;               ///< the prior (bench) calibration.json; "" = DIR/prior/calibration.json if there
  std::string crossovers;          ///< crossovers.csv or the folder holding it; "" = look in DIR
  std::string title;               ///< "" = the folder name
  std::size_t max_points = 4000;   ///< display points per series (min/max per bucket beyond)
  std::size_t max_flag_points = 2000;
};

struct HtmlReportResult {
  std::string out;                    ///< the file written
  std::uintmax_t bytes = 0;
  std::vector<std::string> sections;  ///< ids of the sections present, in order
  std::vector<std::string> missing;   ///< "section: why", for those left out
  std::vector<std::string> warnings;  ///< things the report could not read or use (also shown in it)
  std::size_t track_points = 0, displayed_points = 0;
};

/// Reads the folder and writes the report (staged: .partial, renamed when complete).
/// @throws std::runtime_error naming the file when the folder has no anomaly.csv or summary.json, or an
/// input cannot be parsed (file:line).
HtmlReportResult write_html_report(const HtmlReportOptions& options);

}  // namespace auvgrav::io
