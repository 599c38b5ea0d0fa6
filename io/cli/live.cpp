// auvgrav live / replay — onboard processing over Fast DDS, recorded, and its identical re-run.
//
// live:   subscribes to rt/auvgrav/triax + rt/auvgrav/nav, runs the engine's causal path, publishes
//         rt/auvgrav/gravity (every output) and rt/auvgrav/status (1 Hz), writes the track files as it
//         goes and records every received input sample (rosbag2 SQLite3 layout) before processing it.
// replay: feeds a recording's inputs, in the order live consumed them, through the same causal path:
//         the track it writes is identical to live's, bit for bit.
//
// Restart mid-mission (live --resume): live writes OUT/checkpoint.json (atomically: temporary file,
// fsync, rename) every --checkpoint-s and on a clean stop, after committing the recording and flushing
// the track files: the recording, the configuration fingerprint, the inputs recorded, the last sample
// times, the outputs written and each track file's position. --resume checks the checkpoint against the
// configuration and the recording, opens the recording for append, cuts the track files back to the
// checkpoint (and repairs a partial tail), replays the recording through the causal pipeline (the engine
// state is rebuilt, not serialised; each track writer skips what its file holds, gravity is not
// published again for outputs already published) and continues live. Samples the publishers' durable
// history re-sends that the recording already holds are dropped by (t_ns, seq) / t_ns and counted; a hole
// that could not be recovered is counted too (triax by seq, nav estimated from its interval).

#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/io/calibration_file.hpp"
#include "auvgrav/io/dds.hpp"
#include "auvgrav/io/live_tie.hpp"
#include "auvgrav/io/mission_processing.hpp"
#include "auvgrav/io/process_config.hpp"
#include "auvgrav/io/recording.hpp"
#include "auvgrav/io/track_writers.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <fcntl.h>
#include <unistd.h>

namespace auvgrav::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Latency distribution, bounded memory: log-spaced bins, 100 per decade (bin width 2.3 %) from 1 µs to
// 1000 s; a quantile is reported as its bin's geometric centre, so it is within ±1.2 % of the exact value.
class LatencyHistogram {
 public:
  void add(double seconds) {
    ++count_;
    max_ = std::max(max_, seconds);
    const double x = std::log10(std::max(seconds, kMin) / kMin) * kPerDecade;
    const auto i = static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(kBins - 1)));
    ++bins_[i];
  }
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }
  /// q in (0, 1]; 0 when empty.
  double quantile(double q) const {
    if (count_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t acc = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      acc += bins_[i];
      if (acc >= rank) return std::min(max_, kMin * std::pow(10.0, (static_cast<double>(i) + 0.5) / kPerDecade));
    }
    return max_;
  }

 private:
  static constexpr double kMin = 1e-6;
  static constexpr double kPerDecade = 100;
  static constexpr std::size_t kBins = 900;
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0;
};

// Adds one key to the summary.json that write_summary_json wrote (e.g. the object "live").
void add_summary_field(const std::string& out, const std::string& key, const nlohmann::json& value) {
  const std::string path = (std::filesystem::path(out) / "summary.json").string();
  nlohmann::json j;
  {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read '" + path + "'");
    in >> j;
  }
  j[key] = value;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
}

constexpr const char* kLatencyNote =
    "latency_*: triax sample source time stamp -> wall time its epoch was processed; output_latency_*: -> wall "
    "time of the first gravity output after it. The causal low-pass adds filter_delay_s on top: the output "
    "that first includes a sample is stamped filter_delay_s before it, so the gravity value *at* a sample's "
    "time is published filter_delay_s (data time) later.";

struct LiveOpts {
  std::string config, calibration, out, record;
  std::string ties;  // --ties: the mission's tie file; b0 re-estimated at each tie (io/live_tie.hpp)
  double tie_b1_change_mgal_per_day = io::kDefaultB1ChangeMgalPerDay;
  int domain_id = 0;
  std::string transport = "default";
  double idle_exit_s = 0;
  double max_duration_s = 0;
  double wait_for_publishers_s = 60;
  bool resume = false;
  double checkpoint_s = 1;
  bool volatile_inputs = false;
  std::string sync = "full";
};

// --- checkpoint -------------------------------------------------------------------------------------------

constexpr const char* kCheckpointFormat = "auvgrav-live-checkpoint";
constexpr int kCheckpointVersion = 1;

