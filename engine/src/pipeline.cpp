#include "auvgrav/engine/pipeline.hpp"

#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/engine/output_stage.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/eotvos.hpp"
#include "auvgrav/models/frames.hpp"
#include "auvgrav/models/normal_gravity.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tide.hpp"
#include "iir_model.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

namespace auvgrav::engine {

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kTriaxNonFinite: return "triax_non_finite";
    case Reject::kTriaxOutOfRange: return "triax_out_of_range";
    case Reject::kTriaxClipped: return "triax_clipped";
    case Reject::kTriaxTimeBackwards: return "triax_time_backwards";
    case Reject::kTriaxDuplicate: return "triax_duplicate";
    case Reject::kTriaxNoNavigation: return "triax_no_navigation";
    case Reject::kNavNonFinite: return "nav_non_finite";
    case Reject::kNavOutOfRange: return "nav_out_of_range";
    case Reject::kNavTimeBackwards: return "nav_time_backwards";
    case Reject::kNavDuplicate: return "nav_duplicate";
    case Reject::kTriaxOutlier: return "triax_outlier";
    case Reject::kCount: break;
  }
  return "?";
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// u(3), M·a_kin(3), M·a_cor(3), a_kin(3), a_cor(3), then the position-dependent reference terms and the
// position itself, which the sensor also sees through its IIR: free-water/free-air reduction,
// γ(sea surface), lat, lon (relative to the first fix, wrapped), sensor depth.
constexpr int kNavChannels = 20;
enum NavCh : int { kU = 0, kMk = 3, kMc = 6, kAk = 9, kAc = 12, kFwCh = 15, kGammaCh, kLatCh, kLonCh, kDepthCh };
using NavVec = std::array<double, kNavChannels>;

// Output-filter channels (output_stage.hpp).
constexpr int kOutN = FilteredWindow::kChannels;
static_assert(kOutN == static_cast<int>(kLowPassPipelineChannels),
              "lowpass.cpp weighted_rows() has a fixed-width path for this channel count: keep them equal");

struct NavNode {
  std::int64_t t_ns = 0;
  std::int64_t segment = 0;
  double lat_deg = 0, lon_deg = 0, sensor_depth_m = 0, heading_rad = 0;
  double v_east_mps = 0, v_north_mps = 0;
  double speed_mps = -1;  // |v_EN|, computed at the first triax epoch that uses the node (-1: not yet)
  double speed() {
    if (speed_mps < 0) speed_mps = std::hypot(v_east_mps, v_north_mps);
    return speed_mps;
  }
  NavVec ch{};
  // The navigation noise estimates when the node was formed (NoiseEstimates): carried with the data, so
  // that the sigma of an output does not depend on how triax and nav arrivals interleaved (live).
  double depth_noise_m = 0, velocity_noise_mps = 0;
  // The depth noise's variance on this grid node as the second differences see it: σ_d² · q, where q
  // is the node's share of the fixes' interpolation weight squared (GridSample::noise_q).
  double depth_noise_var_m2 = 0;
  double attitude_noise_rad = 0;  // NoiseEstimates::attitude_noise_rad when the node was formed
  double turn2 = 0;               // |ū × d²ū/dt²|² of the IIR's up vector here, 1/s⁴ (make_node)
  double up_len = 0;              // |ū| (the length the epochs between nodes interpolate)
  bool iir_warming = false;       // within kIirWarmupTau·τ of the IIR model's priming (iir_model.hpp)
};

// Fixed-capacity ring buffer (no allocation after construction); the capacity is a power of two so that
// indexing is a mask, not a division.
template <typename T>
class Ring {
 public:
  explicit Ring(std::size_t capacity) : buf_(capacity), mask_(capacity - 1) {
    if (capacity == 0 || (capacity & mask_) != 0) throw std::logic_error("Ring: capacity must be a power of two");
  }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == buf_.size(); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return buf_[(head_ + i) & mask_]; }
  const T& operator[](std::size_t i) const { return buf_[(head_ + i) & mask_]; }
  T& front() { return buf_[head_]; }
  const T& front() const { return buf_[head_]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }
  void push_back(const T& v) {
    if (full()) pop_front();
    buf_[(head_ + size_) & mask_] = v;
    ++size_;
  }
  // push_back's new last element, left as it was for the caller to fill in place (no copy of a large T).
  T& push_slot() {
    if (full()) pop_front();
    T& slot = buf_[(head_ + size_) & mask_];
    ++size_;
    return slot;
  }
  void pop_front() {
    head_ = (head_ + 1) & mask_;
    --size_;
  }
  std::size_t capacity() const { return buf_.size(); }
  // Twice the capacity, the same elements in the same order (one allocation: not for a hot path).
  void grow() {
    std::vector<T> b(2 * buf_.size());
    for (std::size_t i = 0; i < size_; ++i) b[i] = (*this)[i];
    buf_.swap(b);
    mask_ = buf_.size() - 1;
    head_ = 0;
  }

 private:
  std::vector<T> buf_;
  std::size_t mask_;
  std::size_t head_ = 0, size_ = 0;
};


bool finite_all(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Three-point derivatives on an uneven grid (h1 = t_c − t_p, h2 = t_n − t_c).
double d1_3pt(double p, double c, double n, double h1, double h2) {
  return (h1 * h1 * n - h2 * h2 * p - (h1 * h1 - h2 * h2) * c) / (h1 * h2 * (h1 + h2));
}
double d2_3pt(double p, double c, double n, double h1, double h2) {
  return 2.0 * (h1 * n - (h1 + h2) * c + h2 * p) / (h1 * h2 * (h1 + h2));
}

// Robust running estimate of a white noise from the deviations of fixes from the line through their
// neighbours (see NoiseEstimates). Bounded memory: one block of residuals.
class NoiseEstimator {
 public:
  static constexpr std::size_t kBlock = 256;
  // r: deviation of the middle of three values from the line through the outer two; h1, h2: the steps.
  // √(Var(r) / σ²) for the steps h1, h2 (the same for every channel of one triple of fixes).
  static double scale(double h1, double h2) { return std::sqrt(1.0 + (h1 * h1 + h2 * h2) / ((h1 + h2) * (h1 + h2))); }
  void add(double r, double h1, double h2) { add_scaled(r, scale(h1, h2)); }
  void add_scaled(double r, double sqrt_k) {
    block_[n_++] = std::abs(r) / sqrt_k;
    if (n_ < kBlock) return;
    std::nth_element(block_.begin(), block_.begin() + kBlock / 2, block_.end());
    const double b = 1.4826 * block_[kBlock / 2];
    n_ = 0;
    // A noise-free channel (a simulator without errors) estimates as practically zero.
    const double b_pos = std::max(b, 1e-12);
    ++blocks_;
    const double w = 1.0 / static_cast<double>(std::min<std::int64_t>(blocks_, 64));
    log_est_ = blocks_ == 1 ? std::log(b_pos) : (1 - w) * log_est_ + w * std::log(b_pos);
    value_ = std::exp(log_est_);  // once per block, not at every node that reads it
  }
  bool ready() const { return blocks_ > 0; }
  double value() const { return value_; }

 private:
  std::array<double, kBlock> block_{};
  std::size_t n_ = 0;
  std::int64_t blocks_ = 0;
  double log_est_ = 0;
  double value_ = 1.0;  // exp(log_est_)
};

}  // namespace

struct Pipeline::Impl {
  EngineConfig cfg;
  drift::CalibrationModel calib;
  bool have_calibration;
  TrackSink sink;
  EpochTap tap;
  std::uint32_t calib_flags = 0;  // OR-ed into every epoch's flags (set_calibration)
  RunCounters counters;

  const models::NormalGravity& field = models::NormalGravity::WGS84();
  models::WaterColumn water;
  Matrix3d R_mount_T;
  Vector3d lever;
  std::int64_t offset_ns;
  double fs_limit;

