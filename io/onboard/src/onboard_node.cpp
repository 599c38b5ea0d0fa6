// The onboard node (onboard_node.hpp): live loop, recording, checkpoints, resume, the dock-tie
// recalibration, and the replay of a recording through the same causal path.
#include "auvgrav/io/onboard/onboard_node.hpp"

#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/mission/mission_processing.hpp"
#include "auvgrav/io/mission/track_metadata.hpp"
#include "auvgrav/io/recording/recording.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "onboard_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace auvgrav::io {

const char* const kOnboardLatencyNote =
    "latency_*: triax sample source time stamp -> wall time its epoch was processed; output_latency_*: -> wall "
    "time of the first gravity output after it. The causal low-pass adds filter_delay_s on top: the output "
    "that first includes a sample is stamped filter_delay_s before it, so the gravity value *at* a sample's "
    "time is published filter_delay_s (data time) later. latency_breakdown splits latency per epoch: transport "
    "(source stamp -> received by this participant, Fast DDS's reception stamp; across machines it includes "
    "the clock offset), nav_wait (-> the input that completed the epoch's window was received: the physical "
    "wait for the navigation the epoch needs, velocity_smoothing_s / 2 ahead plus the next fix), queue (that "
    "input received, or the triax sample if later -> taken by live's loop: backlog, checkpoints and status "
    "publishing stall it), engine "
    "(taken -> epoch processed: its recording and the engine's work); all_but_nav_wait = transport + queue "
    "+ engine. record_call: one recorder call (SQLite insert; the commit is in checkpoint_*). Epochs that only "
    "the end of the stream completes (processed at the stop) are not counted.";

const char* const kOnboardLossNote =
    "triax_lost: samples that never arrived, from the gaps of the triax seq (exact); nav_lost: from the gaps of "
    "the nav time stamps against the nominal interval (the median of the last 15; exact for a regular stream, "
    "and it cannot tell a sample lost on the way from one the navigation never produced). Both cover the "
    "whole recording (a resumed run's replayed part included). Samples re-sent from the publishers' history "
    "(after a restart or a rediscovery) that the recording already holds are dropped (duplicates). "
    "dds_sample_lost is Fast DDS's SAMPLE_LOST count, for information: after a restart it includes history "
    "the recording already holds. tail_missing (included in missing): samples a source says it wrote "
    "(rt/auvgrav/source_status) after the last one received from it, counted for a source that sent its "
    "end-of-stream mark or left without one (then only up to its last status: what it wrote after that "
    "cannot be counted, and the source is listed with lost true); a source still publishing at the stop "
    "is not counted (its samples are on the way). triax tail by seq (exact), nav from the interval.";

namespace {

// anomaly.nc's calibration_note when ties re-estimated the calibration during the run (live and replay).
constexpr const char* kTiesCalibrationNote =
    "the calibration after the mission's ties; outputs before the first tie used the provisional one (flag "
    "calibration_provisional)";

using onboard::Checkpoint;
using onboard::LatencyHistogram;
using Log = std::function<void(const std::string&)>;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// One diagnostic line (printf format, no trailing newline needed) to `log`, or stderr.
__attribute__((format(printf, 2, 3))) void say(const Log& log, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  std::string line(buf, n < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
  if (!line.empty() && line.back() == '\n') line.pop_back();
  if (log) {
    log(line);
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
}

// The onboard engine configuration: the process config with the causal filter.
ProcessConfig causal(ProcessConfig c) {
  c.engine.filter_mode = engine::FilterMode::kCausal;
  c.engine.emit_edges = true;
  return c;
}

// The tie re-estimation of b0. Without a ties file, a calibration is still the bench's carried to the
// mission: provisional, with the level and drift-rate changes in its σ, flagged (nullptr: no calibration).
// (Until 2026-12-25 it was applied as it was: the main job's replay without --ties was 4.7 mGal off with
// a sigma of 0.17 mGal and no flag.)
std::shared_ptr<LiveTieCalibration> make_ties(const OnboardConfig& o, const ProcessConfig& c) {
  if (o.ties_file.empty() && o.calibration.is_none()) return nullptr;
  std::vector<GravityTie> ties;
  if (o.ties_file.empty()) {
    say(o.log, "live: WARNING: no --ties: the bench calibration is extrapolated to the mission, provisional (b0 +- "
               "%.3g mGal assumed, outputs flagged calibration provisional)", kDefaultB0ChangeMgal);
  } else {
    ties = read_ties(o.ties_file);
  }
  if (!o.ties_file.empty() && ties.empty())
    say(o.log, "live: WARNING: '%s' holds no ties: the bench calibration stays provisional", o.ties_file.c_str());
  return std::make_shared<LiveTieCalibration>(o.calibration, std::move(ties), c,
                                              mps2_from_mgal(o.tie_b1_change_mgal_per_day));
}

// Called from the EpochTap: a tie that closed updates the running pipeline (from the next epoch).
void on_tie_epoch(LiveTieCalibration& tie, engine::Pipeline& pipeline, const engine::EpochTerms& e, const char* who,
                  const Log& log) {
  const std::size_t closed_before = tie.closed_count();
  const std::size_t rests_before = tie.rests().size();
  const std::optional<std::size_t> changed = tie.on_epoch(e);
  if (changed) {
    pipeline.set_calibration(tie.current(), 0);
    // b0 is now tied at the tie's tilt: the horizontal biases leak relative to it (as in process).
    const auto& u = tie.ties()[*changed];
    if (u.up_set) pipeline.set_tilt_reference(u.up[0], u.up[1]);
  }
  // A static-rest revisit (calibration.fit static / ties+static) updated the drift terms.
  if (tie.take_rest_update())
    pipeline.set_calibration(tie.current(), tie.updated() ? 0u : static_cast<std::uint32_t>(engine::kFlagCalibrationProvisional));
  for (std::size_t i = rests_before; i < tie.rests().size(); ++i) {
    const auto& r = tie.rests()[i];
    say(log, "%s: rest %zu (%s .. %s): %s", who, i + 1, models::format_iso8601_utc_ns(r.period.start_ns).c_str(),
        models::format_iso8601_utc_ns(r.period.end_ns).c_str(), r.note.c_str());
  }
  if (tie.closed_count() == closed_before) return;
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    if (!u.closed || u.applied_from_t_ns != e.t_ns) continue;  // closed by this epoch
    say(log, "%s: %stie %zu (%s .. %s, g %.3f +- %.3f mGal): %s", who, u.used ? "" : "WARNING: ", i + 1,
        models::format_iso8601_utc_ns(u.tie.t_start_ns).c_str(), models::format_iso8601_utc_ns(u.tie.t_end_ns).c_str(),
        mgal_from_mps2(u.tie.g_mps2), mgal_from_mps2(u.tie.sigma_mps2), u.note.c_str());
  }
}

// At the end of the data: the ties whose window had not ended.
void finish_ties(LiveTieCalibration& tie, const char* who, const Log& log) {
  tie.finish();
  for (std::size_t i = 0; i < tie.ties().size(); ++i) {
    const auto& u = tie.ties()[i];
    if (u.closed) continue;
    say(log, "%s: WARNING: tie %zu (%s .. %s): %s", who, i + 1, models::format_iso8601_utc_ns(u.tie.t_start_ns).c_str(),
        models::format_iso8601_utc_ns(u.tie.t_end_ns).c_str(), u.note.c_str());
  }
  if (!tie.updated())
    say(log,
        "%s: WARNING: no tie gave a b0: every output used the bench calibration extrapolated "
        "(flagged calibration provisional)",
        who);
}

// summary.json "tie_calibration".
nlohmann::json tie_summary(const OnboardConfig& o, const LiveTieCalibration& tie) {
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
    }
    ties.push_back(j);
  }
  return {{"ties_file", o.ties_file},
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

std::string calibration_source(const drift::CalibrationModel& cal, const LiveTieCalibration* tie) {
  if (cal.is_none()) return "none";
  if (!tie) return "given calibration file";
  return tie->updated() ? "given calibration file, b0 re-estimated onboard at the mission's tie(s)"
                        : "given calibration file, extrapolated (provisional: no tie used)";
}

// summary.json of a live or replay run; returns its warnings (the navigation's, as `process` gives them).
std::vector<std::string> write_live_summary(const ProcessConfig& cfg, const drift::CalibrationModel& cal,
                                            const engine::Pipeline& p, std::uint64_t outputs, double elapsed,
                                            const std::string& out, const std::string& source) {
  ProcessSummary s;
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
  s.noise = p.noise_estimates();
  s.warnings = navigation_warnings(s.noise, cfg.engine, p);
  write_summary_json(s, (std::filesystem::path(out) / "summary.json").string());
  return s.warnings;
}

const char* transport_name(DdsConfig::Transport t) {
  switch (t) {
    case DdsConfig::Transport::kShm: return "shm";
    case DdsConfig::Transport::kUdpLoopback: return "udp-loopback";
    case DdsConfig::Transport::kUdp: return "udp";
    case DdsConfig::Transport::kDefault: break;
  }
  return "default";
}

LatencySummary latency_summary(const LatencyHistogram& h) {
  return {h.count(), h.quantile(0.50), h.quantile(0.99), h.max()};
}

}  // namespace

// --- OnboardNode ------------------------------------------------------------------------------------------

struct OnboardNode::Impl {
  OnboardConfig o;
  std::shared_ptr<LiveTieCalibration> tie;
  std::string fingerprint;
  std::filesystem::path ckpt_path;
  std::string rec_dir, rec_abs;
  std::string rec_rel;  // checkpoint.json "recording": relative to OUT, empty when outside
  std::optional<Checkpoint> ck;
  // In creation order (destroyed in reverse, as before the node was a class).
  std::optional<Recorder> recorder;
  std::optional<TrackWriterSet> writers;
  std::optional<onboard::CheckpointWriter> checkpoint_writer;  // after the files it makes durable
  std::optional<DdsNode> node;
  std::optional<InputSubscriber> inputs;
  std::optional<GravityWriter> gravity;
  std::optional<StatusWriter> status_writer;
  std::optional<SourceStatusSubscriber> source_sub;  // none when the permissions refuse the topic