// FNV-1a 64 of the effective configuration and calibration as written by their writers (so comments
// and key order in the YAML do not matter, every value does).
std::string config_fingerprint(const io::ProcessConfig& cfg, const drift::CalibrationModel& cal,
                               const std::string& extra) {
  std::ostringstream text;
  text << "auvgrav live causal\n";
  io::write_process_config(cfg, text);
  text << "\n";
  if (cal.is_none()) {
    text << "calibration: none\n";
  } else {
    io::write_calibration(cal, text);
  }
  text << extra;
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text.str()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

nlohmann::json position_json(const io::TrackFilePosition& p) { return {{"bytes", p.bytes}, {"points", p.points}}; }

// Writes `text` to `path` atomically: path.tmp, fsync, rename, fsync of the folder.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  const int dfd = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

// What --resume needs from OUT/checkpoint.json (every key checked, named when missing or wrong).
struct Checkpoint {
  std::string recording, fingerprint;
  std::uint64_t triax = 0, nav = 0;
  std::int64_t last_id = 0;
  std::uint64_t outputs = 0;
  io::TrackSetPosition tracks;
  bool clean = false;
};

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--resume: no checkpoint '" + path.string() + "' (nothing to resume)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error("--resume: '" + path.string() + "' is not valid JSON: " + e.what());
  }
  const auto need = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw std::runtime_error("--resume: '" + path.string() + "': no key '" + key + "'");
    return o.at(key);
  };
  try {
    if (need(j, "format").get<std::string>() != kCheckpointFormat || need(j, "version").get<int>() != kCheckpointVersion)
      throw std::runtime_error("--resume: '" + path.string() + "': not a version " + std::to_string(kCheckpointVersion) +
                               " " + kCheckpointFormat);
    Checkpoint c;
    c.recording = need(j, "recording").get<std::string>();
    c.fingerprint = need(j, "config_fingerprint").get<std::string>();
    c.triax = need(need(j, "inputs_recorded"), "triax").get<std::uint64_t>();
    c.nav = need(need(j, "inputs_recorded"), "nav").get<std::uint64_t>();
    c.last_id = need(j, "recording_last_id").get<std::int64_t>();
    c.outputs = need(j, "outputs").get<std::uint64_t>();
    const auto& w = need(j, "tracks");
    const auto pos = [&](const char* k) {
      const auto& o = need(w, k);
      return io::TrackFilePosition{need(o, "bytes").get<std::uint64_t>(), need(o, "points").get<std::uint64_t>()};
    };
    c.tracks = {pos("csv"), pos("geojson"), pos("m77t")};
    c.clean = need(j, "clean").get<bool>();
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("--resume: '" + path.string() + "': " + e.what());
  }
}

// The samples the recording holds at its end (a bounded window per topic), so that the publishers'
// durable history re-sent to a restarted engine is not recorded twice: triax by (t_ns, seq), nav by t_ns.
// The window must be at least the publishers' kept history (WriterOptions::backlog_depth, simulate
// --backlog-samples): 100 000 samples per topic (a few MB).
constexpr std::size_t kRecordedTailWindow = 100000;
class RecordedTail {
 public:
  explicit RecordedTail(std::size_t window) : window_(window) {}
  void add(const TriaxSample& s) {
    push(triax_, triax_order_, s.t_ns, s.seq);
    last_seq_ = s.seq;
    have_triax_ = true;
  }
  void add(const NavSample& s) {
    if (have_nav_ && s.t_ns > nav_last_t_) nav_dt_ns_ = s.t_ns - nav_last_t_;
    nav_last_t_ = s.t_ns;
    have_nav_ = true;
    push(nav_, nav_order_, s.t_ns, 0);
  }
  bool holds(const TriaxSample& s) const {
    const auto it = triax_.find(s.t_ns);
    return it != triax_.end() && it->second == s.seq;
  }
  bool holds(const NavSample& s) const { return nav_.count(s.t_ns) > 0; }
  bool have_triax() const { return have_triax_; }
  bool have_nav() const { return have_nav_; }
  std::uint32_t last_seq() const { return last_seq_; }
  std::int64_t nav_last_t() const { return nav_last_t_; }
  std::int64_t nav_dt_ns() const { return nav_dt_ns_; }

 private:
  void push(std::unordered_map<std::int64_t, std::uint32_t>& map, std::deque<std::int64_t>& order, std::int64_t t,
            std::uint32_t seq) {
    if (map.insert_or_assign(t, seq).second) order.push_back(t);
    if (order.size() > window_) {
      map.erase(order.front());
      order.pop_front();
    }
  }
  std::size_t window_;
  std::unordered_map<std::int64_t, std::uint32_t> triax_, nav_;
  std::deque<std::int64_t> triax_order_, nav_order_;
  std::uint32_t last_seq_ = 0;
  bool have_triax_ = false, have_nav_ = false;
  std::int64_t nav_last_t_ = 0, nav_dt_ns_ = 0;
};

io::DdsConfig dds_config(const LiveOpts& o, const std::string& name) {
  io::DdsConfig c;
  c.domain_id = o.domain_id;
  c.participant_name = name;
  if (o.transport == "shm") c.transport = io::DdsConfig::Transport::kShm;
  else if (o.transport == "udp-loopback") c.transport = io::DdsConfig::Transport::kUdpLoopback;
  else if (o.transport == "udp") c.transport = io::DdsConfig::Transport::kUdp;
  c.validate();
  return c;
}

void add_tie_options(CLI::App& sub, LiveOpts& o) {
  sub.add_option("--ties", o.ties,
                 "The mission's ties (ties.csv: t_start, t_end, position, g_mgal, sigma_mgal): at the end of each tie "
                 "window b0 of the calibration is re-estimated there; outputs before are flagged calibration "
                 "provisional (256)")
      ->check(CLI::ExistingFile);
  sub.add_option("--tie-b1-change-mgal-per-day", o.tie_b1_change_mgal_per_day,
                 "With --ties: 1-sigma change of the drift rate b1 between the bench and the mission (added to the "
                 "b1 variance)")
      ->check(CLI::Range(0.0, 1.0e3))
      ->capture_default_str();
}

