#include "auvgrav/io/mission/scenario_run.hpp"
#include "csv_table.hpp"

#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/formats/tumble_file.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/mission/evaluation.hpp"
#include "auvgrav/io/formats/mission_files.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/frames.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tilt.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "auvgrav/scenarios/threaded_sink.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io {
namespace fs = std::filesystem;

bool ScenarioRunResult::all_pass() const {
  return std::all_of(metrics.begin(), metrics.end(), [](const MetricResult& m) { return m.pass; });
}

void fill_installation(ProcessConfig& c, const scenarios::Scenario& sc) {
  const scenarios::Sensor& s = sc.sensor;
  auto& e = c.engine;
  if (!c.was_set("mount_pitch_deg")) e.mount_pitch_deg = s.mount_enabled ? s.mount_pitch_deg : 0.0;
  if (!c.was_set("mount_roll_deg")) e.mount_roll_deg = s.mount_enabled ? s.mount_roll_deg : 0.0;
  if (!c.was_set("mount_yaw_deg")) e.mount_yaw_deg = s.mount_enabled ? s.mount_yaw_deg : 0.0;
  if (!c.was_set("mount_sigma_deg")) e.mount_sigma_deg = 0.0;  // the angles are the simulator's own
  if (!c.was_set("lever_arm_m"))
    for (int i = 0; i < 3; ++i) e.lever_arm_m[i] = s.lever_arm_m[i];
  if (!c.was_set("iir_corner_hz")) e.iir_corner_hz = s.iir_enabled ? s.iir_corner_hz : 0.0;
  if (!c.was_set("full_scale_g")) e.full_scale_g = s.full_scale_g;
  // The navigation's stated pitch/roll accuracy: the simulator's own bias σ (its draw stays unknown).
  const scenarios::Navigation& nv = sc.navigation;
  if (!c.was_set("noise.attitude_bias_deg"))
    e.attitude_bias_deg = nv.errors_enabled ? std::abs(nv.pitch_roll_bias_deg) : 0.0;  // a signed σ (simulator)
}

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct SimOutcome {
  scenarios::SimulationStats stats;
};

// `record`, when given, is what the resolved file says instead of `sf` (the same scenario, with its prior
// named as the run simulated it).
// Where a mission's resolved file (DIR/sim/scenario.resolved.yaml) finds its prior's (DIR/prior/sim/…).
constexpr const char* kPriorRecord = "../prior/sim/scenario.resolved.yaml";

SimOutcome simulate_to(const ScenarioFile& sf, const std::string& dir, const ScenarioFile* record = nullptr) {
  fs::create_directories(dir);
  {
    std::ofstream f(fs::path(dir) / "scenario.resolved.yaml");
    write_resolved_scenario(record ? *record : sf, f);
  }
  scenarios::Simulator sim(sf.scenario);
  MissionCsvWriter writer(dir);
  SimOutcome o;
  {
    // The simulation and the nav rows on this thread, the triax and truth rows on a second.
    scenarios::ThreadedSink threaded(writer, 4096, 4, /*nav_on_caller=*/true);
    o.stats = sim.run(threaded);
    threaded.finish();
  }
  writer.close();
  return o;
}

MissionInputs inputs_of(const std::string& dir) {
  MissionInputs in;
  in.triax = {(fs::path(dir) / "triax.csv").string()};
  in.nav = {(fs::path(dir) / "nav.csv").string()};
  in.ties = (fs::path(dir) / "ties.csv").string();
  return in;
}

