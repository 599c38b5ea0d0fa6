#pragma once
/// @file onboard_node.hpp
/// The onboard engine as a library unit: what `auvgrav live` runs, for any vehicle software to embed (a
/// ROS 2 node, a MOOS app, a vendor logger; examples/embed_onboard.cpp). No Fast DDS type appears here.
///
/// OnboardNode subscribes to rt/auvgrav/triax + rt/auvgrav/nav (dds.hpp), records every received input
/// sample before processing it (recording.hpp), runs the engine's causal path, publishes rt/auvgrav/gravity
/// (every output) and rt/auvgrav/status (1 Hz), and writes the track files (track_writers.hpp) as it goes.
/// With ties (live_tie.hpp) it re-estimates the bench calibration's b0 at each mission tie.
///
/// Checkpoint and resume: every OnboardConfig::checkpoint_s and on a clean stop the node commits the
/// recording, flushes the track files to the OS and composes OUT/checkpoint.json; a writer thread then
/// fsyncs the recording (its WAL) and the track files (sync_full) and writes the checkpoint atomically
/// (temporary file, fsync, rename), so the live loop does not wait for the disk. The checkpoint holds the
/// recording, the configuration fingerprint, the inputs recorded, the last sample times, the
/// outputs written and each track file's position. With OnboardConfig::resume the constructor checks the
/// checkpoint against the configuration and the recording, opens the recording for append and cuts the
/// track files back to the checkpoint (repairing a partial tail); run() then replays the recording through
/// the causal pipeline (the engine state is rebuilt, not serialised; gravity is not published again for
/// outputs already published) and continues live. Samples the publishers' durable history re-sends that
/// the recording already holds are dropped by (t_ns, seq) / t_ns and counted; a hole that could not be
/// recovered is counted too (triax by seq, nav estimated from its interval) — in steady state as well, e.g.
/// after a partition longer than the lease, when the rediscovered writers re-send their history
/// (OnboardSummary::triax_loss / nav_loss, OnboardStatus::triax_lost / nav_lost, the health string).
///
/// replay_recording() feeds a recording's inputs, in the order the node consumed them, through the same
/// causal path: the track it writes is the node's, bit for bit.
///
/// Threads: construct, run() and destroy on one thread (run() blocks until stopped); status() and
/// StopToken::request_stop() may be called from any thread (request_stop() also from a signal handler).
/// The callbacks (OnboardConfig::on_output, on_status, log) run on run()'s thread.
///
/// Failures (style.md point 7): a bad configuration, a refused resume or outputs that cannot be created
/// throw from the constructor, before anything is created when the check does not need the outputs (a
/// refused resume creates nothing); a runtime failure (no input at all within the wait, a disk error)
/// throws from run(), after which status().phase is kFailed.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/io/onboard/live_tie.hpp"
#include "auvgrav/io/config/process_config.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvgrav::io {

/// A request to stop OnboardNode::run(), shared with whoever stops it. Async-signal-safe (a lock-free
/// atomic), so a SIGINT handler may call request_stop().
class StopToken {
 public:
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<bool>::is_always_lock_free, "StopToken must be usable from a signal handler");
  std::atomic<bool> stop_{false};
};

/// What the node reports while it runs (status()) and at each 1 Hz status publication (on_status).
struct OnboardStatus {
  enum class Phase {
    kReady,      ///< constructed, run() not called yet
    kReplaying,  ///< resume: rebuilding the engine state from the recording
    kListening,  ///< receiving, recording and processing
    kFinishing,  ///< stopped: the filter's tail, the final checkpoint and the summary
    kStopped,    ///< run() returned normally
    kFailed,     ///< run() threw (error says why)
  };
  Phase phase = Phase::kReady;
  std::uint64_t triax_received = 0, nav_received = 0;  ///< handed out by the subscriber (duplicates included)
  std::uint64_t outputs = 0;                           ///< outputs of the sequence (replayed ones included)
  engine::RunCounters counters;                        ///< the engine's counters
  std::int64_t last_output_t_ns = 0;                   ///< time of the newest output, UTC ns (0: none yet)
  int triax_publishers = 0, nav_publishers = 0;        ///< writers matched now
  std::string health = "ok";                           ///< as published on rt/auvgrav/status
  std::uint64_t triax_lost = 0, nav_lost = 0;          ///< missing so far (LossSummary::missing)
  std::uint64_t triax_tail_lost = 0, nav_tail_lost = 0;  ///< of them: tails of sources that ended or left
  std::uint32_t sources = 0, sources_ended = 0, sources_lost = 0;  ///< input publishers (source status)
  std::uint64_t triax_duplicates = 0, nav_duplicates = 0;  ///< re-sent samples dropped so far
  std::uint64_t checkpoints = 0;                       ///< checkpoints written so far
  double elapsed_s = 0;                                ///< since listening started, s
  std::string error;                                   ///< kFailed: the exception's message
};

