#include "auvgrav/scenarios/simulator.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/iir_filter.hpp"
#include "auvgrav/models/normal_gravity.hpp"
#include "auvgrav/models/prism.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tide.hpp"
#include "auvgrav/models/time.hpp"
#include "auvgrav/models/triax_alignment.hpp"
#include "jet2.hpp"
#include "profile.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvgrav::scenarios {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Independent random streams, one per error source, so that switching one source off leaves the
// others' draws (and so their truth columns) unchanged.
// New streams go at the end: the numbers seed the streams.
enum Stream : std::uint64_t {
  kMotion = 1, kWhite, kFlicker, kNavPos, kNavVel, kNavAtt, kNavDepth, kNavDrop, kTies, kShake, kNavJitter,
  kSinceBench
};
std::mt19937_64 make_rng(std::uint64_t seed, Stream s) {
  // seed_seq takes 32-bit words.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(s), 0x61757667u};
  return std::mt19937_64(seq);
}

// A normal stream owns its engine and its distribution: std::normal_distribution caches the second value
// of each pair, so one distribution shared by several engines would hand one stream's draw to another and
// switching a source off would reshuffle the others.
class Gauss {
 public:
  Gauss(std::uint64_t seed, Stream s) : rng_(make_rng(seed, s)) {}
  double operator()() { return normal_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

// Band-limited random signal: Σ A sin(2π f_k t + φ_k), K sinusoids with f uniform in [f_min, f_max],
// A = amplitude/√K so the RMS is amplitude/√2 (the RMS of a sinusoid of that peak amplitude).
class BandLimited {
 public:
  BandLimited() = default;
  BandLimited(const Oscillation& o, std::mt19937_64& rng, int k = 8) {
    if (!o.enabled || o.amplitude == 0.0) return;
    std::uniform_real_distribution<double> uf(o.f_min_hz, o.f_max_hz), up(0.0, 2 * kPi);
    const double a = o.amplitude / std::sqrt(static_cast<double>(k));
    for (int i = 0; i < k; ++i) {
      const double w = 2 * kPi * uf(rng);
      terms_.push_back({a, w, up(rng)});
    }
  }
  Jet2 at(double t) const {
    Jet2 r;
    for (const auto& c : terms_) {
      const double ph = c.w * t + c.phase;
      const double s = std::sin(ph), co = std::cos(ph);
      r += Jet2(c.a * s, c.a * c.w * co, -c.a * c.w * c.w * s);
    }
    return r;
  }
  double third(double t) const {
    double r = 0;
    for (const auto& c : terms_) r -= c.a * c.w * c.w * c.w * std::cos(c.w * t + c.phase);
    return r;
  }
  void scale(double s) {
    for (auto& c : terms_) c.a *= s;
  }
  /// Sequential evaluation on the grid t_k = k·dt: each term's phasor is rotated by w·dt per step (two
  /// multiplications instead of sin/cos) and re-synchronised with sin/cos every 4096 steps, so rounding
  /// cannot accumulate. step_jet(k) must be called with k = 0, 1, 2, …
  void start_grid(double dt) {
    dt_ = dt;
    for (auto& c : terms_) {
      c.cr = std::cos(c.w * dt);
      c.sr = std::sin(c.w * dt);
    }
  }
  Jet2 step_jet(std::int64_t k) {
    Jet2 r;
    const bool resync = (k % 4096) == 0;
    for (auto& c : terms_) {
      if (resync) {
        const double ph = c.w * (static_cast<double>(k) * dt_) + c.phase;
        c.s = std::sin(ph);
        c.c = std::cos(ph);
      } else {
        const double s2 = c.s * c.cr + c.c * c.sr, c2 = c.c * c.cr - c.s * c.sr;
        c.s = s2;
        c.c = c2;
      }
      r += Jet2(c.a * c.s, c.a * c.w * c.c, -c.a * c.w * c.w * c.s);
    }
    return r;
  }
  bool empty() const { return terms_.empty(); }

 private:
  struct Term {
    double a, w, phase;
    double s = 0, c = 1, sr = 0, cr = 1;
  };
  std::vector<Term> terms_;
  double dt_ = 1.0;
};

// Shaking: displacement d(t) = w(t)·Σ sinusoids per ENU axis, w = sin²(π(t − t0)/D) inside the window.
class Shaking3 {
 public:
  Shaking3() = default;
  Shaking3(const Shaking& s, std::mt19937_64& rng) : cfg_(s) {
    if (!s.enabled) return;
    const Oscillation band{true, 1.0, s.f_min_hz, s.f_max_hz};
    for (auto& a : axes_) a = BandLimited(band, rng, 12);
    // Normalise so the peak acceleration over the window is peak_accel (horizontal) and
    // vertical_ratio × that (vertical), measured on a fine grid.
    for (int i = 0; i < 3; ++i) {
      double peak = 0.0;
      const double dt = 1.0 / (40.0 * s.f_max_hz);
      for (double t = s.start_s; t <= s.start_s + s.duration_s; t += dt) peak = std::max(peak, std::abs(axis(i, t).d2));
      const double want = (i == 2 ? s.vertical_ratio : 1.0) * s.peak_accel_mps2;
      if (peak > 0) axes_[i].scale(want / peak);
    }
  }
  bool active(double t) const { return cfg_.enabled && t > cfg_.start_s && t < cfg_.start_s + cfg_.duration_s; }
  Jet2 axis(int i, double t) const {
    if (!cfg_.enabled || t <= cfg_.start_s || t >= cfg_.start_s + cfg_.duration_s) return {};
    const double k = kPi / cfg_.duration_s;
    const double x = k * (t - cfg_.start_s);
    const Jet2 w(std::sin(x) * std::sin(x), k * std::sin(2 * x), 2 * k * k * std::cos(2 * x));
    return w * axes_[i].at(t);
  }

 private:
  Shaking cfg_;
  std::array<BandLimited, 3> axes_;
};

// Flicker (1/f) noise as a bank of AR(1) processes with log-spaced time constants τ_k = q^k (1 s … 1e6 s):
// Σ_k 4σ²τ_k/(1 + (2πfτ_k)²) ≈ σ²/(f ln q) for 1/(2πτ_max) ≪ f ≪ 1/(2πτ_min), so σ² = S(f0)·f0·ln q.
// Updated once per second (white noise dominates above ~0.1 Hz) and held in between.
class Flicker {
 public:
  Flicker() = default;
  Flicker(double density_at_1mhz, std::uint64_t seed) : rng_(make_rng(seed, kFlicker)) {
    if (density_at_1mhz <= 0) return;
    const double q = std::sqrt(10.0);
    const double sigma = std::sqrt(density_at_1mhz * density_at_1mhz * 1e-3 * std::log(q));
    for (double tau = 1.0; tau <= 1.0e6 * 1.0001; tau *= q) {
      Proc p;
      p.a = std::exp(-1.0 / tau);
      p.b = sigma * std::sqrt(1.0 - p.a * p.a);
      for (auto& x : p.x) x = sigma * normal_(rng_);
      procs_.push_back(p);
    }
  }
  void step_one_second() {
    for (auto& p : procs_)
      for (auto& x : p.x) x = p.a * x + p.b * normal_(rng_);
  }
  Vector3d value() const {
    Vector3d v = Vector3d::Zero();
    for (const auto& p : procs_) v += Vector3d(p.x[0], p.x[1], p.x[2]);
    return v;
  }
  bool empty() const { return procs_.empty(); }

 private:
  struct Proc {
    double a = 0, b = 0;
    std::array<double, 3> x{};
  };
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::vector<Proc> procs_;
};


// The tumble (scenario.hpp Tumble): body → ENU attitude as jets, piecewise: rotations about fixed axes
// with a quintic smoothstep angle profile, dwells at rest; and the chamber temperature.
class TumblePlan {
 public:
  TumblePlan() = default;
  explicit TumblePlan(const Tumble& tb) : cfg_(tb) {
    if (!tb.enabled) return;
    if (tb.repeats < 1) throw std::invalid_argument("tumble.repeats must be >= 1");
    if (!(tb.rotation_rate_deg_per_s > 0) || !(tb.dwell_s > 0) || !(tb.soak_s >= 0) || !(tb.start_s >= 0))
      throw std::invalid_argument("tumble: rotation_rate_deg_per_s and dwell_s must be > 0, soak_s and start_s >= 0");
    const auto design = models::default_tumble_positions();
    auto orient = [](const Vector3d& up) -> Matrix3d {
      const Vector3d z = Vector3d::UnitZ();
      const Vector3d u = up.normalized();
      if (u.dot(z) < -1.0 + 1e-12) return Eigen::AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix();
      return Eigen::Quaterniond::FromTwoVectors(u, z).toRotationMatrix();
    };
    Matrix3d cur = orient(design.front().up);
    first_ = cur;
    double t = tb.start_s;
    const double peak_factor = 1.875;  // smoothstep peak rate / mean rate
    for (int r = 0; r < tb.repeats; ++r) {
      Segment soak;
      soak.t0 = t;
      soak.t1 = t + tb.soak_s;
      soak.from = cur;
      soak.repeat = r;
      segs_.push_back(soak);
      t = soak.t1;
      for (const auto& pos : design) {
        const Matrix3d next = orient(pos.up);
        const Eigen::AngleAxisd d(next * cur.transpose());
        Segment rot;
        rot.t0 = t;
        rot.angle = d.angle();
        rot.axis = d.axis();
        rot.t1 = t + (rot.angle > 0 ? peak_factor * deg_from_rad(rot.angle) / tb.rotation_rate_deg_per_s : 0.0);
        rot.from = cur;
        rot.repeat = r;
        segs_.push_back(rot);
        Segment dwell;
        dwell.t0 = rot.t1;
        dwell.t1 = rot.t1 + tb.dwell_s;
        dwell.from = next;
        dwell.repeat = r;
        segs_.push_back(dwell);
        t = dwell.t1;
        cur = next;
      }
    }
    end_s_ = t;
  }
  bool enabled() const { return cfg_.enabled; }
  double end_s() const { return end_s_; }
  /// Body → ENU at t.
  Mat3J attitude(double t) const {
    const Segment* s = find(t);
    const Matrix3d& base = s ? s->from : (t < cfg_.start_s ? first_ : segs_.back().from);
    Jet2 th(0.0);
    Vector3d a = Vector3d::UnitZ();
    if (s && s->angle > 0 && s->t1 > s->t0) {
      const double T = s->t1 - s->t0, x = (t - s->t0) / T;
      const double S = x * x * x * (10 - 15 * x + 6 * x * x), S1 = 30 * x * x * (1 - x) * (1 - x) / T,
                   S2 = 60 * x * (1 - x) * (1 - 2 * x) / (T * T);
      th = Jet2(s->angle * S, s->angle * S1, s->angle * S2);
      a = s->axis;
    }
    // Rodrigues: R = I + sin θ [a]× + (1 − cos θ) [a]×².
    Matrix3d k;
    k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    const Matrix3d k2 = k * k;
    const Jet2 sn = sin(th), cs1 = Jet2(1.0) - cos(th);
    Mat3J r, b;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        r.m[i][j] = Jet2(i == j ? 1.0 : 0.0) + k(i, j) * sn + k2(i, j) * cs1;
        b.m[i][j] = Jet2(base(i, j));
      }
    return r * b;
  }
  /// The chamber's temperature at t, or NaN when the chamber is off.
  double chamber_temp(double t) const {
    if (!cfg_.enabled || !cfg_.chamber_enabled) return std::numeric_limits<double>::quiet_NaN();
    const Segment* s = find(t);
    const int r = s ? s->repeat : (t < cfg_.start_s ? 0 : cfg_.repeats - 1);
    return cfg_.chamber_temp_degC + r * cfg_.chamber_temp_step_degC;
  }

 private:
  struct Segment {
    double t0 = 0, t1 = 0, angle = 0;
    Vector3d axis = Vector3d::UnitZ();
    Matrix3d from = Matrix3d::Identity();
    int repeat = 0;
  };
  const Segment* find(double t) const {
    if (segs_.empty() || t < segs_.front().t0 || t >= segs_.back().t1) return nullptr;
    while (cursor_ > 0 && t < segs_[cursor_].t0) --cursor_;
    while (cursor_ + 1 < segs_.size() && t >= segs_[cursor_].t1) ++cursor_;
    return &segs_[cursor_];
  }
  Tumble cfg_;
  std::vector<Segment> segs_;
  Matrix3d first_ = Matrix3d::Identity();
  double end_s_ = 0;
  mutable std::size_t cursor_ = 0;
};

double wrap_360(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  return d;
}

}  // namespace