// The calibration a prior scenario yields: simulate it (into out_dir/sim, with its own resolved file)
// and fit its ties (no track written). The prior scenario is the same instrument: `--set sensor.…` and
// `--seed` overrides apply to it too (so that an error budget that switches a sensor error off switches it
// off on the bench as well). `overrides` are the run's.
drift::CalibrationModel prior_calibration(const std::string& path, const std::string& out_dir,
                                          const ScenarioRunOptions& opt, const std::vector<std::string>& overrides) {
  std::vector<std::string> sensor_overrides;
  for (const auto& o : overrides)
    if (o.rfind("sensor.", 0) == 0 || o.rfind("seed=", 0) == 0) sensor_overrides.push_back(o);
  const ScenarioFile sf = load_scenario_file(path, sensor_overrides);
  if (opt.status) opt.status("prior scenario " + sf.scenario.name + ": simulate");
  simulate_to(sf, (fs::path(out_dir) / "sim").string());
  ProcessConfig cfg = sf.process;
  fill_installation(cfg, sf.scenario);
  if (!opt.tumble_file.empty())
    apply_tumble_calibration(cfg.engine, read_tumble_calibration(opt.tumble_file), opt.tumble_change_mps2);
  if (opt.status) opt.status("prior scenario " + sf.scenario.name + ": fit");
  const FitReport rep = fit_from_ties(cfg, inputs_of((fs::path(out_dir) / "sim").string()), std::nullopt);
  write_calibration(rep.model, (fs::path(out_dir) / "calibration.json").string());
  return rep.model;
}

// Rows of truth.csv / triax.csv we need for the tilt and gravity-vector metrics (whole rows, generic).
struct Row {
  std::int64_t t_ns;
  std::vector<double> v;
};
template <typename F>
void scan_csv(const std::string& path, const std::vector<std::string>& cols, F&& f) {
  std::vector<std::string> wanted{"time"};
  wanted.insert(wanted.end(), cols.begin(), cols.end());
  detail::Table table(path, wanted);
  std::vector<double> values;
  Row r;
  r.v.resize(cols.size());
  while (table.next(values, r.t_ns)) {
    for (std::size_t k = 0; k < cols.size(); ++k) r.v[k] = values[k + 1];
    f(r);
  }
}

double tilt_error_rad(const ScenarioFile& sf, const std::string& sim_dir) {
  // Mean reading over the first and the last hour of the triax output; the true sensor-frame
  // direction of the plumb line from the truth attitude and the mount (sim convention: f_s = R_mountᵀ
  // C_b_nᵀ f_n, f_n ≈ |f| ẑ at rest).
  std::vector<Row> triax, truth;
  scan_csv((fs::path(sim_dir) / "triax.csv").string(), {"ax_mps2", "ay_mps2", "az_mps2"},
           [&](const Row& r) { triax.push_back(r); });
  scan_csv((fs::path(sim_dir) / "truth.csv").string(), {"heading_deg", "pitch_deg", "roll_deg", "f_true_mps2"},
           [&](const Row& r) { truth.push_back(r); });
  if (triax.size() < 4 || truth.size() != triax.size()) throw std::runtime_error("tilt metric: too few samples");
  const std::int64_t hour = 3600LL * kNsPerSecond;
  const auto& sn = sf.scenario.sensor;
  const Eigen::Matrix3d R = sn.mount_enabled ? models::alignment_matrix(rad_from_deg(sn.mount_pitch_deg),
                                                                        rad_from_deg(sn.mount_roll_deg),
                                                                        rad_from_deg(sn.mount_yaw_deg))
                                             : Eigen::Matrix3d::Identity();
  auto mean_of = [&](bool first, Eigen::Vector3d& meas, Eigen::Vector3d& tru) {
    meas.setZero();
    tru.setZero();
    int n = 0;
    const std::int64_t t_edge = first ? triax.front().t_ns + hour : triax.back().t_ns - hour;
    for (std::size_t i = 0; i < triax.size(); ++i) {
      if (first ? triax[i].t_ns > t_edge : triax[i].t_ns < t_edge) continue;
      meas += Eigen::Vector3d(triax[i].v[0], triax[i].v[1], triax[i].v[2]);
      const auto& t = truth[i].v;
      const Eigen::Matrix3d C = models::body_to_enu(rad_from_deg(t[0]), rad_from_deg(t[1]), rad_from_deg(t[2]));
      tru += R.transpose() * C.transpose() * Eigen::Vector3d(0, 0, t[3]);
      ++n;
    }
    meas /= n;
    tru /= n;
  };
  Eigen::Vector3d m0, t0, m1, t1;
  mean_of(true, m0, t0);
  mean_of(false, m1, t1);
  // Drift correction as the seed's ("9.77683 (Drift Corrected)"): the gravity vector is invariant, so a
  // change of V is drift, attributed to the near-vertical Z axis: ΔAZ = ΔV·V/AZ (first order).
  const double dV = m1.norm() - m0.norm();
  m1.z() -= dV * m1.norm() / m1.z();
  const auto a = models::tilt_change(m0, m1), b = models::tilt_change(t0, t1);
  return std::max({std::abs(a.dtheta_x_rad - b.dtheta_x_rad), std::abs(a.dtheta_y_rad - b.dtheta_y_rad),
                   std::abs(a.dtheta_z_rad - b.dtheta_z_rad), std::abs(a.dtheta_hp_rad - b.dtheta_hp_rad)});
}