void add_dds_options(CLI::App& sub, LiveOpts& o) {
  sub.add_option("--domain-id", o.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  sub.add_option("--transport", o.transport, "DDS transport: default (shared memory + UDP), shm, udp-loopback, udp")
      ->check(CLI::IsMember({"default", "shm", "udp-loopback", "udp"}))
      ->capture_default_str();
}

// The onboard engine configuration: the process config with the causal filter.
io::ProcessConfig live_config(const LiveOpts& o) {
  io::ProcessConfig c = o.config.empty() ? io::ProcessConfig{} : io::load_process_config(o.config);
  c.engine.filter_mode = engine::FilterMode::kCausal;
  c.engine.emit_edges = true;
  return c;
}

drift::CalibrationModel live_calibration(const LiveOpts& o, const io::ProcessConfig& c) {
  const std::string f = !o.calibration.empty() ? o.calibration : c.calibration.prior_file;
  return f.empty() ? drift::CalibrationModel::none() : io::read_calibration(f);
}

// --ties: the tie re-estimation of b0 (nullptr without --ties).
std::unique_ptr<io::LiveTieCalibration> live_ties(const LiveOpts& o, const io::ProcessConfig& c,
                                                  const drift::CalibrationModel& cal) {
  if (o.ties.empty()) return nullptr;
  std::vector<GravityTie> ties = io::read_ties(o.ties);
  if (ties.empty()) std::fprintf(stderr, "live: WARNING: '%s' holds no ties: the bench calibration stays provisional\n",
                                 o.ties.c_str());
  return std::make_unique<io::LiveTieCalibration>(cal, std::move(ties), c,
                                                  mps2_from_mgal(o.tie_b1_change_mgal_per_day));
}

// What the fingerprint adds for --ties (nothing without it, so a run without --ties keeps its fingerprint).
std::string ties_fingerprint_text(const LiveOpts& o) {
  if (o.ties.empty()) return "";
  std::ifstream in(o.ties, std::ios::binary);
  std::ostringstream t;
  t << "ties:\n" << in.rdbuf() << "\ntie_b1_change_mgal_per_day: " << o.tie_b1_change_mgal_per_day << "\n";
  return t.str();
}

// Called from the EpochTap: a tie that closed updates the running pipeline (from the next epoch).
void on_tie_epoch(io::LiveTieCalibration& tie, engine::Pipeline& pipeline, const engine::EpochTerms& e,
                  const char* who) {
  const std::size_t closed_before = tie.closed_count();
  const std::optional<std::size_t> changed = tie.on_epoch(e);
  if (changed) pipeline.set_calibration(tie.current(), 0);
  if (tie.closed_count() == closed_before) return;
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    if (!u.closed || u.applied_from_t_ns != e.t_ns) continue;  // closed by this epoch
    std::fprintf(stderr, "%s: %stie %zu (%s .. %s, g %.3f +- %.3f mGal): %s\n", who, u.used ? "" : "WARNING: ", i + 1,
                 models::format_iso8601_utc_ns(u.tie.t_start_ns).c_str(),
                 models::format_iso8601_utc_ns(u.tie.t_end_ns).c_str(), mgal_from_mps2(u.tie.g_mps2),
                 mgal_from_mps2(u.tie.sigma_mps2), u.note.c_str());
  }
}

// At the end of the data: the ties whose window had not ended.
void finish_ties(io::LiveTieCalibration& tie, const char* who) {
  tie.finish();
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    if (u.closed) continue;
    std::fprintf(stderr, "%s: WARNING: tie %zu (%s .. %s): %s\n", who, i + 1,
                 models::format_iso8601_utc_ns(u.tie.t_start_ns).c_str(),
                 models::format_iso8601_utc_ns(u.tie.t_end_ns).c_str(), u.note.c_str());
  }
  if (!tie.updated())
    std::fprintf(stderr, "%s: WARNING: no tie gave a b0: every output used the bench calibration extrapolated "
                 "(flagged calibration provisional)\n", who);
}

// summary.json "tie_calibration" and the --json report keys.
nlohmann::json tie_summary(const LiveOpts& o, const io::LiveTieCalibration& tie, Report& report) {
  const auto& p = tie.provisional();
  const auto b0 = p.parameter(drift::Parameter::kB0), b1 = p.parameter(drift::Parameter::kB1);
  nlohmann::json ties = nlohmann::json::array();
  int used = 0;
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    used += u.used ? 1 : 0;
    nlohmann::json j = {{"index", i + 1},
                        {"t_start", models::format_iso8601_utc_ns(u.tie.t_start_ns)},
                        {"t_end", models::format_iso8601_utc_ns(u.tie.t_end_ns)},
                        {"g_mgal", mgal_from_mps2(u.tie.g_mps2)},
                        {"sigma_mgal", mgal_from_mps2(u.tie.sigma_mps2)},
                        {"closed", u.closed},
                        {"used", u.used},
                        {"epochs", u.epochs},
                        {"bins", u.bins},
                        {"note", u.note}};
    if (u.used) {
      j["t_mean"] = models::format_iso8601_utc_ns(u.t_ns);
      j["applied_from"] = models::format_iso8601_utc_ns(u.applied_from_t_ns);
      j["b0_before_mgal"] = mgal_from_mps2(u.b0_before_mps2);
      j["b0_before_sigma_mgal"] = mgal_from_mps2(u.b0_before_sigma_mps2);
      j["b0_after_mgal"] = mgal_from_mps2(u.b0_after_mps2);
      j["b0_after_sigma_mgal"] = mgal_from_mps2(u.b0_after_sigma_mps2);
      report.add("tie" + std::to_string(i + 1) + "_b0_before_mgal", mgal_from_mps2(u.b0_before_mps2), "mGal");
      report.add("tie" + std::to_string(i + 1) + "_b0_before_sigma_mgal", mgal_from_mps2(u.b0_before_sigma_mps2), "mGal");
      report.add("tie" + std::to_string(i + 1) + "_b0_after_mgal", mgal_from_mps2(u.b0_after_mps2), "mGal");
      report.add("tie" + std::to_string(i + 1) + "_b0_after_sigma_mgal", mgal_from_mps2(u.b0_after_sigma_mps2), "mGal");
      report.add("tie" + std::to_string(i + 1) + "_epochs", static_cast<double>(u.epochs));
    }
    ties.push_back(j);
  }
  report.add("ties_used", static_cast<double>(used));
  report.add("calibration_provisional_to_end", tie.updated() ? 0.0 : 1.0);
  return {{"ties_file", o.ties},
          {"b1_change_mgal_per_day", o.tie_b1_change_mgal_per_day},
          {"assumption",
           "until a tie closes, the bench calibration is applied with var(b1) += b1_change^2 (a drift-rate change "
           "between bench and mission), so the extrapolated b0 carries sigma ~ b1_change x days since the bench t0; "
           "outputs using it are flagged calibration provisional (256). At each tie's end b0 is re-estimated at the "
           "tie (t0 moved there); b1, c, d and their covariance stay the bench's"},
          {"provisional_flag", static_cast<unsigned>(engine::kFlagCalibrationProvisional)},
          {"bench_t0", models::format_iso8601_utc_ns(p.t0_ns())},
          {"bench_b0_mgal", mgal_from_mps2(b0.value)},
          {"bench_b0_sigma_mgal", mgal_from_mps2(b0.sigma)},
          {"provisional_b1_mgal_per_day", mgal_from_mps2(b1.value)},
          {"provisional_b1_sigma_mgal_per_day", mgal_from_mps2(b1.sigma)},
          {"updated", tie.updated()},
          {"ties_used", used},
          {"ties", ties}};
}