struct Simulator::Impl {
  Scenario sc;
  MissionProfile profile;
  const models::NormalGravity& field = models::NormalGravity::WGS84();
  models::WaterColumn water;
  std::vector<models::Prism> prisms;
  std::vector<models::PointMass> masses;
  BandLimited heave, pitch, roll, wander;
  Shaking3 shaking;
  TumblePlan tumble;
  std::int64_t t0_ns = 0;
  std::int64_t dt_ns = 0;
  int decimation = 1;
  double a = GeographicLib::Constants::WGS84_a();
  double e2 = GeographicLib::Constants::WGS84_f() * (2 - GeographicLib::Constants::WGS84_f());
  Matrix3d R_local_to_ecef;  // ENU axes at the origin, in ECEF
  bool has_anomaly = false;
  Vector3d origin_ecef = Vector3d::Zero();

  explicit Impl(const Scenario& s)
      : sc(s),
        profile(s.trajectory),
        water(s.environment.water_density_kgm3, s.environment.geoid_height_m) {
    const Sensor& sn = sc.sensor;
    if (!(sn.log_rate_hz > 0) || !(sn.internal_rate_hz > 0))
      throw std::invalid_argument("sensor.log_rate_hz and sensor.internal_rate_hz must be > 0");
    const double ratio = sn.internal_rate_hz / sn.log_rate_hz;
    decimation = static_cast<int>(std::lround(ratio));
    if (decimation < 1 || std::abs(ratio - decimation) > 1e-9)
      throw std::invalid_argument("sensor.internal_rate_hz must be an integer multiple of sensor.log_rate_hz");
    const double dt_ns_d = 1e9 / sn.internal_rate_hz;
    dt_ns = static_cast<std::int64_t>(std::llround(dt_ns_d));
    if (std::abs(dt_ns_d - static_cast<double>(dt_ns)) > 1e-6)
      throw std::invalid_argument("sensor.internal_rate_hz must give a whole number of nanoseconds per sample");
    if (!(sc.navigation.rate_hz > 0)) throw std::invalid_argument("navigation.rate_hz must be > 0");
    const double nav_ratio = sn.internal_rate_hz / sc.navigation.rate_hz;
    if (nav_ratio < 1.0 - 1e-12 || std::abs(nav_ratio - std::round(nav_ratio)) > 1e-9)
      throw std::invalid_argument("sensor.internal_rate_hz must be an integer multiple of navigation.rate_hz");
    if (!(sc.navigation.time_jitter_s >= 0) || !(sc.navigation.time_jitter_s < 0.25 / sc.navigation.rate_hz))
      throw std::invalid_argument("navigation.time_jitter_s must be in [0, 0.25/rate_hz) (stamps strictly increasing)");
    t0_ns = models::parse_iso8601_utc_ns(sc.trajectory.start_time_utc);
    {
      const double la = rad_from_deg(sc.trajectory.origin_lat_deg), lo = rad_from_deg(sc.trajectory.origin_lon_deg);
      R_local_to_ecef << -std::sin(lo), -std::sin(la) * std::cos(lo), std::cos(la) * std::cos(lo),  //
          std::cos(lo), -std::sin(la) * std::sin(lo), std::cos(la) * std::sin(lo),                   //
          0.0, std::cos(la), std::sin(la);
    }
    auto rng = make_rng(sc.seed, kMotion);
    heave = BandLimited(sc.motion.heave, rng);
    pitch = BandLimited(sc.motion.pitch, rng);
    roll = BandLimited(sc.motion.roll, rng);
    wander = BandLimited(sc.motion.heading_wander, rng);
    auto srng = make_rng(sc.seed, kShake);
    shaking = Shaking3(sc.shaking, srng);
    tumble = TumblePlan(sc.tumble);
    if (tumble.enabled() && tumble.end_s() > profile.duration_s())
      throw std::invalid_argument("tumble: the tumble ends at " + std::to_string(tumble.end_s()) +
                                  " s, after the mission (" + std::to_string(profile.duration_s()) +
                                  " s): lengthen the static leg");
    const double floor_up = -sc.anomaly.seafloor_depth_m;
    for (const auto& p : sc.anomaly.prisms) {
      models::Prism mp{p.west_m, p.east_m, p.south_m, p.north_m, floor_up - p.top_below_seafloor_m - p.thickness_m,
                       floor_up - p.top_below_seafloor_m, p.density_contrast_kgm3};
      mp.validate();
      prisms.push_back(mp);
    }
    for (const auto& m : sc.anomaly.point_masses)
      masses.push_back({Vector3d(m.east_m, m.north_m, floor_up - m.depth_below_seafloor_m), m.mass_kg});
    {
      double x, y, z;
      GeographicLib::Geocentric::WGS84().Forward(sc.trajectory.origin_lat_deg, sc.trajectory.origin_lon_deg,
                                                 sc.environment.geoid_height_m, x, y, z);
      origin_ecef = Vector3d(x, y, z);
    }
    has_anomaly = !prisms.empty() || !masses.empty() || sc.anomaly.gradient_east_mgal_per_km != 0.0 ||
                  sc.anomaly.gradient_north_mgal_per_km != 0.0;
  }

