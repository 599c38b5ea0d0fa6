// The sensor's 5-stage IIR low-pass model (models/iir_filter.hpp): DC gain, step and ramp responses,
// the frequency response against the analog model H(s) = (1 + s/ω_c)⁻⁵ and against the running filter,
// the −3 dB point, group delay, per-axis filtering and rejected designs.
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/iir_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

using auvgrav::kPi;
using namespace auvgrav::models;

namespace {

// Analog model magnitude: |H(j2πf)| = (1 + (f/f_c)²)^(−5/2).
double analog_magnitude(double f_hz, double fc_hz) { return std::pow(1.0 + (f_hz / fc_hz) * (f_hz / fc_hz), -2.5); }

}  // namespace

TEST(IirLowpass5, DcGainIsOneAndConstantPassesUnchanged) {
  for (double dt : {0.001, 0.05, 1.0}) {
    const IirLowpass5Design d(0.16, dt);
    EXPECT_NEAR(std::abs(d.response(0.0)), 1.0, 1e-15) << "dt " << dt;
    EXPECT_NEAR(std::arg(d.response(0.0)), 0.0, 1e-15) << "dt " << dt;
    // Primed at a constant, the cascade stays there (x − s = 0 at every stage).
    IirLowpass5<double> f(d);
    for (int n = 0; n < 1000; ++n) ASSERT_EQ(f.step(9.7965), 9.7965) << "dt " << dt << " n " << n;
  }
}

// Step 0 → 1. Five identical real poles: the analog step response is 1 − e^{−t/τ}·Σ_{k<5}(t/τ)^k/k!, so
// it rises monotonically, never overshoots, and at t = 40τ is within 5e-13 of the input. The discrete
// cascade (pole a = e^{−dt/τ}) has residual a^n·(degree-4 polynomial in n), the same to O(dt/τ);
// tolerance 1e-9.
TEST(IirLowpass5, StepResponseSettlesMonotonicallyWithoutOvershoot) {
  const double fc = 0.16, dt = 0.05;
  const IirLowpass5Design d(fc, dt);
  const double tau = 1.0 / (2.0 * kPi * fc);
  IirLowpass5<double> f(d);
  EXPECT_EQ(f.step(0.0), 0.0);
  double prev = 0.0;
  const int n_settle = static_cast<int>(std::ceil(40.0 * tau / dt));
  double y = 0.0;
  for (int n = 1; n <= n_settle; ++n) {
    y = f.step(1.0);
    ASSERT_GE(y, prev) << "not monotonic at n = " << n;
    ASSERT_LE(y, 1.0) << "overshoot at n = " << n;
    prev = y;
  }
  EXPECT_NEAR(y, 1.0, 1e-9);
  EXPECT_LT(y, 1.0);  // still approaching from below (not an instant pass-through)
  // At t = τ·5 (the delay scale), well short of settled: analog 1 − e^{−5}Σ_{k<5} 5^k/k! = 0.5595.
  IirLowpass5<double> g(IirLowpass5Design(fc, 0.001));
  g.step(0.0);
  double y5 = 0.0;
  const int n5 = static_cast<int>(std::lround(5.0 * tau / 0.001));
  for (int n = 1; n <= n5; ++n) y5 = g.step(1.0);
  // dt = 1 ms ≪ τ: discrete ≈ analog; the 5dt/2 = 2.5 ms lead times the slope 0.18/s at 5τ is 4.4e-4.
  EXPECT_NEAR(y5, 0.5595, 0.001);
}

