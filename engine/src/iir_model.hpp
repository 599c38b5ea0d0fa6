#pragma once
// The engine's model of the sensor's 5-stage IIR low-pass (pipeline.hpp step 3), for a variable sample
// interval (navigation dropouts). Each section is the analog one-pole τ ẏ = x − y, τ = 1/(2π f_c),
// integrated exactly for an input that is linear between samples (first-order hold):
//   y₁ = a·y₀ + (1 − a)·x₀ + (x₁ − x₀)·(1 − (τ/h)(1 − a)),   a = e^{−h/τ}
// so a ramp is delayed by exactly τ per section (5τ = 5/(2π f_c) for the cascade), as in the analog
// filter the electronics approximate. Written independently of models::IirLowpass5 (the simulator's).

#include "auvgrav/engine/lowpass.hpp"  // lowpass_uses_avx2

#include <array>
#include <cmath>

namespace auvgrav::engine {

template <int N>
class IirModel5 {
 public:
  using Vec = std::array<double, N>;
  explicit IirModel5(double corner_hz) : tau_(corner_hz > 0 ? 1.0 / (2.0 * 3.14159265358979323846 * corner_hz) : 0.0) {}

  bool enabled() const { return tau_ > 0; }
  double delay_s() const { return 5.0 * tau_; }
  void reset() { primed_ = false; }
  bool primed() const { return primed_; }

  /// Filters x (arrived h seconds after the previous input) in place.
  void step(double h, Vec& x) {
    if (!enabled()) return;
    if (!primed_) {
      for (auto& st : y_) st = x;
      for (auto& st : x_prev_) st = x;
      primed_ = true;
      return;
    }
    if (h != h_) {  // the coefficients of the last interval are kept: navigation comes at a steady rate
      h_ = h;
      a_ = std::exp(-h / tau_);
      c_ = 1.0 - (tau_ / h) * (1.0 - a_);
    }
    if constexpr (N % 4 == 0) {
      if (lowpass_uses_avx2()) {
        sweep_avx2(a_, c_, x.data());
        return;
      }
    }
    sweep(a_, c_, x.data());
  }

 private:
  // The five sections, in place on x. Every channel on its own, in the same order of IEEE operations,
  // so the SSE2 and AVX2 builds of this loop give the same bits (no FMA: "avx2" does not enable it).
  void sweep(double a, double c, double* __restrict x) {
    for (int s = 0; s < 5; ++s) {
      double* __restrict y = y_[s].data();
      double* __restrict xp = x_prev_[s].data();
      for (int i = 0; i < N; ++i) {
        const double out = a * y[i] + (1.0 - a) * xp[i] + (x[i] - xp[i]) * c;
        xp[i] = x[i];
        y[i] = out;
        x[i] = out;
      }
    }
  }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __attribute__((target("avx2"))) void sweep_avx2(double a, double c, double* __restrict x) {
    for (int s = 0; s < 5; ++s) {
      double* __restrict y = y_[s].data();
      double* __restrict xp = x_prev_[s].data();
      for (int i = 0; i < N; ++i) {
        const double out = a * y[i] + (1.0 - a) * xp[i] + (x[i] - xp[i]) * c;
        xp[i] = x[i];
        y[i] = out;
        x[i] = out;
      }
    }
  }
#else
  void sweep_avx2(double a, double c, double* x) { sweep(a, c, x); }
#endif

  double tau_;
  double h_ = -1.0, a_ = 0.0, c_ = 0.0;  // coefficients for the interval h_ (s)
  bool primed_ = false;
  std::array<Vec, 5> y_{}, x_prev_{};
};

}  // namespace auvgrav::engine