  // Geodetic → ECEF with jets (WGS84; Torge & Müller 2012 eq. 4.22).
  // (sl, cl, so, co: sin/cos of latitude and longitude, as jets.)
  Vec3J ecef(const Jet2& sl, const Jet2& cl, const Jet2& so, const Jet2& co, const Jet2& h) const {
    const Jet2 n = a * inverse(sqrt(Jet2(1.0) - e2 * sl * sl));
    return {(n + h) * cl * co, (n + h) * cl * so, (n * (1.0 - e2) + h) * sl};
  }
  // ENU → ECEF rotation (columns: east, north, up) with jets.
  static Mat3J enu_to_ecef(const Jet2& sl, const Jet2& cl, const Jet2& so, const Jet2& co) {
    Mat3J m;
    m.m[0][0] = -1.0 * so; m.m[0][1] = -1.0 * sl * co; m.m[0][2] = cl * co;
    m.m[1][0] = co;        m.m[1][1] = -1.0 * sl * so; m.m[1][2] = cl * so;
    m.m[2][0] = Jet2(0.0); m.m[2][1] = cl;             m.m[2][2] = sl;
    return m;
  }
  // Body (RFU) → ENU from marine attitude, with jets: T·Rz(ψ)Ry(θ)Rx(φ)·T (Titterton & Weston eq. 3.47),
  // T swapping axes 1, 2 and negating 3 (NED ↔ ENU, FRD ↔ RFU). Written independently of models/frames.
  static Mat3J body_to_enu(const Jet2& psi, const Jet2& th, const Jet2& ph) {
    const Jet2 cps = cos(psi), sps = sin(psi), cth = cos(th), sth = sin(th), cph = cos(ph), sph = sin(ph);
    Jet2 c[3][3];
    c[0][0] = cps * cth; c[0][1] = cps * sth * sph - sps * cph; c[0][2] = cps * sth * cph + sps * sph;
    c[1][0] = sps * cth; c[1][1] = sps * sth * sph + cps * cph; c[1][2] = sps * sth * cph - cps * sph;
    c[2][0] = -sth;      c[2][1] = cth * sph;                   c[2][2] = cth * cph;
    Mat3J m;
    m.m[0][0] = c[1][1]; m.m[0][1] = c[1][0]; m.m[0][2] = -c[1][2];
    m.m[1][0] = c[0][1]; m.m[1][1] = c[0][0]; m.m[1][2] = -c[0][2];
    m.m[2][0] = -c[2][1]; m.m[2][1] = -c[2][0]; m.m[2][2] = c[2][2];
    return m;
  }