/// Everything the node is given. Fields marked "replay too" are what replay_recording() uses.
struct OnboardConfig {
  /// Processing configuration (replay too). The node runs the causal filter: engine.filter_mode is set to
  /// kCausal and engine.emit_edges to true whatever is given.
  ProcessConfig process;
  drift::CalibrationModel calibration = drift::CalibrationModel::none();  ///< applied to the stream (replay too)
  /// The mission's ties file (ties.csv), empty for none (replay too): b0 re-estimated at each tie (live_tie.hpp).
  std::string ties_file;
  double tie_b1_change_mgal_per_day = kDefaultB1ChangeMgalPerDay;  ///< σ_Δb1 for the ties, mGal/day (replay too)
  std::string out_dir;        ///< track files, summary.json, checkpoint.json (replay too; created if missing)
  std::string recording_dir;  ///< rosbag2 recording; empty = OUT/recording
  DdsConfig dds;              ///< domain, transport, security, participant name
  /// TRANSIENT_LOCAL inputs (the publishers' history reaches a restarted node); false: VOLATILE, to match
  /// third-party VOLATILE writers.
  bool durable_inputs = true;
  bool resume = false;         ///< continue the interrupted run in out_dir (see the file comment)
  double checkpoint_s = 1;     ///< checkpoint at most this often, s (> 0)
  /// true: before each checkpoint the recording and the track files are fsync'ed (off the live loop), and
  /// the checkpoint too, so a power loss cannot leave a checkpoint ahead of them; false: nothing is
  /// fsync'ed (SQLite synchronous=NORMAL), safe against a process crash only.
  bool sync_full = true;
  /// Stop when no input arrived for this long after the publishers left, s (0 = only the stop token).
  /// With idle_exit_s > 0 and no input at all within wait_for_publishers_s + idle_exit_s, run() throws.
  double idle_exit_s = 0;
  double wait_for_publishers_s = 60;  ///< s, see idle_exit_s
  double max_duration_s = 0;          ///< stop after this long listening, s (0 = no limit)
  /// Called for every output published on rt/auvgrav/gravity, after it was written and recorded (so not for
  /// the outputs an interrupted run had already published, which the resume replay recomputes). Optional.
  std::function<void(const engine::TrackPoint&)> on_output;
  /// Called at every status publication (1 Hz). Optional.
  std::function<void(const OnboardStatus&)> on_status;
  /// Receives each diagnostic line ("live: …", no newline); empty: written to stderr.
  std::function<void(const std::string&)> log;
};

/// Latency quantiles of a LatencyHistogram (±1.2 % of the exact value), s.
struct LatencySummary {
  std::uint64_t count = 0;
  double p50_s = 0, p99_s = 0, max_s = 0;
};

/// What a resumed run did (OnboardSummary::resume; summary.json "live.resume").
struct ResumeSummary {
  std::uint64_t replayed_inputs = 0, replayed_outputs = 0;
  double replay_s = 0;
  std::uint64_t outputs_already_published = 0;
  std::uint64_t track_points_kept = 0, track_bytes_cut = 0, track_bytes_dropped = 0;
  std::uint64_t triax_backlog_duplicates = 0, nav_backlog_duplicates = 0;  ///< re-sent, already recorded
  std::uint64_t triax_unrecovered = 0;         ///< by seq
  std::uint64_t nav_unrecovered_estimate = 0;  ///< from the nav interval
};

/// The loss accounting of one input topic (summary.json "live.triax_loss" / "live.nav_loss";
/// kOnboardLossNote says what each figure means). Samples are counted in steady state, across a
/// rediscovery after a lease expiry and across a restart (--resume) alike.
struct LossSummary {
  std::uint64_t recorded = 0;               ///< samples in the recording (the resumed part included)
  std::uint64_t missing = 0;                ///< never received: triax by seq (exact), nav from its interval
  /// Of missing: written by a source after the last sample received from it (its source status on
  /// rt/auvgrav/source_status: the end-of-stream mark, or the last periodic status of a source that left
  /// without one, whose later samples cannot be counted).
  std::uint64_t tail_missing = 0;
  double missing_fraction = 0;              ///< missing / (missing + recorded)
  std::uint64_t missing_before_resume = 0;  ///< of missing: holes the replayed recording already had
  std::uint64_t gap_events = 0;             ///< holes (each of one or more samples)
  std::uint64_t duplicates = 0;             ///< re-sent from a publisher's history, already recorded: dropped
  std::uint64_t seq_restarts = 0;           ///< triax: the seq went back (a publisher restarted), not counted
  std::uint64_t out_of_order = 0;           ///< older than the newest recorded and not held: recorded as is
  std::uint64_t dds_sample_lost = 0;        ///< Fast DDS SAMPLE_LOST (information only, see the note)
};

/// What the loss figures mean (summary.json "live.loss_note").
extern const char* const kOnboardLossNote;

