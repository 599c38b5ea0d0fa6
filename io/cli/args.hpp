#pragma once
/// @file args.hpp
/// Argument checking shared by every subcommand. A bad argument throws UsageError with a message that
/// names the argument; main() prints it and exits 2 (exit codes: 0 ok, 1 runtime failure, 2 usage).

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::io {
struct ErrorBudget;
}

namespace auvgrav::cli {

class Report;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Validator: the value parses as a finite double.
CLI::Validator finite();
/// Validator: a finite latitude in [−90, 90] degrees.
CLI::Validator latitude_deg();

/// Parses "a,b,c" into exactly n finite doubles; throws UsageError naming `option` otherwise.
std::vector<double> parse_number_list(const std::string& text, std::size_t n, std::string_view option);

/// Adds an error budget (evaluation.hpp) to a report: total_rms_error_mgal, per source
/// budget_<name>_diff_rms_mgal / _diff_mean_mgal / _rms_without_mgal / _compared_points, budget_rss_mgal,
/// budget_rss_over_total, and budget_off_in_scenario per source not run.
void add_budget(Report& report, const io::ErrorBudget& budget, const std::vector<std::string>& sources_off = {});

/// Adds --json (one flat JSON object instead of text) to a subcommand.
void add_json_flag(CLI::App& sub, bool& json);

}  // namespace auvgrav::cli
