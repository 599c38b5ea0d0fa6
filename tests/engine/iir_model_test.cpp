// The engine's sensor-IIR model (engine/src/iir_model.hpp): its 20-channel sweep runs with AVX2 where the
// CPU has it (AUVGRAV_NO_AVX2=1: SSE2). Both must give the bits of the formula evaluated channel by
// channel, written out here on its own, and a ramp must come out delayed by 5τ (the analog cascade).
#include "../../engine/src/iir_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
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
