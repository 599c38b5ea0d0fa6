// auvgrav bench [--hours H] [--triax-rate-hz R] [--nav-rate-hz R] [--internal-rate-hz R] [--dir DIR] [--keep]
// Throughput per stage on a synthetic mission (a surface tie, survey lines at 200 m, a surface tie):
//   sim_core         the simulator into a null sink (internal steps/s and triax samples/s)
//   csv_write        triax.csv / nav.csv / truth.csv / ties.csv written from samples held in memory
//   csv_read_triax   TriaxReader over the written triax.csv
//   csv_read_nav     NavReader over the written nav.csv
//   engine           the pipeline alone, samples pre-generated in memory, zero-phase filter, null sink
//   engine_tap       the same with only the epoch tap (what the tie pass computes)
//   sim_engine       simulator streamed straight into the pipeline (no files)
//   writers          the track writers (anomaly.csv, .geojson, .m77t), points held in memory
//   process          `auvgrav process` path on the written files: tie fit (pass 1) + track (pass 2)
//   binary_*         the same mission as AUVGRAV1 binary files (binary.hpp): write, read, process
// Every stage is timed by wall clock and by this process's CPU time (user + sys; the bench is single-
// threaded): *_per_s keys are triax samples per second of wall time, *_per_cpu_s per second of CPU time
// (the honest figure on a shared machine). projected_30day_* scale a stage to 30 days at the triax rate,
// from its CPU-time rate.

#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/io/formats/binary.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/mission_files.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/io/mission/scenario_run.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "auvgrav/scenarios/threaded_sink.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <ctime>

#include <unistd.h>

namespace auvgrav::cli {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall and CPU time of one stage.
struct Stopwatch {
  double wall0 = now_s(), cpu0 = cpu_s();
  double wall() const { return now_s() - wall0; }
  double cpu() const { return cpu_s() - cpu0; }
};

// Adds <key>_s, <key>_cpu_s, <key>_<unit>_per_s and _per_cpu_s (n items over the stage's time), and with
// n30 > 0 projected_30day_<key>_s (CPU time for n30 items at the CPU rate).
void add_stage(Report& r, const std::string& key, const Stopwatch& sw, double n, const std::string& unit = "triax",
               double n30 = 0) {
  const double wall = std::max(sw.wall(), 1e-9), cpu = std::max(sw.cpu(), 1e-9);
  r.add(key + "_s", wall, "s");
  r.add(key + "_cpu_s", cpu, "s");
  r.add(key + "_" + unit + "_per_s", n / wall);
  r.add(key + "_" + unit + "_per_cpu_s", n / cpu);
  if (n30 > 0) r.add("projected_30day_" + key + "_s", n30 / (n / cpu), "s");
}

scenarios::Scenario bench_scenario(double hours, double triax_hz, double nav_hz, double internal_hz) {
  using scenarios::Leg;
  scenarios::Scenario sc;
  sc.name = "bench";
  sc.seed = 20260601;
  sc.trajectory.origin_lat_deg = 63.5;
  sc.trajectory.origin_lon_deg = 5.0;
  sc.trajectory.start_time_utc = "2026-06-01T06:00:00Z";
  sc.sensor.log_rate_hz = triax_hz;
  sc.sensor.internal_rate_hz = internal_hz;
  sc.navigation.rate_hz = nav_hz;
  const double total_s = hours * 3600.0;
  // Ties of 10–30 min (the tie pass needs epochs inside them past the 60-s margins and the filter).
  const double tie_s = std::max(600.0, std::min(1800.0, total_s / 4.0));
  Leg t0;
  t0.kind = Leg::Kind::kStatic;
  t0.label = "tie before";
  t0.duration_s = tie_s;
  t0.tie = true;
  sc.trajectory.legs.push_back(t0);
  double left = total_s - 2 * tie_s;
  int line = 0;
  while (left > 1.0) {
    Leg c;
    c.kind = Leg::Kind::kCruise;
    c.label = "line " + std::to_string(line);
    c.line_id = line;
    c.heading_deg = line % 2 == 0 ? 0.0 : 180.0;
    c.speed_mps = 1.5;
    c.depth_m = line % 2 == 0 ? 200.0 : 210.0;
    c.duration_s = std::min(3600.0, left);
    left -= c.duration_s;
    sc.trajectory.legs.push_back(c);
    ++line;
  }
  Leg t1 = t0;
  t1.label = "tie after";
  sc.trajectory.legs.push_back(t1);
  return sc;
}

class NullSink final : public scenarios::SimulationSink {
 public:
  void on_triax(const TriaxSample& s, const scenarios::TruthSample&) override { sum += s.v_mps2; }
  void on_nav(const NavSample& s) override { sum += s.depth_m; }
  void on_tie(const GravityTie&) override {}
  double sum = 0;
};

class MemorySink final : public scenarios::SimulationSink {
 public:
  void on_triax(const TriaxSample& s, const scenarios::TruthSample& t) override {
    triax.push_back(s);
    truth.push_back(t);
  }
  void on_nav(const NavSample& s) override { nav.push_back(s); }
  void on_tie(const GravityTie& t) override { ties.push_back(t); }
  std::vector<TriaxSample> triax;
  std::vector<scenarios::TruthSample> truth;
  std::vector<NavSample> nav;
  std::vector<GravityTie> ties;
};

class PipelineSink final : public scenarios::SimulationSink {
 public:
  explicit PipelineSink(engine::Pipeline& p) : p_(p) {}
  void on_triax(const TriaxSample& s, const scenarios::TruthSample&) override { p_.push_triax(s); }
  void on_nav(const NavSample& s) override { p_.push_nav(s); }
  void on_tie(const GravityTie&) override {}

