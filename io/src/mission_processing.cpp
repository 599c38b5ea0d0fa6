#include "auvgrav/io/mission_processing.hpp"

#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/io/binary.hpp"
#include "auvgrav/io/calibration_file.hpp"
#include "auvgrav/io/track_writers.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io {

void feed_pipeline(engine::Pipeline& pipeline, TriaxSource& triax, NavSource& nav, double nav_time_offset_s,
                   const PassProgress& progress) {
  const std::int64_t offset_ns = static_cast<std::int64_t>(std::llround(nav_time_offset_s * 1e9));
  TriaxSample t;
  NavSample n;
  bool have_t = triax.next(t), have_n = nav.next(n);
  std::uint64_t count = 0;
  while (have_t || have_n) {
    // Navigation first when its (triax-clock) time is not later: the pipeline then has the fix
    // that covers the triax epoch as soon as possible, and its queue stays short.
    if (have_n && (!have_t || n.t_ns - offset_ns <= t.t_ns)) {
      pipeline.push_nav(n);
      have_n = nav.next(n);
    } else {
      pipeline.push_triax(t);
      ++count;
      if (progress && (count & 0xFFFF) == 0) progress(t.t_ns, count);
      have_t = triax.next(t);
    }
  }
  pipeline.finish();
  if (progress) progress(0, count);
}

// ------------------------------------------------------------------------------------------ ties

TieObservationCollector::TieObservationCollector(std::vector<GravityTie> ties, const CalibrationPlan& plan,
                                                 engine::FilterKind filter_kind, double filter_length_s)
    : ties_(std::move(ties)), kind_(filter_kind), length_s_(filter_length_s), plan_(plan), n_per_tie_(ties_.size(), 0) {
  std::sort(ties_.begin(), ties_.end(),
            [](const GravityTie& a, const GravityTie& b) { return a.t_start_ns < b.t_start_ns; });
}

void TieObservationCollector::on_epoch(const engine::EpochTerms& e) {
  // Only epochs within one filter length of a tie window need filtering.
  const std::int64_t reach = static_cast<std::int64_t>(length_s_ * 1e9);
  bool near = false;
  for (const auto& t : ties_) near = near || (e.t_ns >= t.t_start_ns - reach && e.t_ns <= t.t_end_ns + reach);
  if (!near) return;
  if (!lp_) {
    if (first_t_ == INT64_MIN) {
      first_t_ = e.t_ns;
      first_ = e;
      return;
    }
    const double dt = seconds_from_ns(e.t_ns - first_t_);
    engine::LowPassConfig lc;
    lc.channels = 3;
    lc.mode = engine::LowPassMode::kZeroPhase;
    lc.output_interval_s = std::min(10.0, plan_.average_s);
    lc.max_gap_s = std::max(5.0, 1.5 * dt);
    lp_ = std::make_unique<engine::LowPassFilter>(
        engine::LowPassDesign(kind_ == engine::FilterKind::kBoxcar ? engine::LowPassKind::kBoxcar
                                                                   : engine::LowPassKind::kBlackman,
                              length_s_, dt),
        lc);
    const double v0[3] = {first_.gravity_at_sensor_mps2(), first_.temp_degC, first_.dtemp_dt_Kps};
    lp_->push(first_.t_ns, v0);
  }
  const double v[3] = {e.gravity_at_sensor_mps2(), e.temp_degC, e.dtemp_dt_Kps};
  lp_->push(e.t_ns, v);
  engine::LowPassOutput o;
  while (lp_->pop(o)) on_filtered(o.t_ns, o.values[0], o.values[1], o.values[2]);
}