// A slow ramp x = r·t comes out delayed by exactly group_delay_s() once the start-up transient has died
// out (H(1) = 1 and H'(1) give y = r(t − D) exactly for a ramp). Tolerance 1e-9 s (transient after
// 60τ is e^{−60}·poly ≈ 1e-20 of the ramp; rounding of r·t ≈ 1e-13 s).
TEST(IirLowpass5, RampDelayEqualsGroupDelay) {
  struct Case {
    double fc_hz, dt_s;
  };
  for (const auto& c : {Case{0.16, 1.0}, Case{0.16, 0.1}, Case{0.16, 0.001}, Case{2.0, 0.01}, Case{0.3, 1.0}}) {
    const IirLowpass5Design d(c.fc_hz, c.dt_s);
    const double tau = 1.0 / (2.0 * kPi * c.fc_hz);
    const int n_end = static_cast<int>(std::ceil(60.0 * tau / c.dt_s)) + 10;
    const double rate = 0.37;  // units per second
    // Start on the ramp's extension (prime at x = 0) so the transient is the ramp start-up only.
    IirLowpass5<double> f(d);
    double y = 0.0, t = 0.0;
    for (int n = 0; n <= n_end; ++n) {
      t = n * c.dt_s;
      y = f.step(rate * t);
    }
    const double measured = (rate * t - y) / rate;
    EXPECT_NEAR(measured, d.group_delay_s(), 1e-9) << "fc " << c.fc_hz << " dt " << c.dt_s;
    // group_delay_s() is 5·dt·(1 − k)/k (header), and ≈ analog − 5dt/2 with error ≤ 5dt·x/12, x = 2π f_c dt
    // (series 1/(eˣ − 1) = 1/x − 1/2 + x/12 − …, alternating and decreasing for x < 2π).
    const double k = d.section_gain();
    EXPECT_NEAR(d.group_delay_s(), 5.0 * c.dt_s * (1.0 - k) / k, 1e-12 * d.group_delay_s());
    const double x = 2.0 * kPi * c.fc_hz * c.dt_s;
    EXPECT_NEAR(d.group_delay_s(), d.analog_group_delay_s() - 2.5 * c.dt_s, 5.0 * c.dt_s * x / 12.0 * 1.0001);
  }
}

// Seed/physics.md §3: IA = 13 → 0.16 Hz; the analog model delays by 5/(2π·0.16) = 4.97359 s. The
// discrete model approaches it as dt → 0 (at 1 ms: 4.97359 − 0.0025 = 4.97109 s); at 1 Hz sampling it is
// only 5/(e^{2π·0.16} − 1) = 2.8856 s.
TEST(IirLowpass5, GroupDelayAtPointSixteenHertz) {
  const IirLowpass5Design fine(0.16, 0.001);
  EXPECT_NEAR(fine.analog_group_delay_s(), 4.97359, 1e-5);
  EXPECT_NEAR(fine.group_delay_s(), 4.97109, 1e-5);
  EXPECT_NEAR(IirLowpass5Design(0.16, 1.0).group_delay_s(), 2.8856, 1e-4);
  // Phase slope of response() at low frequency (central difference in f) = group delay: an independent
  // path (complex arithmetic) to the same number. τ(f) − τ(0) = O(f²): at δf = 1e-5 Hz, < 1e-9 s.
  for (double dt : {0.001, 0.1, 1.0}) {
    const IirLowpass5Design d(0.16, dt);
    const double df = 1e-5;
    const double tau = -(std::arg(d.response(df)) - std::arg(d.response(-df))) / (2.0 * kPi * 2.0 * df);
    EXPECT_NEAR(tau, d.group_delay_s(), 1e-7) << "dt " << dt;
  }
}

// |H(f_c)| = (1/√2)⁵ = 0.1767767 for the analog model; the discrete one matches to O((f_c dt)²).
// At f_c·dt = 1.6e-4 the difference is < 1e-6 relative (tolerance 1e-5).
TEST(IirLowpass5, MagnitudeAtCornerIsHalfPowerToTheFifth) {
  const IirLowpass5Design d(0.16, 0.001);
  EXPECT_NEAR(std::abs(d.response(0.16)), std::pow(std::sqrt(0.5), 5), 1e-5 * 0.1767767);
  // And it follows the analog magnitude across the passband/transition (same tolerance).
  for (double f : {0.01, 0.05, 0.1, 0.3, 0.6, 1.0}) {
    EXPECT_NEAR(std::abs(d.response(f)) / analog_magnitude(f, 0.16), 1.0, 1e-5) << f;
  }
}