  // Navigation.
  double lon0 = 0;
  bool have_lon0 = false;
  // The grid samples of the current segment around the node being formed (see to_window).
  struct GridSample {
    NavSample s;
    Matrix3d C;  // body_to_enu, computed once per sample
    Vector3d L;  // C · lever
    // Σ over the fixes assigned to this sample of (column sum of their interpolation weights)²: 1 on an
    // intact grid; a fix that fills missing nodes carries their weight too, so white depth noise on the
    // fixes reaches the grid correlated, and its variance through the smooth filter kernels grows as
    // Σ_j s_j² / n_nodes (30 % missing fixes: ≈ 1.4, σ ≈ 1.2×). See resample.
    double noise_q = 0;
  };
  std::vector<GridSample> ring;  // sample j of the segment at ring[j & ring_mask] (a power of two: no division)
  std::size_t ring_mask = 0;
  std::int64_t seg_count = 0;    // grid samples pushed in this segment
  std::int64_t next_centre = 1;  // the next node to form (index in the segment)
  int vel_half = 1;              // K: half-width of the velocity slope window, grid steps
  int lever_half = 1;            // half-width of the lever arm's second-derivative window, grid steps
  int node_half = 1;             // max(vel_half, lever_half): the grid samples a node waits for
  models::SurfaceGammaGrid gamma_cache;
  std::int64_t last_nav_t = INT64_MIN;
  std::int64_t segment = 0;
  bool restart_chain = true;
  std::int64_t last_node_t = 0;
  std::int64_t chain_start_t = 0;  // the node that primed the IIR model (this segment's first)
  IirModel5<kNavChannels> iir;
  IirModel5Quadratic<3> iir_up;  // the u channels (kU): second-order hold
  std::array<std::array<double, 3>, 2> up_hist{};  // the IIR's up vector at the last two nodes
  int up_hist_n = 0;
  std::int64_t iir_delay_ns;
  std::int64_t iir_warmup_ns;  // kIirWarmupTau·τ
  Ring<NavNode> nodes{8192};

  // Triax.
  // Triax samples waiting for the navigation that covers them, each with dT/dt as of its own time (the
  // temperatures up to it: not those that arrived while it waited, which depend on how triax and nav
  // arrivals interleave, and ran 15 s ahead with the velocity smoothing).
  struct QueuedTriax {
    TriaxSample s;
    double dtemp_dt_Kps = 0;
  };
  Ring<QueuedTriax> queue{1 << 15};
  std::int64_t last_triax_t = INT64_MIN;
  TriaxSample last_triax;  // the last accepted sample (an exact repeat of it is not flagged)
  std::uint32_t pending_flags = 0;
  // The temperatures of the last 60 s and the one before them (dT/dt). The ring starts at 4 096 (68 Hz
  // for 60 s) and doubles when a faster logger fills it, up to kMaxTemps (17 kHz); at 100 Hz it had cut
  // the window to 41 s before.
  static constexpr std::size_t kMaxTemps = std::size_t{1} << 20;
  Ring<std::pair<std::int64_t, double>> temps{4096};

  // Tide cache: kTideStepNs grid, linear interpolation (see tide_correction).
  static constexpr std::int64_t kTideStepNs = 60 * kNsPerSecond;
  std::int64_t tide_t0 = INT64_MIN;
  double tide_v0 = 0, tide_v1 = 0;

  std::optional<LowPassFilter> lp;  // built at the second triax sample (needs the sample interval)
  std::int64_t first_triax_t = INT64_MIN;
  std::vector<EpochTerms> early;    // the first epoch, held until the interval is known
  double sum_h2 = 0, fs_triax = 0;
  std::optional<OutputStage> stage;  // built with the low-pass (its constants need the triax interval)
  Pipeline::WindowTap window_tap;
  std::int64_t delay_round_ns = 0;  // IIR delay rounded to whole triax intervals (see pipeline.hpp)

  Impl(const EngineConfig& c, const drift::CalibrationModel& cal, TrackSink s, EpochTap t)
      : cfg((c.validate(), c)),
        calib(cal),
        have_calibration(!cal.is_none()),
        sink(std::move(s)),
        tap(std::move(t)),
        water(c.water_density_kgm3, c.geoid_height_m),
        offset_ns(static_cast<std::int64_t>(std::llround(c.nav_time_offset_s * 1e9))),
        fs_limit(c.full_scale_g * kStandardGravity_mps2),
        iir(c.iir_corner_hz),
        iir_up(c.iir_corner_hz),
        iir_delay_ns(static_cast<std::int64_t>(std::llround(iir.delay_s() * 1e9))),
        iir_warmup_ns(static_cast<std::int64_t>(std::llround(iir.delay_s() / 5.0 * kIirWarmupTau * 1e9))) {
    R_mount_T = models::alignment_matrix(rad_from_deg(c.mount_pitch_deg), rad_from_deg(c.mount_roll_deg),
                                         rad_from_deg(c.mount_yaw_deg))
                    .transpose();
    lever = Vector3d(c.lever_arm_m[0], c.lever_arm_m[1], c.lever_arm_m[2]);
  }

  void make_lowpass(double dt_s) {
    const LowPassDesign design(cfg.filter_kind == FilterKind::kBoxcar ? LowPassKind::kBoxcar : LowPassKind::kBlackman,
                               cfg.filter_length_s, dt_s);
    LowPassConfig lc;
    lc.channels = kOutN;
    lc.mode = cfg.filter_mode == FilterMode::kCausal ? LowPassMode::kCausal : LowPassMode::kZeroPhase;
    lc.output_interval_s = cfg.output_interval_s;
    lc.max_gap_s = std::max(cfg.max_triax_gap_s, 1.5 * dt_s);
    lc.emit_edges = cfg.emit_edges;
    sum_h2 = 0;
    for (double h : design.taps()) sum_h2 += h * h;
    fs_triax = 1.0 / dt_s;
    delay_round_ns = static_cast<std::int64_t>(std::llround(std::round(iir.delay_s() / dt_s) * dt_s * 1e9));
    compute_depth_noise_gain(design, dt_s);
    lp.emplace(design, lc);
    stage.emplace(cfg, OutputConstants{sum_h2, fs_triax, depth_gain});
  }

  // Reduction of gravity at the sensor depth to the sea surface, m/s² (added): free-water below the
  // surface, free-air above it (sensor on deck).
  double reduction(double lat, double depth) const {
    if (depth >= 0.0) return water.free_water_correction_mps2(models::WaterDepth(depth));
    return field.gamma_mps2(lat, models::EllipsoidalHeight(cfg.geoid_height_m)) -
           field.gamma_mps2(lat, models::EllipsoidalHeight(cfg.geoid_height_m - depth));
  }

  Matrix3d body_to_enu(const NavSample& s) const {
    return models::body_to_enu(rad_from_deg(s.heading_deg), rad_from_deg(s.pitch_deg), rad_from_deg(s.roll_deg));
  }

  // ---------------------------------------------------------------- navigation
  void push_nav(NavSample s) {
    ++counters.nav_in;
    if (!finite_all({s.lat_deg, s.lon_deg, s.depth_m, s.v_east_mps, s.v_north_mps, s.v_up_mps, s.heading_deg,
                     s.pitch_deg, s.roll_deg})) {
      ++counters.rejected[static_cast<int>(Reject::kNavNonFinite)];
      return;
    }
    if (std::abs(s.lat_deg) > 90.0 || s.depth_m < -50.0 || s.depth_m > 12000.0 ||
        s.v_east_mps * s.v_east_mps + s.v_north_mps * s.v_north_mps > 900.0 || std::abs(s.pitch_deg) > 90.0 ||
        std::abs(s.roll_deg) > 180.0) {
      ++counters.rejected[static_cast<int>(Reject::kNavOutOfRange)];
      return;
    }
    s.t_ns -= offset_ns;  // to the triax clock
    if (last_nav_t != INT64_MIN && s.t_ns <= last_nav_t) {
      ++counters.rejected[static_cast<int>(s.t_ns == last_nav_t ? Reject::kNavDuplicate : Reject::kNavTimeBackwards)];
      return;
    }
    ++counters.nav_used;
    const bool real_gap = last_nav_t != INT64_MIN && seconds_from_ns(s.t_ns - last_nav_t) > cfg.max_nav_gap_s;
    if (real_gap) ++counters.nav_gaps;
    last_nav_t = s.t_ns;
    // Light pass: fixes outside the navigation's windows are counted, not processed; the first fix of
    // a window starts a new segment as after a gap (restrict_to_windows).
    bool gap = real_gap;
    if (!nav_windows.empty()) {
      if (!nav_cursor.inside(nav_windows, s.t_ns)) {
        nav_skipping = true;
        return;
      }
      if (nav_skipping) gap = grid_have || grid_step_ns > 0 || !startup.empty();
      nav_skipping = false;
    }
    observe_noise(s, gap);
    // The grid step is the median of the first kStepFixes intervals: the fixes are held until then.
    if (grid_step_ns == 0) {
      if (gap) {
        flush_startup();  // the fixes before the gap, on a step of their own
        startup.clear();  // (a single fix before the gap gives no step and no node)
      }
      if (grid_step_ns == 0) {
        startup.push_back(s);
        if (startup.size() > kStepFixes) flush_startup();
        return;
      }
    }
    resample(s, gap);
  }

