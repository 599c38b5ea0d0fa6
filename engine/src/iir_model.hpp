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
#include <vector>

namespace auvgrav::engine {

/// How long the model needs after it is primed, in τ. Primed, the model takes the input as constant
/// since forever, while the sensor's own IIR remembers the motion before the navigation began (or
/// before a gap): the state differs by δ, up to the acceleration itself (surface heave at a dock: a
/// tenth of g). With every section off by δ, the output is off by δ·e^{−t/τ}·Σ_{k<5} (t/τ)^k/k!, whose
/// integral is 5τδ, so a 60-s boxcar over the first seconds errs by up to δ·5τ/60 (hundreds of mGal at a
/// dock). What is left after 20 τ (20 s at 0.16 Hz) integrates to 2.1e-5 τδ: 0.03 mGal through a 60-s
/// filter for δ = 1 m/s². Epochs within it are flagged filter edge (pipeline.cpp), as the output
/// filter's own unsupported windows are.
inline constexpr double kIirWarmupTau = 20.0;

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
  // Inlined into both, so each is compiled for its own target.
  __attribute__((always_inline)) inline void sections(double a, double c, double* __restrict x) {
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
  void sweep(double a, double c, double* __restrict x) { sections(a, c, x); }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __attribute__((target("avx2"))) void sweep_avx2(double a, double c, double* __restrict x) { sections(a, c, x); }
#else
  void sweep_avx2(double a, double c, double* x) { sweep(a, c, x); }
#endif

  double tau_;
  double h_ = -1.0, a_ = 0.0, c_ = 0.0;  // coefficients for the interval h_ (s)
  bool primed_ = false;
  std::array<Vec, 5> y_{}, x_prev_{};
};

/// The same cascade for channels that are a turning vector (the up direction u = M ẑ, pipeline.cpp):
/// each section's input taken as the quadratic through its last three samples (second-order hold)
/// instead of linear between the last two. Under a first-order hold a vector turning by φ per step is
/// followed along the chord, which is shorter than the arc by φ²/12 on average, in every one of the five
/// sections (each section's output turns as its input does); SISG's g = u·f/|u|² turns that shortening
/// into gravity. With the quadratic the error is O(φ³) (tests/engine/iir_model_test.cpp). For an input
/// x(s) = x0 + x1 s + x2 s² over the step h:
///   y(h) = a·y0 + (1 − a)·x0 + x1·h·(1 − (τ/h)(1 − a)) + x2·h²·(1 − 2τ/h + 2(τ/h)²(1 − a)),
/// from τẏ = x − y with the particular solution x − τẋ + τ²ẍ. The first step after a reset has only
/// two samples and is linear.
template <int N>
class IirModel5Quadratic {
 public:
  using Vec = std::array<double, N>;
  /// max_step_per_tau: the longest step taken whole, in τ (kMaxStepPerTau; infinity: never substep).
  explicit IirModel5Quadratic(double corner_hz, double max_step_per_tau = kMaxStepPerTau)
      : tau_(corner_hz > 0 ? 1.0 / (2.0 * 3.14159265358979323846 * corner_hz) : 0.0), max_step_(max_step_per_tau * tau_) {}

  bool enabled() const { return tau_ > 0; }
  void reset() {
    samples_ = 0;
    nodes_ = 0;
  }

  /// Filters x (arrived h seconds after the previous input) in place. A step longer than kMaxStepPerTau·τ
  /// (navigation slower than about 2 Hz at the default corner) is taken as k equal substeps, the input
  /// between the nodes the quadratic through the last three (linear after a reset). At 1-Hz navigation
  /// one step per node left the modelled shortening of a rolling up vector off by a fraction of a percent,
  /// and SISG's u·f/|u|² turned that into a bias that grows as h⁴ (+0.17 mGal for the survey's 1° pitch
  /// and 0.5° roll at 0.02–0.1 Hz; +0.022 now). Finer substeps (τ/8, τ/25) gain nothing more: what is
  /// left is the input quadratic's own error (tests/engine/iir_model_test.cpp).
  static constexpr double kMaxStepPerTau = 0.5;
  void step(double h, Vec& x) {
    if (!enabled()) return;
    const int k = samples_ == 0 || !(h > max_step_) ? 1 : static_cast<int>(std::ceil(h / max_step_));
    if (k <= 1) {
      remember_node(h, x);
      step_once(h, x);
      return;
    }
    // The fine inputs at s = j·h/k on the quadratic through (−hn, n₋₁), (0, n₀), (h, x) (Lagrange weights,
    // kept while the steps stay the same), or on the line after a reset.
    const double hn = nodes_ >= 2 ? node_h_ : 0.0;
    if (k != sub_k_ || h != sub_h_ || hn != sub_hn_) {
      sub_k_ = k;
      sub_h_ = h;
      sub_hn_ = hn;
      sub_w_.assign(static_cast<std::size_t>(k), {0.0, 0.0, 0.0});
      for (int j = 1; j < k; ++j) {
        const double t = h * j / k;
        auto& w = sub_w_[static_cast<std::size_t>(j)];
        if (hn > 0) {
          w = {t * (t - h) / (hn * (hn + h)), (t + hn) * (t - h) / (-hn * h), (t + hn) * t / ((h + hn) * h)};
        } else {
          w = {0.0, 1.0 - t / h, t / h};
        }
      }
    }
    const Vec x_node = x;
    const double hf = h / k;
    Vec xin;
    for (int j = 1; j < k; ++j) {
      const auto& w = sub_w_[static_cast<std::size_t>(j)];
      for (int i = 0; i < N; ++i) xin[i] = w[0] * node_prev2_[i] + w[1] * node_prev_[i] + w[2] * x_node[i];
      step_once(hf, xin);
    }
    xin = x_node;
    step_once(hf, xin);
    remember_node(h, x_node);
    x = xin;
  }

