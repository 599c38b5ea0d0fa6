#include "cli/args.hpp"

#include "auvgrav/io/mission/evaluation.hpp"
#include "cli/report.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace auvgrav::cli {
namespace {

bool parse_finite(std::string_view s, double& out) {
  // strtod accepts "nan"/"inf"; we reject non-finite values after parsing.
  std::string tmp(s);
  const char* begin = tmp.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (tmp.empty() || end != begin + tmp.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

}  // namespace

CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v;
        return parse_finite(s, v) ? std::string{} : "'" + s + "' is not a finite number";
      },
      "NUMBER");
}

CLI::Validator latitude_deg() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v;
        if (!parse_finite(s, v)) return "'" + s + "' is not a finite number";
        if (v < -90.0 || v > 90.0) return "latitude " + s + " deg is outside [-90, 90]";
        return {};
      },
      "DEG[-90..90]");
}

std::vector<double> parse_number_list(const std::string& text, std::size_t n, std::string_view option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = std::string_view(text).substr(start, comma == std::string::npos ? std::string::npos
                                                                                                  : comma - start);
    double v;
    if (!parse_finite(item, v)) {
      throw UsageError(std::string(option) + ": '" + std::string(item) + "' is not a finite number (expected " +
                       std::to_string(n) + " comma-separated numbers)");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != n) {
    throw UsageError(std::string(option) + ": expected " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(out.size()));
  }
  return out;
}

void add_json_flag(CLI::App& sub, bool& json) {
  sub.add_flag("--json", json, "Print one flat JSON object instead of aligned text");
}

void add_budget(Report& rep, const io::ErrorBudget& b, const std::vector<std::string>& sources_off) {
  rep.add("total_rms_error_mgal", b.total.stats.rms, "mGal");
  rep.add("total_matched_points", static_cast<double>(b.total.matched));
  for (const auto& l : b.lines) {
    rep.add("budget_" + l.source + "_diff_rms_mgal", l.diff_rms_mgal, "mGal");
    rep.add("budget_" + l.source + "_diff_mean_mgal", l.diff_mean_mgal, "mGal");
    rep.add("budget_" + l.source + "_rms_without_mgal", l.rms_without_mgal, "mGal");
    rep.add("budget_" + l.source + "_compared_points", static_cast<double>(l.compared));
  }
  rep.add("budget_rss_mgal", b.rss_mgal, "mGal");
  rep.add("budget_rss_over_total", b.rss_ratio);
  for (const auto& s : sources_off) rep.add("budget_off_in_scenario", s);
}

}  // namespace auvgrav::cli