  std::uint64_t outputs = 0;       // outputs of the sequence (replayed ones included)
  std::uint64_t publish_from = 0;  // outputs before this index were published by the interrupted run
  std::int64_t last_output_t = 0;
  std::int64_t last_t[2] = {0, 0};  // last recorded triax, nav t_ns
  // Latency: from a triax sample's source time stamp (the writer's clock) to the wall time the engine
  // processed its epoch (EpochTap), and to the wall time of the first gravity output after that
  // (the output that includes it; its time stamp is filter_delay_s earlier than the newest sample).
  struct Pending {
    std::int64_t t_ns, source_ns, receive_ns;
  };
  std::deque<Pending> pending;  // pushed triax, oldest first
  // The input being pushed (wall ns): when it was received and when the loop took it; the epochs it
  // completes are attributed to it (0 while a resume replays the recording: no latency then).
  std::int64_t cur_receive_ns = 0, cur_taken_ns = 0;
  bool finishing = false;
  std::uint64_t epochs_at_stop = 0;
  LatencyHistogram epoch_latency, output_latency;
  LatencyHistogram transport_latency, nav_wait_latency, queue_latency, engine_latency, all_but_nav_wait_latency,
      record_call;
  std::int64_t newest_processed_source_ns = 0;
  bool output_pending = false;
  std::optional<engine::Pipeline> pipeline;  // last: its callbacks use everything above

  // Loss accounting per input topic (0 triax, 1 nav): onboard_support.hpp, StreamTracker.
  onboard::StreamTracker track[2] = {{onboard::kRecordedTailWindow, true}, {onboard::kRecordedTailWindow, false}};
  std::uint64_t duplicates[2] = {0, 0};            // re-sent samples already recorded (dropped)
  std::uint64_t missing_in_recording[2] = {0, 0};  // resume: holes the replayed recording already had
  bool health_loss = false;
  static constexpr std::uint64_t kLoggedGaps = 20;  // gap warnings per topic; the rest only counted

  // The input publishers (README "Loss accounting"): their source status against what was received.
  struct Source {
    std::uint64_t id = 0;
    std::string name;
    bool have_status = false;
    SourceStatusMsg last;  // its latest status
    std::int64_t ended_at_ns = 0;  // wall ns its end-of-stream mark arrived (0: none)
    bool matched = false;          // its source-status writer is matched now
    std::int64_t gone_at_ns = 0;   // wall ns it unmatched without an end mark (0: not gone)
    bool warned = false;           // the "stopped without an end-of-stream mark" warning was given
    bool rx_triax = false, rx_nav = false;
    std::uint32_t rx_triax_seq = 0;
    std::int64_t rx_nav_t_ns = 0;
    std::uint64_t rx_triax_count = 0, rx_nav_count = 0;
  };
  std::vector<Source> sources;
  static constexpr std::size_t kMaxSources = 64;  // bounded: further sources are not tracked (warned once)
  bool sources_full_warned = false;
  Source* source(std::uint64_t id) {
    for (auto& s : sources)
      if (s.id == id) return &s;
    if (sources.size() >= kMaxSources) {
      if (!sources_full_warned) say(o.log, "live: WARNING: more than %zu input sources: the rest are not tracked", kMaxSources);
      sources_full_warned = true;
      return nullptr;
    }
    sources.push_back(Source{});
    sources.back().id = id;
    return &sources.back();
  }
  // Counted for a source that ended (its mark arrived some time ago: samples taken since) or left without
  // a mark (for long enough not to be a mark still on its way), or, at the stop, any source not matched.
  bool tail_counts(const Source& s, std::int64_t now_ns, bool at_stop) const {
    if (!s.have_status) return false;
    if (s.ended_at_ns > 0) return at_stop || now_ns - s.ended_at_ns > 2'000'000'000;
    if (s.gone_at_ns > 0) return at_stop || now_ns - s.gone_at_ns > 1'000'000'000;
    return at_stop && !s.matched;
  }
  // What the source's last status proves missing after the last sample received from it.
  std::uint64_t triax_tail(const Source& s) const {
    if (!s.last.has_triax || s.last.triax_written <= 0) return 0;
    if (!s.rx_triax) return static_cast<std::uint64_t>(s.last.triax_written);
    const std::uint32_t step = s.last.triax_last_seq - s.rx_triax_seq;  // wraps
    return step > 0x7fffffffu ? 0 : step;
  }
  std::uint64_t nav_tail(const Source& s) const {
    if (!s.last.has_nav || s.last.nav_written <= 0) return 0;
    if (!s.rx_nav) return static_cast<std::uint64_t>(s.last.nav_written);
    if (s.last.nav_last_t_ns <= s.rx_nav_t_ns) return 0;
    const std::int64_t nominal = track[1].nominal_interval();
    if (nominal <= 0) {
      const auto rx = static_cast<std::int64_t>(s.rx_nav_count);
      return s.last.nav_written > rx ? static_cast<std::uint64_t>(s.last.nav_written - rx) : 0;
    }
    return static_cast<std::uint64_t>(
        std::llround(static_cast<double>(s.last.nav_last_t_ns - s.rx_nav_t_ns) / static_cast<double>(nominal)));
  }
  std::uint64_t tail_lost(int k, bool at_stop) const {
    const std::int64_t now = wall_ns();
    std::uint64_t n = 0;
    for (const auto& s : sources)
      if (tail_counts(s, now, at_stop)) n += k == 0 ? triax_tail(s) : nav_tail(s);
    return n;
  }
  std::uint64_t lost(int k, bool at_stop = false) const { return track[k].missing() + tail_lost(k, at_stop); }
  void count_sources(std::uint32_t& known, std::uint32_t& ended, std::uint32_t& lost_n, bool at_stop) const {
    known = ended = lost_n = 0;
    const std::int64_t now = wall_ns();
    for (const auto& s : sources) {
      if (!s.have_status) continue;
      ++known;
      if (s.ended_at_ns > 0) ++ended;
      else if (tail_counts(s, now, at_stop)) ++lost_n;
    }
  }
  void on_source_status(const SourceStatusMsg& m, std::uint64_t from, std::int64_t receive_ns, bool replayed);
  void drain_source_statuses();
  void check_sources(bool at_stop);