/// One input publisher as its source status (rt/auvgrav/source_status) and live's reception describe it
/// (summary.json "live.sources").
struct SourceSummary {
  std::uint64_t source_id = 0;
  std::string name;
  bool end_of_stream = false;        ///< its end-of-stream mark arrived
  bool lost = false;                 ///< left (or absent at the stop) without one: its tail after the last
                                     ///< status cannot be counted
  bool has_triax = false, has_nav = false;
  std::int64_t triax_written = 0, nav_written = 0;      ///< per its last status
  std::int64_t triax_unmatched = 0, nav_unmatched = 0;  ///< written while no reader was matched
  std::uint32_t triax_last_seq = 0;                     ///< per its last status
  std::int64_t nav_last_t_ns = 0;
  bool triax_received_any = false;
  std::uint32_t triax_received_last_seq = 0;  ///< the last new triax sample received from it
  std::uint64_t triax_tail_missing = 0, nav_tail_missing = 0;
};

/// run()'s result; summary.json holds the same (keys "live", "tie_calibration").
struct OnboardSummary {
  std::string out_dir, recording_dir;
  TopicStats triax, nav;  ///< the subscriber's counters
  LossSummary triax_loss, nav_loss;
  std::vector<SourceSummary> sources;  ///< input publishers known from their source status
  engine::RunCounters counters;
  std::uint64_t outputs = 0;
  double filter_delay_s = 0;
  /// latency: triax sample source time stamp → wall time its epoch was processed; output_latency: → wall time
  /// of the first gravity output after it (kOnboardLatencyNote).
  LatencySummary latency, output_latency;
  /// Epochs only the end of the stream completed (processed at the stop, the look-ahead never came): not
  /// in the latency figures.
  std::uint64_t latency_epochs_at_stop = 0;
  /// latency split per epoch (kOnboardLatencyNote): transport (source stamp → received), nav_wait (received →
  /// the input that completed the epoch's window was received: the physical wait for the navigation the
  /// epoch needs), queue (that input received, or the triax sample if later → taken by live's loop), engine
  /// (taken → epoch processed: recording it and the engine's work); the four add up to latency.
  /// all_but_nav_wait = transport + queue + engine. record_call: one recorder call (any input), s.
  LatencySummary transport_latency, nav_wait_latency, queue_latency, engine_latency, all_but_nav_wait_latency,
      record_call;
  double elapsed_s = 0;  ///< listening, s
  std::uint64_t checkpoints = 0;
  /// The live loop's time per checkpoint (commit, flush to the OS, compose): what it stalls the inputs.
  double checkpoint_mean_s = 0, checkpoint_max_s = 0;
  /// The checkpoint writer's time (fsyncs with sync_full, then checkpoint.json), off the loop; checkpoints
  /// replaced by a newer one while the writer was busy are counted in checkpoints_superseded.
  double checkpoint_write_mean_s = 0, checkpoint_write_max_s = 0;
  std::uint64_t checkpoints_superseded = 0;
  std::optional<ResumeSummary> resume;
  std::shared_ptr<const LiveTieCalibration> ties;  ///< null without ties_file
  /// The navigation's warnings at the stop, as `process` gives them (io/mission navigation_warnings);
  /// also in summary.json.
  std::vector<std::string> warnings;
};

/// What the latency figures mean (summary.json "latency_note").
extern const char* const kOnboardLatencyNote;

class OnboardNode {
 public:
  /// Checks the configuration (and with resume the checkpoint and the recording), creates the output folder,
  /// the recorder, the track writers, the DDS participant, subscriber and writers, and the pipeline.
  /// @throws std::invalid_argument for a bad field (named), std::runtime_error for a refused resume, a folder
  ///         holding an earlier run's checkpoint without resume, or outputs that cannot be created.
  explicit OnboardNode(OnboardConfig config);
  ~OnboardNode();
  OnboardNode(const OnboardNode&) = delete;
  OnboardNode& operator=(const OnboardNode&) = delete;

  /// Replays the recording (resume), then receives, records and processes until `stop` is requested (checked
  /// at least every 100 ms), idle_exit_s or max_duration_s; then writes the filter's tail, the final
  /// checkpoint, closes the recording and the track files and writes summary.json. Once per node.
  /// @throws std::logic_error on a second call, std::runtime_error on a runtime failure (see the file comment).
  OnboardSummary run(const StopToken& stop);

  /// A snapshot, safe to call from any thread (refreshed at least every 100 ms while listening).
  OnboardStatus status() const;
  /// The configuration as the node uses it (causal filter; recording_dir resolved).
  const OnboardConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// replay_recording()'s result.
struct ReplaySummary {
  std::string out_dir;
  std::uint64_t inputs = 0, outputs = 0;
  double elapsed_s = 0;
  std::shared_ptr<const LiveTieCalibration> ties;  ///< null without ties_file
  std::vector<std::string> warnings;  ///< as OnboardSummary's
};

/// Re-runs the node's causal path on a recording (`auvgrav replay`): the inputs in recorded order through the
/// pipeline, the track files and summary.json in config.out_dir. Uses the fields marked "replay too".
/// @throws std::runtime_error naming the recording or output that cannot be read or written.
ReplaySummary replay_recording(const OnboardConfig& config, const std::string& recording_dir);

}  // namespace auvgrav::io