std::string calibration_source(const drift::CalibrationModel& cal, const io::LiveTieCalibration* tie) {
  if (cal.is_none()) return "none";
  if (!tie) return "given calibration file";
  return tie->updated() ? "given calibration file, b0 re-estimated onboard at the mission's tie(s)"
                        : "given calibration file, extrapolated (provisional: no tie used)";
}

void write_live_summary(const io::ProcessConfig& cfg, const drift::CalibrationModel& cal, const engine::Pipeline& p,
                        std::uint64_t outputs, double elapsed, const std::string& out, const std::string& source) {
  io::ProcessSummary s;
  s.config = cfg;
  s.counters = p.counters();
  s.calibration = cal;
  s.calibration_source = source;
  s.filter_taps = p.filter_taps();
  s.filter_delay_s = p.filter_delay_s();
  s.outputs = outputs;
  s.elapsed_s = elapsed;
  s.samples_per_s = elapsed > 0 ? static_cast<double>(s.counters.triax_in) / elapsed : 0;
  s.out_dir = out;
  io::write_summary_json(s, (std::filesystem::path(out) / "summary.json").string());
}

}  // namespace

void add_live(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<LiveOpts>();
  auto* sub = app.add_subcommand("live", "Onboard: subscribe to triax + nav over DDS, publish gravity and status, record");
  sub->add_option("--config", o->config, "Processing configuration (YAML, as `process --config`); the filter is causal")
      ->check(CLI::ExistingFile);
  sub->add_option("--calibration", o->calibration, "Calibration (JSON from `auvgrav fit`) applied to the stream")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Folder for the track files (anomaly.csv/.geojson/.m77t) and summary.json")->required();
  add_tie_options(*sub, *o);
  sub->add_option("--record", o->record, "Recording folder (rosbag2 SQLite3); default OUT/recording");
  add_dds_options(*sub, *o);
  sub->add_option("--idle-exit-s", o->idle_exit_s,
                  "Stop when no input arrived for this long after the publishers left (0 = run until SIGINT)")
      ->check(finite());
  sub->add_option("--max-duration-s", o->max_duration_s, "Stop after this long (0 = no limit)")->check(finite());
  sub->add_flag("--resume", o->resume,
                "Continue an interrupted run in OUT: check OUT/checkpoint.json against the configuration and the "
                "recording, append to the recording and the track files, rebuild the engine state by replaying "
                "the recording, then go on live (without it, a folder holding a checkpoint is refused)");
  sub->add_option("--checkpoint-s", o->checkpoint_s,
                  "Write OUT/checkpoint.json (recording committed, track files flushed) at most this often, s")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  sub->add_flag("--volatile-inputs", o->volatile_inputs,
                "Subscribe to triax/nav VOLATILE (to match third-party VOLATILE writers); the default "
                "TRANSIENT_LOCAL receives the publishers' history on a restart");
  sub->add_option("--sync", o->sync,
                  "full: every recording commit and checkpoint is fsync'ed (track files too), so a power loss "
                  "cannot leave a checkpoint ahead of the recording; normal: SQLite synchronous=NORMAL, safe "
                  "against a process crash only")
      ->check(CLI::IsMember({"full", "normal"}))
      ->capture_default_str();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const io::ProcessConfig cfg = live_config(*o);
    const drift::CalibrationModel cal = live_calibration(*o, cfg);
    const std::unique_ptr<io::LiveTieCalibration> tie = live_ties(*o, cfg, cal);
    const std::string fingerprint = config_fingerprint(cfg, cal, ties_fingerprint_text(*o));
    const std::filesystem::path ckpt_path = std::filesystem::path(o->out) / "checkpoint.json";
    std::string rec_dir = !o->record.empty() ? o->record : (std::filesystem::path(o->out) / "recording").string();
    std::optional<Checkpoint> ck;
    if (o->resume) {
      ck = read_checkpoint(ckpt_path);
      if (ck->fingerprint != fingerprint) {
        throw std::runtime_error("--resume: the configuration fingerprint " + fingerprint + " (--config + --calibration) "
                                 "differs from the checkpoint's " + ck->fingerprint + " in '" + ckpt_path.string() +
                                 "': resume with the configuration and calibration of the interrupted run");
      }
      if (!o->record.empty() && std::filesystem::weakly_canonical(o->record) != std::filesystem::weakly_canonical(ck->recording))
        throw std::runtime_error("--resume: --record '" + o->record + "' is not the checkpoint's recording '" + ck->recording + "'");
      rec_dir = ck->recording;
    } else if (std::filesystem::exists(ckpt_path)) {
      throw std::runtime_error("'" + o->out + "' holds the checkpoint of an earlier run (" + ckpt_path.string() +
                               "): pass --resume to continue it, or use another --out");
    }
    std::filesystem::create_directories(o->out);
    io::RecorderOptions ropt;
    ropt.append = o->resume;
    ropt.synchronous_full = o->sync == "full";
    io::Recorder recorder(rec_dir, ropt);
    if (ck) {
      const auto at = recorder.stats_at_open();
      if (at.triax < ck->triax || at.nav < ck->nav || at.last_id < ck->last_id) {
        throw std::runtime_error("--resume: the recording " + recorder.db_path() + " holds " + std::to_string(at.triax) +
                                 " triax / " + std::to_string(at.nav) + " nav samples (last id " + std::to_string(at.last_id) +
                                 "), fewer than the checkpoint's " + std::to_string(ck->triax) + " / " +
                                 std::to_string(ck->nav) + " (id " + std::to_string(ck->last_id) + "): lost or replaced");
      }
    }
    io::TrackWriterOptions topt;
    topt.append = o->resume;
    if (ck) topt.cut_to = ck->tracks;
    io::TrackWriterSet writers(o->out, topt);
    const std::string rec_abs = std::filesystem::absolute(rec_dir).lexically_normal().string();
    io::DdsNode node(dds_config(*o, "auvgrav-live"));
    io::InputSubscriber::Options sopt;
    sopt.durable = !o->volatile_inputs;
    io::InputSubscriber inputs(node, sopt);
    io::GravityWriter gravity(node);
    io::StatusWriter status(node);
    std::uint64_t outputs = 0;          // outputs of the sequence (replayed ones included)
    std::uint64_t publish_from = 0;     // outputs before this index were published by the interrupted run
    std::int64_t last_output_t = 0;
    std::int64_t last_t[2] = {0, 0};    // last recorded triax, nav t_ns
    // Latency: from a triax sample's source time stamp (the writer's clock) to the wall time the engine
    // processed its epoch (EpochTap), and to the wall time of the first gravity output after that
    // (the output that includes it; its time stamp is filter_delay_s earlier than the newest sample).
    std::deque<std::pair<std::int64_t, std::int64_t>> pending;  // (t_ns, source_time_ns) of pushed triax
    LatencyHistogram epoch_latency, output_latency;
    std::int64_t newest_processed_source_ns = 0;
    bool output_pending = false;
    engine::Pipeline* pipeline_ptr = nullptr;
    const auto on_epoch = [&](const engine::EpochTerms& e) {
      if (tie) on_tie_epoch(*tie, *pipeline_ptr, e, "live");
      while (!pending.empty() && pending.front().first != e.t_sensor_ns) pending.pop_front();  // rejected ones
      if (pending.empty()) return;
      const std::int64_t now = wall_ns();
      epoch_latency.add(seconds_from_ns(now - pending.front().second));
      newest_processed_source_ns = pending.front().second;
      output_pending = true;
      pending.pop_front();
    };
    engine::Pipeline pipeline(
        cfg.engine, cal,
        [&](const engine::TrackPoint& p) {
          writers.write(p);  // skips the points the (resumed) files hold
          if (outputs >= publish_from) {
            gravity.publish(p);
            const std::int64_t now = wall_ns();
            recorder.record(p, now);
            if (output_pending) output_latency.add(seconds_from_ns(now - newest_processed_source_ns));
          }
          output_pending = false;
          last_output_t = p.t_ns;
          ++outputs;
        },
        on_epoch);
    pipeline_ptr = &pipeline;
    if (tie) pipeline.set_calibration(tie->provisional(), engine::kFlagCalibrationProvisional);

    // --resume: rebuild the engine state from the recording (outputs already written are skipped by the
    // writers, already published ones are not published again).
    RecordedTail tail(kRecordedTailWindow);
    std::uint64_t replayed = 0, replay_outputs = 0;
    double replay_s = 0;
    if (ck) {
      const auto t0 = std::chrono::steady_clock::now();
      io::RecordingReader reader(recorder.db_path(), io::RecordingReader::Order::kRecorded);
      const std::uint64_t after = reader.count_after(io::kRosTopicGravity, ck->last_id);
      publish_from = ck->outputs + (ck->clean ? 0 : after);
      io::RecordedMessage m;
      while (reader.next(m)) {
        if (const auto* t = std::get_if<TriaxSample>(&m.sample)) {
          tail.add(*t);
          last_t[0] = t->t_ns;
          pipeline.push_triax(*t);
          ++replayed;
        } else if (const auto* n = std::get_if<NavSample>(&m.sample)) {
          tail.add(*n);
          last_t[1] = n->t_ns;
          pipeline.push_nav(*n);
          ++replayed;
        }
      }
      replay_outputs = outputs;
      replay_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (publish_from > outputs) {
        std::fprintf(stderr, "live: WARNING: the interrupted run published %llu outputs, the replay gives %llu\n",
                     static_cast<unsigned long long>(publish_from), static_cast<unsigned long long>(outputs));
      }
      std::fprintf(stderr,
                   "live: resumed %s: %llu inputs replayed in %.2f s, %llu outputs (%llu already in the track files; "
                   "%llu bytes cut back to the checkpoint, %llu bytes of partial tail dropped)\n",
                   rec_abs.c_str(), static_cast<unsigned long long>(replayed), replay_s,
                   static_cast<unsigned long long>(outputs), static_cast<unsigned long long>(ck->tracks.csv.points),
                   static_cast<unsigned long long>(writers.csv_repair().cut_bytes + writers.geojson_repair().cut_bytes +
                                                   writers.mgd77t_repair().cut_bytes),
                   static_cast<unsigned long long>(writers.csv_repair().dropped_bytes +
                                                   writers.geojson_repair().dropped_bytes +
                                                   writers.mgd77t_repair().dropped_bytes));
    }
    const auto write_checkpoint = [&](bool clean, const io::TrackSetPosition& tracks, std::uint64_t seq_outputs) {
      const io::RecordingStats rs = recorder.stats();
      nlohmann::json j = {
          {"format", kCheckpointFormat},
          {"version", kCheckpointVersion},
          {"recording", rec_abs},
          {"config_fingerprint", fingerprint},
          {"inputs_recorded", {{"triax", rs.triax}, {"nav", rs.nav}}},
          {"last_t_ns", {{"triax", last_t[0]}, {"nav", last_t[1]}}},
          {"recording_last_id", rs.last_id},
          {"outputs", seq_outputs},
          {"last_output_t_ns", last_output_t},
          {"tracks", {{"csv", position_json(tracks.csv)}, {"geojson", position_json(tracks.geojson)},
                      {"m77t", position_json(tracks.m77t)}}},
          {"clean", clean},
          {"written_utc", models::format_iso8601_utc_ns(wall_ns())},
          {"note", "auvgrav live --resume reads this; tracks: file sizes and points up to the last checkpoint "
                   "(cut back to them on resume); clean: written after a clean stop, whose filter-tail outputs "
                   "(after these positions) are replaced on resume"}};
      write_atomically(ckpt_path, j.dump(2) + "\n");
    };
    // A checkpoint: the recording committed first, then the track files flushed (so everything the
    // checkpoint counts is on disk before it is written).
    std::uint64_t checkpoints = 0;
    double checkpoint_total_s = 0, checkpoint_max_s = 0;
    const auto checkpoint = [&] {
      const auto t0 = std::chrono::steady_clock::now();
      recorder.flush();
      const io::TrackSetPosition tracks = writers.flush(o->sync == "full");
      write_checkpoint(false, tracks, outputs);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++checkpoints;
      checkpoint_total_s += dt;
      checkpoint_max_s = std::max(checkpoint_max_s, dt);
      return tracks;
    };
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    io::TrackSetPosition last_tracks = checkpoint();
    const auto start = std::chrono::steady_clock::now();
    auto last_rx = start, last_status = start, last_checkpoint = start;
    const auto checkpoint_every = std::chrono::duration<double>(o->checkpoint_s);
    bool had_data = false;
    std::string health = "ok";
    std::uint64_t backlog_duplicates[2] = {0, 0};
    std::uint64_t triax_unrecovered = 0, nav_unrecovered_estimate = 0;
    bool first_new[2] = {ck.has_value(), ck.has_value()};
    std::fprintf(stderr, "live: listening on domain %d (%s), recording to %s\n", o->domain_id, o->transport.c_str(),
                 rec_dir.c_str());
    io::Input in;
    while (!g_stop) {
      const auto now = std::chrono::steady_clock::now();
      if (inputs.poll(in, std::chrono::milliseconds(100))) {
        // Record first: nothing received is lost, whatever processing makes of it.
        if (in.is_triax()) {
          const auto& s = std::get<TriaxSample>(in.sample);
          if (ck && tail.holds(s)) {
            ++backlog_duplicates[0];  // re-sent from the publisher's history, already recorded
          } else {
            if (first_new[0]) {  // the first sample after the restart: was anything lost in the outage?
              first_new[0] = false;
              if (tail.have_triax()) triax_unrecovered = static_cast<std::uint32_t>(s.seq - tail.last_seq() - 1u);
              if (triax_unrecovered > 0x7fffffffu) triax_unrecovered = 0;  // seq went back: a new publisher
            }
            recorder.record(s, in.receive_time_ns);
            last_t[0] = s.t_ns;
            pending.emplace_back(s.t_ns, in.source_time_ns);
            if (pending.size() > 1000000) pending.pop_front();  // bounded (a long navigation outage)
            pipeline.push_triax(s);
          }
        } else {
          const auto& s = std::get<NavSample>(in.sample);
          if (ck && tail.holds(s)) {
            ++backlog_duplicates[1];
          } else {
            if (first_new[1]) {
              first_new[1] = false;
              if (tail.have_nav() && tail.nav_dt_ns() > 0 && s.t_ns > tail.nav_last_t()) {
                const double gaps = std::round(static_cast<double>(s.t_ns - tail.nav_last_t()) /
                                               static_cast<double>(tail.nav_dt_ns()));
                nav_unrecovered_estimate = gaps > 1 ? static_cast<std::uint64_t>(gaps - 1) : 0;
              }
            }
            recorder.record(s, in.receive_time_ns);
            last_t[1] = s.t_ns;
            pipeline.push_nav(s);
          }
        }
        had_data = true;
        last_rx = now;
      }
      for (const auto& ev : inputs.take_match_events()) {
        const char* topic = ev.topic == io::InputTopic::kTriax ? "triax" : "nav";
        std::fprintf(stderr, "live: %s publisher %s (now %d)\n", topic, ev.change > 0 ? "appeared" : "left",
                     ev.current_count);
        if (ev.topic == io::InputTopic::kTriax && ev.current_count > 1) {
          health = "warning: " + std::to_string(ev.current_count) + " triax publishers on the topic";
          std::fprintf(stderr, "live: WARNING: %d triax publishers on one topic: samples may interleave\n",
                       ev.current_count);
        }
      }
      if (now - last_status >= std::chrono::seconds(1)) {
        io::EngineStatusMsg st;
        st.t_ns = wall_ns();
        st.set_counters(pipeline.counters());
        st.lag_s = last_output_t ? seconds_from_ns(st.t_ns - last_output_t) : 0.0;
        st.health = health;
        const drift::CalibrationModel& now_cal = tie ? tie->current() : cal;
        st.drift_b0_mps2 = now_cal.parameter(drift::Parameter::kB0).value;
        st.drift_b1_mps2_per_day = now_cal.parameter(drift::Parameter::kB1).value;
        st.thermal_c_mps2_per_K = now_cal.parameter(drift::Parameter::kC).value;
        st.thermal_d_mps2_per_Kps = now_cal.parameter(drift::Parameter::kD).value;
        st.triax_publishers = static_cast<std::uint32_t>(inputs.triax_publishers());
        st.nav_publishers = static_cast<std::uint32_t>(inputs.nav_publishers());
        status.publish(st);
        recorder.record(st, st.t_ns);
        last_status = now;
      }
      if (now - last_checkpoint >= checkpoint_every) {
        last_tracks = checkpoint();
        last_checkpoint = now;
      }
      const double idle = std::chrono::duration<double>(now - last_rx).count();
      if (o->idle_exit_s > 0 && had_data && idle > o->idle_exit_s && inputs.triax_publishers() == 0 &&
          inputs.nav_publishers() == 0)
        break;
      if (o->idle_exit_s > 0 && !had_data && idle > o->wait_for_publishers_s + o->idle_exit_s) {
        std::string why;
        for (const auto& st : {inputs.triax_stats(), inputs.nav_stats()}) {
          if (st.incompatible_writers > 0 && why.empty()) {
            why = "; " + std::to_string(st.incompatible_writers) + " writer(s) offered an incompatible " +
                  st.incompatible_policy + " QoS" +
                  (st.incompatible_policy == "DURABILITY" ? " (VOLATILE writers need --volatile-inputs)" : "");
          }
        }
        throw std::runtime_error("no input arrived within " + std::to_string(o->wait_for_publishers_s + o->idle_exit_s) +
                                 " s on domain " + std::to_string(o->domain_id) + why);
      }
      if (o->max_duration_s > 0 && std::chrono::duration<double>(now - start).count() > o->max_duration_s) break;
    }
    // Clean stop: a checkpoint of the sequence so far, then the filter's tail (edge outputs) so that the
    // files are complete; a later --resume cuts the tail off again and continues the sequence.
    last_tracks = checkpoint();
    const std::uint64_t seq_outputs = outputs;
    pipeline.finish();
    if (tie) finish_ties(*tie, "live");
    gravity.wait_for_acknowledgments(std::chrono::milliseconds(2000));
    recorder.close();
    writers.close();
    write_checkpoint(true, last_tracks, seq_outputs);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_live_summary(cfg, tie ? tie->current() : cal, pipeline, outputs, elapsed, o->out,
                       calibration_source(cal, tie.get()));
    if (tie) add_summary_field(o->out, "tie_calibration", tie_summary(*o, *tie, ctx.report));
    const auto& c = pipeline.counters();
    ctx.report.add("out", o->out);
    ctx.report.add("recording", rec_dir);
    ctx.report.add("triax_received", static_cast<double>(inputs.triax_stats().received));
    ctx.report.add("nav_received", static_cast<double>(inputs.nav_stats().received));
    ctx.report.add("triax_lost", static_cast<double>(inputs.triax_stats().lost));
    ctx.report.add("nav_lost", static_cast<double>(inputs.nav_stats().lost));
    ctx.report.add("max_triax_publishers", static_cast<double>(inputs.triax_stats().max_publishers));
    ctx.report.add("triax_incompatible_writers", static_cast<double>(inputs.triax_stats().incompatible_writers));
    ctx.report.add("nav_incompatible_writers", static_cast<double>(inputs.nav_stats().incompatible_writers));
    ctx.report.add("triax_used", static_cast<double>(c.triax_used));
    ctx.report.add("outputs", static_cast<double>(outputs));
    ctx.report.add("filter_delay_s", pipeline.filter_delay_s(), "s");
    ctx.report.add("latency_count", static_cast<double>(epoch_latency.count()));
    ctx.report.add("latency_p50_s", epoch_latency.quantile(0.50), "s");
    ctx.report.add("latency_p99_s", epoch_latency.quantile(0.99), "s");
    ctx.report.add("latency_max_s", epoch_latency.max(), "s");
    ctx.report.add("output_latency_count", static_cast<double>(output_latency.count()));
    ctx.report.add("output_latency_p50_s", output_latency.quantile(0.50), "s");
    ctx.report.add("output_latency_p99_s", output_latency.quantile(0.99), "s");
    ctx.report.add("latency_note", std::string(kLatencyNote));
    ctx.report.add("elapsed_s", elapsed, "s");
    ctx.report.add("triax_samples_per_s", elapsed > 0 ? static_cast<double>(c.triax_in) / elapsed : 0.0);
    ctx.report.add("checkpoints", static_cast<double>(checkpoints));
    ctx.report.add("checkpoint_mean_s", checkpoints ? checkpoint_total_s / static_cast<double>(checkpoints) : 0.0, "s");
    ctx.report.add("checkpoint_max_s", checkpoint_max_s, "s");
    nlohmann::json resume_json = nullptr;
    if (ck) {
      resume_json = {{"replayed_inputs", replayed},
                     {"replayed_outputs", replay_outputs},
                     {"replay_s", replay_s},
                     {"outputs_already_published", publish_from},
                     {"track_points_kept", ck->tracks.csv.points},
                     {"track_bytes_cut", writers.csv_repair().cut_bytes + writers.geojson_repair().cut_bytes +
                                             writers.mgd77t_repair().cut_bytes},
                     {"track_bytes_dropped", writers.csv_repair().dropped_bytes +
                                                 writers.geojson_repair().dropped_bytes +
                                                 writers.mgd77t_repair().dropped_bytes},
                     {"triax_backlog_duplicates", backlog_duplicates[0]},
                     {"nav_backlog_duplicates", backlog_duplicates[1]},
                     {"triax_unrecovered", triax_unrecovered},
                     {"nav_unrecovered_estimate", nav_unrecovered_estimate}};
      ctx.report.add("resumed", 1.0);
      ctx.report.add("replayed_inputs", static_cast<double>(replayed));
      ctx.report.add("replayed_outputs", static_cast<double>(replay_outputs));
      ctx.report.add("replay_s", replay_s, "s");
      ctx.report.add("triax_backlog_duplicates", static_cast<double>(backlog_duplicates[0]));
      ctx.report.add("nav_backlog_duplicates", static_cast<double>(backlog_duplicates[1]));
      ctx.report.add("triax_unrecovered", static_cast<double>(triax_unrecovered));
      ctx.report.add("nav_unrecovered_estimate", static_cast<double>(nav_unrecovered_estimate));
      if (triax_unrecovered > 0 || nav_unrecovered_estimate > 0) {
        std::fprintf(stderr,
                     "live: WARNING: the outage was not fully covered by the publishers' history: %llu triax samples "
                     "(by seq) and about %llu nav samples missing\n",
                     static_cast<unsigned long long>(triax_unrecovered),
                     static_cast<unsigned long long>(nav_unrecovered_estimate));
      }
    }
    add_summary_field(
        o->out, "live", {{"triax_received", inputs.triax_stats().received},
                 {"nav_received", inputs.nav_stats().received},
                 {"triax_lost", inputs.triax_stats().lost},
                 {"nav_lost", inputs.nav_stats().lost},
                 {"max_triax_publishers", inputs.triax_stats().max_publishers},
                 {"max_nav_publishers", inputs.nav_stats().max_publishers},
                 {"triax_incompatible_writers", inputs.triax_stats().incompatible_writers},
                 {"nav_incompatible_writers", inputs.nav_stats().incompatible_writers},
                 {"latency_count", epoch_latency.count()},
                 {"latency_p50_s", epoch_latency.quantile(0.50)},
                 {"latency_p99_s", epoch_latency.quantile(0.99)},
                 {"latency_max_s", epoch_latency.max()},
                 {"output_latency_count", output_latency.count()},
                 {"output_latency_p50_s", output_latency.quantile(0.50)},
                 {"output_latency_p99_s", output_latency.quantile(0.99)},
                 {"filter_delay_s", pipeline.filter_delay_s()},
                 {"latency_note", kLatencyNote},
                 {"checkpoints", checkpoints},
                 {"checkpoint_mean_s", checkpoints ? checkpoint_total_s / static_cast<double>(checkpoints) : 0.0},
                 {"checkpoint_max_s", checkpoint_max_s},
                 {"sync", o->sync},
                 {"resume", resume_json}});
  });
}