  std::uint64_t checkpoints = 0;
  double checkpoint_total_s = 0, checkpoint_max_s = 0;
  std::string health = "ok";
  /// health as published: the publisher warning, and the loss so far.
  std::string health_text() const {
    const std::uint64_t lt = lost(0), ln = lost(1);
    if (!health_loss && lt + ln == 0) return health;
    std::string loss = "lost " + std::to_string(lt) + " triax (by seq), ~" + std::to_string(ln) + " nav";
    return health == "ok" ? "warning: " + loss : health + "; " + loss;
  }
  bool ran = false;

  mutable std::mutex status_mutex;
  OnboardStatus snapshot;

  explicit Impl(OnboardConfig config);
  OnboardSummary run(const StopToken& stop);
  std::string checkpoint_text(bool clean, const TrackSetPosition& tracks, std::uint64_t seq_outputs);
  std::vector<std::filesystem::path> durable_files() const;
  TrackSetPosition checkpoint();
  OnboardStatus current_status(OnboardStatus::Phase phase, double elapsed_s) const;
  void set_status(OnboardStatus s) {
    std::lock_guard<std::mutex> lock(status_mutex);
    snapshot = std::move(s);
  }
  void set_phase(OnboardStatus::Phase phase, double elapsed_s) { set_status(current_status(phase, elapsed_s)); }
};

OnboardNode::Impl::Impl(OnboardConfig config) : o(std::move(config)) {
  o.process = causal(o.process);
  if (!(o.checkpoint_s > 0)) throw std::invalid_argument("OnboardConfig::checkpoint_s: must be > 0");
  if (o.out_dir.empty()) throw std::invalid_argument("OnboardConfig::out_dir: empty");
  o.dds.validate();
  const ProcessConfig& cfg = o.process;
  const drift::CalibrationModel& cal = o.calibration;
  tie = make_ties(o, cfg);
  fingerprint = onboard::config_fingerprint(cfg, cal, onboard::ties_fingerprint_text(o.ties_file,
                                                                                      o.tie_b1_change_mgal_per_day));
  ckpt_path = std::filesystem::path(o.out_dir) / "checkpoint.json";
  rec_dir = !o.recording_dir.empty() ? o.recording_dir : (std::filesystem::path(o.out_dir) / "recording").string();
  if (o.resume) {
    ck = onboard::read_checkpoint(ckpt_path);
    if (ck->fingerprint != fingerprint) {
      throw std::runtime_error("--resume: the configuration fingerprint " + fingerprint + " (--config + --calibration) "
                               "differs from the checkpoint's " + ck->fingerprint + " in '" + ckpt_path.string() +
                               "': resume with the configuration and calibration of the interrupted run");
    }
    // The checkpoint names its recording relative to OUT (read_checkpoint refused anything else), so a
    // copied or moved OUT resumes its own copy; a recording outside OUT must be given again (--record).
    if (ck->recording.empty()) {
      if (o.recording_dir.empty()) {
        throw std::runtime_error("--resume: '" + ckpt_path.string() + "': the interrupted run recorded outside '" +
                                 o.out_dir + "' (field 'recording' is null): pass its --record again");
      }
    } else {
      const std::filesystem::path own = std::filesystem::path(o.out_dir) / ck->recording;
      if (!o.recording_dir.empty() &&
          std::filesystem::weakly_canonical(o.recording_dir) != std::filesystem::weakly_canonical(own)) {
        throw std::runtime_error("--resume: --record '" + o.recording_dir + "' is not the checkpoint's recording '" +
                                 own.string() + "'");
      }
      std::error_code ec;
      if (!std::filesystem::is_directory(own, ec)) {
        throw std::runtime_error("--resume: cannot resume: the checkpoint's recording '" + own.string() +
                                 "' (field 'recording' of '" + ckpt_path.string() + "') is not a folder");
      }
      rec_dir = own.string();
    }
  } else if (std::filesystem::exists(ckpt_path)) {
    throw std::runtime_error("'" + o.out_dir + "' holds the checkpoint of an earlier run (" + ckpt_path.string() +
                             "): pass --resume to continue it, or use another --out");
  }
  o.recording_dir = rec_dir;
  std::filesystem::create_directories(o.out_dir);
  RecorderOptions ropt;
  ropt.append = o.resume;
  // NORMAL even with --sync full: a FULL commit fsyncs inside the recorder's lock, which stalls the live
  // loop (and its latency) for the disk's time. The checkpoint writer fsyncs the WAL instead, off the loop,
  // before each checkpoint, so what a checkpoint counts is durable all the same.
  ropt.synchronous_full = false;
  recorder.emplace(rec_dir, ropt);
  if (ck) {
    const auto at = recorder->stats_at_open();
    if (at.triax < ck->triax || at.nav < ck->nav || at.last_id < ck->last_id) {
      throw std::runtime_error("--resume: the recording " + recorder->db_path() + " holds " + std::to_string(at.triax) +
                               " triax / " + std::to_string(at.nav) + " nav samples (last id " +
                               std::to_string(at.last_id) + "), fewer than the checkpoint's " +
                               std::to_string(ck->triax) + " / " + std::to_string(ck->nav) + " (id " +
                               std::to_string(ck->last_id) + "): lost or replaced");
    }
    if (ck->last_id > 0 && at.start_ns != ck->recording_start_ns) {
      throw std::runtime_error("--resume: the recording " + recorder->db_path() + " starts at " +
                               models::format_iso8601_utc_ns(at.start_ns) + ", the checkpoint's (field "
                               "'recording_start_ns' of '" + ckpt_path.string() + "') at " +
                               models::format_iso8601_utc_ns(ck->recording_start_ns) +
                               ": not the interrupted run's recording");
    }
  }
  // anomaly.nc is made from the whole anomaly.csv at a clean stop (below); a resumed run's old one, made
  // at the previous stop, no longer matches the CSV that is about to be continued.
  for (const char* stale : {"anomaly.nc", "anomaly.nc.partial"}) std::filesystem::remove(std::filesystem::path(o.out_dir) / stale);
  TrackWriterOptions topt;
  topt.append = o.resume;
  if (ck) topt.cut_to = ck->tracks;
  writers.emplace(o.out_dir, topt);
  checkpoint_writer.emplace(ckpt_path, durable_files(), o.sync_full);
  rec_abs = std::filesystem::absolute(rec_dir).lexically_normal().string();
  rec_rel = onboard::recording_relative_to_out(o.out_dir, rec_dir);
  node.emplace(o.dds);
  InputSubscriber::Options sopt;
  sopt.durable = o.durable_inputs;
  inputs.emplace(*node, sopt);
  gravity.emplace(*node);
  status_writer.emplace(*node);
  try {
    source_sub.emplace(*node);
  } catch (const std::exception& e) {  // e.g. DDS-Security permissions made before the topic existed
    say(o.log, "live: WARNING: %s: no source status (rt/auvgrav/source_status): the tail of a stream whose "
        "publisher leaves cannot be counted", e.what());
  }
  const auto on_epoch = [this](const engine::EpochTerms& e) {
    if (tie) on_tie_epoch(*tie, *pipeline, e, "live", o.log);
    while (!pending.empty() && pending.front().t_ns != e.t_sensor_ns) pending.pop_front();  // rejected ones
    if (pending.empty()) return;
    if (finishing) {  // the end of the stream completes these epochs, not an input: no latency
      ++epochs_at_stop;
      pending.pop_front();
      return;
    }
    const std::int64_t now = wall_ns();
    const Pending& p = pending.front();
    epoch_latency.add(seconds_from_ns(now - p.source_ns));
    if (cur_taken_ns > 0) {
      const double transport = seconds_from_ns(p.receive_ns - p.source_ns);
      // The input that completed the epoch may have been received before the triax sample (the topics are
      // taken in turn): then nothing was waited for, and the queue counts from the triax sample's reception.
      // The four parts add up to the whole latency exactly.
      const std::int64_t ready_ns = std::max(cur_receive_ns, p.receive_ns);
      const double queue = seconds_from_ns(cur_taken_ns - ready_ns);
      const double engine = seconds_from_ns(now - cur_taken_ns);
      transport_latency.add(transport);
      nav_wait_latency.add(seconds_from_ns(ready_ns - p.receive_ns));
      queue_latency.add(queue);
      engine_latency.add(engine);
      all_but_nav_wait_latency.add(transport + queue + engine);
    }
    newest_processed_source_ns = p.source_ns;
    output_pending = true;
    pending.pop_front();
  };
  pipeline.emplace(
      cfg.engine, cal,
      [this](const engine::TrackPoint& p) {
        writers->write(p);  // skips the points the (resumed) files hold
        if (outputs >= publish_from) {
          gravity->publish(p);
          const std::int64_t now = wall_ns();
          recorder->record(p, now);
          if (output_pending) output_latency.add(seconds_from_ns(now - newest_processed_source_ns));
          if (o.on_output) o.on_output(p);
        }
        output_pending = false;
        last_output_t = p.t_ns;
        ++outputs;
      },
      on_epoch);
  if (tie) pipeline->set_calibration(tie->provisional(), engine::kFlagCalibrationProvisional);
  snapshot = current_status(OnboardStatus::Phase::kReady, 0);
}

OnboardStatus OnboardNode::Impl::current_status(OnboardStatus::Phase phase, double elapsed_s) const {
  OnboardStatus s;
  s.phase = phase;
  s.triax_received = inputs->triax_stats().received;
  s.nav_received = inputs->nav_stats().received;
  s.outputs = outputs;
  s.counters = pipeline->counters();
  s.last_output_t_ns = last_output_t;
  s.triax_publishers = inputs->triax_publishers();
  s.nav_publishers = inputs->nav_publishers();
  s.health = health_text();
  s.triax_lost = lost(0, phase == OnboardStatus::Phase::kStopped);
  s.nav_lost = lost(1, phase == OnboardStatus::Phase::kStopped);
  s.triax_tail_lost = tail_lost(0, phase == OnboardStatus::Phase::kStopped);
  s.nav_tail_lost = tail_lost(1, phase == OnboardStatus::Phase::kStopped);
  count_sources(s.sources, s.sources_ended, s.sources_lost, phase == OnboardStatus::Phase::kStopped);
  s.triax_duplicates = duplicates[0];
  s.nav_duplicates = duplicates[1];
  s.checkpoints = checkpoints;
  s.elapsed_s = elapsed_s;
  return s;
}

std::vector<std::filesystem::path> OnboardNode::Impl::durable_files() const {
  return {recorder->db_path(), recorder->db_path() + "-wal", writers->csv_path(), writers->geojson_path(),
          writers->mgd77t_path()};
}

std::string OnboardNode::Impl::checkpoint_text(bool clean, const TrackSetPosition& tracks, std::uint64_t seq_outputs) {
  const RecordingStats rs = recorder->stats();
  nlohmann::json j = {
      {"format", onboard::kCheckpointFormat},
      {"version", onboard::kCheckpointVersion},
      {"recording", rec_rel.empty() ? nlohmann::json(nullptr) : nlohmann::json(rec_rel)},
      {"recording_start_ns", rs.last_id > 0 ? rs.start_ns : 0},
      {"config_fingerprint", fingerprint},
      {"inputs_recorded", {{"triax", rs.triax}, {"nav", rs.nav}}},
      {"last_t_ns", {{"triax", last_t[0]}, {"nav", last_t[1]}}},
      {"recording_last_id", rs.last_id},
      {"outputs", seq_outputs},
      {"last_output_t_ns", last_output_t},
      {"tracks", {{"csv", onboard::position_json(tracks.csv)}, {"geojson", onboard::position_json(tracks.geojson)},
                  {"m77t", onboard::position_json(tracks.m77t)}}},
      {"clean", clean},
      {"written_utc", models::format_iso8601_utc_ns(wall_ns())},
      {"note", "auvgrav live --resume reads this; tracks: file sizes and points up to the last checkpoint "
               "(cut back to them on resume); clean: written after a clean stop, whose filter-tail outputs "
               "(after these positions) are replaced on resume"}};
  return j.dump(2) + "\n";
}

// A checkpoint: the recording committed first, then the track files flushed to the OS; the checkpoint
// writer makes them durable (--sync full) before it writes checkpoint.json, off this thread, so everything
// the checkpoint counts is on disk before it is written. checkpoint_*_s: this thread's time.
TrackSetPosition OnboardNode::Impl::checkpoint() {
  const auto t0 = std::chrono::steady_clock::now();
  recorder->flush();
  const TrackSetPosition tracks = writers->flush(false);
  checkpoint_writer->submit(checkpoint_text(false, tracks, outputs));
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++checkpoints;
  checkpoint_total_s += dt;
  checkpoint_max_s = std::max(checkpoint_max_s, dt);
  return tracks;
}

// A source status received (or replayed from the recording on --resume: from 0). The status is keyed by
// the participant that wrote it (`from`), which also writes the data; recorded as keyed.
void OnboardNode::Impl::on_source_status(const SourceStatusMsg& msg, std::uint64_t from, std::int64_t receive_ns,
                                         bool replayed) {
  SourceStatusMsg m = msg;
  if (from != 0) m.source_id = from;
  if (m.source_id == 0) return;
  Source* src = source(m.source_id);
  if (src == nullptr) return;
  if (!replayed) recorder->record(m, receive_ns);
  src->name = m.source_name.empty() ? "(unnamed)" : m.source_name;
  src->last = m;
  src->have_status = true;
  if (!replayed && src->gone_at_ns > 0) {
    src->gone_at_ns = 0;
    src->warned = false;
    say(o.log, "live: source %s is back", src->name.c_str());
  }
  if (!m.end_of_stream) {
    src->ended_at_ns = 0;
    return;
  }
  if (src->ended_at_ns == 0) {
    src->ended_at_ns = replayed ? 1 : wall_ns();  // replayed: ended long ago
    if (!replayed)
      say(o.log, "live: source %s ended its stream (end-of-stream mark): %lld triax written (last seq %u), %lld nav",
          src->name.c_str(), static_cast<long long>(m.triax_written), m.triax_last_seq,
          static_cast<long long>(m.nav_written));
  }
}

void OnboardNode::Impl::drain_source_statuses() {
  if (!source_sub) return;
  Received<SourceStatusMsg> r;
  std::uint64_t from = 0;
  while (source_sub->poll(r, from, std::chrono::milliseconds(0))) on_source_status(r.sample, from, r.receive_time_ns, false);
}

// The sources' match changes, and the warning for one that left without an end-of-stream mark.
void OnboardNode::Impl::check_sources(bool at_stop) {
  if (!source_sub) return;
  drain_source_statuses();
  const auto events = source_sub->take_match_events();
  if (!events.empty()) drain_source_statuses();  // a mark written just before the writer left
  for (const auto& ev : events) {
    Source* src = source(ev.source_id);
    if (src == nullptr) continue;
    if (ev.change > 0) {
      src->matched = true;
      if (src->gone_at_ns > 0 && src->have_status) say(o.log, "live: source %s is back", src->name.c_str());
      src->gone_at_ns = 0;
      src->warned = false;
    } else if (ev.change < 0) {
      src->matched = false;
      if (src->ended_at_ns == 0) src->gone_at_ns = ev.t_ns;
    }
  }
  const std::int64_t now = wall_ns();
  for (auto& src : sources) {
    if (src.warned || src.ended_at_ns > 0 || !tail_counts(src, now, at_stop)) continue;
    src.warned = true;
    std::string last;
    if (src.last.has_triax) last += "triax seq " + std::to_string(src.last.triax_last_seq);
    if (src.last.has_nav)
      last += std::string(last.empty() ? "" : ", ") + "nav " + models::format_iso8601_utc_ns(src.last.nav_last_t_ns);
    const std::uint64_t tt = triax_tail(src), tn = nav_tail(src);
    if (tt + tn > 0) health_loss = true;
    say(o.log,
        "live: WARNING: source %s stopped without an end-of-stream mark; samples after its last status (%s) cannot "
        "be counted; that status proves %llu triax and %llu nav missing after the last received",
        src.name.c_str(), last.c_str(), static_cast<unsigned long long>(tt), static_cast<unsigned long long>(tn));
  }
}

OnboardSummary OnboardNode::Impl::run(const StopToken& stop) {
  if (ran) throw std::logic_error("OnboardNode::run: called twice");
  ran = true;
  engine::Pipeline& pl = *pipeline;
  InputSubscriber& in_sub = *inputs;
  // Resume: rebuild the engine state from the recording (outputs already written are skipped by the
  // writers, already published ones are not published again).
  std::uint64_t replayed = 0, replay_outputs = 0;
  double replay_s = 0;
  if (ck) {
    set_phase(OnboardStatus::Phase::kReplaying, 0);
    const auto t0 = std::chrono::steady_clock::now();
    RecordingReader reader(recorder->db_path(), RecordingReader::Order::kRecorded);
    const std::uint64_t after = reader.count_after(kRosTopicGravity, ck->last_id);
    publish_from = ck->outputs + (ck->clean ? 0 : after);
    RecordedMessage m;
    while (reader.next(m)) {
      if (const auto* t = std::get_if<TriaxSample>(&m.sample)) {
        track[0].add(t->t_ns, t->seq, 0);
        last_t[0] = t->t_ns;
        pl.push_triax(*t);
        ++replayed;
      } else if (const auto* n = std::get_if<NavSample>(&m.sample)) {
        track[1].add(n->t_ns, 0, 0);
        last_t[1] = n->t_ns;
        pl.push_nav(*n);
        ++replayed;
      } else if (const auto* ss = std::get_if<SourceStatusMsg>(&m.sample)) {
        on_source_status(*ss, 0, m.timestamp_ns, true);  // absent from a recording made before the topic
      }
    }
    // The replayed samples carry no writer: each source's last received is the recording's last.
    for (auto& src : sources) {
      if (src.last.has_triax && !track[0].empty()) {
        src.rx_triax = true;
        src.rx_triax_seq = track[0].last_seq();
      }
      if (src.last.has_nav && !track[1].empty()) {
        src.rx_nav = true;
        src.rx_nav_t_ns = track[1].last_t_ns();
      }
    }
    replay_outputs = outputs;
    missing_in_recording[0] = track[0].missing();
    missing_in_recording[1] = track[1].missing();
    if (last_t[0] < ck->last_t_triax_ns || last_t[1] < ck->last_t_nav_ns) {
      throw std::runtime_error("--resume: the recording " + recorder->db_path() + " ends before the checkpoint's "
                               "last_t_ns (triax " + models::format_iso8601_utc_ns(ck->last_t_triax_ns) + ", nav " +
                               models::format_iso8601_utc_ns(ck->last_t_nav_ns) + "): not the interrupted run's recording");
    }
    replay_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (publish_from > outputs) {
      say(o.log, "live: WARNING: the interrupted run published %llu outputs, the replay gives %llu",
          static_cast<unsigned long long>(publish_from), static_cast<unsigned long long>(outputs));
    }
    say(o.log,
        "live: resumed %s: %llu inputs replayed in %.2f s, %llu outputs (%llu already in the track files; "
        "%llu bytes cut back to the checkpoint, %llu bytes of partial tail dropped)",
        rec_abs.c_str(), static_cast<unsigned long long>(replayed), replay_s, static_cast<unsigned long long>(outputs),
        static_cast<unsigned long long>(ck->tracks.csv.points),
        static_cast<unsigned long long>(writers->csv_repair().cut_bytes + writers->geojson_repair().cut_bytes +
                                        writers->mgd77t_repair().cut_bytes),
        static_cast<unsigned long long>(writers->csv_repair().dropped_bytes +
                                        writers->geojson_repair().dropped_bytes +
                                        writers->mgd77t_repair().dropped_bytes));
  }
  TrackSetPosition last_tracks = checkpoint();
  const auto start = std::chrono::steady_clock::now();
  auto last_rx = start, last_status = start, last_checkpoint = start, last_snapshot = start, last_source_check = start;
  const auto checkpoint_every = std::chrono::duration<double>(o.checkpoint_s);
  bool had_data = false;
  std::uint64_t boundary_duplicates[2] = {0, 0};  // resume: re-sent samples before the first new one
  std::uint64_t boundary_missing[2] = {0, 0};     // resume: missing at the first new sample (the outage)
  bool first_new[2] = {ck.has_value(), ck.has_value()};
  say(o.log, "live: listening on domain %d (%s), recording to %s", o.dds.domain_id, transport_name(o.dds.transport),
      rec_dir.c_str());
  set_phase(OnboardStatus::Phase::kListening, 0);
  Input in;
  // A sample that is not a re-sent duplicate: counts the hole before it (steady state, after a rediscovery
  // or across a restart alike), warns, and is recorded before it is processed (nothing received is lost).
  const auto on_new = [&](int k, std::int64_t t_ns, std::uint32_t seq, std::uint64_t writer, std::uint64_t source_id) {
    const std::uint64_t missing = track[k].add(t_ns, seq, writer);
    if (Source* src = source_id != 0 ? source(source_id) : nullptr) {
      if (k == 0) {
        src->rx_triax = true;
        src->rx_triax_seq = seq;
        ++src->rx_triax_count;
      } else if (!src->rx_nav || t_ns > src->rx_nav_t_ns) {
        src->rx_nav = true;
        src->rx_nav_t_ns = t_ns;
        ++src->rx_nav_count;
      }
    }
    if (first_new[k]) {
      first_new[k] = false;
      boundary_missing[k] = missing;
    }
    if (missing > 0) {
      health_loss = true;
      if (track[k].gap_events() <= kLoggedGaps) {
        say(o.log, "live: WARNING: %llu %s sample(s) missing before %s (%s)%s",
            static_cast<unsigned long long>(missing), k == 0 ? "triax" : "nav",
            models::format_iso8601_utc_ns(t_ns).c_str(),
            k == 0 ? ("by seq, now " + std::to_string(seq)).c_str() : "estimated from the nav interval",
            track[k].gap_events() == kLoggedGaps ? "; further gaps are counted, not logged" : "");
      }
    }
  };
  while (!stop.stop_requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (in_sub.poll(in, std::chrono::milliseconds(100))) {
      // Record first: nothing received is lost, whatever processing makes of it.
      if (in.is_triax()) {
        const auto& s = std::get<TriaxSample>(in.sample);
        if (track[0].holds(s.t_ns, s.seq, in.writer_id)) {
          ++duplicates[0];  // re-sent from the publisher's history, already recorded
          if (first_new[0]) ++boundary_duplicates[0];
        } else {
          on_new(0, s.t_ns, s.seq, in.writer_id, in.source_id);
          cur_receive_ns = in.receive_time_ns;
          cur_taken_ns = wall_ns();
          recorder->record(s, in.receive_time_ns);
          record_call.add(seconds_from_ns(wall_ns() - cur_taken_ns));
          last_t[0] = s.t_ns;
          pending.push_back({s.t_ns, in.source_time_ns, in.receive_time_ns});
          if (pending.size() > 1000000) pending.pop_front();  // bounded (a long navigation outage)
          pl.push_triax(s);
        }
      } else {
        const auto& s = std::get<NavSample>(in.sample);
        if (track[1].holds(s.t_ns, 0, in.writer_id)) {
          ++duplicates[1];
          if (first_new[1]) ++boundary_duplicates[1];
        } else {
          on_new(1, s.t_ns, 0, in.writer_id, in.source_id);
          cur_receive_ns = in.receive_time_ns;
          cur_taken_ns = wall_ns();
          recorder->record(s, in.receive_time_ns);
          record_call.add(seconds_from_ns(wall_ns() - cur_taken_ns));
          last_t[1] = s.t_ns;
          pl.push_nav(s);
        }
      }
      had_data = true;
      last_rx = now;
    }
    if (now - last_source_check >= std::chrono::milliseconds(100)) {  // not per sample
      check_sources(false);
      last_source_check = now;
    }
    for (const auto& ev : in_sub.take_match_events()) {
      const char* topic = ev.topic == InputTopic::kTriax ? "triax" : "nav";
      say(o.log, "live: %s publisher %s (now %d)", topic, ev.change > 0 ? "appeared" : "left", ev.current_count);
      if (ev.topic == InputTopic::kTriax && ev.current_count > 1) {
        health = "warning: " + std::to_string(ev.current_count) + " triax publishers on the topic";
        say(o.log, "live: WARNING: %d triax publishers on one topic: samples may interleave", ev.current_count);
      }
    }
    if (now - last_status >= std::chrono::seconds(1)) {
      EngineStatusMsg st;
      st.t_ns = wall_ns();
      st.set_counters(pl.counters());
      st.lag_s = last_output_t ? seconds_from_ns(st.t_ns - last_output_t) : 0.0;
      st.health = health_text();
      const drift::CalibrationModel& now_cal = tie ? tie->current() : o.calibration;
      st.drift_b0_mps2 = now_cal.parameter(drift::Parameter::kB0).value;
      st.drift_b1_mps2_per_day = now_cal.parameter(drift::Parameter::kB1).value;
      st.thermal_c_mps2_per_K = now_cal.parameter(drift::Parameter::kC).value;
      st.thermal_d_mps2_per_Kps = now_cal.parameter(drift::Parameter::kD).value;
      st.triax_publishers = static_cast<std::uint32_t>(in_sub.triax_publishers());
      st.nav_publishers = static_cast<std::uint32_t>(in_sub.nav_publishers());
      st.triax_lost = static_cast<std::int64_t>(lost(0));
      st.nav_lost = static_cast<std::int64_t>(lost(1));
      st.triax_tail_lost = static_cast<std::int64_t>(tail_lost(0, false));
      st.nav_tail_lost = static_cast<std::int64_t>(tail_lost(1, false));
      st.triax_duplicates = static_cast<std::int64_t>(duplicates[0]);
      st.nav_duplicates = static_cast<std::int64_t>(duplicates[1]);
      count_sources(st.sources, st.sources_ended, st.sources_lost, false);
      status_writer->publish(st);
      recorder->record(st, st.t_ns);
      last_status = now;
      if (o.on_status) o.on_status(current_status(OnboardStatus::Phase::kListening,
                                                  std::chrono::duration<double>(now - start).count()));
    }
    if (now - last_checkpoint >= checkpoint_every) {
      last_tracks = checkpoint();
      last_checkpoint = now;
    }
    if (now - last_snapshot >= std::chrono::milliseconds(100)) {
      set_phase(OnboardStatus::Phase::kListening, std::chrono::duration<double>(now - start).count());
      last_snapshot = now;
    }
    const double idle = std::chrono::duration<double>(now - last_rx).count();
    if (o.idle_exit_s > 0 && had_data && idle > o.idle_exit_s && in_sub.triax_publishers() == 0 &&
        in_sub.nav_publishers() == 0)
      break;
    if (o.idle_exit_s > 0 && !had_data && idle > o.wait_for_publishers_s + o.idle_exit_s) {
      std::string why;
      for (const auto& st : {in_sub.triax_stats(), in_sub.nav_stats()}) {
        if (st.incompatible_writers > 0 && why.empty()) {
          why = "; " + std::to_string(st.incompatible_writers) + " writer(s) offered an incompatible " +
                st.incompatible_policy + " QoS" +
                (st.incompatible_policy == "DURABILITY" ? " (VOLATILE writers need --volatile-inputs)" : "");
        }
      }
      throw std::runtime_error("no input arrived within " + std::to_string(o.wait_for_publishers_s + o.idle_exit_s) +
                               " s on domain " + std::to_string(o.dds.domain_id) + why);
    }
    if (o.max_duration_s > 0 && std::chrono::duration<double>(now - start).count() > o.max_duration_s) break;
  }
  set_phase(OnboardStatus::Phase::kFinishing, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  // The sources at the stop: one that left (or never came back after a restart) without an end mark is
  // warned about; one still publishing is not counted (its samples are on the way; a --resume gets them).
  check_sources(true);
  for (const auto& src : sources) {
    if (src.have_status && src.matched && src.ended_at_ns == 0)
      say(o.log, "live: source %s still publishing at the stop (last status: %lld triax, seq %u; %lld nav): its "
          "samples not received yet are not counted as lost", src.name.c_str(),
          static_cast<long long>(src.last.triax_written), src.last.triax_last_seq,
          static_cast<long long>(src.last.nav_written));
  }
  // Clean stop: a checkpoint of the sequence so far, then the filter's tail (edge outputs) so that the
  // files are complete; a later --resume cuts the tail off again and continues the sequence.
  last_tracks = checkpoint();
  const std::uint64_t seq_outputs = outputs;
  finishing = true;
  pl.finish();
  if (tie) finish_ties(*tie, "live", o.log);
  gravity->wait_for_acknowledgments(std::chrono::milliseconds(2000));
  recorder->close();
  writers->close();
  checkpoint_writer->drain();  // the clean checkpoint comes last
  if (o.sync_full) {
    for (const auto& f : durable_files()) onboard::fsync_path(f);
  }
  onboard::write_atomically(ckpt_path, checkpoint_text(true, last_tracks, seq_outputs), o.sync_full);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<std::string> warnings = write_live_summary(o.process, tie ? tie->current() : o.calibration, pl, outputs,
                                                         elapsed, o.out_dir, calibration_source(o.calibration, tie.get()));
  if (tie) onboard::add_summary_field(o.out_dir, "tie_calibration", tie_summary(o, *tie));
  {  // anomaly.nc from the finished anomaly.csv (live's files are continued across restarts; a NetCDF is not)
    auto nc = netcdf_track_options(o.process, tie ? tie->current() : o.calibration,
                                   calibration_source(o.calibration, tie.get()), "auvgrav live");
    nc.summary += " Computed onboard by auvgrav live (causal path); made from the whole anomaly.csv at the stop.";
    if (tie)
      nc.attributes.emplace_back("calibration_note",
                                 std::string(kTiesCalibrationNote));
    write_netcdf_track_from_csv(writers->csv_path(), (std::filesystem::path(o.out_dir) / "anomaly.nc").string(), nc);
  }

  OnboardSummary s;
  s.out_dir = o.out_dir;
  s.recording_dir = rec_dir;
  s.warnings = std::move(warnings);
  s.triax = in_sub.triax_stats();
  s.nav = in_sub.nav_stats();
  s.counters = pl.counters();
  s.outputs = outputs;
  s.filter_delay_s = pl.filter_delay_s();
  s.latency = latency_summary(epoch_latency);
  s.output_latency = latency_summary(output_latency);
  s.latency_epochs_at_stop = epochs_at_stop;
  s.transport_latency = latency_summary(transport_latency);
  s.nav_wait_latency = latency_summary(nav_wait_latency);
  s.queue_latency = latency_summary(queue_latency);
  s.engine_latency = latency_summary(engine_latency);
  s.all_but_nav_wait_latency = latency_summary(all_but_nav_wait_latency);
  s.record_call = latency_summary(record_call);
  s.elapsed_s = elapsed;
  s.checkpoints = checkpoints;
  s.checkpoint_mean_s = checkpoints ? checkpoint_total_s / static_cast<double>(checkpoints) : 0.0;
  s.checkpoint_max_s = checkpoint_max_s;
  const std::uint64_t written = checkpoint_writer->written();
  s.checkpoint_write_mean_s = written ? checkpoint_writer->total_s() / static_cast<double>(written) : 0.0;
  s.checkpoint_write_max_s = checkpoint_writer->max_s();
  s.checkpoints_superseded = checkpoint_writer->superseded();
  s.ties = tie;
  for (int k = 0; k < 2; ++k) {
    LossSummary& l = k == 0 ? s.triax_loss : s.nav_loss;
    l.recorded = k == 0 ? recorder->stats().triax : recorder->stats().nav;
    l.tail_missing = tail_lost(k, true);
    l.missing = track[k].missing() + l.tail_missing;
    l.missing_before_resume = missing_in_recording[k];
    l.gap_events = track[k].gap_events();
    l.duplicates = duplicates[k];
    l.seq_restarts = track[k].seq_restarts();
    l.out_of_order = track[k].out_of_order();
    l.dds_sample_lost = (k == 0 ? s.triax : s.nav).lost;
    l.missing_fraction = l.missing + l.recorded > 0
                             ? static_cast<double>(l.missing) / static_cast<double>(l.missing + l.recorded)
                             : 0.0;
  }
  if (s.triax_loss.missing > 0 || s.nav_loss.missing > 0) {
    say(o.log,
        "live: WARNING: samples LOST (never received): %llu triax by seq (%.3g %% of the stream), about %llu nav "
        "from its interval (%.3g %%); of them %llu triax and %llu nav after the last received from a source that "
        "ended or left (its source status); the outputs around each gap are flagged by the engine (triax/nav gap). "
        "Counted over the whole recording%s.",
        static_cast<unsigned long long>(s.triax_loss.missing), 100 * s.triax_loss.missing_fraction,
        static_cast<unsigned long long>(s.nav_loss.missing), 100 * s.nav_loss.missing_fraction,
        static_cast<unsigned long long>(s.triax_loss.tail_missing),
        static_cast<unsigned long long>(s.nav_loss.tail_missing), ck ? ", the resumed part included" : "");
  }
  const auto loss_json = [](const LossSummary& l) {
    return nlohmann::json{{"recorded", l.recorded},
                          {"missing", l.missing},
                          {"tail_missing", l.tail_missing},
                          {"missing_fraction", l.missing_fraction},
                          {"missing_before_resume", l.missing_before_resume},
                          {"gap_events", l.gap_events},
                          {"duplicates_dropped", l.duplicates},
                          {"seq_restarts", l.seq_restarts},
                          {"out_of_order", l.out_of_order},
                          {"dds_sample_lost", l.dds_sample_lost}};
  };
  const auto latency_json = [](const LatencySummary& l) {
    return nlohmann::json{{"count", l.count}, {"p50_s", l.p50_s}, {"p99_s", l.p99_s}, {"max_s", l.max_s}};
  };
  nlohmann::json sources_json = nlohmann::json::array();
  for (const auto& src : sources) {
    if (!src.have_status) continue;
    SourceSummary ss;
    ss.source_id = src.id;
    ss.name = src.name;
    ss.end_of_stream = src.ended_at_ns > 0;
    ss.lost = !ss.end_of_stream && tail_counts(src, wall_ns(), true);
    ss.has_triax = src.last.has_triax;
    ss.has_nav = src.last.has_nav;
    ss.triax_written = src.last.triax_written;
    ss.nav_written = src.last.nav_written;
    ss.triax_unmatched = src.last.triax_unmatched;
    ss.nav_unmatched = src.last.nav_unmatched;
    ss.triax_last_seq = src.last.triax_last_seq;
    ss.nav_last_t_ns = src.last.nav_last_t_ns;
    ss.triax_received_any = src.rx_triax;
    ss.triax_received_last_seq = src.rx_triax_seq;
    const bool counted = tail_counts(src, wall_ns(), true);
    ss.triax_tail_missing = counted ? triax_tail(src) : 0;
    ss.nav_tail_missing = counted ? nav_tail(src) : 0;
    char id_hex[17];
    std::snprintf(id_hex, sizeof id_hex, "%016llx", static_cast<unsigned long long>(ss.source_id));
    sources_json.push_back({{"source_id", id_hex},
                            {"name", ss.name},
                            {"end_of_stream", ss.end_of_stream},
                            {"lost_without_end_of_stream", ss.lost},
                            {"triax_written", ss.has_triax ? nlohmann::json(ss.triax_written) : nlohmann::json(nullptr)},
                            {"triax_last_seq", ss.has_triax ? nlohmann::json(ss.triax_last_seq) : nlohmann::json(nullptr)},
                            {"triax_received_last_seq",
                             ss.triax_received_any ? nlohmann::json(ss.triax_received_last_seq) : nlohmann::json(nullptr)},
                            {"triax_written_unmatched", ss.triax_unmatched},
                            {"triax_tail_missing", ss.triax_tail_missing},
                            {"nav_written", ss.has_nav ? nlohmann::json(ss.nav_written) : nlohmann::json(nullptr)},
                            {"nav_last_t", ss.has_nav && ss.nav_written > 0
                                               ? nlohmann::json(models::format_iso8601_utc_ns(ss.nav_last_t_ns))
                                               : nlohmann::json(nullptr)},
                            {"nav_written_unmatched", ss.nav_unmatched},
                            {"nav_tail_missing", ss.nav_tail_missing}});
    s.sources.push_back(std::move(ss));
  }
  nlohmann::json resume_json = nullptr;
  if (ck) {
    ResumeSummary r;
    r.replayed_inputs = replayed;
    r.replayed_outputs = replay_outputs;
    r.replay_s = replay_s;
    r.outputs_already_published = publish_from;
    r.track_points_kept = ck->tracks.csv.points;
    r.track_bytes_cut =
        writers->csv_repair().cut_bytes + writers->geojson_repair().cut_bytes + writers->mgd77t_repair().cut_bytes;
    r.track_bytes_dropped = writers->csv_repair().dropped_bytes + writers->geojson_repair().dropped_bytes +
                            writers->mgd77t_repair().dropped_bytes;
    r.triax_backlog_duplicates = boundary_duplicates[0];
    r.nav_backlog_duplicates = boundary_duplicates[1];
    r.triax_unrecovered = boundary_missing[0];
    r.nav_unrecovered_estimate = boundary_missing[1];
    resume_json = {{"replayed_inputs", r.replayed_inputs},
                   {"replayed_outputs", r.replayed_outputs},
                   {"replay_s", r.replay_s},
                   {"outputs_already_published", r.outputs_already_published},
                   {"track_points_kept", r.track_points_kept},
                   {"track_bytes_cut", r.track_bytes_cut},
                   {"track_bytes_dropped", r.track_bytes_dropped},
                   {"triax_backlog_duplicates", r.triax_backlog_duplicates},
                   {"nav_backlog_duplicates", r.nav_backlog_duplicates},
                   {"triax_unrecovered", r.triax_unrecovered},
                   {"nav_unrecovered_estimate", r.nav_unrecovered_estimate}};
    if (r.triax_unrecovered > 0 || r.nav_unrecovered_estimate > 0) {
      say(o.log,
          "live: WARNING: the outage was not fully covered by the publishers' history: %llu triax samples "
          "(by seq) and about %llu nav samples missing",
          static_cast<unsigned long long>(r.triax_unrecovered), static_cast<unsigned long long>(r.nav_unrecovered_estimate));
    }
    s.resume = r;
  }
  onboard::add_summary_field(
      o.out_dir, "live",
      {{"triax_received", s.triax.received},
       {"nav_received", s.nav.received},
       {"triax_lost", s.triax_loss.missing},
       {"nav_lost", s.nav_loss.missing},
       {"triax_duplicates", s.triax_loss.duplicates},
       {"nav_duplicates", s.nav_loss.duplicates},
       {"loss_note", kOnboardLossNote},
       {"triax_loss", loss_json(s.triax_loss)},
       {"nav_loss", loss_json(s.nav_loss)},
       {"sources", sources_json},
       {"max_triax_publishers", s.triax.max_publishers},
       {"max_nav_publishers", s.nav.max_publishers},
       {"triax_incompatible_writers", s.triax.incompatible_writers},
       {"nav_incompatible_writers", s.nav.incompatible_writers},
       {"latency_count", s.latency.count},
       {"latency_p50_s", s.latency.p50_s},
       {"latency_p99_s", s.latency.p99_s},
       {"latency_max_s", s.latency.max_s},
       {"latency_epochs_at_stop", s.latency_epochs_at_stop},
       {"output_latency_count", s.output_latency.count},
       {"output_latency_p50_s", s.output_latency.p50_s},
       {"output_latency_p99_s", s.output_latency.p99_s},
       {"filter_delay_s", s.filter_delay_s},
       {"latency_note", kOnboardLatencyNote},
       {"latency_breakdown",
        {{"transport", latency_json(s.transport_latency)},
         {"nav_wait", latency_json(s.nav_wait_latency)},
         {"queue", latency_json(s.queue_latency)},
         {"engine", latency_json(s.engine_latency)},
         {"all_but_nav_wait", latency_json(s.all_but_nav_wait_latency)},
         {"record_call", latency_json(s.record_call)}}},
       {"checkpoints", s.checkpoints},
       {"checkpoint_mean_s", s.checkpoint_mean_s},
       {"checkpoint_max_s", s.checkpoint_max_s},
       {"checkpoint_write_mean_s", s.checkpoint_write_mean_s},
       {"checkpoint_write_max_s", s.checkpoint_write_max_s},
       {"checkpoints_superseded", s.checkpoints_superseded},
       {"sync", o.sync_full ? "full" : "normal"},
       {"resume", resume_json}});
  set_phase(OnboardStatus::Phase::kStopped, elapsed);
  return s;
}

OnboardNode::OnboardNode(OnboardConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
OnboardNode::~OnboardNode() = default;

OnboardSummary OnboardNode::run(const StopToken& stop) {
  try {
    return impl_->run(stop);
  } catch (const std::exception& e) {
    OnboardStatus s = status();
    s.phase = OnboardStatus::Phase::kFailed;
    s.error = e.what();
    impl_->set_status(std::move(s));
    throw;
  }
}

OnboardStatus OnboardNode::status() const {
  std::lock_guard<std::mutex> lock(impl_->status_mutex);
  return impl_->snapshot;
}

const OnboardConfig& OnboardNode::config() const { return impl_->o; }

// --- replay -----------------------------------------------------------------------------------------------

ReplaySummary replay_recording(const OnboardConfig& config, const std::string& recording_dir) {
  const ProcessConfig cfg = causal(config.process);
  const drift::CalibrationModel& cal = config.calibration;
  const std::shared_ptr<LiveTieCalibration> tie = make_ties(config, cfg);
  std::filesystem::create_directories(config.out_dir);
  // The track files of live, bit for bit, and anomaly.nc (one pass: nothing to continue), all staged:
  // a replay that fails leaves no track under the final names. The NetCDF's calibration attributes are
  // rewritten at the end with the calibration the ties left (with --ties it changes during the run).
  TrackWriterOptions track_options;
  track_options.staged = true;
  track_options.netcdf = netcdf_track_options(cfg, cal, calibration_source(cal, tie.get()), "auvgrav replay");
  track_options.netcdf->summary += " Replayed through the onboard (causal) path from a recording of auvgrav live.";
  TrackWriterSet writers(config.out_dir, track_options);
  std::uint64_t outputs = 0;
  engine::Pipeline* pipeline_ptr = nullptr;
  engine::Pipeline pipeline(
      cfg.engine, cal,
      [&](const engine::TrackPoint& p) {
        writers.write(p);
        ++outputs;
      },
      [&](const engine::EpochTerms& e) {
        if (tie) on_tie_epoch(*tie, *pipeline_ptr, e, "replay", config.log);
      });
  pipeline_ptr = &pipeline;
  if (tie) pipeline.set_calibration(tie->provisional(), engine::kFlagCalibrationProvisional);
  const auto start = std::chrono::steady_clock::now();
  RecordingReader reader(recording_dir, RecordingReader::Order::kRecorded);
  RecordedMessage m;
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
  if (tie) finish_ties(*tie, "replay", config.log);
  if (tie) {
    auto end = netcdf_track_options(cfg, tie->current(), calibration_source(cal, tie.get()), "auvgrav replay");
    end.attributes.emplace_back("calibration_note",
                                std::string(kTiesCalibrationNote));
    writers.set_netcdf_attributes_at_close(std::move(end.attributes));
  }
  writers.commit();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<std::string> warnings = write_live_summary(cfg, tie ? tie->current() : cal, pipeline, outputs, elapsed,
                                                         config.out_dir, calibration_source(cal, tie.get()));
  if (tie) onboard::add_summary_field(config.out_dir, "tie_calibration", tie_summary(config, *tie));
  ReplaySummary s;
  s.out_dir = config.out_dir;
  s.warnings = std::move(warnings);
  s.inputs = n_in;
  s.outputs = outputs;
  s.elapsed_s = elapsed;
  s.ties = tie;
  return s;
}

}  // namespace auvgrav::io