void TieObservationCollector::on_filtered(std::int64_t t_ns, double g, double temp, double dtemp) {
  const std::int64_t margin = static_cast<std::int64_t>(plan_.tie_margin_s * 1e9);
  const std::int64_t half = static_cast<std::int64_t>(0.5 * length_s_ * 1e9);
  engine::EpochTerms e;
  e.t_ns = t_ns;
  e.temp_degC = temp;
  e.dtemp_dt_Kps = dtemp;
  int tie = -1;
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    if (t_ns - half >= ties_[i].t_start_ns + margin && t_ns + half <= ties_[i].t_end_ns - margin) {
      tie = static_cast<int>(i);
      break;
    }
  }
  if (tie < 0) {
    if (bin_.n > 0) close_bin();
    return;
  }
  const std::int64_t bin_ns = static_cast<std::int64_t>(plan_.average_s * 1e9);
  if (bin_.n > 0 && (bin_.tie != tie || e.t_ns - bin_.start_ns >= bin_ns)) close_bin();
  if (bin_.n == 0) {
    bin_.tie = tie;
    bin_.start_ns = e.t_ns;
  }
  ++n_per_tie_[static_cast<std::size_t>(tie)];
  const double err = g - ties_[static_cast<std::size_t>(tie)].g_mps2;
  bin_.sum_err += err;
  bin_.sum_err2 += err * err;
  bin_.sum_t += seconds_from_ns(e.t_ns - bin_.start_ns);
  bin_.sum_temp += e.temp_degC;
  bin_.sum_dtemp += e.dtemp_dt_Kps;
  ++bin_.n;
}

void TieObservationCollector::close_bin() {
  // Only full bins (at least 90 % of the nominal count is not known here; require ≥ 2 epochs).
  if (bin_.n >= 2) {
    const double n = static_cast<double>(bin_.n);
    const double mean = bin_.sum_err / n;
    const double var = std::max(0.0, bin_.sum_err2 / n - mean * mean) * n / (n - 1.0);
    bins_.push_back({bin_.tie, bin_.start_ns + static_cast<std::int64_t>(std::llround(bin_.sum_t / n * 1e9)), mean,
                     bin_.sum_temp / n, bin_.sum_dtemp / n, std::sqrt(var / n)});
  }
  bin_ = Bin{};
}

std::vector<drift::CalibrationObservation> TieObservationCollector::finish() {
  if (lp_) {
    lp_->flush();
    engine::LowPassOutput o;
    while (lp_->pop(o)) on_filtered(o.t_ns, o.values[0], o.values[1], o.values[2]);
  }
  if (bin_.n > 0) close_bin();
  // Noise per bin from successive differences (robust: 1.4826·MAD / √2), over all ties.
  std::vector<double> diffs;
  for (std::size_t i = 1; i < bins_.size(); ++i)
    if (bins_[i].tie == bins_[i - 1].tie) diffs.push_back(bins_[i].err - bins_[i - 1].err);
  double sigma = 0;
  if (diffs.size() >= 3) {
    std::vector<double> d = diffs;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    const double med = d[d.size() / 2];
    for (auto& x : d) x = std::abs(x - med);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    sigma = 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
  }
  // Floor: the configured sensor white noise through a bin average, σ = S/√(2·T) (one-sided density);
  // with fewer than three bins there is no scatter to measure and the floor is the σ.
  sigma = std::max(sigma, std::max(noise_floor_mps2_, 1e-9));
  std::vector<drift::CalibrationObservation> out;
  out.reserve(bins_.size());
  for (const auto& b : bins_) {
    drift::CalibrationObservation o;
    o.t_ns = b.t_ns;
    o.temp_degC = b.temp;
    o.dtemp_dt_Kps = b.dtemp;
    o.error_mps2 = b.err;
    o.sigma_mps2 = std::max(sigma, b.sigma_within);
    o.source = drift::CalibrationObservation::Source::kTie;
    out.push_back(o);
  }
  return out;
}

// ------------------------------------------------------------------------------------------ passes