 private:
  void remember_node(double h, const Vec& x) {
    node_prev2_ = node_prev_;
    node_prev_ = x;
    node_h_ = nodes_ > 0 ? h : 0.0;
    nodes_ = std::min(nodes_ + 1, 2);
  }
  void step_once(double h, Vec& x) {
    if (samples_ == 0) {
      for (auto& st : y_) st = x;
      for (auto& st : x_prev_) st = x;
      samples_ = 1;
      h_prev_ = h;
      return;
    }
    if (h != h_ || h_prev_ != h_prev_used_) {
      h_ = h;
      h_prev_used_ = h_prev_;
      a_ = std::exp(-h / tau_);
      const double r = tau_ / h;
      c1_ = 1.0 - r * (1.0 - a_);
      c2_ = 1.0 - 2.0 * r + 2.0 * r * r * (1.0 - a_);
      // x1·h and x2·h² of the quadratic through (−h_p, x₋₁), (0, x₀), (h, x_h):
      //   x1·h  = [h_p²(x_h − x₀) + h²(x₀ − x₋₁)] / (h_p (h + h_p))
      //   x2·h² = h·[h_p(x_h − x₀) − h(x₀ − x₋₁)] / (h_p (h + h_p))
      const double hp = h_prev_, d = hp * (h + hp);
      const double q_hh = hp * hp / d;  // x1·h: weight of (x_h − x₀)
      const double q_hm = h * h / d;    //        weight of (x₀ − x₋₁)
      const double q2_hh = h * hp / d;  // x2·h²: weight of (x_h − x₀)
      const double q2_hm = h * h / d;   //        weight of (x₀ − x₋₁)
      // y(h) = a·y0 + w0·x₀ + wh·x_h + wm·x₋₁ (the terms above gathered per sample)
      wh_ = c1_ * q_hh + c2_ * q2_hh;
      wm_ = -c1_ * q_hm + c2_ * q2_hm;
      w0_ = (1.0 - a_) - c1_ * q_hh + c1_ * q_hm - c2_ * q2_hh - c2_ * q2_hm;
    }
    const bool quadratic = samples_ >= 2;
    for (int s = 0; s < 5; ++s) {
      for (int i = 0; i < N; ++i) {
        const double x0 = x_prev_[s][i], xh = x[i];
        const double out = quadratic ? a_ * y_[s][i] + w0_ * x0 + wh_ * xh + wm_ * x_prev2_[s][i]
                                     : a_ * y_[s][i] + (1.0 - a_) * x0 + (xh - x0) * c1_;
        x_prev2_[s][i] = x0;
        x_prev_[s][i] = xh;
        y_[s][i] = out;
        x[i] = out;
      }
    }
    samples_ = 2;
    h_prev_ = h;
  }

  double tau_, max_step_;
  int samples_ = 0;
  int nodes_ = 0;
  double node_h_ = 0;  // the interval from node_prev2_ to node_prev_
  Vec node_prev_{}, node_prev2_{};
  int sub_k_ = 0;
  double sub_h_ = 0, sub_hn_ = 0;
  std::vector<std::array<double, 3>> sub_w_;  // per substep j: the weights of n₋₁, n₀, x
  double h_prev_ = 0, h_ = -1.0, h_prev_used_ = -1.0;
  double a_ = 0, c1_ = 0, c2_ = 0, w0_ = 0, wh_ = 0, wm_ = 0;
  std::array<Vec, 5> y_{}, x_prev_{}, x_prev2_{};
};

}  // namespace auvgrav::engine