// Seed: "attenuate at 100 dB/decade above the selected corner". Analog: 50·log10((1 + 200²)/(1 + 20²))
// = 99.95 dB between 20 f_c and 200 f_c. Discrete at dt = 0.1 ms (Nyquist 5 kHz ≫ 32 Hz) within 0.01 dB
// of that, and within 0.1 dB of 100 dB/decade.
TEST(IirLowpass5, AttenuationSlopeIs100DbPerDecade) {
  const double fc = 0.16;
  const IirLowpass5Design d(fc, 1e-4);
  const double f1 = 20 * fc, f2 = 200 * fc;
  const double slope_db = 20.0 * std::log10(std::abs(d.response(f1)) / std::abs(d.response(f2)));
  const double analog_db = 50.0 * std::log10((1.0 + 200.0 * 200.0) / (1.0 + 20.0 * 20.0));
  EXPECT_NEAR(slope_db, analog_db, 0.01);
  EXPECT_NEAR(slope_db, 100.0, 0.1);
}

// The running filter's steady-state sinusoid matches response(): amplitude and phase (after 50τ the
// transient is e^{−50}·poly ≈ 1e-19; tolerance 1e-9 in amplitude, 1e-7 rad in phase, set by sampling the
// last two samples as a quadrature pair).
TEST(IirLowpass5, RunningFilterMatchesResponse) {
  const double fc = 0.16, dt = 0.05;
  const IirLowpass5Design d(fc, dt);
  const double tau = 1.0 / (2.0 * kPi * fc);
  for (double f : {0.02, 0.16, 0.5, 3.0}) {
    IirLowpass5<double> fi(d);
    const double w = 2.0 * kPi * f;
    const int n_end = static_cast<int>(std::ceil(50.0 * tau / dt));
    double y_prev = 0.0, y = 0.0;
    for (int n = 0; n <= n_end; ++n) {
      y_prev = y;
      y = fi.step(std::sin(w * n * dt));
    }
    // Steady state y[n] = A sin(ω n dt + φ): fit A, φ from the last two samples.
    const std::complex<double> h = d.response(f);
    const double n1 = n_end, n0 = n_end - 1;
    const double pred = std::abs(h) * std::sin(w * n1 * dt + std::arg(h));
    const double pred_prev = std::abs(h) * std::sin(w * n0 * dt + std::arg(h));
    EXPECT_NEAR(y, pred, 1e-9) << "f " << f;
    EXPECT_NEAR(y_prev, pred_prev, 1e-9) << "f " << f;
  }
}

// −3 dB (half power): analog f_c·√(2^{1/5} − 1) = 0.385614 f_c (physics.md §3: ≈ 0.386 f_c). For any
// f_c·dt, |H(cutoff)|² = 1/2 exactly (checks the closed form against response()).
TEST(IirLowpass5, CutoffIsAtHalfPower) {
  const double analog_ratio = std::sqrt(std::pow(2.0, 0.2) - 1.0);
  EXPECT_NEAR(analog_ratio, 0.385614, 1e-6);
  const IirLowpass5Design fine(0.16, 0.001);
  EXPECT_NEAR(fine.cutoff_3db_hz() / 0.16, analog_ratio, 1e-6);  // O((f_c dt)²) ≈ 3e-8 relative
  for (double dt : {0.001, 0.1, 1.0, 3.0}) {
    const IirLowpass5Design d(0.16, dt);
    const double f3 = d.cutoff_3db_hz();
    EXPECT_NEAR(std::norm(d.response(f3)), 0.5, 1e-12) << "dt " << dt;
    EXPECT_GT(std::norm(d.response(0.99 * f3)), 0.5);
    EXPECT_LT(std::norm(d.response(1.01 * f3)), 0.5);
  }
  // Coarse sampling moves the discrete point (dt = 1 s: 0.4048 f_c) — a documented model limitation.
  EXPECT_GT(IirLowpass5Design(0.16, 1.0).cutoff_3db_hz() / 0.16, analog_ratio + 0.01);
}