namespace {

engine::EngineConfig engine_config(const ProcessConfig& c, const std::optional<engine::TimeOffsetEstimate>& off) {
  engine::EngineConfig e = c.engine;
  if (off && off->reliable) e.nav_time_offset_s = off->offset_s;
  return e;
}

drift::FitOptions fit_options(const CalibrationPlan& plan, const std::optional<drift::CalibrationModel>& prior) {
  drift::FitOptions o;
  o.drift_rate = plan.drift_rate;
  o.thermal = plan.thermal;
  o.thermal_rate = plan.thermal_rate;
  o.settling = plan.settling;
  if (prior && !prior->is_none()) {
    o.thermal_prior = *prior;
    o.t_ref_degC = prior->t_ref_degC();
  }
  return o;
}

}  // namespace

engine::TimeOffsetEstimate estimate_offset(const ProcessConfig& config, const MissionInputs& inputs, double window_s) {
  auto triax = open_mission_triax(inputs);
  auto nav = open_mission_nav(inputs);
  std::vector<TriaxSample> ts;
  std::vector<NavSample> ns;
  TriaxSample t;
  NavSample n;
  const std::int64_t window_ns = static_cast<std::int64_t>(window_s * 1e9);
  while (triax->next(t)) {
    if (!ts.empty() && t.t_ns - ts.front().t_ns > window_ns) break;
    if (std::isfinite(t.v_mps2)) ts.push_back(t);
  }
  while (nav->next(n)) {
    if (!ns.empty() && n.t_ns - ns.front().t_ns > window_ns + 2 * static_cast<std::int64_t>(config.engine.max_time_offset_s * 1e9)) break;
    if (std::isfinite(n.depth_m)) ns.push_back(n);
  }
  return engine::estimate_time_offset(ts, ns, config.engine.max_time_offset_s, config.engine.iir_corner_hz);
}

namespace {

// Pass 1's navigation, written to the NavCache file as it is read.
class CachingNavSource final : public NavSource {
 public:
  CachingNavSource(NavSource& src, const std::string& path) : src_(src), out_(path, BinaryRecordType::kNav) {}
  bool next(NavSample& s) override {
    if (!src_.next(s)) return false;
    out_.write(s);
    return true;
  }
  const ReaderStats& stats() const override { return src_.stats(); }
  void close() { out_.close(); }

 private:
  NavSource& src_;
  BinaryWriter out_;
};

}  // namespace