void add_replay(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<LiveOpts>();
  auto rec = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("replay", "Re-run the live causal path on a recording: the same track, bit for bit");
  sub->add_option("--record", *rec, "Recording folder written by `auvgrav live`")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--config", o->config, "The processing configuration live used")->check(CLI::ExistingFile);
  sub->add_option("--calibration", o->calibration, "The calibration live used")->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output folder")->required();
  add_tie_options(*sub, *o);
  add_json_flag(*sub, ctx.json);
  sub->callback([o, rec, &ctx] {
    const io::ProcessConfig cfg = live_config(*o);
    const drift::CalibrationModel cal = live_calibration(*o, cfg);
    const std::unique_ptr<io::LiveTieCalibration> tie = live_ties(*o, cfg, cal);
    std::filesystem::create_directories(o->out);
    io::TrackWriterSet writers(o->out);
    std::uint64_t outputs = 0;
    engine::Pipeline* pipeline_ptr = nullptr;
    engine::Pipeline pipeline(
        cfg.engine, cal,
        [&](const engine::TrackPoint& p) {
          writers.write(p);
          ++outputs;
        },
        [&](const engine::EpochTerms& e) {
          if (tie) on_tie_epoch(*tie, *pipeline_ptr, e, "replay");
        });
    pipeline_ptr = &pipeline;
    if (tie) pipeline.set_calibration(tie->provisional(), engine::kFlagCalibrationProvisional);
    const auto start = std::chrono::steady_clock::now();
    io::RecordingReader reader(*rec, io::RecordingReader::Order::kRecorded);
    io::RecordedMessage m;
    std::uint64_t n_in = 0;
    while (reader.next(m)) {
      if (const auto* t = std::get_if<TriaxSample>(&m.sample)) {
        pipeline.push_triax(*t);
        ++n_in;
      } else if (const auto* n = std::get_if<NavSample>(&m.sample)) {
        pipeline.push_nav(*n);
        ++n_in;
      }
    }
    pipeline.finish();
    if (tie) finish_ties(*tie, "replay");
    writers.close();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_live_summary(cfg, tie ? tie->current() : cal, pipeline, outputs, elapsed, o->out,
                       calibration_source(cal, tie.get()));
    if (tie) add_summary_field(o->out, "tie_calibration", tie_summary(*o, *tie, ctx.report));
    ctx.report.add("out", o->out);
    ctx.report.add("inputs", static_cast<double>(n_in));
    ctx.report.add("outputs", static_cast<double>(outputs));
    ctx.report.add("elapsed_s", elapsed, "s");
    ctx.report.add("input_samples_per_s", elapsed > 0 ? static_cast<double>(n_in) / elapsed : 0.0);
  });
}

}  // namespace auvgrav::cli
