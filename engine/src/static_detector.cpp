// Static-period detection from the pipeline's epoch tap (static_detector.hpp; physics.md §5).

#include "auvgrav/engine/static_detector.hpp"

#include "auvgrav/models/conventions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace auvgrav::engine {

namespace {

constexpr double kMetresPerDegLat = 111'320.0;  // mean; ample for site radii of metres to kilometres

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

double wrap180(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}

}  // namespace

void StaticDetectorConfig::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0)) throw std::invalid_argument(std::string(name) + " must be finite and > 0 (got " + num(v) + ")");
  };
  positive(block_s, "block_s");
  positive(min_duration_s, "min_duration_s");
  positive(max_speed_mps, "max_speed_mps");
  positive(max_depth_range_m, "max_depth_range_m");
  positive(max_heading_range_deg, "max_heading_range_deg");
  positive(max_gravity_std_mgal, "max_gravity_std_mgal");
  positive(max_position_drift_m, "max_position_drift_m");
  positive(site_radius_m, "site_radius_m");
  positive(site_depth_tolerance_m, "site_depth_tolerance_m");
  if (min_duration_s < block_s)
    throw std::invalid_argument("min_duration_s (" + num(min_duration_s) + ") must be >= block_s (" + num(block_s) + ")");
}

double horizontal_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  const double dn = (lat2_deg - lat1_deg) * kMetresPerDegLat;
  const double de = wrap180(lon2_deg - lon1_deg) * kMetresPerDegLat * std::cos(rad_from_deg(0.5 * (lat1_deg + lat2_deg)));
  return std::hypot(de, dn);
}

StaticDetector::StaticDetector(const StaticDetectorConfig& config,
                               std::vector<std::pair<std::int64_t, std::int64_t>> declared)
    : cfg_(config), windows_(std::move(declared)) {
  cfg_.validate();
  block_ns_ = static_cast<std::int64_t>(std::llround(cfg_.block_s * 1e9));
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    if (windows_[i].second <= windows_[i].first)
      throw std::invalid_argument("static window " + std::to_string(i) + ": end must be after start");
    StaticPeriod p;
    p.start_ns = windows_[i].first;
    p.end_ns = windows_[i].second;
    p.declared = true;
    declared_.push_back(p);
  }
  win_sum_lat_.assign(windows_.size(), 0.0);
  win_sum_lon_.assign(windows_.size(), 0.0);
  win_sum_depth_.assign(windows_.size(), 0.0);
}

std::int64_t StaticDetector::open_since_ns() const {
  if (run_.open) return run_.start_ns;
  return have_block_ ? block_.start_ns : INT64_MAX;
}

void StaticDetector::on_epoch(const EpochTerms& e) {
  if (have_block_ && (e.t_ns - block_.start_ns >= block_ns_ || e.t_ns - block_.last_ns > block_ns_)) {
    if (e.t_ns - block_.last_ns > block_ns_) block_.gap = true;
    close_block();
  }
  const double g = e.gravity_at_sensor_mps2() + e.free_water_mps2;
  if (!have_block_) {
    block_ = Block{};
    block_.start_ns = e.t_ns;
    block_.dmin = block_.dmax = e.depth_m;
    block_.h0 = e.heading_deg;
    block_.g_ref = g;
    have_block_ = true;
  }
  Block& b = block_;
  b.last_ns = e.t_ns;
  ++b.n;
  b.max_speed = std::max(b.max_speed, e.speed_mps);
  b.dmin = std::min(b.dmin, e.depth_m);
  b.dmax = std::max(b.dmax, e.depth_m);
  const double dh = wrap180(e.heading_deg - b.h0);
  b.hmin = std::min(b.hmin, dh);
  b.hmax = std::max(b.hmax, dh);
  const double dg = g - b.g_ref;
  b.sum_g += dg;
  b.sum_g2 += dg * dg;
  b.sum_lat += e.lat_deg;
  b.sum_lon += e.lon_deg;
  b.sum_depth += e.depth_m;
}

std::string StaticDetector::failure(const Block& b, double heading_range, double g_std_mgal) const {
  if (b.n < 3) return "fewer than 3 epochs in the block";
  if (b.gap) return "a gap in the epochs";
  if (!(b.max_speed < cfg_.max_speed_mps)) return "speed " + num(b.max_speed) + " m/s >= " + num(cfg_.max_speed_mps);
  if (!(b.dmax - b.dmin < cfg_.max_depth_range_m))
    return "depth range " + num(b.dmax - b.dmin) + " m >= " + num(cfg_.max_depth_range_m);
  if (!(heading_range < cfg_.max_heading_range_deg))
    return "heading range " + num(heading_range) + " deg >= " + num(cfg_.max_heading_range_deg);
  if (!(g_std_mgal < cfg_.max_gravity_std_mgal))
    return "gravity std " + num(g_std_mgal) + " mGal >= " + num(cfg_.max_gravity_std_mgal);
  return "";
}