FitReport fit_from_ties(const ProcessConfig& config, const MissionInputs& inputs,
                        const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress,
                        NavCache* nav_cache) {
  if (inputs.ties.empty()) throw std::runtime_error("calibration.fit = ties needs a ties file (--ties)");
  FitReport rep;
  rep.ties = read_ties(inputs.ties);
  if (rep.ties.empty()) throw std::runtime_error("'" + inputs.ties + "' has no ties: nothing to fit the drift to");
  std::optional<engine::TimeOffsetEstimate> off;
  if (config.engine.estimate_time_offset) off = estimate_offset(config, inputs);
  TieObservationCollector collector(rep.ties, config.calibration, config.engine.filter_kind,
                                    config.engine.filter_length_s);
  collector.set_noise_floor(config.engine.sensor_white_mps2_per_rthz / std::sqrt(2.0 * config.calibration.average_s));
  const engine::EngineConfig ec = engine_config(config, off);
  engine::Pipeline pipeline(ec, drift::CalibrationModel::none(), {},
                            [&](const engine::EpochTerms& e) { collector.on_epoch(e); });
  // Light pass: the collector only needs the epochs (sensor time − the IIR delay) near the tie windows;
  // the pipeline processes the triax epochs of [tie start − one output-filter length − 180 s, tie end +
  // one filter length + 60 s] only (the tie margin is not subtracted; 180 s ≥ the 60 s dT/dt history).
  // The navigation is fed in full (the IIR chain, the first fix), so these epochs are bit for bit those
  // of a full run (for triax times that increase into each window). The triax reader passes over the
  // lines outside the windows after parsing their time only (csv_reader.hpp; pass 2 reads, validates
  // and reports every line). AUVGRAV_FULL_TIE_PASS=1: read and process all.
  TimeWindows triax_windows;
  if (!std::getenv("AUVGRAV_FULL_TIE_PASS")) {
    const double delay_s = ec.iir_corner_hz > 0 ? 5.0 / (2.0 * kPi * ec.iir_corner_hz) : 0.0;
    const auto delay_ns = static_cast<std::int64_t>(std::llround(delay_s * 1e9));
    const auto reach_ns = static_cast<std::int64_t>(std::ceil(std::max(0.0, ec.filter_length_s) * 1e9));
    std::vector<std::pair<std::int64_t, std::int64_t>> windows;
    for (const auto& t : rep.ties) {
      windows.emplace_back(t.t_start_ns - reach_ns + delay_ns - 180 * kNsPerSecond,
                           t.t_end_ns + reach_ns + delay_ns + 60 * kNsPerSecond);
    }
    triax_windows = windows;
    pipeline.restrict_to_windows(std::move(windows));
  }
  auto triax = open_mission_triax(inputs);
  if (!triax_windows.empty()) triax->restrict_to_windows(std::move(triax_windows));
  auto nav = open_mission_nav(inputs);
  if (nav_cache) {
    nav_cache->written = false;
    CachingNavSource caching(*nav, nav_cache->path);
    feed_pipeline(pipeline, *triax, caching, ec.nav_time_offset_s, progress);
    caching.close();
    nav_cache->stats = nav->stats();
    nav_cache->written = true;
  } else {
    feed_pipeline(pipeline, *triax, *nav, ec.nav_time_offset_s, progress);
  }
  rep.counters = pipeline.counters();
  rep.observations = collector.finish();
  if (rep.observations.empty()) {
    throw std::runtime_error("no processed epochs fall inside the tie windows of '" + inputs.ties +
                             "' (check the tie times against the data, and calibration.tie_margin_s)");
  }
  drift::FitOptions opts = fit_options(config.calibration, prior);
  std::ostringstream used;
  used << rep.observations.size() << " bins of " << config.calibration.average_s << " s in " << rep.ties.size()
       << " tie window(s) of " << inputs.ties;
  if (prior && !prior->is_none()) used << "; thermal prior from an earlier calibration";
  opts.data_used = used.str();
  drift::CalibrationModel fitted = drift::fit_calibration(rep.observations, opts);
  // The tie values' own uncertainty (common to the bins of a tie) enters b0 (see the header).
  drift::CalibrationModel::Contents c = fitted.contents();
  double tie_var = 0;
  for (const auto& t : rep.ties) tie_var += t.sigma_mps2 * t.sigma_mps2;
  tie_var /= static_cast<double>(rep.ties.size() * rep.ties.size());
  const int ib0 = static_cast<int>(drift::Parameter::kB0);
  if (c.parameters[static_cast<std::size_t>(ib0)].estimated && tie_var > 0) {
    c.covariance(ib0, ib0) += tie_var;
    c.warnings.push_back("b0 variance includes the tie values' own uncertainty (" +
                         std::to_string(mgal_from_mps2(std::sqrt(tie_var))) + " mGal)");
  }
  rep.model = drift::CalibrationModel(c);
  return rep;
}

