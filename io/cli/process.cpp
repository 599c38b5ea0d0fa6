// auvgrav process / fit / evaluate — post-mission reprocessing from files.

#include "auvgrav/io/config/input_profile_file.hpp"
#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/formats/tumble_file.hpp"
#include "auvgrav/io/mission/evaluation.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/io/formats/staged_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/progress.hpp"

#include "auvgrav/io/formats/binary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <utility>

namespace auvgrav::cli {
namespace {

struct InputOpts {
  std::vector<std::string> triax, nav;
  std::string record;  // process only: a live recording instead of --triax/--nav
  std::string ties, config, calibration;
  std::string mode;
  std::optional<double> filter_length_s;
  std::string tumble;  // --tumble: a tumble calibration (calibrate tumble), applied to every triax sample
  double tumble_change_mgal = mgal_from_mps2(io::kDefaultTumbleChangeMps2);
  std::vector<std::string> profiles, columns;  // --input-profile, --column (real loggers' files)
};

void add_input_options(CLI::App& sub, InputOpts& o, bool ties_required, bool allow_record = false) {
  auto* tr = sub.add_option("--triax", o.triax, "Triax file(s): triax.csv or binary, in time order")->check(CLI::ExistingFile);
  auto* nv = sub.add_option("--nav", o.nav, "Navigation file(s): nav.csv or binary")->check(CLI::ExistingFile);
  if (allow_record) {
    auto* rec = sub.add_option("--record", o.record,
                               "A recording folder of `auvgrav live` (rosbag2 SQLite3): its triax and nav, in the "
                               "order received, instead of --triax/--nav")
                    ->check(CLI::ExistingPath);
    rec->excludes(tr)->excludes(nv);
  } else {
    tr->required();
    nv->required();
  }
  auto* t = sub.add_option("--ties", o.ties, "Gravity ties (ties.csv)")->check(CLI::ExistingFile);
  if (ties_required) t->required();
  sub.add_option("--config", o.config, "Processing configuration (YAML; keys as a scenario's process: section)")
      ->check(CLI::ExistingFile);
  sub.add_option("--mode", o.mode, "Motion removal: sisg (attitude) or risg (rotation-invariant)")
      ->check(CLI::IsMember({"sisg", "risg"}));
  sub.add_option("--filter-length-s", o.filter_length_s, "Output low-pass length, s")->check(finite());
  sub.add_option("--tumble", o.tumble,
                 "Tumble calibration (JSON from `auvgrav calibrate tumble`): raw -> aligned axes, bias and scale "
                 "removed on every triax sample; its X/Y bias sigma replaces noise.horizontal_bias_mps2")
      ->check(CLI::ExistingFile);
  sub.add_option("--input-profile", o.profiles,
                 "Input profile (YAML, README \"Inputs\"; e.g. io/formats/profiles/*.yaml) for the triax or nav "
                 "files of a real logger; one per stream (its stream: key says which); repeatable")
      ->check(CLI::ExistingFile);
  sub.add_option("--column", o.columns,
                 "Column map [triax:|nav:]OURS=EXPR with scale or unit (e.g. ax_mps2=ACCX*1e-5, "
                 "temp_degC=T[K], nav:depth_m=Z*-1); amends the stream's profile; repeatable");
  sub.add_option("--tumble-change-mgal", o.tumble_change_mgal,
                 "With --tumble: assumed 1-sigma change of the X/Y biases since the tumble (added to its sigma)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

io::ProcessConfig make_config(const InputOpts& o) {
  io::ProcessConfig c = o.config.empty() ? io::ProcessConfig{} : io::load_process_config(o.config);
  if (!o.mode.empty()) c.engine.mode = o.mode == "risg" ? engine::MotionMode::kRisg : engine::MotionMode::kSisg;
  if (o.filter_length_s) c.engine.filter_length_s = *o.filter_length_s;
  if (!o.tumble.empty())
    io::apply_tumble_calibration(c.engine, io::read_tumble_calibration(o.tumble), mps2_from_mgal(o.tumble_change_mgal));
  try {
    c.engine.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--filter-length-s / --config: ") + e.what());
  }
  return c;
}

io::MissionInputs make_inputs(const InputOpts& o) {
  io::MissionInputs in;
  in.triax = o.triax;
  in.nav = o.nav;
  in.ties = o.ties;
  in.record = o.record;
  if (in.record.empty() && (in.triax.empty() || in.nav.empty()))
    throw UsageError("--triax and --nav are required (or --record with a live recording)");
  if (o.profiles.empty() && o.columns.empty()) return in;
  if (!in.record.empty()) throw UsageError("--input-profile / --column apply to --triax/--nav files, not --record");
  // Real loggers' files (input_profile.hpp): a stream with a profile or a --column is read through it.
  io::InputProfile tp, np;
  tp.stream = "triax";
  np.stream = "nav";
  tp.name = np.name = "--column";
  bool have_t = false, have_n = false;
  for (const auto& f : o.profiles) {
    io::InputProfile p = io::load_input_profile(f);
    bool& have = p.stream == "triax" ? have_t : have_n;
    if (have) throw UsageError("--input-profile '" + f + "': a second " + p.stream + " profile (one per stream)");
    have = true;
    (p.stream == "triax" ? tp : np) = std::move(p);
  }
  for (const auto& c : o.columns) {
    const auto before_t = tp.columns.size(), before_n = np.columns.size();
    try {
      io::apply_column_option(c, tp, np);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    have_t = have_t || tp.columns.size() != before_t || c.rfind("triax:", 0) == 0;
    have_n = have_n || np.columns.size() != before_n || c.rfind("nav:", 0) == 0;
  }
  try {
    if (have_t) tp.validate();
    if (have_n) np.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  for (const auto& [have, files] : {std::pair{have_t, &in.triax}, std::pair{have_n, &in.nav}})
    for (const auto& f : *files)
      if (have && io::is_binary_file(f)) throw UsageError("'" + f + "' is an AUVGRAV1 binary file: it takes no input profile");
  if (have_t) in.triax_profile = std::make_shared<const io::InputProfile>(std::move(tp));
  if (have_n) in.nav_profile = std::make_shared<const io::InputProfile>(std::move(np));
  return in;
}

std::optional<drift::CalibrationModel> prior_from(const std::string& cli_file, const io::ProcessConfig& c) {
  const std::string f = !cli_file.empty() ? cli_file : c.calibration.prior_file;
  if (f.empty()) return std::nullopt;
  return io::read_calibration(f);
}

/// The time of a triax CSV line (its first field: ISO 8601 or Unix seconds), or nullopt.
std::optional<std::int64_t> line_time(const std::string& line) {
  const std::string f = line.substr(0, line.find(','));
  try {
    return models::parse_iso8601_utc_ns(f);
  } catch (const std::exception&) {
  }
  char* end = nullptr;
  const double s = std::strtod(f.c_str(), &end);
  if (end == f.c_str() || *end != '\0' || !std::isfinite(s)) return std::nullopt;
  return static_cast<std::int64_t>(s * 1e9);
}

/// First and last time stamp of the triax files (the first data line of the first file, the last line of
/// the last; for AUVGRAV1 the first and last record), for the progress percentage; nullopt when unknown.
std::optional<std::pair<std::int64_t, std::int64_t>> triax_time_span(const std::vector<std::string>& files) {
  if (files.empty()) return std::nullopt;
  std::optional<std::int64_t> t0, t1;
  const auto first = files.front(), last = files.back();
  std::ifstream a(first, std::ios::binary), b(last, std::ios::binary);
  if (!a || !b) return std::nullopt;
  if (io::is_binary_file(first) && io::is_binary_file(last)) {
    const auto rec = [](std::ifstream& in, std::streamoff at) -> std::optional<std::int64_t> {
      unsigned char x[8];
      in.seekg(at);
      if (!in.read(reinterpret_cast<char*>(x), 8)) return std::nullopt;
      std::uint64_t u = 0;
      for (int i = 7; i >= 0; --i) u = (u << 8) | x[i];
      return static_cast<std::int64_t>(u);
    };
    const auto size = static_cast<std::streamoff>(std::filesystem::file_size(last));
    if (size < 16 + 56) return std::nullopt;
    t0 = rec(a, 16);
    t1 = rec(b, 16 + (size - 16) / 56 * 56 - 56);
  } else {
    std::string l;
    std::getline(a, l);  // header
    if (std::getline(a, l)) t0 = line_time(l);
    b.seekg(0, std::ios::end);
    const std::streamoff size = b.tellg();
    const std::streamoff from = size > 4096 ? size - 4096 : 0;
    b.seekg(from);
    std::string tail((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r')) tail.pop_back();
    const std::size_t nl = tail.rfind('\n');
    if (nl != std::string::npos) t1 = line_time(tail.substr(nl + 1));
  }
  if (!t0 || !t1 || *t1 <= *t0) return std::nullopt;
  return std::make_pair(*t0, *t1);
}

/// Progress of `process` / `fit`: the pass, and the data time reached as a fraction of the triax span.
io::PassProgress progress_for(Progress& p, const InputOpts& o, int passes) {
  // (With an input profile the first field need not be the time: no span, the progress shows the data time.)
  const bool profiled = !o.profiles.empty() || !o.columns.empty();
  const auto span = o.record.empty() && !profiled ? triax_time_span(o.triax) : std::nullopt;
  auto pass = std::make_shared<int>(1);
  const auto name = [passes](int k) { return passes == 1 ? "track" : (k == 1 ? "calibration fit" : "track"); };
  p.set_pass(1, passes, name(1));
  return [&p, span, pass, passes, name](std::int64_t t, std::uint64_t n) {
    if (t == 0) {  // the end of a pass
      *pass = std::min(*pass + 1, passes);
      p.set_pass(*pass, passes, name(*pass));
      return;
    }
    const std::string detail = std::to_string(n) + " triax samples, data time " + models::format_iso8601_utc_ns(t).substr(0, 19);
    if (span) {
      p.update(static_cast<double>(t - span->first) / static_cast<double>(span->second - span->first), detail);
    } else {
      p.update_text(detail);
    }
  };
}

int passes_of(const io::ProcessConfig& cfg, const InputOpts& o) {
  using Fit = io::CalibrationPlan::Fit;
  const auto f = cfg.calibration.fit;
  return ((f == Fit::kTies && !o.ties.empty()) || f == Fit::kStatic || f == Fit::kTiesStatic) ? 2 : 1;
}

void report_calibration(Report& r, const drift::CalibrationModel& m) {
  for (auto p : drift::kAllParameters) {
    const auto e = m.parameter(p);
    if (!e.estimated) continue;
    const std::string name(drift::parameter_name(p));
    const bool tau = p == drift::Parameter::kTau;
    std::string unit = tau ? "day" : std::string(drift::parameter_unit(p));
    if (!tau) unit.replace(0, 5, "mGal");
    r.add(name + (tau ? "_day" : "_mgal"), tau ? e.value : mgal_from_mps2(e.value), unit);
    r.add(name + "_sigma" + (tau ? "_day" : "_mgal"), tau ? e.sigma : mgal_from_mps2(e.sigma), unit);
  }
  r.add("residual_rms_mgal", mgal_from_mps2(m.residual_rms_mps2()), "mGal");
  r.add("n_observations", static_cast<double>(m.n_observations()));
  for (const auto& w : m.warnings()) r.add("warning", w);
}

}  // namespace

void add_process(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<InputOpts>();
  auto out = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("process", "Reprocess a mission from files or a live recording: anomaly track (CSV, GeoJSON, MGD77T) + summary");
  add_input_options(*sub, *o, false, true);
  sub->add_option("--calibration", o->calibration, "Calibration file (JSON from `auvgrav fit`): applied, or the prior of the tie fit")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", *out, "Output folder")->required();
  auto fit = std::make_shared<std::string>();
  sub->add_option("--fit", *fit,
                  "Override calibration.fit: none, ties, static (detected/declared static periods; b0 not observable "
                  "without a tie), ties+static")
      ->check(CLI::IsMember({"none", "ties", "static", "ties+static"}));
  add_json_flag(*sub, ctx.json);
  sub->callback([o, out, fit, &ctx] {
    io::ProcessConfig cfg = make_config(*o);
    using Fit = io::CalibrationPlan::Fit;
    if (*fit == "none") cfg.calibration.fit = Fit::kNone;
    else if (*fit == "ties") cfg.calibration.fit = Fit::kTies;
    else if (*fit == "static") cfg.calibration.fit = Fit::kStatic;
    else if (*fit == "ties+static") cfg.calibration.fit = Fit::kTiesStatic;
    Progress progress("process");
    const io::ProcessSummary s =
        io::process_mission(cfg, make_inputs(*o), prior_from(o->calibration, cfg), *out,
                            progress_for(progress, *o, passes_of(cfg, *o)));
    progress.finish();
    auto& r = ctx.report;
    r.add("out", *out);
    r.add("triax_in", static_cast<double>(s.counters.triax_in));
    r.add("triax_used", static_cast<double>(s.counters.triax_used));
    r.add("nav_in", static_cast<double>(s.counters.nav_in));
    r.add("rejected", static_cast<double>(s.counters.triax_in - s.counters.triax_used + s.counters.nav_in - s.counters.nav_used));
    r.add("outputs", static_cast<double>(s.outputs));
    r.add("outputs_flagged", static_cast<double>(s.counters.outputs_flagged));
    r.add("mode", engine::to_string(cfg.engine.mode));
    r.add("filter_kind", engine::to_string(cfg.engine.filter_kind));
    r.add("filter_length_s", cfg.engine.filter_length_s, "s");
    r.add("half_wavelength_m", s.half_wavelength_m, "m");
    r.add("calibration", s.calibration_source);
    r.add("calibration_fit", io::to_string(cfg.calibration.fit));
    if (!s.calibration.is_none()) report_calibration(r, s.calibration);
    for (std::size_t k = 0; k < s.parameter_sources.size(); ++k)
      r.add("source_" + std::string(drift::parameter_name(drift::kAllParameters[k])), s.parameter_sources[k]);
    if (s.horizontal_bias) {  // calibration.horizontal_bias: the in-mission X/Y bias estimate
      const auto& h = *s.horizontal_bias;
      r.add("bx_mgal", 1e5 * h.b_mps2[0], "mGal");
      r.add("bx_sigma_mgal", 1e5 * h.sigma_mps2[0], "mGal");
      r.add("by_mgal", 1e5 * h.b_mps2[1], "mGal");
      r.add("by_sigma_mgal", 1e5 * h.sigma_mps2[1], "mGal");
      r.add("source_bx", h.source[0]);
      r.add("source_by", h.source[1]);
      r.add("horizontal_bias_applied", s.horizontal_bias_applied ? "yes" : "no (prior sigma kept)");
    }
    for (const auto& w : s.calibration.warnings()) std::cerr << "auvgrav process: calibration: " << w << "\n";
    for (const auto& w : s.warnings) std::cerr << "auvgrav process: warning: " << w << "\n";
    // The run's own warnings in --json too, after the calibration's (warning_2, warning_3, …): the count
    // below has always included them.
    for (const auto& w : s.warnings) r.add("warning", w);
    r.add("warnings", static_cast<double>(s.warnings.size() + s.calibration.warnings().size()));
    if (!s.static_periods.empty()) {
      int used = 0;
      for (const auto& p : s.static_periods) used += p.bins > 0 ? 1 : 0;
      r.add("static_periods_found", static_cast<double>(s.static_periods.size()));
      r.add("static_periods_used", static_cast<double>(used));
    }
    r.add("elapsed_s", s.elapsed_s, "s");
    r.add("triax_samples_per_s", s.samples_per_s);
    r.add("summary", (std::filesystem::path(*out) / "summary.txt").string());
  });
}

void add_fit(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<InputOpts>();
  struct FitOpts {
    std::string out, prior, fit;
    bool settling = false, thermal_rate = false, no_thermal = false, no_drift_rate = false;
  };
  auto f = std::make_shared<FitOpts>();
  auto* sub = app.add_subcommand("fit", "Fit the drift + thermal sensor-error model to the tie windows and/or static periods; write a calibration JSON");
  add_input_options(*sub, *o, false);
  sub->add_option("--fit", f->fit,
                  "What to fit to: ties (default, unless the config's calibration.fit says static or ties+static), "
                  "static (detected/declared static periods; b0 is then not observable), ties+static")
      ->check(CLI::IsMember({"ties", "static", "ties+static"}));
  sub->add_option("--prior", f->prior, "Earlier calibration (e.g. a bench fit) whose thermal terms are a prior")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", f->out, "Calibration file to write (JSON)")->required();
  sub->add_flag("--settling", f->settling, "Also fit the exponential settling a·(1 − e^(−t/τ))");
  sub->add_flag("--thermal-rate", f->thermal_rate, "Also fit the dT/dt term");
  sub->add_flag("--no-thermal", f->no_thermal, "Do not fit the linear thermal coefficient");
  sub->add_flag("--no-drift-rate", f->no_drift_rate, "Do not fit the linear drift rate");
  add_json_flag(*sub, ctx.json);
  sub->callback([o, f, &ctx] {
    io::ProcessConfig cfg = make_config(*o);
    if (f->settling) cfg.calibration.settling = true;
    if (f->thermal_rate) cfg.calibration.thermal_rate = true;
    if (f->no_thermal) cfg.calibration.thermal = false;
    if (f->no_drift_rate) cfg.calibration.drift_rate = false;
    using Fit = io::CalibrationPlan::Fit;
    if (f->fit == "ties") cfg.calibration.fit = Fit::kTies;
    else if (f->fit == "static") cfg.calibration.fit = Fit::kStatic;
    else if (f->fit == "ties+static") cfg.calibration.fit = Fit::kTiesStatic;
    else if (cfg.calibration.fit == Fit::kNone) cfg.calibration.fit = Fit::kTies;
    if (cfg.calibration.fit != Fit::kStatic && o->ties.empty())
      throw UsageError("--ties is required for fit " + io::to_string(cfg.calibration.fit) + " (or use --fit static)");
    Progress progress("fit");
    const io::FitReport rep =
        io::fit_mission_calibration(cfg, make_inputs(*o), prior_from(f->prior, cfg), progress_for(progress, *o, 1));
    progress.finish();
    {
      io::StagedFile staged(f->out);  // written whole, then renamed: never a cut calibration under --out
      io::write_calibration(rep.model, staged.path());
      staged.commit();
    }
    ctx.report.add("out", f->out);
    ctx.report.add("fit", io::to_string(cfg.calibration.fit));
    ctx.report.add("ties", static_cast<double>(rep.ties.size()));
    if (cfg.calibration.fit != Fit::kTies) {
      int used = 0;
      for (const auto& p : rep.static_periods) used += p.bins > 0 ? 1 : 0;
      ctx.report.add("static_periods_found", static_cast<double>(rep.static_periods.size()));
      ctx.report.add("static_periods_used", static_cast<double>(used));
      ctx.report.add("static_groups", static_cast<double>(rep.static_groups));
    }
    report_calibration(ctx.report, rep.model);
    for (std::size_t k = 0; k < rep.parameter_sources.size(); ++k)
      ctx.report.add("source_" + std::string(drift::parameter_name(drift::kAllParameters[k])), rep.parameter_sources[k]);
  });
}

void add_evaluate(CLI::App& app, Context& ctx) {
  struct EvalOpts {
    std::string truth, track, summary, errors_out;
    double skip_first_s = 0;
    std::vector<std::string> without;
  };
  auto o = std::make_shared<EvalOpts>();
  auto* sub = app.add_subcommand("evaluate", "Error of a track against the simulator's truth (same low-pass)");
  sub->add_option("--truth", o->truth, "truth.csv from `auvgrav simulate`")->required()->check(CLI::ExistingFile);
  sub->add_option("--track", o->track, "anomaly.csv from `auvgrav process`")->required()->check(CLI::ExistingFile);
  sub->add_option("--summary", o->summary, "The track's summary.json (default: next to the track)");
  sub->add_option("--skip-first-s", o->skip_first_s, "Ignore the first seconds of the mission")->check(finite());
  sub->add_option("--errors-out", o->errors_out, "Write every compared point (time, track, truth, error) to this CSV");
  sub->add_option("--without", o->without,
                  "Error budget: NAME=anomaly.csv of the same mission processed the same way with one error source "
                  "switched off; repeatable. Prints per source the RMS of (track - that track) and the RMS error "
                  "without it, and the root-sum-square of the differences against the total");
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const std::string summary =
        !o->summary.empty() ? o->summary : (std::filesystem::path(o->track).parent_path() / "summary.json").string();
    const io::TrackFilterSpec spec = io::read_filter_spec(summary);
    const io::EvaluationResult r = io::evaluate_track(o->truth, o->track, spec, o->skip_first_s, o->errors_out);
    if (r.matched == 0) throw std::runtime_error("no track point matched a truth output: wrong files?");
    auto& rep = ctx.report;
    const auto& s = r.stats;
    rep.add("matched_points", static_cast<double>(r.matched));
    rep.add("skipped_flagged", static_cast<double>(r.skipped_flagged));
    rep.add("unmatched", static_cast<double>(r.unmatched));
    rep.add("truth_rms_mgal", r.truth_rms_mgal, "mGal");
    rep.add("mean_error_mgal", s.mean, "mGal");
    rep.add("rms_error_mgal", s.rms, "mGal");
    rep.add("std_error_mgal", s.std, "mGal");
    rep.add("max_abs_error_mgal", s.max_abs, "mGal");
    // Drift and coverage: over the unflagged points only (evaluation.hpp); the σ allows for the
    // autocorrelation of the filtered error (AR(1), engine/error_stats.hpp), the _iid one does not.
    rep.add("drift_points", static_cast<double>(s.n_drift));
    rep.add("drift_mgal_per_day", s.drift_per_day, "mGal/day");
    rep.add("drift_sigma_mgal_per_day", s.drift_per_day_sigma, "mGal/day");
    rep.add("drift_sigma_iid_mgal_per_day", s.drift_per_day_sigma_iid, "mGal/day");
    rep.add("residual_lag1_corr", s.residual_lag1_corr);
    rep.add("n_effective", s.n_effective);
    rep.add("rms_detrended_mgal", s.rms_detrended, "mGal");
    rep.add("coverage_points", static_cast<double>(s.n_coverage));
    rep.add("within_1sigma_fraction", s.within_1sigma_fraction);
    rep.add("within_2sigma_fraction", s.within_2sigma_fraction);
    rep.add("sigma_ratio_rms", s.sigma_ratio_rms);
    rep.add("heading_correlated_mgal", s.heading_amplitude, "mGal");
    rep.add("speed_correlated_mgal", s.speed_rms, "mGal");
    rep.add("tilt_leak_points", static_cast<double>(r.tilt_leak_points));
    rep.add("rms_error_without_tilt_leak_mgal", r.rms_error_without_tilt_leak_mgal, "mGal");
    rep.add("max_abs_error_without_tilt_leak_mgal", r.max_abs_error_without_tilt_leak_mgal, "mGal");
    if (!o->without.empty()) {
      std::vector<std::pair<std::string, std::string>> w;
      for (const auto& text : o->without) {
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
          throw UsageError("--without " + text + ": expected NAME=anomaly.csv");
        const std::string name = text.substr(0, eq), file = text.substr(eq + 1);
        if (!std::filesystem::is_regular_file(file))
          throw UsageError("--without " + text + ": '" + file + "' is not a file");
        for (const auto& prev : w)
          if (prev.first == name) throw UsageError("--without: source '" + name + "' given twice");
        w.emplace_back(name, file);
      }
      add_budget(rep, io::error_budget(o->truth, o->track, w, spec, o->skip_first_s));
    }
  });
}

}  // namespace auvgrav::cli