double gravity_vector_change_mgal(const ScenarioFile& sf, const std::string& sim_dir) {
  const auto& sh = sf.scenario.shaking;
  if (!sh.enabled) throw std::runtime_error("gravity_vector_change_mgal needs shaking.enabled");
  std::int64_t t_start = 0;
  bool first = true;
  double sv0 = 0, sv1 = 0, sg0 = 0, sg1 = 0;
  int n0 = 0, n1 = 0;
  std::vector<Row> truth;
  scan_csv((fs::path(sim_dir) / "truth.csv").string(), {"g_true_mgal"}, [&](const Row& r) { truth.push_back(r); });
  std::size_t i = 0;
  scan_csv((fs::path(sim_dir) / "triax.csv").string(), {"v_mps2"}, [&](const Row& r) {
    if (first) {
      t_start = r.t_ns;
      first = false;
    }
    const double t = seconds_from_ns(r.t_ns - t_start);
    const double g = truth.at(i++).v[0];
    if (t >= sh.start_s - 300 && t < sh.start_s - 10) {
      sv0 += r.v[0];
      sg0 += g;
      ++n0;
    } else if (t >= sh.start_s + sh.duration_s + 60 && t < sh.start_s + sh.duration_s + 360) {
      sv1 += r.v[0];
      sg1 += g;
      ++n1;
    }
  });
  if (n0 < 10 || n1 < 10) throw std::runtime_error("gravity_vector_change_mgal: the mission must cover 5 min before and 6 min after the shaking");
  return std::abs(mgal_from_mps2(sv1 / n1 - sv0 / n0) - (sg1 / n1 - sg0 / n0));
}

}  // namespace