ProcessSummary process_mission(const ProcessConfig& config, const MissionInputs& inputs,
                               const std::optional<drift::CalibrationModel>& prior, const std::string& out_dir,
                               const PassProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  ProcessSummary sum;
  sum.config = config;
  sum.inputs = inputs;
  sum.out_dir = out_dir;
  std::filesystem::create_directories(out_dir);
  if (config.engine.estimate_time_offset) sum.time_offset = estimate_offset(config, inputs);

  // Pass 1 keeps the navigation it parsed for pass 2 when it comes from CSV (parsing is most of the
  // cost of a nav line; the binary copy reads back ~15x faster, bit for bit). AUVGRAV_NO_NAV_CACHE=1: not.
  struct CacheFile {
    NavCache cache;
    ~CacheFile() {
      std::error_code ec;
      if (!cache.path.empty()) std::filesystem::remove(cache.path, ec);
    }
  } nav_cache;
  if (inputs.record.empty() && !inputs.nav.empty() && !is_binary_file(inputs.nav.front()) &&
      !std::getenv("AUVGRAV_NO_NAV_CACHE")) {
    nav_cache.cache.path = (std::filesystem::path(out_dir) / ".nav_pass1.auvgrav1").string();
  }

  // Calibration: fitted to the ties (pass 1), or the prior as it is, or none.
  if (config.calibration.fit == CalibrationPlan::Fit::kTies && !inputs.ties.empty()) {
    FitReport rep = fit_from_ties(config, inputs, prior, progress, nav_cache.cache.path.empty() ? nullptr : &nav_cache.cache);
    sum.calibration = rep.model;
    sum.calibration_source = "fitted to " + std::to_string(rep.ties.size()) + " tie(s) (" +
                             std::to_string(rep.observations.size()) + " bins)" +
                             (prior && !prior->is_none() ? ", thermal prior from the given calibration" : "");
    write_calibration(sum.calibration, (std::filesystem::path(out_dir) / "calibration.json").string());
  } else if (config.calibration.fit == CalibrationPlan::Fit::kTies && inputs.ties.empty() && !(prior && !prior->is_none())) {
    throw std::runtime_error("calibration.fit = ties but no ties file was given (--ties), and no calibration "
                             "(--calibration) either; give one, or set calibration.fit: none");
  } else if (prior && !prior->is_none()) {
    sum.calibration = *prior;
    sum.calibration_source = "given calibration file";
  } else {
    sum.calibration_source = "none";
  }

  // Pass 2: the track.
  const engine::EngineConfig ec = engine_config(config, sum.time_offset);
  TrackWriterSet writers(out_dir);
  std::vector<double> speeds;
  engine::Pipeline pipeline(ec, sum.calibration, [&](const engine::TrackPoint& p) {
    writers.write(p);
    if (p.speed_mps > 0.05 && speeds.size() < 100000) speeds.push_back(p.speed_mps);
  });
  auto triax = open_mission_triax(inputs);
  const bool cached = nav_cache.cache.written;
  std::unique_ptr<NavSource> nav;
  if (cached) {
    nav = std::make_unique<BinaryNavReader>(std::vector<std::string>{nav_cache.cache.path});
  } else {
    nav = open_mission_nav(inputs);
  }
  feed_pipeline(pipeline, *triax, *nav, ec.nav_time_offset_s, progress);
  writers.close();
  sum.counters = pipeline.counters();
  sum.triax_reader = triax->stats();
  sum.nav_reader = cached ? nav_cache.cache.stats : nav->stats();
  sum.outputs = writers.points();
  sum.filter_taps = pipeline.filter_taps();
  sum.filter_delay_s = pipeline.filter_delay_s();
  if (sum.filter_taps > 0) {
    const double dt = pipeline.filter_length_s() / sum.filter_taps;
    const engine::LowPassDesign d(ec.filter_kind == engine::FilterKind::kBoxcar ? engine::LowPassKind::kBoxcar
                                                                               : engine::LowPassKind::kBlackman,
                                  ec.filter_length_s, dt);
    sum.filter_cutoff_3db_hz = d.cutoff_3db_hz();
  }
  if (!speeds.empty()) {
    std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
    sum.median_speed_mps = speeds[speeds.size() / 2];
  }
  sum.half_wavelength_m = sum.median_speed_mps * pipeline.filter_length_s() / 2.0;
  sum.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.samples_per_s = sum.elapsed_s > 0 ? static_cast<double>(sum.counters.triax_in) / sum.elapsed_s : 0.0;
  write_summary_json(sum, (std::filesystem::path(out_dir) / "summary.json").string());
  std::ofstream txt((std::filesystem::path(out_dir) / "summary.txt").string());
  write_summary_text(sum, txt);
  return sum;
}

