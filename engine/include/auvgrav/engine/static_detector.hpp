#pragma once
/// @file static_detector.hpp
/// Static periods as calibration data (physics.md §5, issue #4): where the vehicle rests (on the
/// seafloor, on a lander, at the dock) its true gravity is unknown but constant, so the period's
/// readings constrain the change of the sensor error (drift, thermal) but not its level.
///
/// StaticDetector is a streaming consumer of the pipeline's per-epoch tap (EpochTerms). It cuts the
/// epochs into consecutive blocks of `block_s` and calls a block static when, over the block,
///   - the horizontal nav speed stays below max_speed_mps (every epoch),
///   - the depth range (max − min) is below max_depth_range_m (the vehicle may heave a little),
///   - the heading range is below max_heading_range_deg (attitude steady; pitch and roll motion shows in
///     the gravity scatter below, which EpochTerms carries, and a resting vehicle does not turn),
///   - the standard deviation of the motion-corrected vertical gravity of the epochs
///     (gravity_at_sensor + free-water, i.e. the triax vertical after the kinematic removal) is below
///     max_gravity_std_mgal,
///   - and it has at least 3 epochs, with no gap longer than block_s between epochs.
/// Consecutive static blocks whose mean position stays within max_position_drift_m (horizontal) of the
/// run's first block form a period; a period of at least min_duration_s is reported. Periods whose mean
/// positions lie within site_radius_m horizontally and site_depth_tolerance_m in depth share a site (a
/// revisit): the calibration fit then gives them one common unknown offset.
///
/// Declared windows (from the configuration) are used as given, but checked with the same statistics:
/// check_declared() reports, per window, the worst speed, depth range, heading range and gravity scatter
/// over its blocks and whether they pass the thresholds.
///
/// Memory: O(1) per block plus one StaticPeriod per period found (bounded by mission / min_duration_s).
/// No allocation per epoch.

#include "auvgrav/engine/pipeline.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::engine {

struct StaticDetectorConfig {
  double block_s = 60.0;                ///< test block, s
  double min_duration_s = 1800.0;       ///< shortest period reported, s
  double max_speed_mps = 0.1;           ///< horizontal nav speed, m/s (at rest: DVL noise ~0.01 m/s; cruise 1–2 m/s)
  /// Depth range within a block, m: heave at the dock or while hovering (measured 1.05 m within a minute at the
  /// dock of tests/data/scenarios/short_survey.yaml, heave ±0.3 m); a descent at 0.5 m/s moves 30 m a block.
  double max_depth_range_m = 2.0;
  /// Heading range within a block, deg: a resting vehicle's heading wanders by ±1° (survey_lawnmower.yaml),
  /// 2–3° peak to peak within a minute.
  double max_heading_range_deg = 5.0;
  /// Std of the motion-corrected 1-epoch gravity within a block, mGal. Before the output low-pass the
  /// motion-removal residual is ~100 mGal with ±0.3 m heave (measured on seafloor_rests.yaml, at rest and
  /// cruising alike), so this default only rejects violent motion (shaking, surf, a vehicle being lifted).
  double max_gravity_std_mgal = 500.0;
  double max_position_drift_m = 20.0;   ///< block mean positions within this of the period's first block, m
  double site_radius_m = 100.0;         ///< periods this close share a site (horizontal), m
  double site_depth_tolerance_m = 5.0;  ///< … and within this in depth, m
  /// @throws std::invalid_argument naming the field (all > 0, min_duration_s ≥ block_s).
  void validate() const;
};

/// Worst block statistics over a period or window.
struct StaticStats {
  double max_speed_mps = 0, max_depth_range_m = 0, max_heading_range_deg = 0, max_gravity_std_mgal = 0;
  double lat_deg = 0, lon_deg = 0, depth_m = 0;  ///< mean position
  std::int64_t n_epochs = 0;
  int n_blocks = 0, n_moving_blocks = 0;          ///< blocks failing a threshold (declared windows)
  std::int64_t first_moving_ns = 0;               ///< start of the first failing block
  std::string first_moving_reason;                ///< which threshold it failed, with the value
};

struct StaticPeriod {
  std::int64_t start_ns = 0, end_ns = 0;  ///< epoch time (EpochTerms::t_ns), block edges
  StaticStats stats;
  int site = -1;          ///< site index (assign_sites)
  bool declared = false;  ///< from the configuration (else detected)
};

class StaticDetector {
 public:
  /// @param declared windows [start, end] (ns UTC, epoch time) to check instead of detect in; may be empty.
  /// @throws std::invalid_argument for a bad config, or a window with end <= start.
  explicit StaticDetector(const StaticDetectorConfig& config,
                          std::vector<std::pair<std::int64_t, std::int64_t>> declared = {});
  void on_epoch(const EpochTerms& e);
  /// Closes the last block and period.
  void finish();

  /// Detected periods closed so far (in time order), sites not yet assigned.
  const std::vector<StaticPeriod>& detected() const { return detected_; }
  /// The declared windows with their statistics (after finish()).
  const std::vector<StaticPeriod>& declared() const { return declared_; }
  /// Epoch time before which no detected period can still open: the start of the current candidate run,
  /// or the start of the current block.
  std::int64_t open_since_ns() const;
  const StaticDetectorConfig& config() const { return cfg_; }

 private:
  struct Block {
    std::int64_t start_ns = 0, last_ns = 0;
    std::int64_t n = 0;
    double max_speed = 0, dmin = 0, dmax = 0, h0 = 0, hmin = 0, hmax = 0;
    double g_ref = 0, sum_g = 0, sum_g2 = 0;  // gravity about the first epoch (numerics)
    double sum_lat = 0, sum_lon = 0, sum_depth = 0;
    bool gap = false;
  };
  struct Run {
    bool open = false;
    std::int64_t start_ns = 0, end_ns = 0;
    double lat0 = 0, lon0 = 0;
    StaticStats stats;
    double sum_lat = 0, sum_lon = 0, sum_depth = 0;
  };
  void close_block();
  void close_run();
  std::string failure(const Block& b, double heading_range, double g_std_mgal) const;

  StaticDetectorConfig cfg_;
  std::int64_t block_ns_ = 0;
  Block block_;
  bool have_block_ = false;
  Run run_;
  std::vector<StaticPeriod> detected_, declared_;
  std::vector<std::pair<std::int64_t, std::int64_t>> windows_;
  std::vector<double> win_sum_lat_, win_sum_lon_, win_sum_depth_;
};

/// Horizontal distance between two positions, m (local flat approximation: fine over site radii).
double horizontal_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);

/// Groups periods into sites (StaticPeriod::site, 0…n−1 in order of first appearance): a period joins the
/// first site whose first period lies within site_radius_m and site_depth_tolerance_m. Returns the number
/// of sites.
int assign_sites(std::vector<StaticPeriod*>& periods, const StaticDetectorConfig& config);

}  // namespace auvgrav::engine
