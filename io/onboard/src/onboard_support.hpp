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
#include <cmath>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <string>
#include <unordered_map>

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
inline constexpr int kCheckpointVersion = 1;

// FNV-1a 64 of the effective configuration and calibration as written by their writers (so comments
// and key order in the YAML do not matter, every value does), plus `extra` (the ties).
std::string config_fingerprint(const ProcessConfig& cfg, const drift::CalibrationModel& cal, const std::string& extra);

// What the fingerprint adds for ties (nothing without them, so a run without ties keeps its fingerprint).
std::string ties_fingerprint_text(const std::string& ties_file, double tie_b1_change_mgal_per_day);

inline nlohmann::json position_json(const TrackFilePosition& p) { return {{"bytes", p.bytes}, {"points", p.points}}; }

// Writes `text` to `path` atomically: path.tmp, fsync, rename, fsync of the folder.
void write_atomically(const std::filesystem::path& path, const std::string& text);

// What --resume needs from OUT/checkpoint.json (every key checked, named when missing or wrong).
struct Checkpoint {
  std::string recording, fingerprint;
  std::uint64_t triax = 0, nav = 0;
  std::int64_t last_id = 0;
  std::uint64_t outputs = 0;
  TrackSetPosition tracks;
  bool clean = false;
};

Checkpoint read_checkpoint(const std::filesystem::path& path);

// The samples the recording holds at its end (a bounded window per topic), so that the publishers'
// durable history re-sent to a restarted engine is not recorded twice: triax by (t_ns, seq), nav by t_ns.
// The window must be at least the publishers' kept history (WriterOptions::backlog_depth, simulate
// --backlog-samples): 100 000 samples per topic (a few MB).
inline constexpr std::size_t kRecordedTailWindow = 100000;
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

}  // namespace auvgrav::io::onboard