// ------------------------------------------------------------------------------------------ summary

namespace {

nlohmann::ordered_json reader_json(const ReaderStats& r) {
  nlohmann::ordered_json j;
  j["lines_read"] = r.lines_read;
  j["samples"] = r.samples;
  nlohmann::ordered_json bad = nlohmann::ordered_json::object();
  for (int i = 0; i < kBadLineReasons; ++i)
    if (r.bad[static_cast<std::size_t>(i)] > 0) bad[to_string(static_cast<BadLine>(i))] = r.bad[static_cast<std::size_t>(i)];
  j["bad_lines"] = bad;
  j["messages"] = r.messages;
  return j;
}

nlohmann::ordered_json calibration_json(const drift::CalibrationModel& m) {
  nlohmann::ordered_json j;
  for (auto p : drift::kAllParameters) {
    const auto e = m.parameter(p);
    const bool is_tau = p == drift::Parameter::kTau;
    const double scale = is_tau ? 1.0 : kMgalPerMps2;
    std::string unit = is_tau ? "day" : std::string(drift::parameter_unit(p));
    if (!is_tau) unit.replace(0, 5, "mGal");
    j[std::string(drift::parameter_name(p))] = {{"value", e.value * scale}, {"sigma", e.sigma * scale},
                                                 {"estimated", e.estimated}, {"unit", unit}};
  }
  j["t_ref_degC"] = m.t_ref_degC();
  j["residual_rms_mgal"] = mgal_from_mps2(m.residual_rms_mps2());
  j["n_observations"] = m.n_observations();
  j["warnings"] = m.warnings();
  return j;
}

}  // namespace

void write_summary_json(const ProcessSummary& s, const std::string& path) {
  nlohmann::ordered_json j;
  j["auvgrav_version"] = AUVGRAV_VERSION;
  j["inputs"] = {{"triax", s.inputs.triax}, {"nav", s.inputs.nav}, {"ties", s.inputs.ties}};
  const auto& c = s.counters;
  nlohmann::ordered_json rej = nlohmann::ordered_json::object();
  for (int i = 0; i < static_cast<int>(engine::Reject::kCount); ++i)
    rej[engine::to_string(static_cast<engine::Reject>(i))] = c.rejected[static_cast<std::size_t>(i)];
  j["samples"] = {{"triax_in", c.triax_in}, {"triax_used", c.triax_used}, {"nav_in", c.nav_in},
                  {"nav_used", c.nav_used},   {"rejected", rej},           {"triax_gaps", c.triax_gaps},
                  {"nav_gaps", c.nav_gaps}};
  j["readers"] = {{"triax", reader_json(s.triax_reader)}, {"nav", reader_json(s.nav_reader)}};
  const auto& e = s.config.engine;
  j["engine"] = {{"mode", engine::to_string(e.mode)},
                 {"iir_corner_hz", e.iir_corner_hz},
                 {"nav_time_offset_s", s.time_offset && s.time_offset->reliable ? s.time_offset->offset_s : e.nav_time_offset_s},
                 {"tide", e.tide},
                 {"water_density_kgm3", e.water_density_kgm3},
                 {"geoid_height_m", e.geoid_height_m}};
  if (s.time_offset) {
    j["time_offset_estimate"] = {{"offset_s", s.time_offset->offset_s},
                                 {"correlation", s.time_offset->correlation},
                                 {"reliable", s.time_offset->reliable},
                                 {"message", s.time_offset->message}};
  }
  j["filter"] = {{"kind", engine::to_string(e.filter_kind)},
                 {"length_s", e.filter_length_s},
                 {"mode", engine::to_string(e.filter_mode)},
                 {"output_interval_s", e.output_interval_s},
                 {"taps", s.filter_taps},
                 {"delay_s", s.filter_delay_s},
                 {"cutoff_3db_hz", s.filter_cutoff_3db_hz},
                 {"median_speed_mps", s.median_speed_mps},
                 {"half_wavelength_m", s.half_wavelength_m}};
  j["calibration"] = calibration_json(s.calibration);
  j["calibration"]["source"] = s.calibration_source;
  j["outputs"] = {{"points", s.outputs}, {"flagged", c.outputs_flagged}};
  j["performance"] = {{"elapsed_s", s.elapsed_s}, {"triax_samples_per_s", s.samples_per_s}};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << j.dump(2) << '\n';
}