  // The noise of the raw fixes (NoiseEstimates), from every three successive ones within a segment: the
  // middle one's deviation from the line through its neighbours. That deviation also holds the motion's
  // curvature, h²/2 times its second derivative, which a slow navigation rate lets through: at 1 Hz the
  // survey's heave and attitude motion (0.02–0.1 Hz) read as 0.020 m of depth noise for a true 0.010 and
  // 0.041° of attitude noise for 0.010, and sigma covered 99.9 % of the errors within 1σ. So a second
  // estimate takes the fourth difference of five fixes on a near-uniform step (y₀ − 4y₁ + 6y₂ − 4y₃ + y₄,
  // √70 σ for white noise), which sees the motion's fourth derivative times h⁴ instead; each noise is the
  // smaller of the two (on white noise both estimate σ: at 10 Hz they agree).
  NoiseEstimator depth_noise, velocity_noise, attitude_noise;
  NoiseEstimator depth_noise4, velocity_noise4, attitude_noise4;
  // The last four fixes of the segment, oldest first from noise_head (a ring: no copies per fix).
  std::array<NavSample, 4> noise_ring{};
  std::size_t noise_head = 0, noise_n = 0;
  std::int64_t irregular_steps = 0;
  void observe_noise(const NavSample& s, bool gap) {
    if (gap) noise_n = 0;
    const auto q = [&](std::size_t i) -> const NavSample& { return noise_ring[(noise_head + i) & 3]; };
    if (noise_n >= 2) {
      const NavSample &p = q(noise_n - 2), &c = q(noise_n - 1);
      const double h1 = seconds_from_ns(c.t_ns - p.t_ns), h2 = seconds_from_ns(s.t_ns - c.t_ns);
      const auto dev = [&](double yp, double yc, double yn) { return yc - (h2 * yp + h1 * yn) / (h1 + h2); };
      const double sk = NoiseEstimator::scale(h1, h2);
      depth_noise.add_scaled(dev(p.depth_m, c.depth_m, s.depth_m), sk);
      velocity_noise.add_scaled(dev(p.v_east_mps, c.v_east_mps, s.v_east_mps), sk);
      velocity_noise.add_scaled(dev(p.v_north_mps, c.v_north_mps, s.v_north_mps), sk);
      attitude_noise.add_scaled(rad_from_deg(dev(p.pitch_deg, c.pitch_deg, s.pitch_deg)), sk);
      attitude_noise.add_scaled(rad_from_deg(dev(p.roll_deg, c.roll_deg, s.roll_deg)), sk);
      if (grid_step_ns > 0 && std::abs(static_cast<double>(s.t_ns - c.t_ns - grid_step_ns)) > 0.25 * static_cast<double>(grid_step_ns))
        ++irregular_steps;
    }
    if (noise_n == 4) {
      std::int64_t lo = s.t_ns - q(3).t_ns, hi = lo;
      for (std::size_t i = 0; i < 3; ++i) {
        const std::int64_t d = q(i + 1).t_ns - q(i).t_ns;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      if (4 * hi <= 5 * lo) {  // steps within 25 % of each other
        const double k = std::sqrt(70.0);
        const auto d4 = [&](double NavSample::*f) {
          return q(0).*f - 4.0 * q(1).*f + 6.0 * q(2).*f - 4.0 * q(3).*f + s.*f;
        };
        depth_noise4.add_scaled(d4(&NavSample::depth_m), k);
        velocity_noise4.add_scaled(d4(&NavSample::v_east_mps), k);
        velocity_noise4.add_scaled(d4(&NavSample::v_north_mps), k);
        attitude_noise4.add_scaled(rad_from_deg(d4(&NavSample::pitch_deg)), k);
        attitude_noise4.add_scaled(rad_from_deg(d4(&NavSample::roll_deg)), k);
      }
      noise_ring[noise_head] = s;  // the oldest goes
      noise_head = (noise_head + 1) & 3;
    } else {
      noise_ring[(noise_head + noise_n++) & 3] = s;
    }
  }
  static double smaller(const NoiseEstimator& a, const NoiseEstimator& b) {
    return b.ready() ? std::min(a.value(), b.value()) : a.value();
  }
  double depth_noise_m() const { return depth_noise.ready() ? smaller(depth_noise, depth_noise4) : cfg.depth_noise_m; }
  double velocity_noise_mps() const {
    return velocity_noise.ready() ? smaller(velocity_noise, velocity_noise4) : cfg.velocity_noise_mps;
  }
  double attitude_noise_rad() const {
    return attitude_noise.ready() ? smaller(attitude_noise, attitude_noise4) : rad_from_deg(cfg.attitude_noise_deg);
  }

  // Output σ per metre of white depth noise on the nav grid: a unit impulse in one fix's depth gives
  // vertical accelerations −[1, −2, 1]/h² at three nodes; the sensor-IIR model's response to them is
  // sampled at the triax epochs (linear between nodes) and weighed by the output taps. Summing the
  // squared responses over every node position the taps can see gives the variance gain.
  // The linear interpolation starts one node before the impulse, from 0 to y[0]: an epoch between the
  // node before and the impulse's node sees part of it. Sampled without that ramp, the response no longer
  // sums to the second difference's zero when the triax samples fall between nodes (triax faster than
  // the navigation), and the gain was 7.3× too large for 1-Hz navigation under a 10-Hz log (27.7 against
  // 3.76 mGal/m; measured with and without the simulator's depth noise: 3.8 mGal/m; tests/roundtrip/
  // sim_engine_test.cpp, DepthNoiseSigmaWithTheTriaxFasterThanTheNavigation).
  double depth_gain = 0;
  void compute_depth_noise_gain(const LowPassDesign& design, double dt_s) {
    depth_gain = 0;
    if (grid_step_ns <= 0) return;
    const double h = seconds_from_ns(grid_step_ns);
    IirModel5<1> model(cfg.iir_corner_hz);
    const int settle = static_cast<int>(std::ceil((model.enabled() ? 12.0 * model.delay_s() : 0.0) / h)) + 3;
    std::vector<double> y(static_cast<std::size_t>(settle) + 1, 0.0);  // y[k]: response k − 1 nodes after the impulse
    std::array<double, 1> x{0.0};
    model.step(h, x);  // prime at zero
    for (int k = 0; k <= settle; ++k) {
      const double a = k == 0 ? 1.0 / (h * h) : k == 1 ? -2.0 / (h * h) : k == 2 ? 1.0 / (h * h) : 0.0;
      x[0] = a;
      model.step(h, x);
      y[static_cast<std::size_t>(k)] = x[0];
    }
    const auto response = [&](double tau_s) {  // at tau_s after the first node of the impulse response
      const double u = tau_s / h;
      if (u <= -1.0 || u >= static_cast<double>(settle)) return 0.0;
      if (u < 0) return (1.0 + u) * y[0];  // between the node before the impulse (0) and its node
      const auto i = static_cast<std::size_t>(u);
      const double w = u - static_cast<double>(i);
      return y[i] + w * (y[i + 1] - y[i]);
    };
    const auto& taps = design.taps();
    const double span = static_cast<double>(taps.size()) * dt_s;
    double sum = 0;
    for (int n = -settle;; ++n) {
      const double t_n = static_cast<double>(n) * h;  // the impulse's node, from the first tap
      if (t_n > span + h) break;
      double c = 0;
      const auto j0 = static_cast<std::size_t>(std::max(0.0, std::ceil((t_n - h) / dt_s)));
      for (std::size_t j = j0; j < taps.size(); ++j) {
        const double tau = static_cast<double>(j) * dt_s - t_n;
        if (tau >= static_cast<double>(settle) * h) break;
        c += taps[j] * response(tau);
      }
      sum += c * c;
    }
    depth_gain = std::sqrt(sum);
  }

  // Sets the grid step from the held fixes (median interval) and processes them; with fewer than two
  // fixes there is no step yet and they stay held.
  void flush_startup() {
    if (startup.size() < 2) return;
    std::vector<std::int64_t> d;
    for (std::size_t i = 1; i < startup.size(); ++i) d.push_back(startup[i].t_ns - startup[i - 1].t_ns);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    grid_step_ns = d[d.size() / 2];
    for (const auto& x : startup) resample(x, false);
    startup.clear();
    startup.shrink_to_fit();
  }

  // ---------------------------------------------------------------- navigation grid
  // Kinematic accelerations are second differences: on an uneven grid (a dropped fix, time-stamp jitter)
  // the three-point stencils no longer telescope through the sensor's IIR, and the pressure depth's
  // white noise leaks into gravity as (h1 − h2)-weighted spikes (14 mGal RMS for 1 % dropped fixes on
  // the survey). The fixes are therefore first put on a uniform grid of the nominal nav interval
  // (grid_step_ns), each grid node interpolated from the fixes around it (heading on the circle; see resample); on that grid the IIR of the second differences integrates exactly to the velocity change,
  // and noise is treated as in an intact record. A fix exactly on the grid is taken as it is, so a
  // regular record gives bit for bit the same nodes as before.
  static constexpr std::size_t kStepFixes = 16;
  std::int64_t grid_step_ns = 0;
  std::vector<NavSample> startup;
  NavSample grid_last{};  // the last fix
  NavSample grid_prev{};  // the fix before it (grid_prev_have)
  bool grid_prev_have = false;
  bool grid_have = false;
  std::int64_t grid_next_ns = 0;

  double grid_last_col = 0;  // column sum of the interpolation weights of grid_last (the last fix) so far
  void assign_noise_q(double col) {
    if (seg_count > 0) ring[static_cast<std::size_t>(seg_count - 1) & ring_mask].noise_q += col * col;
  }
  void resample(const NavSample& s, bool gap) {
    if (gap || !grid_have) {
      if (gap) {
        assign_noise_q(grid_last_col);
        flush_nodes();
        restart_chain = true;
      }
      grid_have = true;
      grid_prev_have = false;
      grid_last = s;
      grid_last_col = 1.0;
      grid_next_ns = s.t_ns + grid_step_ns;
      to_window(s);
      return;
    }
    // Grid nodes in (previous fix, s]: linear between the two fixes. (A quadratic through three fixes
    // was tried: it carries more of the depth noise into the nodes, and the survey at 30 % missing fixes
    // came out worse, 0.376 against 0.357 mGal RMS.)
    const NavSample& p1 = grid_last;
    const double t2 = seconds_from_ns(s.t_ns - p1.t_ns);
    // The last fix's column is complete once the nodes up to s are known: assign it before they are
    // pushed (the grid sample at or before it is not a node yet; a node needs a later sample).
    double col_s = 0;
    for (std::int64_t t = grid_next_ns; t <= s.t_ns; t += grid_step_ns) {
      const double w = seconds_from_ns(t - p1.t_ns) / t2;
      grid_last_col += 1.0 - w;
      col_s += w;
    }
    assign_noise_q(grid_last_col);
    grid_last_col = col_s;
    while (grid_next_ns <= s.t_ns) {
      if (grid_next_ns == s.t_ns) {
        to_window(s);
      } else {
        const double t = seconds_from_ns(grid_next_ns - p1.t_ns);
        const double w = t / t2;
        const auto mix = [&](double y1, double y2) { return y1 + w * (y2 - y1); };
        // Angles and longitude on the circle: the difference wrapped.
        const auto mix_circle = [&](double y1, double y2) {
          const double d = y2 - y1;
          return y1 + w * (d - 360.0 * std::round(d / 360.0));
        };
        NavSample g = s;
        g.t_ns = grid_next_ns;
        g.lat_deg = mix(p1.lat_deg, s.lat_deg);
        g.lon_deg = mix_circle(p1.lon_deg, s.lon_deg);
        g.depth_m = mix(p1.depth_m, s.depth_m);
        g.v_east_mps = mix(p1.v_east_mps, s.v_east_mps);
        g.v_north_mps = mix(p1.v_north_mps, s.v_north_mps);
        g.v_up_mps = mix(p1.v_up_mps, s.v_up_mps);
        // The attitude through the fix before as well (quadratic in time): a turning up vector must follow
        // its curve across missing fixes, as the IIR model's second-order hold does between nodes
        // (iir_model.hpp). Linear in the angles, the missing fixes' curvature reached g: 0.26 mGal RMS
        // for a 5° roll with 30 % of the fixes missing and error-free data, 0.022 now (0.007 intact).
        double h, pitch, roll;
        if (grid_prev_have) {
          const NavSample& p0 = grid_prev;
          const double t0 = -seconds_from_ns(p1.t_ns - p0.t_ns);  // < 0, p1 at 0
          const double l0 = t * (t - t2) / (t0 * (t0 - t2)), l2 = (t - t0) * t / (t2 * (t2 - t0));
          const auto wrap = [](double d) { return d - 360.0 * std::round(d / 360.0); };
          h = p1.heading_deg + l0 * wrap(p0.heading_deg - p1.heading_deg) + l2 * wrap(s.heading_deg - p1.heading_deg);
          pitch = p1.pitch_deg + l0 * (p0.pitch_deg - p1.pitch_deg) + l2 * (s.pitch_deg - p1.pitch_deg);
          roll = p1.roll_deg + l0 * (p0.roll_deg - p1.roll_deg) + l2 * (s.roll_deg - p1.roll_deg);
        } else {
          h = mix_circle(p1.heading_deg, s.heading_deg);
          pitch = mix(p1.pitch_deg, s.pitch_deg);
          roll = mix(p1.roll_deg, s.roll_deg);
        }
        h -= 360.0 * std::floor(h / 360.0);
        g.heading_deg = h;
        g.pitch_deg = pitch;
        g.roll_deg = roll;
        to_window(g);
      }
      grid_next_ns += grid_step_ns;
    }
    grid_prev = grid_last;
    grid_prev_have = true;
    grid_last = s;
  }

  // Grid samples → nodes. A node is formed at every grid sample but the segment's first and last: the
  // depth, attitude and lever arm from the three-point stencils around it, the horizontal accelerations
  // from the least-squares slope of the DVL velocities over ±w samples (w = vel_half, i.e.
  // velocity_smoothing_s / 2, less at the segment's ends; w = 1 is the three-point difference). The
  // centred window is unbiased for a quadratic velocity and delays the node by vel_half samples.
  void to_window(const NavSample& s) {
    if (ring.empty()) {
      const double h = seconds_from_ns(grid_step_ns);
      // (SISG only: RISG takes the horizontal accelerations into V at full weight, a_h·δa_h/g, and a
      // speed ramp's onset smoothed over the window cost it 0.17 mGal on the round trip's legs.)
      vel_half = cfg.mode == MotionMode::kSisg && cfg.velocity_smoothing_s > 0 && h > 0
                     ? std::max(1, static_cast<int>(std::llround(0.5 * cfg.velocity_smoothing_s / h)))
                     : 1;
      lever_half = h > 0 ? std::max(1, static_cast<int>(std::llround(0.5 * kLeverSmoothing_s / h))) : 1;
      node_half = std::max(vel_half, lever_half);
      std::size_t cap = 4;
      while (cap < static_cast<std::size_t>(2 * node_half + 2)) cap *= 2;
      ring.resize(cap);
      ring_mask = cap - 1;
    }
    GridSample& g = ring[static_cast<std::size_t>(seg_count) & ring_mask];
    g.s = s;
    g.C = body_to_enu(s);
    g.L = g.C * lever;
    g.noise_q = 0;
    ++seg_count;
    while (next_centre <= seg_count - 2 && seg_count - 1 - next_centre >= std::min<std::int64_t>(node_half, next_centre)) {
      make_node(next_centre, static_cast<int>(std::min<std::int64_t>(node_half, next_centre)));
      ++next_centre;
    }
    drain_triax(false);
  }
  // The segment's last nodes, with the window shrinking to what remains (at a gap and at the end).
  void flush_nodes() {
    while (next_centre <= seg_count - 2) {
      const auto w = std::min<std::int64_t>({node_half, next_centre, seg_count - 1 - next_centre});
      make_node(next_centre, static_cast<int>(w));
      ++next_centre;
    }
    seg_count = 0;
    next_centre = 1;
    slope_c = -1;
  }
  // S = Σ_{k=−w..w} k·v_{c+k} and A = Σ v over the window, per horizontal axis. From node c to c + 1
  // at the same w: S' = S + w·v_{c−w} + (w + 1)·v_{c+w+1} − A', A' = A − v_{c−w} + v_{c+w+1}, so the
  // steady state costs O(1) per node; exact sums at a change of w, after a restart, and every 4096 nodes.
  double slope_S[2] = {0, 0}, slope_A[2] = {0, 0};
  std::int64_t slope_c = -1;
  int slope_w = 0, slope_steps = 0;
  void slope_sums(std::int64_t c, int w) {
    const auto v = [&](std::int64_t j, int axis) { return axis == 0 ? at(j).s.v_east_mps : at(j).s.v_north_mps; };
    if (c == slope_c + 1 && w == slope_w && ++slope_steps < 4096) {
      for (int a = 0; a < 2; ++a) {
        const double out = v(c - 1 - w, a), in = v(c + w, a);
        slope_A[a] = slope_A[a] - out + in;
        slope_S[a] = slope_S[a] + w * out + (w + 1.0) * in - slope_A[a];
      }
    } else {
      slope_steps = 0;
      for (int a = 0; a < 2; ++a) {
        double sum = 0, asum = 0;
        for (int k = -w; k <= w; ++k) {
          sum += k * v(c + k, a);
          asum += v(c + k, a);
        }
        slope_S[a] = sum;
        slope_A[a] = asum;
      }
    }
    slope_c = c;
    slope_w = w;
  }
  const GridSample& at(std::int64_t j) const { return ring[static_cast<std::size_t>(j) & ring_mask]; }  // j >= 0

  // The lever arm's acceleration is the second derivative of L = C l from the fixes' attitude. The
  // attitude's white noise δ makes that derivative noisy (≈ δ·|l|·√6/h² per node), and the node's own
  // rotation M, noisy by the same δ, multiplies it: the product is rectified (E[δ_c·(−2δ_c/h²)] ≠ 0), a
  // bias of ≈ 2σ_δ²|l|/h² that fluctuates with the noise: 0.18 mGal RMS on the survey (seed 94, 0.05°
  // pitch/roll noise, 0.5 m lever, no other error), 0.03 with the lever at 0. The derivative is therefore
  // the quadratic least-squares fit's over ±kLeverSmoothing_s/2 (exact for a quadratic motion; its
  // centre weight, which sets the bias, is 1/86 of the three-point stencil's at 10 Hz).
  static constexpr double kLeverSmoothing_s = 1.0;

  void make_node(std::int64_t ic, int w) {
    const NavSample &p = at(ic - 1).s, &c = at(ic).s, &n = at(ic + 1).s;
    const double h1 = seconds_from_ns(c.t_ns - p.t_ns), h2 = seconds_from_ns(n.t_ns - c.t_ns);
    const Matrix3d& Cc = at(ic).C;
    // Lever arm: position of the sensor relative to the nav reference in ENU, L = C_b^n l.
    const Vector3d &Lp = at(ic - 1).L, &Lc = at(ic).L, &Ln = at(ic + 1).L;
    Vector3d lever_acc;
    const int wl = std::min(w, lever_half);
    if (wl > 1) {  // L'' = 2 a₂ / h², a₂ = Σ (k² − c̄) L_k / Σ (k² − c̄)², c̄ = wl(wl + 1)/3 (uniform grid)
      const double m = wl, cbar = m * (m + 1.0) / 3.0;
      const double den = m * (m + 1.0) * (2.0 * m + 1.0) * (2.0 * m - 1.0) * (2.0 * m + 3.0) / 45.0;  // Σ (k² − c̄)²
      const std::size_t R = ring.size();
      std::size_t j = static_cast<std::size_t>(ic - wl) & ring_mask;
      Vector3d num = Vector3d::Zero();
      for (int k = -wl; k <= wl; ++k) {
        num += (k * k - cbar) * ring[j].L;
        if (++j == R) j = 0;
      }
      lever_acc = (2.0 / (den * h1 * h1)) * num;
    } else {
      for (int i = 0; i < 3; ++i) lever_acc[i] = d2_3pt(Lp[i], Lc[i], Ln[i], h1, h2);
    }
    w = std::min(w, vel_half);  // the velocity slope's window
    // Kinematic acceleration: DVL velocity differentiated; vertical from the pressure depth
    // (v_U = −ḋ, v̇_U = −d̈; physics.md §2).
    const double vU = -d1_3pt(p.depth_m, c.depth_m, n.depth_m, h1, h2);
    Vector3d vdot(d1_3pt(p.v_east_mps, c.v_east_mps, n.v_east_mps, h1, h2),
                  d1_3pt(p.v_north_mps, c.v_north_mps, n.v_north_mps, h1, h2),
                  -d2_3pt(p.depth_m, c.depth_m, n.depth_m, h1, h2));
    if (w > 1) {  // the slope over ±w grid samples: Σ k·v_{c+k} / (h·Σ k²)
      slope_sums(ic, w);
      const double sk2 = w * (w + 1.0) * (2.0 * w + 1.0) / 3.0;
      vdot.x() = slope_S[0] / (sk2 * h1);
      vdot.y() = slope_S[1] / (sk2 * h1);
    }
    const Vector3d a_kin = vdot + lever_acc;
    const Vector3d v(c.v_east_mps, c.v_north_mps, vU);
    const double h_ell = cfg.geoid_height_m - c.depth_m;
    const Vector3d a_cor = models::coriolis_transport_enu(c.lat_deg, h_ell, v);
    const Matrix3d M = R_mount_T * Cc.transpose();
    const Vector3d u = M.col(2), mk = M * a_kin, mc = M * a_cor;
    const double sensor_depth = c.depth_m - Lc.z();
    if (!have_lon0) {
      lon0 = c.lon_deg;
      have_lon0 = true;
    }
    double dlon = c.lon_deg - lon0;
    dlon -= 360.0 * std::round(dlon / 360.0);
    NavVec x{u[0], u[1], u[2], mk[0], mk[1], mk[2], mc[0], mc[1], mc[2],
             a_kin[0], a_kin[1], a_kin[2], a_cor[0], a_cor[1], a_cor[2],
             reduction(c.lat_deg, sensor_depth), gamma_cache(water, c.lat_deg), c.lat_deg, dlon, sensor_depth};
    if (restart_chain) {
      iir.reset();
      iir_up.reset();
      up_hist_n = 0;
      ++segment;
      restart_chain = false;
      chain_start_t = c.t_ns;
    }
    // The up direction turns with the attitude: its sections follow the arc, not the chord (iir_model.hpp).
    std::array<double, 3> up{x[kU], x[kU + 1], x[kU + 2]};
    const double step_s = seconds_from_ns(c.t_ns - last_node_t);
    iir.step(step_s, x);
    iir_up.step(step_s, up);
    for (int i = 0; i < 3; ++i) x[kU + i] = up[static_cast<std::size_t>(i)];
    last_node_t = c.t_ns;
    NavNode& node = nodes.push_slot();  // (nothing below throws: the node is written in place)
    node = NavNode{};
    node.t_ns = c.t_ns;
    node.segment = segment;
    node.lat_deg = c.lat_deg;
    node.lon_deg = c.lon_deg;
    node.sensor_depth_m = sensor_depth;
    node.heading_rad = rad_from_deg(c.heading_deg);
    node.v_east_mps = c.v_east_mps;  // speed: at first use (the light pass never needs most nodes')
    node.v_north_mps = c.v_north_mps;
    node.ch = x;
    node.depth_noise_m = depth_noise_m();
    node.depth_noise_var_m2 = node.depth_noise_m * node.depth_noise_m * at(ic).noise_q;
    node.velocity_noise_mps = velocity_noise_mps();
    node.attitude_noise_rad = attitude_noise_rad();
    node.up_len = std::sqrt(x[kU] * x[kU] + x[kU + 1] * x[kU + 1] + x[kU + 2] * x[kU + 2]);
    node.iir_warming = iir.enabled() && c.t_ns - chain_start_t < iir_warmup_ns;
    // The IIR's up vector's turn (its second difference over the last three nodes, backward by one node:
    // the filtered vector is smooth, the fixes' white noise hardly reaches it).
    if (up_hist_n >= 2 && step_s > 0) {
      Vector3d ud;
      for (int i = 0; i < 3; ++i) ud[i] = (up_hist[0][static_cast<std::size_t>(i)] - 2.0 * up_hist[1][static_cast<std::size_t>(i)] + x[kU + i]) / (step_s * step_s);
      const Vector3d uc(x[kU], x[kU + 1], x[kU + 2]);
      node.turn2 = uc.cross(ud).squaredNorm();
    }
    up_hist[0] = up_hist[1];
    up_hist[1] = {x[kU], x[kU + 1], x[kU + 2]};
    up_hist_n = std::min(up_hist_n + 1, 2);
  }

  // ---------------------------------------------------------------- triax
  // Tumble calibration (EngineConfig::sensor_correction): aligned axes, bias and scale removed; V = |f|.
  TriaxSample correct_sensor(const TriaxSample& raw) const {
    TriaxSample c = raw;
    const double dt = raw.temp_degC - cfg.sensor_t_ref_degC;
    const double* A = cfg.sensor_alignment;
    const double x = raw.ax_mps2 - cfg.sensor_bias_mps2[0] - cfg.sensor_thermal_mps2_per_K[0] * dt;
    const double y = raw.ay_mps2 - cfg.sensor_bias_mps2[1] - cfg.sensor_thermal_mps2_per_K[1] * dt;
    const double z = raw.az_mps2 - cfg.sensor_bias_mps2[2] - cfg.sensor_thermal_mps2_per_K[2] * dt;
    c.ax_mps2 = A[0] * x + A[1] * y + A[2] * z;
    c.ay_mps2 = A[3] * x + A[4] * y + A[5] * z;
    c.az_mps2 = A[6] * x + A[7] * y + A[8] * z;
    c.v_mps2 = std::sqrt(c.ax_mps2 * c.ax_mps2 + c.ay_mps2 * c.ay_mps2 + c.az_mps2 * c.az_mps2);
    return c;
  }

  void push_triax(const TriaxSample& raw) {
    const TriaxSample s = cfg.sensor_correction ? correct_sensor(raw) : raw;
    ++counters.triax_in;
    if (!finite_all({s.ax_mps2, s.ay_mps2, s.az_mps2, s.v_mps2, s.temp_degC})) {
      reject_triax(Reject::kTriaxNonFinite);
      return;
    }
    if ((s.status & kTriaxStatusClipped) != 0 || std::abs(s.ax_mps2) >= fs_limit || std::abs(s.ay_mps2) >= fs_limit ||
        std::abs(s.az_mps2) >= fs_limit) {
      reject_triax(Reject::kTriaxClipped);
      return;
    }
    if (s.v_mps2 < 0.5 * kStandardGravity_mps2 || s.v_mps2 > fs_limit * std::sqrt(3.0) || s.temp_degC < -10.0 ||
        s.temp_degC > 60.0) {
      reject_triax(Reject::kTriaxOutOfRange);
      return;
    }
    if (last_triax_t != INT64_MIN && s.t_ns <= last_triax_t) {
      // A line logged twice (the same stamp and the same values) loses nothing: counted, but its outputs
      // are not flagged. Flagged, 1 % of the survey's lines twice had flagged 8 315 of its 8 700 outputs
      // and left the in-mission horizontal-bias estimate too few to use (0.26 mGal RMS instead of 0.16).
      const bool same = s.t_ns == last_triax_t && s.ax_mps2 == last_triax.ax_mps2 && s.ay_mps2 == last_triax.ay_mps2 &&
                        s.az_mps2 == last_triax.az_mps2 && s.v_mps2 == last_triax.v_mps2 &&
                        s.temp_degC == last_triax.temp_degC && s.status == last_triax.status;
      if (same)
        ++counters.rejected[static_cast<int>(Reject::kTriaxDuplicate)];
      else
        reject_triax(s.t_ns == last_triax_t ? Reject::kTriaxDuplicate : Reject::kTriaxTimeBackwards);
      return;
    }
    if (last_triax_t != INT64_MIN && seconds_from_ns(s.t_ns - last_triax_t) > cfg.max_triax_gap_s) ++counters.triax_gaps;
    last_triax_t = s.t_ns;
    last_triax = s;
    // Temperature history for dT/dt (causal, over ~60 s).
    if (temps.full() && temps.capacity() < kMaxTemps && seconds_from_ns(s.t_ns - temps[1].first) < 60.0) temps.grow();
    temps.push_back({s.t_ns, s.temp_degC});
    while (temps.size() > 2 && seconds_from_ns(s.t_ns - temps[1].first) >= 60.0) temps.pop_front();
    if (!windows.empty() && !in_windows(s.t_ns)) return;
    const double dtemp_dt = temps.size() >= 2 && temps.back().first > temps.front().first
                                ? (temps.back().second - temps.front().second) /
                                      seconds_from_ns(temps.back().first - temps.front().first)
                                : 0.0;
    queue.push_back({s, dtemp_dt});
    if (queue.full()) drain_triax(true);
    drain_triax(false);
  }

  // Light pass (restrict_to_windows): sorted, non-overlapping windows; the cursor follows the stream.
  using Windows = std::vector<std::pair<std::int64_t, std::int64_t>>;
  struct WindowCursor {
    std::size_t i = 0;
    bool inside(const Windows& w, std::int64_t t) {
      // (The cursor may sit one past the last window; step back before reading a window. ASan found the
      // read past the end.)
      if (i == w.size()) {
        if (t > w.back().second) return false;
        i = w.size() - 1;
      }
      while (i > 0 && t < w[i].first) --i;
      while (i < w.size() && t > w[i].second) ++i;
      return i < w.size() && t >= w[i].first;
    }
  };
  Windows windows, nav_windows;
  WindowCursor window_cursor, nav_cursor;
  bool nav_skipping = false;
  bool in_windows(std::int64_t t) { return window_cursor.inside(windows, t); }

  // Outliers (EngineConfig::outlier_sigma). r is the epoch's motion-corrected gravity less the normal
  // field (its anomaly before the sensor-error model): it moves with the geology and with the
  // navigation's noise through the IIR model (tens of mGal at the epochs for 1 cm of depth noise at
  // 10 Hz, correlated over a few seconds), not by a tenth of g from one epoch to the next as a corrupted
  // sample or a navigation glitch makes it. The reference is the first epoch of each whole second of the
  // segment's last kOutlierWindow seconds after the IIR model's warm-up (rejected ones too, so that a
  // lasting change takes the median over instead of being rejected for ever). Spread over minutes they
  // see the correlated noise's whole spread (a minute's worth, about a dozen independent values, had put
  // the limit low enough for 5 cm of depth noise at 1-Hz navigation to cross it), and the reference at an
  // epoch depends only on the seconds before it. The median and the limit are refreshed every
  // kOutlierRefresh seconds (two nth_element on ≤ 300 values: about 3 µs each time), and tested from
  // kOutlierMinimum seconds of reference on.
  static constexpr int kOutlierWindow = 300, kOutlierMinimum = 60, kOutlierRefresh = 30;
  std::array<double, kOutlierWindow> outlier_ring{}, outlier_scratch{};
  int outlier_n = 0, outlier_pos = 0;
  double outlier_median = 0, outlier_limit = 0;
  std::int64_t outlier_segment = -1, outlier_last_sec = INT64_MIN, outlier_sec_start = 0;

  bool is_outlier(std::int64_t node_segment, std::int64_t t_ns, double r) {
    if (node_segment != outlier_segment) {
      outlier_segment = node_segment;
      outlier_n = outlier_pos = 0;
      outlier_last_sec = INT64_MIN;
    }
    const bool out = outlier_n >= kOutlierMinimum && !(std::abs(r - outlier_median) <= outlier_limit);
    // (Within the second of the last reference value: nothing more to do, and no division. The unsigned
    // difference of t ≥ start is exact however far apart they are.)
    if (outlier_last_sec != INT64_MIN && t_ns >= outlier_sec_start &&
        static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(outlier_sec_start) < static_cast<std::uint64_t>(kNsPerSecond))
      return out;
    std::int64_t sec = t_ns / kNsPerSecond;
    if (t_ns < 0 && sec * kNsPerSecond != t_ns) --sec;  // floor
    outlier_last_sec = sec;
    outlier_sec_start = sec * kNsPerSecond;
    outlier_ring[static_cast<std::size_t>(outlier_pos)] = r;
    outlier_pos = (outlier_pos + 1) % kOutlierWindow;
    outlier_n = std::min(outlier_n + 1, kOutlierWindow);
    // Refreshed on whole multiples of kOutlierRefresh seconds (not counted from the segment's start), so
    // that a light pass refreshes when a full run does.
    if (sec % kOutlierRefresh != 0 && outlier_n != kOutlierMinimum) return out;
    const auto n = static_cast<std::size_t>(outlier_n);
    std::copy_n(outlier_ring.begin(), n, outlier_scratch.begin());
    const auto mid = outlier_scratch.begin() + static_cast<std::ptrdiff_t>(n / 2);
    const auto end = outlier_scratch.begin() + static_cast<std::ptrdiff_t>(n);
    std::nth_element(outlier_scratch.begin(), mid, end);
    outlier_median = *mid;
    for (std::size_t i = 0; i < n; ++i) outlier_scratch[i] = std::abs(outlier_scratch[i] - outlier_median);
    std::nth_element(outlier_scratch.begin(), mid, end);
    outlier_limit = std::max(cfg.outlier_sigma * 1.4826 * *mid, EngineConfig::kOutlierFloor_mps2);
    return out;
  }

  void reject_triax(Reject r) {
    ++counters.rejected[static_cast<int>(r)];
    pending_flags |= kFlagRejectedInput;
  }

  // Processes queued triax samples that navigation now covers; with `force`, also the oldest ones
  // navigation can no longer cover.
  void drain_triax(bool force) {
    while (!queue.empty()) {
      const QueuedTriax& q = queue.front();
      const bool covered = !nodes.empty() && nodes.back().t_ns >= q.s.t_ns;
      if (!covered && !force) return;
      process_triax(q.s, q.dtemp_dt_Kps);
      queue.pop_front();
      force = false;
    }
  }

  // The Longman tide at the epoch, from the two grid nodes (multiples of kTideStepNs = 60 s) around it,
  // both evaluated at the position of the first epoch in that interval, linear in time between them: two
  // evaluations per minute instead of two per second. Error against evaluating every epoch directly:
  // time curvature ≤ h²/8·|T̈| (|T̈| ≲ 3e-6 m/s² · (1.4e-4 /s)² → 3e-11 m/s² at h = 60 s) plus the
  // position held over the interval (≲ 1e-12 m/s² per m moved: 2e-9 m/s² at 30 m/s): ≤ 2e-4 mGal.
  // Checked against the direct evaluation on every epoch of a survey (engine_tide_grid_test).
  double tide_correction(std::int64_t t_ns, double lat, double lon, double depth) {
    if (!cfg.tide) return 0.0;
    std::int64_t node = tide_t0;
    // (Within the last node's minute it is the same node: no division. The unsigned difference of t ≥ t0 is
    // exact however far apart they are.)
    if (tide_t0 == INT64_MIN || t_ns < tide_t0 ||
        static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(tide_t0) >= static_cast<std::uint64_t>(kTideStepNs)) {
      node = (t_ns / kTideStepNs) * kTideStepNs;  // floor, also before 1970
      if (node > t_ns) node -= kTideStepNs;
    }
    if (node != tide_t0) {
      tide_t0 = node;
      tide_v0 = models::longman_tide(node, lat, lon, -depth).correction_mps2();
      tide_v1 = models::longman_tide(node + kTideStepNs, lat, lon, -depth).correction_mps2();
    }
    return tide_v0 + (tide_v1 - tide_v0) * (static_cast<double>(t_ns - node) / static_cast<double>(kTideStepNs));
  }

  void process_triax(const TriaxSample& s, double dtemp_dt_Kps) {
    // Find the nav nodes bracketing s.t_ns in one segment.
    while (nodes.size() >= 2 && nodes[1].t_ns < s.t_ns) nodes.pop_front();
    const bool exact = !nodes.empty() && nodes[0].t_ns == s.t_ns;
    if (nodes.empty() || nodes[0].t_ns > s.t_ns ||
        (!exact && (nodes.size() < 2 || nodes[0].segment != nodes[1].segment))) {
      ++counters.rejected[static_cast<int>(Reject::kTriaxNoNavigation)];
      pending_flags |= kFlagNavGap;
      return;
    }
    const NavNode& a = nodes[0];
    const NavNode& b = exact ? nodes[0] : nodes[1];
    const double w = exact ? 0.0 : static_cast<double>(s.t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    // (SISG does not read the ENU acceleration channels kAk, kAc: they are not interpolated there.)
    NavVec ch;
    if (cfg.mode == MotionMode::kSisg) {
      for (int i = 0; i < kAk; ++i) ch[i] = a.ch[i] + w * (b.ch[i] - a.ch[i]);
      for (int i = kFwCh; i < kNavChannels; ++i) ch[i] = a.ch[i] + w * (b.ch[i] - a.ch[i]);
    } else {
      for (int i = 0; i < kNavChannels; ++i) ch[i] = a.ch[i] + w * (b.ch[i] - a.ch[i]);
    }
    // The filtered up vector turns between the nodes too: linear interpolation would cut the chord (shorter
    // by w(1 − w)φ²/2 for a turn φ between them, which SISG's division by |u|² turns into gravity); its
    // length is taken linear between the nodes' instead.
    if (!exact) {
      const double la = a.up_len, lb = b.up_len;
      const double li = std::sqrt(ch[0] * ch[0] + ch[1] * ch[1] + ch[2] * ch[2]);
      if (li > 0) {
        const double k = (la + w * (lb - la)) / li;
        for (int i = 0; i < 3; ++i) ch[i] *= k;
      }
    }
    // Position and reference terms as the sensor saw them (through the IIR); the epoch is restamped by
    // the IIR's delay, so that slowly varying gravity and the position it belongs to line up.
    const double lat = ch[kLatCh];
    double lon = lon0 + ch[kLonCh];
    lon -= 360.0 * std::round(lon / 360.0);
    const double depth = ch[kDepthCh];
    double dh = b.heading_rad - a.heading_rad;
    if (dh > kPi) dh -= 2 * kPi;
    if (dh < -kPi) dh += 2 * kPi;
    const double heading = a.heading_rad + w * dh;
    const double speed_a = nodes[0].speed(), speed_b = exact ? speed_a : nodes[1].speed();
    const double speed = speed_a + w * (speed_b - speed_a);
    const std::int64_t t_epoch = s.t_ns - iir_delay_ns;
    EpochTerms e;
    e.t_ns = t_epoch;
    e.t_sensor_ns = s.t_ns;
    e.lat_deg = lat;
    e.lon_deg = lon;
    e.depth_m = depth;
    e.heading_deg = deg_from_rad(heading);
    e.speed_mps = speed;
    if (cfg.mode == MotionMode::kSisg) {
      const Vector3d f(s.ax_mps2, s.ay_mps2, s.az_mps2);
      const Vector3d u(ch[0], ch[1], ch[2]), mk(ch[3], ch[4], ch[5]), mc(ch[6], ch[7], ch[8]);
      const double uu = u.squaredNorm();
      e.kinematic_mps2 = u.dot(mk) / uu;
      e.g_obs_mps2 = u.dot(f) / uu - e.kinematic_mps2;
      e.eotvos_mps2 = -u.dot(mc) / uu;
      e.up_x = u.x() / uu;
      e.up_y = u.y() / uu;
      // A mount error δ moves the up direction by δ × u: gravity by δ·(u × a)/|u|² to first order, a the
      // non-gravitational specific force the navigation predicts (kinematic + Coriolis/Eötvös: mk + mc).
      // (u × f would hold g·(u × u_true) too: a constant that the ties' b0 takes, with −g|δ|²/2.)
      const Vector3d m = u.cross(mk + mc) / uu;
      e.mount_x = m.x();
      e.mount_y = m.y();
    } else {
      const double aE = ch[9] + ch[12], aN = ch[10] + ch[13];
      const double r2 = s.v_mps2 * s.v_mps2 - aE * aE - aN * aN;
      if (!(r2 > 0)) {
        reject_triax(Reject::kTriaxOutOfRange);
        return;
      }
      const double root = std::sqrt(r2);
      e.g_obs_mps2 = root - ch[11];
      e.up_x = s.ax_mps2 / s.v_mps2;
      e.up_y = s.ay_mps2 / s.v_mps2;
      // RISG assumes V is gravity's length; the electronics' IIR shortens a rotating up vector, so V
      // reads g·|IIR[M ẑ]| (the SISG model's u, interpolated here too): the shortfall is RISG's
      // systematic error under attitude motion, stated in sigma (16.6 mGal on the survey).
      e.model_sigma_mps2 = kStandardGravity_mps2 * std::max(0.0, 1.0 - std::sqrt(ch[0] * ch[0] + ch[1] * ch[1] + ch[2] * ch[2]));
      e.kinematic_mps2 = (s.v_mps2 - root) + ch[11];
      e.eotvos_mps2 = -ch[14];
    }
    if (tap) e.tilt_leak_sigma_mps2 = tilt_leak_sigma_mps2(cfg, e.up_x, e.up_y);  // only a tap reads it
    e.depth_noise_m = a.depth_noise_m;
    e.depth_noise_var_m2 = a.depth_noise_var_m2;
    e.velocity_noise_mps = a.velocity_noise_mps;
    if (cfg.mode == MotionMode::kSisg) {  // (RISG does not project on the navigation's up vector)
      const double tau = iir.enabled() ? iir.delay_s() / 5.0 : 0.0;
      const double k = kStandardGravity_mps2 * a.attitude_noise_rad * 5.0 * tau * tau;
      e.attitude_noise_var_mps2sq = k * k * (a.turn2 + w * (b.turn2 - a.turn2));
    }
    e.gamma_surface_mps2 = ch[kGammaCh];
    e.free_water_mps2 = ch[kFwCh];
    e.tide_mps2 = tide_correction(t_epoch, lat, lon, depth);
    if (cfg.outlier_sigma > 0 && !a.iir_warming &&
        is_outlier(a.segment, s.t_ns, e.g_obs_mps2 + e.eotvos_mps2 + e.free_water_mps2 - e.gamma_surface_mps2 + e.tide_mps2)) {
      reject_triax(Reject::kTriaxOutlier);
      return;
    }
    e.temp_degC = s.temp_degC;
    e.dtemp_dt_Kps = dtemp_dt_Kps;
    double cal_sigma = 0.0;
    if (have_calibration) {
      const auto c = calib.evaluate(t_epoch, e.temp_degC, e.dtemp_dt_Kps);
      e.drift_mps2 = c.drift_mps2;
      e.thermal_mps2 = c.thermal_mps2;
      cal_sigma = c.sigma_mps2;
    } else {
      pending_flags |= kFlagNoCalibration;
    }
    // The IIR model still warming up (primed on this segment's first node): not the sensor's state yet.
    e.flags = pending_flags | calib_flags | (a.iir_warming ? kFlagFilterEdge : 0u);
    pending_flags = 0;
    ++counters.triax_used;
    if (tap) tap(e);
    if (!sink) return;
    if (!lp) {
      if (first_triax_t == INT64_MIN) {
        first_triax_t = e.t_ns;
        early.push_back(e);
        early_sigma = cal_sigma;
        return;
      }
      make_lowpass(seconds_from_ns(e.t_ns - first_triax_t));
      for (const auto& x : early) to_lowpass(x, early_sigma);
      early.clear();
    }
    to_lowpass(e, cal_sigma);
  }

  double early_sigma = 0;

  void to_lowpass(const EpochTerms& e, double cal_sigma) {
    const double hr = rad_from_deg(e.heading_deg);
    const std::int64_t t_lp = e.t_sensor_ns - delay_round_ns;
    // In FilteredWindow::Channel order.
    const double v[kOutN] = {e.g_obs_mps2, e.kinematic_mps2, e.eotvos_mps2, e.gamma_surface_mps2, e.free_water_mps2,
                             e.tide_mps2, e.drift_mps2, e.thermal_mps2, e.lat_deg, e.lon_deg, e.depth_m,
                             std::sin(hr), std::cos(hr), e.speed_mps, cal_sigma, e.up_x, e.up_y,
                             e.model_sigma_mps2, e.depth_noise_var_m2, e.velocity_noise_mps, e.mount_x, e.mount_y,
                             e.up_x * e.up_x + e.up_y * e.up_y,
                             e.attitude_noise_var_mps2sq * seconds_from_ns(grid_step_ns) * fs_triax};
    lp->push(t_lp, v, e.flags);
    drain_lowpass();
  }

  void drain_lowpass() {
    LowPassOutput o;
    while (lp->pop(o)) emit(o);
  }

  void emit(const LowPassOutput& o) {
    FilteredWindow w;
    w.t_ns = o.t_ns;
    w.flags = o.flags;
    w.weight = o.weight;
    std::copy(o.values, o.values + kOutN, w.values);
    if (window_tap) window_tap(w);
    const TrackPoint p = stage->emit(w);
    counters.outputs = stage->outputs();
    counters.outputs_flagged = stage->outputs_flagged();
    sink(p);
  }

  void finish() {
    flush_startup();
    flush_nodes();
    // Remaining triax samples: those navigation covers are processed; the rest are counted no-nav.
    drain_triax(false);
    while (!queue.empty()) drain_triax(true);
    if (!lp && !early.empty()) make_lowpass(1.0);  // a single epoch: any interval will do
    if (!lp) return;
    for (const auto& x : early) to_lowpass(x, early_sigma);
    early.clear();
    lp->flush();
    drain_lowpass();
  }
};

Pipeline::Pipeline(const EngineConfig& config, const drift::CalibrationModel& calibration, TrackSink sink,
                   EpochTap tap)
    : impl_(std::make_unique<Impl>(config, calibration, std::move(sink), std::move(tap))) {}
Pipeline::~Pipeline() = default;
void Pipeline::restrict_to_windows(std::vector<std::pair<std::int64_t, std::int64_t>> w) {
  std::sort(w.begin(), w.end());
  std::vector<std::pair<std::int64_t, std::int64_t>> merged;
  for (const auto& x : w) {
    if (x.second < x.first) continue;
    if (!merged.empty() && x.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, x.second);
    } else {
      merged.push_back(x);
    }
  }
  // The navigation each window needs: from a lead before it that the sensor-IIR model's memory and the
  // velocity smoothing forget (the 5-stage chain's memory of the skipped fixes is e^(-t/τ)·(t/τ)⁴/4!:
  // below 1e-40 after the lead of max(600 s, 120 τ)), to a tail that forms the nodes its last epochs need.
  const EngineConfig& c = impl_->cfg;
  const double tau_s = c.iir_corner_hz > 0 ? 1.0 / (2.0 * kPi * c.iir_corner_hz) : 0.0;
  const double lead_s = std::max(600.0, 120.0 * tau_s) + c.velocity_smoothing_s;
  const double tail_s = 120.0 + c.velocity_smoothing_s;
  std::vector<std::pair<std::int64_t, std::int64_t>> nav;
  if (lead_s < 1e6 && tail_s < 1e6) {  // (otherwise all of it: no light pass for the navigation)
    const auto lead_ns = static_cast<std::int64_t>(std::llround(lead_s * 1e9));
    const auto tail_ns = static_cast<std::int64_t>(std::llround(tail_s * 1e9));
    for (const auto& x : merged) {
      const std::int64_t a = x.first > INT64_MIN + lead_ns ? x.first - lead_ns : INT64_MIN;
      const std::int64_t b = x.second < INT64_MAX - tail_ns ? x.second + tail_ns : INT64_MAX;
      if (!nav.empty() && a <= nav.back().second) {
        nav.back().second = std::max(nav.back().second, b);
      } else {
        nav.emplace_back(a, b);
      }
    }
  }
  impl_->windows = std::move(merged);
  impl_->window_cursor = {};
  impl_->nav_windows = std::move(nav);
  impl_->nav_cursor = {};
}
void Pipeline::push_nav(const NavSample& s) { impl_->push_nav(s); }
void Pipeline::push_triax(const TriaxSample& s) { impl_->push_triax(s); }
void Pipeline::finish() { impl_->finish(); }
const RunCounters& Pipeline::counters() const { return impl_->counters; }
NoiseEstimates Pipeline::noise_estimates() const {
  NoiseEstimates n;
  n.depth_noise_m = impl_->depth_noise_m();
  n.velocity_noise_mps = impl_->velocity_noise_mps();
  n.attitude_noise_rad = impl_->attitude_noise_rad();
  n.attitude_estimated = impl_->attitude_noise.ready();
  n.depth_estimated = impl_->depth_noise.ready();
  n.velocity_estimated = impl_->velocity_noise.ready();
  n.depth_noise_gain_mps2_per_m = impl_->depth_gain;
  n.nav_grid_step_ns = impl_->grid_step_ns;
  n.nav_irregular_steps = impl_->irregular_steps;
  return n;
}
double Pipeline::filter_delay_s() const { return impl_->lp ? impl_->lp->delay_s() : 0.0; }
double Pipeline::filter_length_s() const { return impl_->lp ? impl_->lp->design().length_s() : impl_->cfg.filter_length_s; }
int Pipeline::filter_taps() const { return impl_->lp ? static_cast<int>(impl_->lp->design().num_taps()) : 0; }
void Pipeline::set_tilt_reference(double up_x, double up_y) {
  for (EngineConfig* c : {&impl_->cfg, impl_->stage ? &impl_->stage->config() : nullptr}) {
    if (!c) continue;
    c->tilt_reference_set = true;
    c->tilt_reference_up[0] = up_x;
    c->tilt_reference_up[1] = up_y;
  }
}
void Pipeline::set_window_tap(WindowTap tap) { impl_->window_tap = std::move(tap); }
OutputStage Pipeline::output_stage(const EngineConfig& config) const {
  if (!impl_->stage) throw std::logic_error("Pipeline::output_stage: no output filter yet (fewer than two triax samples)");
  return OutputStage(config, impl_->stage->constants());
}
void Pipeline::set_calibration(const drift::CalibrationModel& calibration, std::uint32_t epoch_flags) {
  impl_->calib = calibration;
  impl_->have_calibration = !calibration.is_none();
  impl_->calib_flags = epoch_flags;
}

}  // namespace auvgrav::engine
