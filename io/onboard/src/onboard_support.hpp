#pragma once
// Private parts of the onboard node (onboard_node.cpp): the latency histogram, the checkpoint file, the
// configuration fingerprint, the recording's tail (backlog duplicates), summary.json additions.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/models/samples.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace auvgrav::io::onboard {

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
void add_summary_field(const std::string& out, const std::string& key, const nlohmann::json& value);

// --- checkpoint -------------------------------------------------------------------------------------------

inline constexpr const char* kCheckpointFormat = "auvgrav-live-checkpoint";
inline constexpr int kCheckpointVersion = 2;  // 2: recording relative to OUT, recording_start_ns

// FNV-1a 64 of the effective configuration and calibration as written by their writers (so comments
// and key order in the YAML do not matter, every value does), plus `extra` (the ties).
std::string config_fingerprint(const ProcessConfig& cfg, const drift::CalibrationModel& cal, const std::string& extra);

// What the fingerprint adds for ties (nothing without them, so a run without ties keeps its fingerprint).
std::string ties_fingerprint_text(const std::string& ties_file, double tie_b1_change_mgal_per_day);

inline nlohmann::json position_json(const TrackFilePosition& p) { return {{"bytes", p.bytes}, {"points", p.points}}; }

// Writes `text` to `path` atomically: path.tmp, (durable: fsync), rename, (durable: fsync of the folder).
// Without durable, the file is complete or absent after a process crash, not after a power loss.
void write_atomically(const std::filesystem::path& path, const std::string& text, bool durable = true);

// fsync of a file by its path (its own descriptor: fsync makes the file's data durable, whoever wrote it).
// A missing file is skipped (e.g. a SQLite WAL not created yet); @throws std::runtime_error on an error.
void fsync_path(const std::filesystem::path& path);

// Writes checkpoint.json off the live loop. The loop commits the recording and flushes the track files to
// the OS (fast, no fsync), composes the checkpoint and submits it; this worker then makes those files
// durable (fsync of each of `durable_files`, with durable) and only then writes the checkpoint atomically,
// so a checkpoint is never ahead of what is on disk. A checkpoint submitted while the worker is busy
// replaces one still waiting (the newest wins; counted in superseded). A failure is rethrown by the next
// submit() or drain().
class CheckpointWriter {
 public:
  CheckpointWriter(std::filesystem::path checkpoint, std::vector<std::filesystem::path> durable_files, bool durable);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  void submit(std::string text);
  /// Waits until everything submitted is written; @throws what the worker met.
  void drain();
  std::uint64_t written() const;
  std::uint64_t superseded() const;
  double total_s() const;  ///< the worker's time (fsyncs and the write), summed
  double max_s() const;

 private:
  void run();
  std::filesystem::path path_;
  std::vector<std::filesystem::path> files_;
  bool durable_;
  mutable std::mutex m_;
  std::condition_variable cv_, idle_cv_;
  std::optional<std::string> pending_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::uint64_t written_ = 0, superseded_ = 0;
  double total_s_ = 0, max_s_ = 0;
  std::thread worker_;
};

// What --resume needs from OUT/checkpoint.json. The file is untrusted input (it may come from a copied,
// moved or edited folder): every field is checked for presence, type and range, and a failure names the
// file and the field. The recording is named relative to OUT ("recording"; null when the run recorded
// outside OUT with --record, which resume must then be given again), never by an absolute path, and never
// with a ".." component; recording_start_ns (the smallest message time stamp, Recorder::stats) ties the
// checkpoint to that very recording.
struct Checkpoint {
  std::string recording;            ///< relative to OUT; empty: recorded outside OUT (--record needed)
  std::string fingerprint;
  std::uint64_t triax = 0, nav = 0;
  std::int64_t last_id = 0;
  std::int64_t recording_start_ns = 0;  ///< 0 with last_id 0 (nothing recorded yet)
  std::int64_t last_t_triax_ns = 0, last_t_nav_ns = 0;
  std::int64_t last_output_t_ns = 0;
  std::uint64_t outputs = 0;
  TrackSetPosition tracks;
  bool clean = false;
};

Checkpoint read_checkpoint(const std::filesystem::path& path);

// checkpoint.json's "recording": `recording` relative to `out_dir` when it is inside it (no ".."), else
// empty (recorded elsewhere).
std::string recording_relative_to_out(const std::filesystem::path& out_dir, const std::filesystem::path& recording);