ScenarioRunResult run_scenario(const std::string& path, const std::string& out_dir, const ScenarioRunOptions& opt) {
  const ScenarioFile sf = load_scenario_file(path, opt.overrides);
  ScenarioRunResult res;
  res.name = sf.scenario.name;
  res.out_dir = out_dir;
  const std::string sim_dir = (fs::path(out_dir) / "sim").string();
  const std::string track_dir = (fs::path(out_dir) / "track").string();

  bool need_track = opt.force_track;
  for (const auto& e : sf.scenario.expect)
    if (e.metric != "tilt_error_rad" && e.metric != "gravity_vector_change_mgal") need_track = true;
  // The prior scenario as this run simulates it (with the run's seed and sensor overrides) is recorded
  // in DIR/prior/sim/scenario.resolved.yaml; the mission's resolved file names that one, relative to its
  // own folder, so that running the resolved file repeats the run exactly.
  const bool prior_run = need_track && !sf.process.calibration.prior_scenario.empty();
  ScenarioFile record = sf;
  if (prior_run) record.process.calibration.prior_scenario = kPriorRecord;

  if (opt.status) opt.status("simulate " + sf.scenario.name);
  double t = now_s();
  const SimOutcome sim = simulate_to(sf, sim_dir, &record);
  res.simulate_s = now_s() - t;
  res.triax_samples = static_cast<std::uint64_t>(sim.stats.triax_samples);
  res.clipped_samples = static_cast<std::uint64_t>(sim.stats.clipped_samples);
  res.b1_change_since_bench_mgal_per_day = sim.stats.b1_change_mgal_per_day;
  res.settling_change_since_bench_mgal = sim.stats.settling_change_mgal;

  ProcessConfig cfg = sf.process;
  fill_installation(cfg, sf.scenario);
  if (!opt.tumble_file.empty())
    apply_tumble_calibration(cfg.engine, read_tumble_calibration(opt.tumble_file), opt.tumble_change_mps2);
  res.mode = engine::to_string(cfg.engine.mode);

  std::optional<EvaluationResult> ev;
  if (need_track) {
    std::optional<drift::CalibrationModel> prior;
    if (prior_run) {
      prior = prior_calibration(cfg.calibration.prior_scenario, (fs::path(out_dir) / "prior").string(), opt,
                                opt.overrides);
    } else if (!cfg.calibration.prior_file.empty()) {
      prior = read_calibration(cfg.calibration.prior_file);
    }
    if (opt.status) opt.status("process " + sf.scenario.name + " (" + res.mode + ")");
    t = now_s();
    MissionInputs in = inputs_of(sim_dir);
    const ProcessSummary ps = process_mission(cfg, in, prior, track_dir);
    res.process_s = now_s() - t;
    res.outputs = ps.outputs;
    if (opt.status) opt.status("evaluate " + sf.scenario.name);
    t = now_s();
    TrackFilterSpec spec;
    spec.kind = cfg.engine.filter_kind;
    spec.length_s = cfg.engine.filter_length_s;
    spec.mode = cfg.engine.filter_mode;
    spec.output_interval_s = cfg.engine.output_interval_s;
    ev = evaluate_track((fs::path(sim_dir) / "truth.csv").string(), (fs::path(track_dir) / "anomaly.csv").string(),
                        spec);
    res.evaluate_s = now_s() - t;
    if (ev->matched == 0) throw std::runtime_error("evaluation matched no track point against the truth");
  }
  for (const auto& e : sf.scenario.expect) {
    MetricResult m;
    m.metric = e.metric;
    m.max = e.max;
    m.min = e.min;
    if (e.metric == "rms_error_mgal") m.value = ev->stats.rms;
    else if (e.metric == "max_abs_error_mgal") m.value = ev->stats.max_abs;
    else if (e.metric == "mean_error_mgal") m.value = std::abs(ev->stats.mean);
    else if (e.metric == "drift_mgal_per_day") m.value = std::abs(ev->stats.drift_per_day);
    else if (e.metric == "drift_sigma_mgal_per_day") m.value = ev->stats.drift_per_day_sigma;
    else if (e.metric == "within_1sigma_fraction") m.value = ev->stats.within_1sigma_fraction;
    else if (e.metric == "within_2sigma_fraction") m.value = ev->stats.within_2sigma_fraction;
    else if (e.metric == "sigma_ratio_rms") m.value = ev->stats.sigma_ratio_rms;
    else if (e.metric == "heading_correlated_mgal") m.value = ev->stats.heading_amplitude;
    else if (e.metric == "speed_correlated_mgal") m.value = ev->stats.speed_rms;
    else if (e.metric == "rms_60s_error_mgal") {
      if (cfg.engine.filter_kind != engine::FilterKind::kBoxcar || std::abs(cfg.engine.filter_length_s - 60) > 1e-9)
        throw std::runtime_error("rms_60s_error_mgal needs process.filter {kind: boxcar, length_s: 60}");
      m.value = ev->stats.std;
    } else if (e.metric == "noise_floor_ratio") {
      ScenarioRunOptions noise_only = opt;
      for (const char* k : {"bias", "scale", "misalignment", "drift", "thermal"})
        noise_only.overrides.push_back(std::string("sensor.") + k + "_enabled=false");
      noise_only.overrides.push_back("navigation.errors_enabled=false");
      noise_only.overrides.push_back("ties.errors_enabled=false");
      // The floor run checks no bounds of its own: only its error scatter is used.
      if (opt.status) opt.status("noise floor: the same scenario with only the sensor noise on");
      const std::string floor_dir = (fs::path(out_dir) / "noise_floor").string();
      const ScenarioFile nf = load_scenario_file(path, noise_only.overrides);
      simulate_to(nf, (fs::path(floor_dir) / "sim").string());
      ProcessConfig fcfg = nf.process;
      fill_installation(fcfg, nf.scenario);
      std::optional<drift::CalibrationModel> fprior;
      if (!fcfg.calibration.prior_scenario.empty())
        fprior = prior_calibration(fcfg.calibration.prior_scenario, (fs::path(floor_dir) / "prior").string(), opt,
                                   noise_only.overrides);  // the floor's bench has the floor's errors: noise only
      process_mission(fcfg, inputs_of((fs::path(floor_dir) / "sim").string()), fprior,
                      (fs::path(floor_dir) / "track").string());
      TrackFilterSpec spec;
      spec.kind = fcfg.engine.filter_kind;
      spec.length_s = fcfg.engine.filter_length_s;
      spec.mode = fcfg.engine.filter_mode;
      spec.output_interval_s = fcfg.engine.output_interval_s;
      const EvaluationResult fev = evaluate_track((fs::path(floor_dir) / "sim" / "truth.csv").string(),
                                                  (fs::path(floor_dir) / "track" / "anomaly.csv").string(), spec);
      m.value = ev->stats.std / fev.stats.std;
    } else if (e.metric == "tilt_error_rad") m.value = tilt_error_rad(sf, sim_dir);
    else if (e.metric == "gravity_vector_change_mgal") m.value = gravity_vector_change_mgal(sf, sim_dir);
    else throw std::runtime_error("unknown metric " + e.metric);
    m.pass = std::isfinite(m.value) && m.value <= m.max && m.value >= m.min;
    res.metrics.push_back(m);
  }
  if (!opt.keep_files) {
    fs::remove_all(sim_dir);
    fs::remove_all(track_dir);
  }
  return res;
}