void write_summary_text(const ProcessSummary& s, std::ostream& out) {
  const auto& c = s.counters;
  out << "auvgrav process — run summary\n";
  out << "  triax samples    in " << c.triax_in << ", used " << c.triax_used << "\n";
  out << "  nav samples      in " << c.nav_in << ", used " << c.nav_used << "\n";
  for (int i = 0; i < static_cast<int>(engine::Reject::kCount); ++i) {
    const auto n = c.rejected[static_cast<std::size_t>(i)];
    if (n > 0) out << "  rejected         " << engine::to_string(static_cast<engine::Reject>(i)) << ": " << n << "\n";
  }
  for (const auto* r : {&s.triax_reader, &s.nav_reader}) {
    for (int i = 0; i < kBadLineReasons; ++i) {
      const auto n = r->bad[static_cast<std::size_t>(i)];
      if (n > 0) out << "  bad input lines  " << (r == &s.triax_reader ? "triax " : "nav ") << to_string(static_cast<BadLine>(i)) << ": " << n << "\n";
    }
    for (const auto& m : r->messages) out << "                   " << m << "\n";
  }
  if (c.triax_gaps + c.nav_gaps > 0) out << "  gaps             triax " << c.triax_gaps << ", nav " << c.nav_gaps << "\n";
  if (s.time_offset)
    out << "  time offset      " << s.time_offset->offset_s << " s (correlation " << s.time_offset->correlation
        << (s.time_offset->reliable ? "" : ", NOT reliable: " + s.time_offset->message) << ")\n";
  out << "  mode             " << engine::to_string(s.config.engine.mode) << "\n";
  out << "  filter           " << engine::to_string(s.config.engine.filter_kind) << " " << s.config.engine.filter_length_s
      << " s, " << s.filter_taps << " taps, " << engine::to_string(s.config.engine.filter_mode) << ", −3 dB at "
      << s.filter_cutoff_3db_hz << " Hz, delay " << s.filter_delay_s << " s\n";
  out << "  resolution       " << s.half_wavelength_m << " m half-wavelength at " << s.median_speed_mps << " m/s\n";
  out << "  calibration      " << s.calibration_source << "\n";
  for (auto p : drift::kAllParameters) {
    const auto e = s.calibration.parameter(p);
    if (!e.estimated) continue;
    const bool tau = p == drift::Parameter::kTau;
    std::string unit = tau ? "day" : std::string(drift::parameter_unit(p));
    if (!tau) unit.replace(0, 5, "mGal");
    out << "                   " << drift::parameter_name(p) << " = " << (tau ? e.value : mgal_from_mps2(e.value)) << " ± "
        << (tau ? e.sigma : mgal_from_mps2(e.sigma)) << " " << unit << "\n";
  }
  for (const auto& w : s.calibration.warnings()) out << "  warning          " << w << "\n";
  out << "  outputs          " << s.outputs << " points (" << c.outputs_flagged << " flagged)\n";
  out << "  time             " << s.elapsed_s << " s (" << s.samples_per_s << " triax samples/s)\n";
}

}  // namespace auvgrav::io