  // Anomaly attraction (ENU of the origin's local frame, m/s²) at local coordinates p.
  Vector3d anomaly_local(const Vector3d& p) const {
    Vector3d g = Vector3d::Zero();
    for (const auto& pr : prisms) g += models::prism_attraction_enu(pr, p);
    for (const auto& m : masses) g += models::point_mass_attraction_enu(m, p);
    // Regional gradient: a downward attraction growing linearly east/north (mGal per km).
    const double reg_mgal = sc.anomaly.gradient_east_mgal_per_km * p.x() * 1e-3 +
                            sc.anomaly.gradient_north_mgal_per_km * p.y() * 1e-3;
    g.z() -= mps2_from_mgal(reg_mgal);
    return g;
  }
};

Simulator::Simulator(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
Simulator::~Simulator() = default;
double Simulator::duration_s() const { return impl_->profile.duration_s(); }

SimulationStats Simulator::run(SimulationSink& sink) {
  Impl& m = *impl_;
  const Scenario& sc = m.sc;
  const Sensor& sn = sc.sensor;
  const Navigation& nv = sc.navigation;
  const Environment& env = sc.environment;
  SimulationStats st;
  const double duration = m.profile.duration_s();
  st.duration_s = duration;
  const double dt = seconds_from_ns(m.dt_ns);
  const double omega = kOmegaEarth_radps;
  const Vector3d w_ie(0, 0, omega);

  // --- sensor error model, fixed parts ---
  Vector3d bias = Vector3d::Zero(), scale = Vector3d::Zero(), drift = Vector3d::Zero(), settle = Vector3d::Zero(),
           thermal = Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (sn.bias_enabled) bias[i] = mps2_from_mgal(sn.bias_mgal[i]);
    if (sn.scale_enabled) scale[i] = sn.scale_ppm[i] * 1e-6;
    if (sn.drift_enabled) {
      drift[i] = mps2_from_mgal(sn.drift_mgal_per_day[i]);
      settle[i] = mps2_from_mgal(sn.settling_mgal[i]);
    }
    if (sn.thermal_enabled) thermal[i] = mps2_from_mgal(sn.thermal_mgal_per_degC[i]);
  }
  if (sn.drift_enabled) {
    // Both draws always taken, so that one σ at 0 leaves the other's draw unchanged.
    Gauss g_since(sc.seed, kSinceBench);
    const double n_b1 = g_since(), n_a = g_since();
    st.b1_change_mgal_per_day = sc.since_bench.b1_sigma_mgal_per_day * n_b1;
    st.settling_change_mgal = sc.since_bench.settling_sigma_mgal * n_a;
    drift[2] += mps2_from_mgal(st.b1_change_mgal_per_day);
    settle[2] += mps2_from_mgal(st.settling_change_mgal);
  }
  // Residual misalignment: small rotation about X, Y, Z (first order: I + [δ]×).
  Matrix3d misalign = Matrix3d::Identity();
  if (sn.misalignment_enabled) {
    const Vector3d d = Vector3d(sn.misalignment_urad[0], sn.misalignment_urad[1], sn.misalignment_urad[2]) * 1e-6;
    const Vector3d o =
        Vector3d(sn.nonorthogonality_urad[0], sn.nonorthogonality_urad[1], sn.nonorthogonality_urad[2]) * 1e-6;
    misalign << 1, -d.z() + o.z(), d.y() + o.y(), d.z() + o.z(), 1, -d.x() + o.x(), -d.y() + o.y(), d.x() + o.x(), 1;
  }
  // Mount: f_b = R_mount · f_s with the seed's alignment matrix, so f_s = R_mountᵀ f_b.
  const Matrix3d R_mount = sn.mount_enabled ? models::alignment_matrix(rad_from_deg(sn.mount_pitch_deg),
                                                                       rad_from_deg(sn.mount_roll_deg),
                                                                       rad_from_deg(sn.mount_yaw_deg))
                                            : Matrix3d::Identity();
  const Matrix3d R_mount_T = R_mount.transpose();
  const Vector3d lever(sn.lever_arm_m[0], sn.lever_arm_m[1], sn.lever_arm_m[2]);
  const double fs_limit = sn.full_scale_g * kStandardGravity_mps2;

  Gauss g_white(sc.seed, kWhite);
  const double white_sigma = sn.noise_enabled ? sn.white_mps2_per_rthz * std::sqrt(0.5 * sn.internal_rate_hz) : 0.0;
  Flicker flicker(sn.noise_enabled ? sn.flicker_mps2_per_rthz_at_1mhz : 0.0, sc.seed);

  std::optional<models::IirLowpass5Design> design;
  if (sn.iir_enabled) design.emplace(sn.iir_corner_hz, dt);
  // The electronics' filter, effectively continuous, on a second-order hold for the specific force: the
  // body's up axis turns, and a linear hold would shorten it along the chord (iir_filter.hpp; a 15° roll at
  // 20 Hz: 0.78 mGal RMS of the survey's track with error-free data, 0.04 at 100 Hz). The truth's error
  // terms (scalars, no turning vector) keep the linear hold, which costs less.
  using Filt3 = models::IirLowpass5Soh<Vector3d>;
  using Filt1 = models::IirLowpass5Foh<double>;
  std::optional<Filt3> f_out;
  std::array<std::optional<Filt1>, 6> f_err;  // bias, scale, misalignment, drift, thermal, noise
  if (design) {
    f_out.emplace(*design);
    for (auto& f : f_err) f.emplace(*design);
  }

  // --- navigation error model ---
  Gauss g_pos(sc.seed, kNavPos), g_vel(sc.seed, kNavVel), g_att(sc.seed, kNavAtt), g_dep(sc.seed, kNavDepth);
  std::mt19937_64 rng_drop = make_rng(sc.seed, kNavDrop);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Stamp jitter: its own engine and distribution, one draw per nav epoch (dropped or not), none at 0.
  std::mt19937_64 rng_jitter = make_rng(sc.seed, kNavJitter);
  std::uniform_real_distribution<double> jitter_s(-nv.time_jitter_s, nv.time_jitter_s);
  const bool nav_err = nv.errors_enabled;
  Vector3d vel_bias = Vector3d::Zero();
  double head_bias = 0, pitch_bias = 0, roll_bias = 0;
  if (nav_err) {
    vel_bias = Vector3d(g_vel(), g_vel(), 0.2 * g_vel()) * nv.velocity_bias_mps;
    head_bias = nv.heading_bias_deg * g_att();
    pitch_bias = nv.pitch_roll_bias_deg * g_att();
    roll_bias = nv.pitch_roll_bias_deg * g_att();
  }
  double pos_err_e = 0, pos_err_n = 0, last_fix_s = 0;
  const std::int64_t nav_dt_ns = static_cast<std::int64_t>(std::llround(1e9 / nv.rate_hz));
  const std::int64_t nav_offset_ns = static_cast<std::int64_t>(std::llround(nv.time_offset_s * 1e9));
  std::int64_t next_nav_ns = 0;  // relative to t0, true time

  // --- temperature: water T_w(d, t), housing first-order lag (exact exponential update) ---
  auto water_temp = [&](double depth, double t_s) {
    const double tw = std::max(env.deep_temp_degC, env.surface_temp_degC + env.temp_gradient_degC_per_m * depth);
    return tw + env.daily_temp_amplitude_degC * std::sin(2 * kPi * t_s / kSecondsPerDay);
  };
  double temp = std::isnan(m.tumble.chamber_temp(0.0)) ? water_temp(sc.trajectory.legs.front().depth_m, 0.0)
                                                        : m.tumble.chamber_temp(0.0);
  const double temp_alpha = 1.0 - std::exp(-dt / sn.housing_time_constant_s);

  // --- ties: accumulate true |g| over each tie leg ---
  Gauss g_ties(sc.seed, kTies);
  const LegTiming* cur_leg = nullptr;
  double tie_sum = 0, tie_lat = 0, tie_lon = 0, tie_depth = 0;
  std::int64_t tie_n = 0, tie_last_ns = 0, tie_first_ns = 0;
  auto emit_tie = [&] {
    if (cur_leg != nullptr && cur_leg->tie && tie_n > 0) {
      GravityTie tie;
      tie.t_start_ns = m.t0_ns + tie_first_ns;
      tie.t_end_ns = m.t0_ns + tie_last_ns;
      tie.lat_deg = tie_lat;
      tie.lon_deg = tie_lon;
      tie.depth_m = tie_depth;
      tie.sigma_mps2 = mps2_from_mgal(sc.ties.sigma_mgal);
      tie.g_mps2 = tie_sum / static_cast<double>(tie_n) +
                   (sc.ties.errors_enabled ? tie.sigma_mps2 * g_ties() : 0.0);
      sink.on_tie(tie);
      ++st.ties;
    }
    tie_sum = 0;
    tie_n = 0;
  };

  // --- caches for slowly varying fields (evaluated every `slow_every` steps, linearly interpolated) ---
  const std::int64_t slow_dt_ns = std::max<std::int64_t>(m.dt_ns, kNsPerSecond);
  double tide_prev = 0, tide_next = 0;
  std::int64_t anom_next_ns = 0, grav_next_ns = 0;
  Vector3d grav_p0 = Vector3d::Zero(), grav_g0 = Vector3d::Zero();
  Matrix3d grav_J = Matrix3d::Zero();
  Vector3d anom_p0 = Vector3d::Zero(), anom_g0 = Vector3d::Zero();
  Matrix3d anom_J = Matrix3d::Zero();
  std::int64_t tide_t_prev = -1, tide_t_next = -1;

  double lat = rad_from_deg(sc.trajectory.origin_lat_deg);
  double lon = rad_from_deg(sc.trajectory.origin_lon_deg);
  const double N_geoid = env.geoid_height_m;
  const auto rm = [&](double la, double hh) {
    const double s = std::sin(la);
    const double w2 = 1.0 - m.e2 * s * s;
    return m.a * (1.0 - m.e2) / (w2 * std::sqrt(w2)) + hh;
  };
  const auto rn = [&](double la, double hh) {
    const double s = std::sin(la);
    return m.a / std::sqrt(1.0 - m.e2 * s * s) + hh;
  };

  models::SurfaceGammaGrid surface_gamma;
  const std::int64_t n_steps = static_cast<std::int64_t>(std::floor(duration / dt)) + 1;
  m.heave.start_grid(dt);
  m.pitch.start_grid(dt);
  m.roll.start_grid(dt);
  m.wander.start_grid(dt);
  std::uint32_t seq = 0;
  int sub = 0;
  double next_progress = 0;
  bool clipped_in_interval = false;

  for (std::int64_t k = 0; k < n_steps; ++k) {
    const std::int64_t rel_ns = k * m.dt_ns;
    const double t = seconds_from_ns(rel_ns);
    const auto ps = m.profile.at(t);
    // Depth (pressure) and heave, ellipsoidal height of the nav reference.
    const Jet2 heave_j = m.heave.step_jet(k);
    const Jet2 depth = ps.depth_m + heave_j;
    const Jet2 h = Jet2(N_geoid) - depth;
    const Jet2 vE = ps.speed_mps * sin(ps.course_rad), vN = ps.speed_mps * cos(ps.course_rad);
    // Geodetic rates (exact for the ellipsoid): φ̇ = v_N/(R_M + h), λ̇ = v_E/((R_N + h) cos φ).
    // φ̈, λ̈ by differentiating those expressions with jets.
    const double latdot = vN.v / rm(lat, h.v);
    const Jet2 latj0(lat, latdot, 0.0), hj0(h.v, h.d1, 0.0);
    const Jet2 sl = sin(latj0);
    const Jet2 w2 = Jet2(1.0) - m.e2 * sl * sl;
    const Jet2 RM = m.a * (1.0 - m.e2) * inverse(w2 * sqrt(w2)), RN = m.a * inverse(sqrt(w2));
    const Jet2 latrate = Jet2(vN.v, vN.d1, 0.0) / (RM + hj0);
    const Jet2 lonrate = Jet2(vE.v, vE.d1, 0.0) / ((RN + hj0) * cos(latj0));
    const Jet2 latj(lat, latrate.v, latrate.d1), lonj(lon, lonrate.v, lonrate.d1);

    // Attitude (true): course + wander, glide-path pitch + oscillation + tilt, roll oscillation + tilt.
    // Glide-path pitch of the planned depth profile while moving, atan(v_U·u/(u² + 0.01)) ≈ atan(v_U/u) for u ≫ 0.1 m/s, → 0 when
    // static (a lander descending on a line does not pitch).
    const Jet2 vUj(-ps.depth_m.d1, -ps.depth_m.d2, -m.profile.depth_third(t));  // the plan, not heave
    const Jet2 glide = atan(vUj * ps.speed_mps / (ps.speed_mps * ps.speed_mps + Jet2(0.01)));
    const double tilt_days = t / kSecondsPerDay;
    const Jet2 tilt_p(rad_from_deg(sc.motion.tilt_pitch_deg_per_day * tilt_days),
                      rad_from_deg(sc.motion.tilt_pitch_deg_per_day / kSecondsPerDay), 0.0);
    const Jet2 tilt_r(rad_from_deg(sc.motion.tilt_roll_deg_per_day * tilt_days),
                      rad_from_deg(sc.motion.tilt_roll_deg_per_day / kSecondsPerDay), 0.0);
    const Jet2 heading = ps.course_rad + rad_from_deg(1.0) * m.wander.step_jet(k);
    const Jet2 pitch = glide + rad_from_deg(1.0) * m.pitch.step_jet(k) + tilt_p;
    const Jet2 rollj = rad_from_deg(1.0) * m.roll.step_jet(k) + tilt_r;

    // Sensor position in ECEF: nav reference + C_n^e C_b^n lever + C_n^e shaking displacement.
    const Jet2 sl_j = sin(latj), cl_j = cos(latj), so_j = sin(lonj), co_j = cos(lonj);
    const Mat3J Cne = Impl::enu_to_ecef(sl_j, cl_j, so_j, co_j);
    const Mat3J Cbn = m.tumble.enabled() ? m.tumble.attitude(t) : Impl::body_to_enu(heading, pitch, rollj);
    Vec3J r = m.ecef(sl_j, cl_j, so_j, co_j, h);
    const Vec3J lever_n = Cbn * Vec3J{Jet2(lever.x()), Jet2(lever.y()), Jet2(lever.z())};
    Vec3J disp_n = lever_n;
    if (m.shaking.active(t)) disp_n = disp_n + Vec3J{m.shaking.axis(0, t), m.shaking.axis(1, t), m.shaking.axis(2, t)};
    r = r + Cne * disp_n;
    const Vector3d rv(r.x.v, r.y.v, r.z.v), rd(r.x.d1, r.y.d1, r.z.d1), rdd(r.x.d2, r.y.d2, r.z.d2);

    // Gravity at the sensor: gravitation G (V0) + centrifugal gives normal gravity γ_vec.
    // Gravitation, with its gradient (forward differences, 1 m) once per simulated second and linear in
    // between: the gradient is ~3e-6 s⁻², its change over a few metres ~1e-12 s⁻² per metre, so the
    // neglected term is < 1e-11 m/s². At rest it is exact (p − p0 = 0).
    if (rel_ns >= grav_next_ns) {
      grav_p0 = rv;
      m.field.gravitation_ecef_mps2(rv.x(), rv.y(), rv.z(), grav_g0.x(), grav_g0.y(), grav_g0.z());
      for (int i = 0; i < 3; ++i) {
        Vector3d q = rv, gq;
        q[i] += 1.0;
        m.field.gravitation_ecef_mps2(q.x(), q.y(), q.z(), gq.x(), gq.y(), gq.z());
        grav_J.col(i) = gq - grav_g0;
      }
      grav_next_ns = rel_ns + slow_dt_ns;
    }
    const Vector3d G = grav_g0 + grav_J * (rv - grav_p0);
    const Vector3d centrifugal(omega * omega * rv.x(), omega * omega * rv.y(), 0.0);
    const Vector3d gamma_vec = G + centrifugal;
    const Vector3d down_e = gamma_vec.normalized();
    const double lat_deg = deg_from_rad(lat), lon_deg = deg_from_rad(lon);
    // Sensor depth: the nav depth plus the vertical part of lever arm and shaking.
    const double sensor_depth = std::max(0.0, depth.v - disp_n.z.v);
    // γ(sea surface, φ) + the free-water gradient × depth (models::WaterColumn::gamma_at_depth_mps2).
    const double gamma_depth =
        surface_gamma(m.water, lat_deg) - m.water.free_water_correction_mps2(models::WaterDepth(sensor_depth));
    const Vector3d water_vec = (gamma_depth - gamma_vec.norm()) * down_e;
    // Anomaly, in the origin's local frame (GeographicLib LocalCartesian), rotated to ECEF.
    Vector3d g_anom_e = Vector3d::Zero();
    if (m.has_anomaly) {
      // Local Cartesian coordinates of the sensor (GeographicLib LocalCartesian's definition: ENU axes
      // at the origin on the sea surface), from its ECEF position.
      const Vector3d p = m.R_local_to_ecef.transpose() * (rv - m.origin_ecef);
      // The field (prisms, masses, gradient) is evaluated with its spatial Jacobian (forward differences,
      // 1 m) once per simulated second and used linearly in between: the neglected second-order term is
      // ≈ |Δp|²·∂²g/2 ≈ (1.5 m)² · 4e-5 mGal/m² ≈ 1e-4 mGal for the survey bodies.
      if (rel_ns >= anom_next_ns) {
        anom_p0 = p;
        anom_g0 = m.anomaly_local(p);
        for (int i = 0; i < 3; ++i) {
          Vector3d q = p;
          q[i] += 1.0;
          anom_J.col(i) = m.anomaly_local(q) - anom_g0;
        }
        anom_next_ns = rel_ns + slow_dt_ns;
      }
      g_anom_e = m.R_local_to_ecef * (anom_g0 + anom_J * (p - anom_p0));
    }
    // Tide (Longman), evaluated once per second and linearly interpolated; along the vertical.
    if (env.tide_enabled) {
      while (tide_t_next < 0 || rel_ns >= tide_t_next) {
        tide_t_prev = tide_t_next < 0 ? rel_ns : tide_t_next;
        tide_prev = tide_t_next < 0 ? models::longman_tide(m.t0_ns + tide_t_prev, lat_deg, lon_deg, -sensor_depth).total_mps2
                                    : tide_next;
        tide_t_next = tide_t_prev + slow_dt_ns;
        tide_next = models::longman_tide(m.t0_ns + tide_t_next, lat_deg, lon_deg, -sensor_depth).total_mps2;
      }
    }
    const double tide = env.tide_enabled ? tide_prev + (tide_next - tide_prev) * static_cast<double>(rel_ns - tide_t_prev) /
                                                           static_cast<double>(tide_t_next - tide_t_prev)
                                         : 0.0;
    const Vector3d g_total = gamma_vec + water_vec + g_anom_e + tide * down_e;

    // Specific force (ECEF): f = r̈ + 2ω×ṙ + ω×(ω×r) − G − δg_water − δg_anomaly − δg_tide
    // (the centrifugal term ω×(ω×r) = −centrifugal cancels inside γ_vec = G + centrifugal).
    const Vector3d f_e = rdd + 2.0 * w_ie.cross(rd) + w_ie.cross(w_ie.cross(rv)) - G - water_vec - g_anom_e - tide * down_e;
    Matrix3d Cne_d;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Cne_d(i, j) = Cne.m[i][j].v;
    Matrix3d Cbn_d;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Cbn_d(i, j) = Cbn.m[i][j].v;
    // Attitude reported (truth, nav): the plan's, or under a tumble the table's, from C_b^n (RFU → ENU:
    // forward = column 1, starboard = column 0).
    double att_heading = heading.v, att_pitch = pitch.v, att_roll = rollj.v;
    if (m.tumble.enabled()) {
      att_pitch = std::asin(std::clamp(Cbn_d(2, 1), -1.0, 1.0));
      att_heading = std::atan2(Cbn_d(0, 1), Cbn_d(1, 1));
      att_roll = std::atan2(-Cbn_d(2, 0), Cbn_d(2, 2));
    }
    const Vector3d f_n = Cne_d.transpose() * f_e;
    const Vector3d f_b = Cbn_d.transpose() * f_n;
    const Vector3d f_s = R_mount_T * f_b;

    // Sensor temperature (housing lag behind the water).
    const double chamber = m.tumble.chamber_temp(t);
    temp += temp_alpha * ((std::isnan(chamber) ? water_temp(sensor_depth, t) : chamber) - temp);

    // Sensor errors.
    const double t_day = t / kSecondsPerDay;
    const Vector3d e_bias = bias;
    const Vector3d e_scale = scale.cwiseProduct(f_s);
    const Vector3d f_mis = misalign * f_s;
    const Vector3d e_mis = f_mis - f_s;
    const Vector3d e_drift = drift * t_day + settle * (1.0 - std::exp(-t_day / sn.settling_tau_day));
    const Vector3d e_thermal = thermal * (temp - sn.t_ref_degC);
    Vector3d e_noise = Vector3d::Zero();
    if (sn.noise_enabled) {
      e_noise = Vector3d(g_white(), g_white(), g_white()) * white_sigma;
      if (!flicker.empty()) {
        if (rel_ns % kNsPerSecond < m.dt_ns) flicker.step_one_second();
        e_noise += flicker.value();
      }
    }
    Vector3d raw = f_s + e_bias + e_scale + e_mis + e_drift + e_thermal + e_noise;
    bool clipped = false;
    if (sn.clipping_enabled) {
      for (int i = 0; i < 3; ++i) {
        if (std::abs(raw[i]) > fs_limit) {
          raw[i] = std::copysign(fs_limit, raw[i]);
          clipped = true;
        }
      }
    }
    clipped_in_interval = clipped_in_interval || clipped;
    // Error terms projected on the true specific-force direction: their effect on V (first order).
    const Vector3d u = f_s.normalized();
    const double proj[6] = {u.dot(e_bias), u.dot(e_scale), u.dot(e_mis), u.dot(e_drift), u.dot(e_thermal), u.dot(e_noise)};
    Vector3d out = raw;
    double err_f[6];
    if (f_out) {
      out = f_out->step(raw);
      for (int i = 0; i < 6; ++i) err_f[i] = f_err[i]->step(proj[i]);
    } else {
      for (int i = 0; i < 6; ++i) err_f[i] = proj[i];
    }

    // Ties: average true |g| (without tide: station values are tide-free) over each tie leg.
    if (ps.leg != cur_leg) {
      emit_tie();
      cur_leg = ps.leg;
    }
    // A tie is the station value while the vehicle sits at the station: from the end of the leg's
    // transitions (e.g. the ascent to the dock) to the end of the leg.
    if (ps.leg->tie && t >= ps.leg->settled_t) {
      if (tie_n == 0) tie_first_ns = rel_ns;
      tie_sum += (g_total - tide * down_e).norm();
      tie_lat = lat_deg;
      tie_lon = lon_deg;
      tie_depth = sensor_depth;
      tie_last_ns = rel_ns;
      ++tie_n;
    }

    // Triax output at the log rate (decimation after the IIR), quantised.
    if (sub == 0) {
      TriaxSample ts;
      ts.t_ns = m.t0_ns + rel_ns;
      auto quant = [&](double v) { return sn.quantum_mps2 > 0 ? std::round(v / sn.quantum_mps2) * sn.quantum_mps2 : v; };
      ts.ax_mps2 = quant(out.x());
      ts.ay_mps2 = quant(out.y());
      ts.az_mps2 = quant(out.z());
      ts.v_mps2 = quant(std::sqrt(ts.ax_mps2 * ts.ax_mps2 + ts.ay_mps2 * ts.ay_mps2 + ts.az_mps2 * ts.az_mps2));
      ts.temp_degC = temp;
      ts.seq = seq++;
      ts.status = clipped_in_interval ? kTriaxStatusClipped : 0u;
      TruthSample tr;
      tr.t_ns = ts.t_ns;
      tr.lat_deg = lat_deg;
      tr.lon_deg = lon_deg;
      tr.depth_m = sensor_depth;
      tr.g_true_mps2 = g_total.norm();
      tr.gamma_depth_mps2 = gamma_depth;
      tr.anomaly_mps2 = g_anom_e.dot(down_e);
      tr.tide_mps2 = tide;
      tr.f_true_mps2 = f_s.norm();
      tr.bias_mps2 = err_f[0];
      tr.scale_mps2 = err_f[1];
      tr.misalignment_mps2 = err_f[2];
      tr.drift_mps2 = err_f[3];
      tr.thermal_mps2 = err_f[4];
      tr.noise_mps2 = err_f[5];
      tr.temp_degC = temp;
      tr.v_east_mps = vE.v;
      tr.v_north_mps = vN.v;
      tr.v_up_mps = -depth.d1;
      tr.heading_deg = wrap_360(deg_from_rad(att_heading));
      tr.pitch_deg = deg_from_rad(att_pitch);
      tr.roll_deg = deg_from_rad(att_roll);
      tr.line_id = ps.leg->line_id;
      tr.clipped = clipped_in_interval;
      if (clipped_in_interval) ++st.clipped_samples;
      sink.on_triax(ts, tr);
      ++st.triax_samples;
      clipped_in_interval = false;
    }
    sub = (sub + 1) % m.decimation;

    // Navigation at its own rate (true time grid), stamped with the nav clock.
    // (internal_rate_hz is a multiple of the nav rate, so nav epochs fall exactly on internal steps.)
    if (next_nav_ns == rel_ns) {
      {
        const double nav_dt = seconds_from_ns(nav_dt_ns);
        const double speed = ps.speed_mps.v;
        if (nav_err) {
          const double ds = speed * nav_dt;
          const double sd = nv.position_drift_fraction * std::sqrt(1000.0 * ds);
          pos_err_e += sd * g_pos();
          pos_err_n += sd * g_pos();
          if (nv.fix_interval_s > 0 && t - last_fix_s >= nv.fix_interval_s) {
            pos_err_e = nv.fix_sigma_m * g_pos();
            pos_err_n = nv.fix_sigma_m * g_pos();
            last_fix_s = t;
          }
        }
        const bool dropped = nav_err && nv.dropout_probability > 0 && uniform(rng_drop) < nv.dropout_probability;
        const std::int64_t jitter_ns =
            nav_err && nv.time_jitter_s > 0 ? static_cast<std::int64_t>(std::llround(jitter_s(rng_jitter) * 1e9)) : 0;
        if (dropped) {
          ++st.nav_dropouts;
        } else {
          NavSample ns;
          ns.t_ns = m.t0_ns + next_nav_ns + nav_offset_ns + jitter_ns;  // the stamp is wrong, not the values
          ns.lat_deg = lat_deg + (nav_err ? deg_from_rad(pos_err_n / rm(lat, h.v)) : 0.0);
          ns.lon_deg = lon_deg + (nav_err ? deg_from_rad(pos_err_e / (rn(lat, h.v) * std::cos(lat))) : 0.0);
          ns.depth_m = depth.v + (nav_err ? nv.depth_noise_m * g_dep() : 0.0);
          ns.v_east_mps = vE.v + (nav_err ? vel_bias.x() + nv.velocity_noise_mps * g_vel() : 0.0);
          ns.v_north_mps = vN.v + (nav_err ? vel_bias.y() + nv.velocity_noise_mps * g_vel() : 0.0);
          ns.v_up_mps = -depth.d1 + (nav_err ? vel_bias.z() + nv.velocity_noise_mps * g_vel() : 0.0);
          ns.heading_deg = wrap_360(deg_from_rad(att_heading) + (nav_err ? head_bias + nv.heading_noise_deg * g_att() : 0.0));
          ns.pitch_deg = deg_from_rad(att_pitch) + (nav_err ? pitch_bias + nv.pitch_roll_noise_deg * g_att() : 0.0);
          ns.roll_deg = deg_from_rad(att_roll) + (nav_err ? roll_bias + nv.pitch_roll_noise_deg * g_att() : 0.0);
          sink.on_nav(ns);
          ++st.nav_samples;
        }
      }
      next_nav_ns += nav_dt_ns;
    }

    // Advance the geodetic position of the nav reference: second-order Taylor step from the exact
    // rates (φ̇, φ̈, λ̇, λ̈ of the jets); the local error O(dt³ φ⃛) is ~1e-14 rad per step. The reported
    // accelerations are exact derivatives of the motion through the current state either way.
    lat += latj.d1 * dt + 0.5 * latj.d2 * dt * dt;
    lon += lonj.d1 * dt + 0.5 * lonj.d2 * dt * dt;
    ++st.internal_steps;
    if (t >= next_progress) {
      sink.on_progress(duration > 0 ? t / duration : 1.0);
      next_progress += 60.0;
    }
  }
  emit_tie();
  sink.on_progress(1.0);
  return st;
}

}  // namespace auvgrav::scenarios