// One input topic's stream as recorded: a bounded window of the recorded samples' (t_ns, seq), so that
// the publishers' durable history re-sent to the engine (after a restart, or after a rediscovery that
// followed a lease expiry) is not recorded twice, and the count of the samples that never arrived.
//   * triax (by_seq): a duplicate is a sample whose (t_ns, seq) the window holds from the same writer (or
//     from the replayed recording, writer unknown); a hole is a jump of the
//     seq (wrapping uint32) by more than 1 between consecutive new samples — exact. A seq that goes back
//     while t_ns goes on is a publisher that restarted (counted in seq_restarts, not as loss).
//   * nav (no seq on the wire): a duplicate is a t_ns the window holds; a hole is an interval of more than
//     1.5 nominal intervals (the median of the last 15), counted as round(interval / nominal) - 1 — exact
//     for a regular stream, an estimate when the navigation itself skips or jitters.
// The window must be at least the publishers' kept history (WriterOptions::backlog_depth, simulate
// --backlog-samples): kRecordedTailWindow = 100 000 samples per topic, 2.4 MB each, allocated once.
// Samples are kept in the window only when they advance t_ns (the window stays sorted by t_ns, searched by
// bisection); an older sample that the window does not hold is new (recorded, left to the engine).
inline constexpr std::size_t kRecordedTailWindow = 100000;
class StreamTracker {
 public:
  StreamTracker(std::size_t window, bool by_seq) : ring_(std::max<std::size_t>(window, 1)), by_seq_(by_seq) {}

  /// Already recorded from this writer (a re-sent sample)? Samples added with writer 0 (replayed from the
  /// recording, writer unknown) match any writer; a second publisher sending the same samples does not
  /// match (its samples are recorded, and the engine rejects them as not advancing in time).
  bool holds(std::int64_t t_ns, std::uint32_t seq, std::uint64_t writer) const {
    if (size_ == 0 || t_ns > newest().t_ns || t_ns < at(0).t_ns) return false;
    std::size_t lo = 0, hi = size_;  // first entry with t >= t_ns
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (at(mid).t_ns < t_ns) lo = mid + 1; else hi = mid;
    }
    return lo < size_ && at(lo).t_ns == t_ns && (!by_seq_ || at(lo).seq == seq) &&
           (at(lo).writer == 0 || at(lo).writer == writer);
  }

  /// A new sample (not held) recorded: returns how many samples are missing just before it.
  std::uint64_t add(std::int64_t t_ns, std::uint32_t seq, std::uint64_t writer) {
    if (size_ > 0 && t_ns <= newest().t_ns) {  // out of order (another writer): recorded, not tracked
      ++out_of_order_;
      return 0;
    }
    std::uint64_t missing = 0;
    if (size_ > 0) {
      const Entry& last = newest();
      if (by_seq_) {
        const std::uint32_t step = seq - last.seq;  // wraps
        if (step == 0 || step > 0x7fffffffu) {
          ++seq_restarts_;
        } else {
          missing = step - 1u;
        }
      } else {
        const std::int64_t interval = t_ns - last.t_ns;
        const std::int64_t nominal = nominal_interval();
        if (nominal > 0 && 2 * interval > 3 * nominal) {
          const double n = std::round(static_cast<double>(interval) / static_cast<double>(nominal));
          missing = n > 1 ? static_cast<std::uint64_t>(n - 1) : 0;
        }
        intervals_[interval_next_ % kIntervals] = interval;
        ++interval_next_;
      }
    }
    push({t_ns, seq, writer});
    missing_ += missing;
    if (missing > 0) ++gap_events_;
    return missing;
  }

  bool empty() const { return size_ == 0; }
  std::int64_t last_t_ns() const { return size_ ? newest().t_ns : 0; }
  std::uint32_t last_seq() const { return size_ ? newest().seq : 0; }
  std::uint64_t missing() const { return missing_; }
  std::uint64_t gap_events() const { return gap_events_; }
  std::uint64_t seq_restarts() const { return seq_restarts_; }
  std::uint64_t out_of_order() const { return out_of_order_; }
  /// The nav stream's nominal interval (median of the last intervals), ns; 0 before the first interval.
  std::int64_t nominal_interval() const {
    const std::size_t n = std::min<std::size_t>(interval_next_, kIntervals);
    if (n == 0) return 0;
    std::array<std::int64_t, kIntervals> v{};
    std::copy(intervals_.begin(), intervals_.begin() + static_cast<std::ptrdiff_t>(n), v.begin());
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.begin() + static_cast<std::ptrdiff_t>(n));
    return v[n / 2];
  }

 private:
  struct Entry {
    std::int64_t t_ns = 0;
    std::uint32_t seq = 0;
    std::uint64_t writer = 0;
  };
  static constexpr std::size_t kIntervals = 15;
  const Entry& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }  // 0 = oldest
  const Entry& newest() const { return at(size_ - 1); }
  void push(Entry e) {
    if (size_ < ring_.size()) {
      ring_[(head_ + size_) % ring_.size()] = e;
      ++size_;
    } else {
      ring_[head_] = e;
      head_ = (head_ + 1) % ring_.size();
    }
  }
  std::vector<Entry> ring_;
  std::size_t head_ = 0, size_ = 0;
  bool by_seq_;
  std::array<std::int64_t, kIntervals> intervals_{};
  std::size_t interval_next_ = 0;
  std::uint64_t missing_ = 0, gap_events_ = 0, seq_restarts_ = 0, out_of_order_ = 0;
};

}  // namespace auvgrav::io::onboard
