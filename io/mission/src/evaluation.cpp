#include "auvgrav/io/mission/evaluation.hpp"

#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/conventions.hpp"
#include "csv_table.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace auvgrav::io {

namespace {

using detail::Table;

// A small streaming reader for our own output tables (truth.csv, anomaly.csv): named columns, one
// reused line buffer, std::from_chars. Any unreadable line is an error (these files are ours).
engine::FilterKind kind_from(const std::string& s, const std::string& path) {
  if (s == "blackman") return engine::FilterKind::kBlackman;
  if (s == "boxcar") return engine::FilterKind::kBoxcar;
  throw std::runtime_error(path + ": filter.kind '" + s + "' is not blackman or boxcar");
}

}  // namespace

TrackFilterSpec read_filter_spec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "' (the track's summary.json; give --summary)");
  nlohmann::json j;
  try {
    in >> j;
    const auto& f = j.at("filter");
    TrackFilterSpec s;
    s.kind = kind_from(f.at("kind").get<std::string>(), path);
    s.length_s = f.at("length_s").get<double>();
    const std::string mode = f.at("mode").get<std::string>();
    if (mode != "zero_phase" && mode != "causal") throw std::runtime_error("filter.mode '" + mode + "'");
    s.mode = mode == "causal" ? engine::FilterMode::kCausal : engine::FilterMode::kZeroPhase;
    s.output_interval_s = f.at("output_interval_s").get<double>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

EvaluationResult evaluate_track(const std::string& truth_csv, const std::string& track_csv,
                                const TrackFilterSpec& filter, double skip_first_s, const std::string& errors_csv) {
  std::optional<CsvWriter> dump;
  if (!errors_csv.empty()) dump.emplace(errors_csv, "time,track_mgal,truth_mgal,error_mgal,heading_deg,speed_mps,flags");
  Table truth(truth_csv, {"time", "anomaly_mgal"});
  Table track(track_csv, {"time", "anomaly_mgal", "heading_deg", "speed_mps", "flags", "sigma_mgal"});
  EvaluationResult res;
  engine::ErrorStatsAccumulator acc;

  // The truth through the same low-pass; its sample interval from the first two rows.
  std::vector<double> v;
  std::int64_t t0 = 0, t1 = 0;
  std::vector<std::pair<std::int64_t, double>> pending;  // the first two rows
  if (!truth.next(v, t0)) throw std::runtime_error("'" + truth_csv + "' has no rows");
  pending.push_back({t0, v[1]});
  if (!truth.next(v, t1)) throw std::runtime_error("'" + truth_csv + "' has one row only");
  pending.push_back({t1, v[1]});
  const double dt = seconds_from_ns(t1 - t0);
  const engine::LowPassDesign design(filter.kind == engine::FilterKind::kBoxcar ? engine::LowPassKind::kBoxcar
                                                                               : engine::LowPassKind::kBlackman,
                                     filter.length_s, dt);
  engine::LowPassConfig lc;
  lc.channels = 1;
  lc.mode = filter.mode == engine::FilterMode::kCausal ? engine::LowPassMode::kCausal : engine::LowPassMode::kZeroPhase;
  lc.output_interval_s = filter.output_interval_s;
  lc.max_gap_s = std::max(5.0, 1.5 * dt);
  lc.emit_edges = false;
  engine::LowPassFilter lp(design, lc);

  // Merge-join on the time stamp: truth outputs arrive in time order, so do track rows.
  std::vector<double> tv;
  std::int64_t tt = 0;
  bool have_track = track.next(tv, tt);
  double sum_truth2 = 0, ss_level = 0;
  std::uint64_t n_truth = 0, n_level = 0;
  const std::int64_t skip_until = t0 + static_cast<std::int64_t>(skip_first_s * 1e9);
  auto consume = [&](std::int64_t t_out, double truth_value) {
    while (have_track && tt < t_out) {
      ++((static_cast<std::uint32_t>(tv[4]) & engine::kFlagFilterEdge) != 0 ? res.skipped_flagged : res.unmatched);
      have_track = track.next(tv, tt);
    }
    if (!have_track || tt != t_out) return;
    const auto flags = static_cast<std::uint32_t>(tv[4]);
    if ((flags & (engine::kFlagFilterEdge | engine::kFlagNavGap)) != 0 || tt < skip_until) {
      ++res.skipped_flagged;
    } else {
      acc.add(tt, tv[1] - truth_value, rad_from_deg(tv[2]), tv[3], tv[5], (flags & kDriftFitExcludedFlags) != 0);
      if ((flags & engine::kFlagTiltLeak) != 0) {
        ++res.tilt_leak_points;
      } else {
        const double err = tv[1] - truth_value;
        ss_level += err * err;
        ++n_level;
        res.max_abs_error_without_tilt_leak_mgal = std::max(res.max_abs_error_without_tilt_leak_mgal, std::abs(err));
      }
      if (dump) {
        dump->time(tt).num(tv[1]).num(truth_value).num(tv[1] - truth_value).num(tv[2]).num(tv[3]).integer(flags);
        dump->end_row();
      }
      ++res.matched;
      sum_truth2 += truth_value * truth_value;
      ++n_truth;
    }
    have_track = track.next(tv, tt);
  };
  auto push = [&](std::int64_t t, double a) {
    lp.push(t, &a);
    engine::LowPassOutput o;
    while (lp.pop(o)) consume(o.t_ns, o.values[0]);
  };
  for (const auto& p : pending) push(p.first, p.second);
  std::int64_t t = 0;
  while (truth.next(v, t)) push(t, v[1]);
  lp.flush();
  engine::LowPassOutput o;
  while (lp.pop(o)) consume(o.t_ns, o.values[0]);
  while (have_track) {
    ++((static_cast<std::uint32_t>(tv[4]) & engine::kFlagFilterEdge) != 0 ? res.skipped_flagged : res.unmatched);
    have_track = track.next(tv, tt);
  }
  if (dump) dump->close();
  res.stats = acc.result();
  res.truth_rms_mgal = n_truth ? std::sqrt(sum_truth2 / static_cast<double>(n_truth)) : 0.0;
  res.rms_error_without_tilt_leak_mgal = n_level ? std::sqrt(ss_level / static_cast<double>(n_level)) : 0.0;
  return res;
}

ErrorBudget error_budget(const std::string& truth_csv, const std::string& all_track_csv,
                         const std::vector<std::pair<std::string, std::string>>& without, const TrackFilterSpec& filter,
                         double skip_first_s) {
  ErrorBudget b;
  b.total = evaluate_track(truth_csv, all_track_csv, filter, skip_first_s);
  if (b.total.matched == 0) throw std::runtime_error("'" + all_track_csv + "': no track point matched the truth");
  // The mission start (for skip_first_s): the truth's first row.
  std::int64_t t_start = 0;
  {
    Table truth(truth_csv, {"time"});
    std::vector<double> v;
    if (!truth.next(v, t_start)) throw std::runtime_error("'" + truth_csv + "' has no rows");
  }
  const std::int64_t skip_until = t_start + static_cast<std::int64_t>(skip_first_s * 1e9);
  const std::uint32_t bad = engine::kFlagFilterEdge | engine::kFlagNavGap;
  double ss_all = 0;
  for (const auto& [name, path] : without) {
    BudgetLine line;
    line.source = name;
    line.track = path;
    line.rms_without_mgal = evaluate_track(truth_csv, path, filter, skip_first_s).stats.rms;
    Table a(all_track_csv, {"time", "anomaly_mgal", "flags"});
    Table w(path, {"time", "anomaly_mgal", "flags"});
    std::vector<double> va, vw;
    std::int64_t ta = 0, tw = 0;
    bool ha = a.next(va, ta), hw = w.next(vw, tw);
    double sum = 0, sum2 = 0;
    while (ha && hw) {
      if (ta < tw) {
        ha = a.next(va, ta);
      } else if (tw < ta) {
        hw = w.next(vw, tw);
      } else {
        const auto fa = static_cast<std::uint32_t>(va[2]), fw = static_cast<std::uint32_t>(vw[2]);
        if ((fa & bad) == 0 && (fw & bad) == 0 && ta >= skip_until) {
          const double d = va[1] - vw[1];
          sum += d;
          sum2 += d * d;
          ++line.compared;
        }
        ha = a.next(va, ta);
        hw = w.next(vw, tw);
      }
    }
    if (line.compared == 0)
      throw std::runtime_error("'" + path + "' (without " + name + ") shares no unflagged time stamp with '" +
                               all_track_csv + "': not the same mission and processing?");
    const double n = static_cast<double>(line.compared);
    line.diff_mean_mgal = sum / n;
    line.diff_rms_mgal = std::sqrt(sum2 / n);
    ss_all += line.diff_rms_mgal * line.diff_rms_mgal;
    b.lines.push_back(line);
  }
  b.rss_mgal = std::sqrt(ss_all);
  b.rss_ratio = b.total.stats.rms > 0 ? b.rss_mgal / b.total.stats.rms : 0.0;
  return b;
}

}  // namespace auvgrav::io
