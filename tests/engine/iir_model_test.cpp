// The engine's sensor-IIR model (engine/src/iir_model.hpp): its 20-channel sweep runs with AVX2 where the
// CPU has it (AUVGRAV_NO_AVX2=1: SSE2). Both must give the bits of the formula evaluated channel by
// channel, written out here on its own, and a ramp must come out delayed by 5τ (the analog cascade).
#include "../../engine/src/iir_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <cstring>
#include <random>

namespace {

constexpr int kN = 20;
using Vec = std::array<double, kN>;

// One section per stage, τ ẏ = x − y under a first-order hold, in the order of operations of the model.
struct Reference {
  double tau;
  bool primed = false;
  std::array<Vec, 5> y{}, xp{};
  void step(double h, Vec& x) {
    if (!primed) {
      for (auto& s : y) s = x;
      for (auto& s : xp) s = x;
      primed = true;
      return;
    }
    const double a = std::exp(-h / tau);
    const double c = 1.0 - (tau / h) * (1.0 - a);
    for (int s = 0; s < 5; ++s) {
      for (int i = 0; i < kN; ++i) {
        const double out = a * y[s][i] + (1.0 - a) * xp[s][i] + (x[i] - xp[s][i]) * c;
        xp[s][i] = x[i];
        y[s][i] = out;
        x[i] = out;
      }
    }
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(IirModel, TwentyChannelSweepHasTheBitsOfTheFormula) {
  const double corner_hz = 0.5;
  auvgrav::engine::IirModel5<kN> model(corner_hz);
  Reference ref{1.0 / (2.0 * 3.14159265358979323846 * corner_hz)};
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> value(0.0, 3.0);
  std::uniform_int_distribution<int> irregular(0, 9);
  std::size_t compared = 0, differing = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec x, xr;
    for (int i = 0; i < kN; ++i) x[i] = value(rng) * std::pow(10.0, i % 7 - 3);
    xr = x;
    const double h = irregular(rng) == 0 ? 0.1 + 0.05 * irregular(rng) : 0.1;  // dropouts change the coefficients
    model.step(h, x);
    ref.step(h, xr);
    for (int i = 0; i < kN; ++i) {
      ++compared;
      if (!same_bits(x[i], xr[i])) ++differing;
    }
  }
  EXPECT_EQ(compared, 400000u);
  EXPECT_EQ(differing, 0u) << "AVX2 in use: " << auvgrav::engine::lowpass_uses_avx2();
}

TEST(IirModel, RampIsDelayedByFiveTau) {
  const double corner_hz = 0.5, h = 0.01;
  auvgrav::engine::IirModel5<kN> model(corner_hz);
  const double delay = 5.0 / (2.0 * 3.14159265358979323846 * corner_hz);  // 1.5915 s
  EXPECT_NEAR(model.delay_s(), delay, 1e-12);
  Vec x{};
  double t = 0;
  for (int k = 0; k <= 4000; ++k, t += h) {
    for (int i = 0; i < kN; ++i) x[i] = (i + 1) * t;
    model.step(h, x);
  }
  t -= h;
  // After 40 s (25 delays) the transient is gone: the output is the ramp at t − 5τ, in every channel.
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(x[i], (i + 1) * (t - delay), 1e-9 * (i + 1)) << "channel " << i;
}

}  // namespace

namespace {

// The analog cascade itself, for a reference: the first-order-hold model at a step 1000 times finer
// (its O(h²) error is then below 1e-12 of these signals).
template <typename Signal>
std::array<double, 3> analog_at(Signal x_of_t, double corner_hz, double t_end) {
  auvgrav::engine::IirModel5<3> fine(corner_hz);
  const double h = 1e-4;
  std::array<double, 3> x{};
  const long n = std::lround(t_end / h);
  for (long k = 0; k <= n; ++k) {
    x = x_of_t(static_cast<double>(k) * h);
    fine.step(h, x);
  }
  return x;
}

// The same input through the second-order-hold model and the first-order-hold one.
struct BothHolds {
  auvgrav::engine::IirModel5Quadratic<3> q;
  auvgrav::engine::IirModel5<3> lin;
  std::array<double, 3> xq{}, xl{};
  explicit BothHolds(double corner_hz) : q(corner_hz), lin(corner_hz) {}
  void step(double h, const std::array<double, 3>& x) {
    xq = x;
    xl = x;
    q.step(h, xq);
    lin.step(h, xl);
  }
};

TEST(IirModelQuadratic, QuadraticInputIsIntegratedExactly) {
  // x(t) = 0.3 + 0.2 t − 0.05 t² per channel (scaled): the second-order hold is exact for it, the
  // first-order hold is not (its chord error is h²·ẍ/12 per section).
  const double corner_hz = 0.16, h = 0.1, t_end = 30.0;
  const auto x_of_t = [](double t) {
    std::array<double, 3> v;
    for (int i = 0; i < 3; ++i) v[static_cast<std::size_t>(i)] = (i + 1) * (0.3 + 0.2 * t - 0.05 * t * t);
    return v;
  };
  BothHolds m(corner_hz);
  for (int k = 0; k <= 300; ++k) m.step(h, x_of_t(k * h));
  const auto& xq = m.xq;
  const auto& xl = m.xl;
  const auto ref = analog_at(x_of_t, corner_hz, t_end);
  for (int i = 0; i < 3; ++i) {
    // (the first step is linear: its error has decayed by e^{-30 s/τ}·poly < 1e-9 at 30 s)
    EXPECT_NEAR(xq[static_cast<std::size_t>(i)], ref[static_cast<std::size_t>(i)], 1e-9 * (i + 1)) << i;
    EXPECT_GT(std::abs(xl[static_cast<std::size_t>(i)] - ref[static_cast<std::size_t>(i)]), 1e-5 * (i + 1)) << i;
  }
}

TEST(IirModelQuadratic, RotatingUpVectorKeepsItsLength) {
  // Roll θ(t) = 5° sin(2π·0.08 t): u = (sin θ, 0, cos θ) sampled at 10 Hz. φ = θ̇h ≤ 4.4e-3 rad per step:
  // the chord is shorter than the arc by φ²/12 ≈ 1.6e-6 per section; the quadratic leaves O(φ³) ≈ 8.5e-8.
  const double corner_hz = 0.16, h = 0.1;
  const double pi = 3.14159265358979323846, amp = 5.0 * pi / 180.0;
  const auto u_of_t = [&](double t) {
    const double th = amp * std::sin(2 * pi * 0.08 * t);
    return std::array<double, 3>{std::sin(th), 0.0, std::cos(th)};
  };
  BothHolds m(corner_hz);
  const auto& xq = m.xq;
  const auto& xl = m.xl;
  double worst_q = 0, worst_lin = 0;
  for (int k = 0; k <= 600; ++k) {
    m.step(h, u_of_t(k * h));
    if (k >= 300 && k % 50 == 0) {  // after 30 s, every 5 s
      const auto ref = analog_at(u_of_t, corner_hz, k * h);
      const auto len = [](const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
      worst_q = std::max(worst_q, std::abs(len(xq) - len(ref)));
      worst_lin = std::max(worst_lin, std::abs(len(xl) - len(ref)));
    }
  }
  EXPECT_LT(worst_q, 8.5e-8);   // O(φ³)
  EXPECT_GT(worst_lin, 1e-6);   // the chord's shortening, which SISG turned into gravity (≈ g·5φ²/12)
  std::printf("length error: second-order hold %.3g, first-order hold %.3g\n", worst_q, worst_lin);
}

// Navigation at 1 Hz: pitch θ(t) = 1° sin(2π·0.1 t), u = (0, sin θ, cos θ) at the nodes. The IIR shortens
// the rolling vector by about 6e-5 (the effect SISG models); taken in one step per node (ωh = 0.63), the
// second-order hold's error in each section left the modelled length off by 3.9e-7 on average, a bias
// of g·3.9e-7 = 0.38 mGal (a 6-h cruise at 1-Hz navigation with the survey's motion: +0.17 mGal). Substeps
// of ≤ τ/2, the input on the quadratic through the last three nodes, leave the input quadratic's own
// error (finer substeps gain nothing; a one-sided cubic through four nodes overshoots: worse, of the
// other sign).
TEST(IirModelQuadratic, CoarseNodesAreSubstepped) {
  const double corner_hz = 0.16, h = 1.0;
  const double pi = 3.14159265358979323846, amp = 1.0 * pi / 180.0;
  const auto u_of_t = [&](double t) {
    const double th = amp * std::sin(2 * pi * 0.1 * t);
    return std::array<double, 3>{0.0, std::sin(th), std::cos(th)};
  };
  auvgrav::engine::IirModel5Quadratic<3> sub(corner_hz), whole(corner_hz, std::numeric_limits<double>::infinity());
  const auto len = [](const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
  // The reference: the first-order-hold cascade at 1e-4 s, run alongside.
  auvgrav::engine::IirModel5<3> fine(corner_hz);
  std::array<double, 3> xf{};
  double sum_sub = 0, sum_whole = 0, sum_short = 0;
  int n = 0;
  for (int k = 0; k <= 200; ++k) {
    auto xs = u_of_t(k * h), xw = xs;
    sub.step(h, xs);
    whole.step(h, xw);
    if (k == 0) {
      xf = u_of_t(0);
      fine.step(1e-4, xf);
    } else {
      for (int j = 1; j <= 10000; ++j) {
        xf = u_of_t((k - 1) * h + j * 1e-4);
        fine.step(1e-4, xf);
      }
    }
    if (k >= 50) {  // after the start's transient (50 τ)
      sum_sub += len(xs) - len(xf);
      sum_whole += len(xw) - len(xf);
      sum_short += 1.0 - len(xf);
      ++n;
    }
  }
  const double mean_sub = sum_sub / n, mean_whole = sum_whole / n, shortening = sum_short / n;
  std::printf("1-Hz nodes: mean shortening %.3g; its error substepped %.3g, in one step %.3g\n", shortening,
              mean_sub, mean_whole);
  EXPECT_GT(shortening, 4e-5);  // the effect being modelled: (θ²/4)(1 − |H|²) ≈ 6e-5
  EXPECT_LT(shortening, 8e-5);
  // Measured: −6.4e-8 substepped (0.063 mGal of g), −3.9e-7 in one step (0.38 mGal).
  EXPECT_LT(std::abs(mean_sub), 0.25 * std::abs(mean_whole));  // at least 4× better than one step
  EXPECT_LT(std::abs(mean_sub) * 9.80665e5, 0.1);             // mGal of g
  EXPECT_GT(std::abs(mean_whole) * 9.80665e5, 0.2);           // what one step per node cost
}

}  // namespace