// Eigen::Vector3d (three axes) filters each component exactly as three scalar filters do.
TEST(IirLowpass5, VectorFiltersEachAxisLikeScalar) {
  const IirLowpass5Design d(0.16, 0.1);
  IirLowpass5<Eigen::Vector3d> fv(d);
  IirLowpass5<double> fx(d), fy(d), fz(d);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d x(0.01 * noise(rng), -0.12 + noise(rng), 9.7965 + noise(rng));
    const Eigen::Vector3d y = fv.step(x);
    ASSERT_DOUBLE_EQ(y.x(), fx.step(x.x())) << n;
    ASSERT_DOUBLE_EQ(y.y(), fy.step(x.y())) << n;
    ASSERT_DOUBLE_EQ(y.z(), fz.step(x.z())) << n;
  }
  // reset() forgets the state: the next sample primes both again.
  fv.reset();
  fx.reset();
  EXPECT_FALSE(fv.primed());
  const Eigen::Vector3d x(1.0, 2.0, 3.0);
  EXPECT_EQ(fv.step(x), x);
  EXPECT_EQ(fx.step(1.0), 1.0);
  EXPECT_TRUE(fv.primed());
}

TEST(IirLowpass5, RejectsBadDesignsNamingTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double fc, dt;
    std::string name;
  };
  const Case cases[] = {
      {0.0, 1.0, "corner_hz"}, {-0.16, 1.0, "corner_hz"}, {nan, 1.0, "corner_hz"}, {inf, 1.0, "corner_hz"},
      {0.16, 0.0, "dt_s"},     {0.16, -1.0, "dt_s"},      {0.16, nan, "dt_s"},     {0.16, inf, "dt_s"},
      {0.5, 1.0, "Nyquist"},   {0.6, 1.0, "Nyquist"},     {50.0, 0.01, "Nyquist"},
  };
  for (const auto& c : cases) {
    try {
      const IirLowpass5Design d(c.fc, c.dt);
      ADD_FAILURE() << "accepted f_c = " << c.fc << ", dt = " << c.dt << " (k = " << d.section_gain() << ")";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(IirLowpass5Design(0.4999, 1.0));
}

// First-order-hold form: a ramp is delayed by exactly the analog 5/(2π f_c), at any dt (the
// exponential form falls short by ≈ 5 dt/2); DC gain 1; agrees with the analog response at low f.
TEST(IirLowpass5Foh, RampDelayIsTheAnalogDelayAtAnyDt) {
  for (double dt : {0.05, 0.1, 1.0}) {
    const auvgrav::models::IirLowpass5Design d(0.16, dt);
    auvgrav::models::IirLowpass5Foh<double> f(d);
    const double slope = 0.37;
    double y = 0;
    const int n = static_cast<int>(400.0 / dt);
    for (int i = 0; i <= n; ++i) y = f.step(slope * i * dt);
    const double delay = (slope * n * dt - y) / slope;
    EXPECT_NEAR(delay, d.analog_group_delay_s(), 1e-9) << dt;
    EXPECT_GT(d.analog_group_delay_s() - d.group_delay_s(), 2.0 * dt) << "exponential form is shorter";
  }
}

TEST(IirLowpass5Foh, UnitDcGainAndLowFrequencyAmplitude) {
  const double dt = 0.05, fc = 0.16, f0 = 0.02;
  const auvgrav::models::IirLowpass5Design d(fc, dt);
  auvgrav::models::IirLowpass5Foh<double> f(d);
  for (int i = 0; i < 1000; ++i) EXPECT_NEAR(f.step(2.5), 2.5, 1e-12);
  // Sinusoid at f0: steady-state amplitude vs the analog |H| = (1 + (f0/fc)²)^(−5/2).
  auvgrav::models::IirLowpass5Foh<double> g(d);
  double peak = 0;
  for (int i = 0; i < 40000; ++i) {
    const double y = g.step(std::sin(2 * 3.14159265358979323846 * f0 * i * dt));
    if (i > 20000) peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(peak, std::pow(1 + (f0 / fc) * (f0 / fc), -2.5), 2e-4);
}

// Second-order-hold form: a quadratic input comes out exactly as the analog cascade's, once the start's
// transient has decayed: (1 + τD)⁻⁵ x = x − 5τ x′ + 15τ² x″ for x = q t² + l t + c.
TEST(IirLowpass5Soh, QuadraticInputIsExactAtAnyDt) {
  const double fc = 0.16, tau = 1.0 / (2.0 * 3.14159265358979323846 * fc);
  const double q = 0.013, l = -0.4, c = 9.8;
  for (double dt : {0.05, 0.5, 1.0}) {
    const auvgrav::models::IirLowpass5Design d(fc, dt);
    auvgrav::models::IirLowpass5Soh<double> f(d);
    auvgrav::models::IirLowpass5Foh<double> g(d);
    const int n = static_cast<int>(400.0 / dt);
    double y = 0, yl = 0, t = 0;
    for (int i = 0; i <= n; ++i) {
      t = i * dt;
      y = f.step(q * t * t + l * t + c);
      yl = g.step(q * t * t + l * t + c);
    }
    const double analog = q * t * t + l * t + c - 5.0 * tau * (2.0 * q * t + l) + 15.0 * tau * tau * 2.0 * q;
    EXPECT_NEAR(y, analog, 1e-9 * std::abs(analog)) << dt;
    EXPECT_GT(std::abs(yl - analog), 1e-4 * q * dt * dt) << "the linear hold is not exact here: " << dt;
  }
}

// A turning unit vector (the body's up axis in the sensor frame under a roll at 0.1 rad/s): the linear
// hold follows the chord and shortens it; the quadratic hold stays on the arc to O(φ³). Reference: the
// linear hold at a 100 times finer step (its chord error falls with dt²).
TEST(IirLowpass5Soh, TurningVectorKeepsTheArcsLength) {
  using V = Eigen::Vector3d;
  const double fc = 0.16, w = 0.1, dt = 0.05, fine = dt / 100;
  const auto up = [&](double t) { return V(0.0, std::sin(0.3 * std::sin(w * t / 0.3)), std::cos(0.3 * std::sin(w * t / 0.3))); };
  auvgrav::models::IirLowpass5Soh<V> soh(auvgrav::models::IirLowpass5Design(fc, dt));
  auvgrav::models::IirLowpass5Foh<V> foh(auvgrav::models::IirLowpass5Design(fc, dt));
  auvgrav::models::IirLowpass5Foh<V> ref(auvgrav::models::IirLowpass5Design(fc, fine));
  double max_soh = 0, max_foh = 0;
  for (int k = 0; k <= 600000; ++k) {  // 300 s
    const double t = k * fine;
    const V r = ref.step(up(t));
    if (k % 100 != 0) continue;
    const V s = soh.step(up(t)), l = foh.step(up(t));
    if (t < 60) continue;  // the start's transient
    max_soh = std::max(max_soh, std::abs(s.norm() - r.norm()));
    max_foh = std::max(max_foh, std::abs(l.norm() - r.norm()));
  }
  std::printf("turning vector, |length error| vs the fine reference: quadratic hold %.3g, linear hold %.3g\n", max_soh,
              max_foh);
  EXPECT_LT(max_soh, 0.1 * max_foh);
  EXPECT_GT(max_foh, 1e-7);  // the chord effect is there to be removed
}