void StaticDetector::close_block() {
  if (!have_block_) return;
  have_block_ = false;
  const Block& b = block_;
  const double n = static_cast<double>(b.n);
  const double mean_g = b.sum_g / n;
  const double g_std_mgal = b.n > 1 ? mgal_from_mps2(std::sqrt(std::max(0.0, (b.sum_g2 / n - mean_g * mean_g) * n / (n - 1.0)))) : 0.0;
  const double heading_range = b.hmax - b.hmin;
  const std::string why = failure(b, heading_range, g_std_mgal);
  const double lat = b.sum_lat / n, lon = b.sum_lon / n;
  const std::int64_t end_ns = b.start_ns + block_ns_;

  const auto add_stats = [&](StaticStats& s) {
    s.max_speed_mps = std::max(s.max_speed_mps, b.max_speed);
    s.max_depth_range_m = std::max(s.max_depth_range_m, b.dmax - b.dmin);
    s.max_heading_range_deg = std::max(s.max_heading_range_deg, heading_range);
    s.max_gravity_std_mgal = std::max(s.max_gravity_std_mgal, g_std_mgal);
    s.n_epochs += b.n;
    ++s.n_blocks;
  };

  // Declared windows: every block lying wholly inside one is checked.
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    if (b.start_ns < windows_[i].first || b.last_ns > windows_[i].second) continue;
    StaticStats& s = declared_[i].stats;
    add_stats(s);
    win_sum_lat_[i] += b.sum_lat, win_sum_lon_[i] += b.sum_lon, win_sum_depth_[i] += b.sum_depth;
    if (!why.empty() && b.n >= 3) {
      if (s.n_moving_blocks++ == 0) {
        s.first_moving_ns = b.start_ns;
        s.first_moving_reason = why;
      }
    }
  }

  // Detection.
  if (!why.empty()) {
    close_run();
    return;
  }
  if (run_.open && horizontal_distance_m(run_.lat0, run_.lon0, lat, lon) > cfg_.max_position_drift_m) close_run();
  if (!run_.open) {
    run_ = Run{};
    run_.open = true;
    run_.start_ns = b.start_ns;
    run_.lat0 = lat, run_.lon0 = lon;
  }
  run_.end_ns = end_ns;
  add_stats(run_.stats);
  run_.sum_lat += b.sum_lat, run_.sum_lon += b.sum_lon, run_.sum_depth += b.sum_depth;
}

void StaticDetector::close_run() {
  if (!run_.open) return;
  run_.open = false;
  if (static_cast<double>(run_.end_ns - run_.start_ns) * 1e-9 + 1e-9 < cfg_.min_duration_s) return;
  StaticPeriod p;
  p.start_ns = run_.start_ns;
  p.end_ns = run_.end_ns;
  p.stats = run_.stats;
  const double n = static_cast<double>(run_.stats.n_epochs);
  p.stats.lat_deg = run_.sum_lat / n;
  p.stats.lon_deg = run_.sum_lon / n;
  p.stats.depth_m = run_.sum_depth / n;
  detected_.push_back(p);
}

void StaticDetector::finish() {
  close_block();
  close_run();
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    StaticStats& s = declared_[i].stats;
    if (s.n_epochs > 0) {
      const double n = static_cast<double>(s.n_epochs);
      s.lat_deg = win_sum_lat_[i] / n;
      s.lon_deg = win_sum_lon_[i] / n;
      s.depth_m = win_sum_depth_[i] / n;
    }
  }
}

int assign_sites(std::vector<StaticPeriod*>& periods, const StaticDetectorConfig& config) {
  std::vector<const StaticPeriod*> first;  // the first period of each site
  for (StaticPeriod* p : periods) {
    p->site = -1;
    for (std::size_t s = 0; s < first.size(); ++s) {
      const auto& a = first[s]->stats;
      if (horizontal_distance_m(a.lat_deg, a.lon_deg, p->stats.lat_deg, p->stats.lon_deg) <= config.site_radius_m &&
          std::abs(a.depth_m - p->stats.depth_m) <= config.site_depth_tolerance_m) {
        p->site = static_cast<int>(s);
        break;
      }
    }
    if (p->site < 0) {
      p->site = static_cast<int>(first.size());
      first.push_back(p);
    }
  }
  return static_cast<int>(first.size());
}

}  // namespace auvgrav::engine