 private:
  engine::Pipeline& p_;
};

// Feeds in-memory samples as io::feed_pipeline does (nav first when not later).
void feed(engine::Pipeline& p, const std::vector<TriaxSample>& ts, const std::vector<NavSample>& ns, double offset_s) {
  const std::int64_t off = static_cast<std::int64_t>(std::llround(offset_s * 1e9));
  std::size_t i = 0, j = 0;
  while (i < ts.size() || j < ns.size()) {
    if (j < ns.size() && (i == ts.size() || ns[j].t_ns - off <= ts[i].t_ns)) {
      p.push_nav(ns[j++]);
    } else {
      p.push_triax(ts[i++]);
    }
  }
  p.finish();
}

}  // namespace

void add_bench(CLI::App& app, Context& ctx) {
  struct Opts {
    double hours = 3.0, triax_hz = 20.0, nav_hz = 10.0, internal_hz = 0.0;
    std::string dir;
    bool keep = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("bench", "Throughput per stage (samples/s) on a synthetic mission");
  sub->add_option("--hours", o->hours, "Mission length, hours")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--triax-rate-hz", o->triax_hz, "Triax logging rate, Hz")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--nav-rate-hz", o->nav_hz, "Navigation rate, Hz")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--internal-rate-hz", o->internal_hz,
                  "Simulator internal (IIR) rate, Hz; default: the larger of the triax and nav rates");
  sub->add_option("--dir", o->dir, "Work folder for the generated files (default: a temporary folder)");
  sub->add_flag("--keep", o->keep, "Keep the generated files");
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const double internal = o->internal_hz > 0 ? o->internal_hz : std::max(o->triax_hz, o->nav_hz);
    const scenarios::Scenario sc = bench_scenario(o->hours, o->triax_hz, o->nav_hz, internal);
    namespace fs = std::filesystem;
    const fs::path dir = o->dir.empty() ? fs::temp_directory_path() / ("auvgrav-bench-" + std::to_string(::getpid()))
                                        : fs::path(o->dir);
    fs::create_directories(dir);
    struct Cleanup {  // the generated files go, whatever happens, unless kept
      fs::path dir;
      bool remove;
      ~Cleanup() {
        std::error_code ec;
        if (remove) fs::remove_all(dir, ec);
      }
    } cleanup{dir, !o->keep && o->dir.empty()};
    Report& r = ctx.report;
    r.add("mission_hours", o->hours, "h");
    r.add("triax_rate_hz", o->triax_hz, "Hz");
    r.add("nav_rate_hz", o->nav_hz, "Hz");
    r.add("internal_rate_hz", internal, "Hz");
    r.add("dir", dir.string());

    const double n30 = 30.0 * 86400.0 * o->triax_hz;  // triax samples in 30 days
    // 1. Simulator core, null sink.
    scenarios::SimulationStats st;
    {
      scenarios::Simulator sim(sc);
      NullSink null;
      const Stopwatch sw;
      st = sim.run(null);
      r.add("triax_samples", static_cast<double>(st.triax_samples));
      r.add("nav_samples", static_cast<double>(st.nav_samples));
      add_stage(r, "sim_core", sw, static_cast<double>(st.triax_samples), "triax", n30);
    }
    // Samples in memory (for the stages that must not include the simulator).
    MemorySink mem;
    {
      scenarios::Simulator sim(sc);
      sim.run(mem);
    }
    const double n_triax = static_cast<double>(mem.triax.size()), n_nav = static_cast<double>(mem.nav.size());
    // 2. CSV writing.
    {
      const Stopwatch sw;
      io::MissionCsvWriter w(dir.string());
      for (std::size_t i = 0, j = 0; i < mem.triax.size() || j < mem.nav.size();) {
        if (j < mem.nav.size() && (i == mem.triax.size() || mem.nav[j].t_ns <= mem.triax[i].t_ns)) {
          w.on_nav(mem.nav[j++]);
        } else {
          w.on_triax(mem.triax[i], mem.truth[i]);
          ++i;
        }
      }
      for (const auto& t : mem.ties) w.on_tie(t);
      w.close();
      add_stage(r, "csv_write", sw, n_triax);
      const double bytes = static_cast<double>(fs::file_size(dir / "triax.csv") + fs::file_size(dir / "nav.csv") +
                                               fs::file_size(dir / "truth.csv"));
      r.add("csv_write_mb_per_s", bytes / 1e6 / sw.wall(), "MB/s");
    }
    // 2a. What `simulate --out` does: the simulator (and the nav rows) on this thread, the triax and truth
    //     rows on a second (ThreadedSink); wall time, and the 30-day projection at the wall rate (both cores
    //     busy). simulate_csv_one_writer: every row on the second thread (for comparison).
    for (const bool nav_on_caller : {true, false}) {
      const fs::path sim_dir = dir / "simulate";
      const Stopwatch sw;
      {
        scenarios::Simulator sim(sc);
        io::MissionCsvWriter w(sim_dir.string());
        scenarios::ThreadedSink threaded(w, 4096, 4, nav_on_caller);
        sim.run(threaded);
        threaded.finish();
        w.close();
      }
      const std::string key = nav_on_caller ? "simulate_csv" : "simulate_csv_one_writer";
      add_stage(r, key, sw, n_triax);
      r.add("projected_30day_" + key + "_wall_s", n30 / (n_triax / std::max(sw.wall(), 1e-9)), "s");
      fs::remove_all(sim_dir);
    }
    // 2b. Binary writing (triax + nav as AUVGRAV1).
    {
      const Stopwatch sw;
      io::BinaryWriter bt((dir / "triax.bin").string(), io::BinaryRecordType::kTriax);
      for (const auto& x : mem.triax) bt.write(x);
      bt.close();
      io::BinaryWriter bn((dir / "nav.bin").string(), io::BinaryRecordType::kNav);
      for (const auto& x : mem.nav) bn.write(x);
      bn.close();
      add_stage(r, "binary_write", sw, n_triax);
    }
    // 3. Reading, CSV and binary; the light read of the tie pass (time field only outside the ties).
    auto read_triax = [&](const std::string& key, io::TriaxSource& src, const fs::path& file) {
      TriaxSample t;
      std::uint64_t n = 0;
      double sum = 0;
      const Stopwatch sw;
      while (src.next(t)) {
        sum += t.az_mps2;
        ++n;
      }
      add_stage(r, key, sw, static_cast<double>(src.stats().lines_read), "lines");
      r.add(key + "_mb_per_cpu_s", static_cast<double>(fs::file_size(file)) / 1e6 / std::max(1e-9, sw.cpu()), "MB/s");
      if (sum == 42.0) r.add(key + "_checksum", sum);  // keeps the loop
      return n;
    };
    auto read_nav = [&](const std::string& key, io::NavSource& src, const fs::path& file) {
      NavSample x;
      double sum = 0;
      const Stopwatch sw;
      while (src.next(x)) sum += x.depth_m;
      add_stage(r, key, sw, static_cast<double>(src.stats().lines_read), "lines");
      r.add(key + "_mb_per_cpu_s", static_cast<double>(fs::file_size(file)) / 1e6 / std::max(1e-9, sw.cpu()), "MB/s");
      if (sum == 42.0) r.add(key + "_checksum", sum);
    };
    {
      io::TriaxReader tr({(dir / "triax.csv").string()});
      read_triax("csv_read_triax", tr, dir / "triax.csv");
      io::NavReader nr({(dir / "nav.csv").string()});
      read_nav("csv_read_nav", nr, dir / "nav.csv");
      io::TriaxReader light({(dir / "triax.csv").string()});
      io::TimeWindows w;
      for (const auto& t : mem.ties) w.emplace_back(t.t_start_ns, t.t_end_ns);
      light.restrict_to_windows(w);
      read_triax("csv_light_read_triax", light, dir / "triax.csv");
      io::BinaryTriaxReader bt({(dir / "triax.bin").string()});
      read_triax("binary_read_triax", bt, dir / "triax.bin");
      io::BinaryNavReader bn({(dir / "nav.bin").string()});
      read_nav("binary_read_nav", bn, dir / "nav.bin");
    }
    io::ProcessConfig cfg;
    io::fill_installation(cfg, sc);
    cfg.engine.validate();
    // 4. Engine alone, in memory.
    std::vector<engine::TrackPoint> points;
    {
      engine::Pipeline p(cfg.engine, drift::CalibrationModel::none(), [&](const engine::TrackPoint& tp) { points.push_back(tp); });
      const Stopwatch sw;
      feed(p, mem.triax, mem.nav, cfg.engine.nav_time_offset_s);
      add_stage(r, "engine", sw, n_triax, "triax", n30);
      r.add("engine_outputs", static_cast<double>(points.size()));
    }
    {
      double sum = 0;
      engine::Pipeline p(cfg.engine, drift::CalibrationModel::none(), {},
                         [&](const engine::EpochTerms& e) { sum += e.g_obs_mps2; });
      const Stopwatch sw;
      feed(p, mem.triax, mem.nav, cfg.engine.nav_time_offset_s);
      add_stage(r, "engine_tap", sw, n_triax);
    }
    {
      // The navigation stage alone (nav fixes, IIR model of 20 channels, no triax epoch).
      engine::Pipeline p(cfg.engine, drift::CalibrationModel::none(), {});
      const Stopwatch sw;
      for (const auto& x : mem.nav) p.push_nav(x);
      p.finish();
      add_stage(r, "engine_nav_only", sw, n_nav, "nav");
    }
    // 5. Simulator streamed into the engine.
    {
      std::uint64_t n = 0;
      engine::Pipeline p(cfg.engine, drift::CalibrationModel::none(), [&](const engine::TrackPoint&) { ++n; });
      scenarios::Simulator sim(sc);
      PipelineSink ps(p);
      const Stopwatch sw;
      sim.run(ps);
      p.finish();
      add_stage(r, "sim_engine", sw, static_cast<double>(st.triax_samples));
    }
    // 6. Track writers.
    {
      const Stopwatch sw;
      io::TrackWriterSet w((dir / "writers").string());
      for (const auto& tp : points) w.write(tp);
      w.close();
      add_stage(r, "writers", sw, static_cast<double>(points.size()), "points");
    }
    mem = MemorySink{};
    // 7. End to end: process (tie fit + track) from the files, CSV then binary.
    auto process = [&](const std::string& key, const std::string& triax, const std::string& nav) {
      io::MissionInputs in;
      in.triax = {(dir / triax).string()};
      in.nav = {(dir / nav).string()};
      in.ties = (dir / "ties.csv").string();
      {
        const Stopwatch sw;
        const io::FitReport fit = io::fit_from_ties(cfg, in, std::nullopt);
        add_stage(r, key + "_tie_pass", sw, static_cast<double>(st.triax_samples));
      }
      const Stopwatch sw;
      const io::ProcessSummary s = io::process_mission(cfg, in, std::nullopt, (dir / (key + "_out")).string());
      add_stage(r, key, sw, static_cast<double>(s.counters.triax_in), "triax", n30);
      r.add(key + "_outputs", static_cast<double>(s.outputs));
      r.add(key + "_calibration", s.calibration_source);
    };
    process("process", "triax.csv", "nav.csv");
    process("process_binary", "triax.bin", "nav.bin");
  });
}

}  // namespace auvgrav::cli