const std::vector<std::pair<std::string, std::string>>& budget_sources() {
  static const std::vector<std::pair<std::string, std::string>> kSources = {
      {"noise", "sensor.noise_enabled"},   {"bias", "sensor.bias_enabled"},
      {"scale", "sensor.scale_enabled"},   {"misalignment", "sensor.misalignment_enabled"},
      {"drift", "sensor.drift_enabled"},   {"thermal", "sensor.thermal_enabled"},
      {"navigation", "navigation.errors_enabled"}, {"ties", "ties.errors_enabled"}};
  return kSources;
}

ScenarioBudgetResult run_scenario_budget(const std::string& path, const std::string& out_dir,
                                         const ScenarioRunOptions& opt) {
  const ScenarioFile sf = load_scenario_file(path, opt.overrides);
  const auto& sn = sf.scenario.sensor;
  const auto is_on = [&](const std::string& key) {
    if (key == "sensor.noise_enabled") return sn.noise_enabled;
    if (key == "sensor.bias_enabled") return sn.bias_enabled;
    if (key == "sensor.scale_enabled") return sn.scale_enabled;
    if (key == "sensor.misalignment_enabled") return sn.misalignment_enabled;
    if (key == "sensor.drift_enabled") return sn.drift_enabled;
    if (key == "sensor.thermal_enabled") return sn.thermal_enabled;
    if (key == "navigation.errors_enabled") return sf.scenario.navigation.errors_enabled;
    if (key == "ties.errors_enabled") return sf.scenario.ties.errors_enabled;
    return false;
  };
  ScenarioBudgetResult out;
  ScenarioRunOptions all = opt;
  all.keep_files = true;
  all.force_track = true;
  if (opt.status) opt.status("budget: all sources on");
  const std::string all_dir = (fs::path(out_dir) / "all").string();
  out.all = run_scenario(path, all_dir, all);
  std::vector<std::pair<std::string, std::string>> tracks;
  for (const auto& [name, key] : budget_sources()) {
    if (!is_on(key)) {
      out.sources_off.push_back(name);
      continue;
    }
    ScenarioRunOptions w = all;
    w.overrides.push_back(key + "=false");
    if (opt.status) opt.status("budget: without " + name + " (" + key + "=false)");
    const std::string dir = (fs::path(out_dir) / ("without_" + name)).string();
    run_scenario(path, dir, w);
    tracks.emplace_back(name, (fs::path(dir) / "track" / "anomaly.csv").string());
  }
  ProcessConfig cfg = sf.process;
  TrackFilterSpec spec;
  spec.kind = cfg.engine.filter_kind;
  spec.length_s = cfg.engine.filter_length_s;
  spec.mode = cfg.engine.filter_mode;
  spec.output_interval_s = cfg.engine.output_interval_s;
  out.budget = error_budget((fs::path(all_dir) / "sim" / "truth.csv").string(),
                            (fs::path(all_dir) / "track" / "anomaly.csv").string(), tracks, spec);
  return out;
}

}  // namespace auvgrav::io
