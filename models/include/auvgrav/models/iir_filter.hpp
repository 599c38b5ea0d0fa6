#pragma once
/// @file iir_filter.hpp
/// Model of the Nano-Resolution electronics' 5-stage IIR anti-aliasing low-pass (seed: "5-stage,
/// low-pass IIR filters attenuate at 100 dB/decade above the selected corner frequency"; IA = 13 →
/// 0.16 Hz). Modelled as five identical cascaded single-pole sections, each with corner f_c:
///   continuous:  H(s) = (1 / (1 + s/(2π f_c)))⁵,  group delay at DC = 5 / (2π f_c) (≈ 4.97 s at 0.16 Hz),
///                −3 dB (half-power) point f_c·√(2^{1/5} − 1) ≈ 0.386 f_c, 100 dB/decade well above f_c.
///   discrete (per section, sample interval dt; the analog pole mapped by z = e^{sT} as in impulse
///   invariance, gain normalised to exactly 1 at DC, i.e. exponential smoothing):
///     y[n] = y[n−1] + k (x[n] − y[n−1]),  k = 1 − exp(−2π f_c dt)
///     H(z) = (k / (1 − (1 − k) z⁻¹))⁵.
///   Its DC group delay is exactly (1 − k)/k = 1/(exp(2π f_c dt) − 1) samples per section
///   = 5/(2π f_c) − 5 dt/2 + O(f_c dt²) for the cascade: the discrete model is shorter than the analog
///   one by about 5 dt/2 (relative error ≈ π f_c dt). It matches the analog filter only for f_c·dt ≪ 1
///   (delay within 1 % needs f_c·dt ≤ 0.003, i.e. dt ≤ 20 ms at 0.16 Hz; at dt = 1 s the discrete delay
///   is 2.89 s, not 4.97 s). Near Nyquist the discrete response flattens (no longer 100 dB/decade).
/// The filter is applied sample by sample with no allocation; the state starts at the first input (no
/// start-up transient) unless reset().
///
/// T is double or a fixed-size Eigen vector (e.g. Eigen::Vector3d for the three axes); every component
/// is filtered exactly as the scalar filter would filter it.

#include <Eigen/Core>

#include <array>
#include <complex>
#include <type_traits>

namespace auvgrav::models {

namespace detail {
// Zero of a filter's value type (a scalar, or a fixed-size Eigen vector, whose default is uninitialised).
template <typename T>
T zero_of() {
  if constexpr (std::is_arithmetic_v<T>) {
    return T(0);
  } else {
    return T::Zero();
  }
}
}  // namespace detail

class IirLowpass5Design {
 public:
  static constexpr int kStages = 5;
  /// @param corner_hz  corner frequency f_c of each section, Hz
  /// @param dt_s       sample interval dt, s
  /// @throws std::invalid_argument naming the argument if f_c or dt is not positive and finite, or
  ///         f_c ≥ 1/(2 dt) (the Nyquist frequency).
  IirLowpass5Design(double corner_hz, double dt_s);

  double corner_hz() const { return corner_hz_; }
  double dt_s() const { return dt_s_; }
  double section_gain() const { return k_; }  ///< k above
  /// Group delay at DC of the discrete cascade, seconds: exactly 5·dt·(1 − k)/k (a ramp input is
  /// delayed by this much once the start-up transient has decayed).
  double group_delay_s() const;
  /// Group delay at DC of the continuous model, seconds: 5 / (2π f_c).
  double analog_group_delay_s() const;
  /// Complex frequency response H(e^{j2πf dt}) of the discrete cascade at f_hz (Hz; periodic in 1/dt).
  std::complex<double> response(double f_hz) const;
  /// −3 dB (half-power, |H|² = 1/2) frequency of the discrete cascade, Hz, exact:
  /// (1/(π dt))·asin(√(2^{1/5} − 1)·sinh(π f_c dt)); → f_c·√(2^{1/5} − 1) ≈ 0.386 f_c as f_c·dt → 0.
  double cutoff_3db_hz() const;

 private:
  double corner_hz_;
  double dt_s_;
  double k_;
};

template <typename T>
class IirLowpass5 {
 public:
  explicit IirLowpass5(const IirLowpass5Design& design) : k_(design.section_gain()) {}

  /// Filters one sample; returns the cascade output.
  T step(const T& x) {
    if (!primed_) {
      state_.fill(x);
      primed_ = true;
      return x;
    }
    T u = x;
    for (auto& s : state_) {
      s = s + k_ * (u - s);
      u = s;
    }
    return u;
  }
  /// Forgets the state; the next sample primes it.
  void reset() { primed_ = false; }
  bool primed() const { return primed_; }

 private:
  double k_;
  bool primed_ = false;
  std::array<T, IirLowpass5Design::kStages> state_{};
};

/// The same five analog sections discretised for an input that is linear between samples (first-order
/// hold), integrating τ ẏ = x − y exactly over each interval (τ = 1/(2π f_c), a = e^{−dt/τ} = 1 − k):
///   y[n] = a·y[n−1] + (1 − a)·x[n−1] + (x[n] − x[n−1])·(1 − (τ/dt)(1 − a))
/// A ramp is delayed by exactly τ per section, i.e. 5/(2π f_c) for the cascade — the analog delay —
/// at any dt, where IirLowpass5 falls short by ≈ 5 dt/2. (The simulator stands for the electronics'
/// effectively continuous filter with IirLowpass5Soh below: this linear hold shortens a turning vector.)
template <typename T>
class IirLowpass5Foh {
 public:
  explicit IirLowpass5Foh(const IirLowpass5Design& design)
      : a_(1.0 - design.section_gain()),
        c_(1.0 - design.section_gain() / (2.0 * 3.14159265358979323846 * design.corner_hz() * design.dt_s())) {
    y_.fill(detail::zero_of<T>());
    x_prev_.fill(detail::zero_of<T>());
  }

  T step(const T& x) {
    if (!primed_) {
      y_.fill(x);
      x_prev_.fill(x);
      primed_ = true;
      return x;
    }
    T u = x;
    for (int i = 0; i < IirLowpass5Design::kStages; ++i) {
      const T out = a_ * y_[i] + (1.0 - a_) * x_prev_[i] + c_ * (u - x_prev_[i]);
      x_prev_[i] = u;
      y_[i] = out;
      u = out;
    }
    return u;
  }
  void reset() { primed_ = false; }
  bool primed() const { return primed_; }

 private:
  double a_, c_;
  bool primed_ = false;
  std::array<T, IirLowpass5Design::kStages> y_{}, x_prev_{};
};

/// The same five analog sections for an input that is quadratic between samples (second-order hold):
/// over [t_{n−1}, t_n] the input is the parabola through x[n−2], x[n−1], x[n],
///   x(s) = x[n−1] + b·s + c·s²,  b = (x[n] − x[n−2]) / (2 dt),  c = (x[n] − 2x[n−1] + x[n−2]) / (2 dt²),
/// and τ ẏ = x − y is integrated exactly over the interval (a = e^{−dt/τ}; the particular solutions of
/// the input's 1, s and s² terms are 1, s − τ and s² − 2τs + 2τ²):
///   y[n] = a·y[n−1] + (1 − a)·x[n−1] + b·(dt − τ(1 − a)) + c·(dt² − 2τ·dt + 2τ²(1 − a)).
/// A quadratic input is filtered exactly (IirLowpass5Foh is exact for a linear one). Why it matters: a
/// turning vector such as the body's up axis in the sensor frame is curved in time (its second
/// derivative is −ω² times itself); a linear hold follows the chord, shorter than the arc by ≈ φ²/12 on
/// average for a turn φ per sample, and every section shortens it again: at 20 Hz a 15° roll at
/// 0.02–0.1 Hz shortened the simulated specific force by ~1e-6 g, as much as a mGal. The quadratic
/// hold's error is O(φ³). Until the third sample (and after reset()) it steps as IirLowpass5Foh.
template <typename T>
class IirLowpass5Soh {
 public:
  explicit IirLowpass5Soh(const IirLowpass5Design& design) {
    const double dt = design.dt_s(), tau = 1.0 / (2.0 * 3.14159265358979323846 * design.corner_hz());
    a_ = 1.0 - design.section_gain();
    const double w1 = dt - tau * (1.0 - a_), w2 = dt * dt - 2.0 * tau * dt + 2.0 * tau * tau * (1.0 - a_);
    kb_ = w1 / (2.0 * dt);       // b·w1 = kb·(x[n] − x[n−2])
    kc_ = w2 / (2.0 * dt * dt);  // c·w2 = kc·(x[n] − 2x[n−1] + x[n−2])
    kl_ = w1 / dt;               // the first interval's line: b = (x[n] − x[n−1]) / dt
    y_.fill(detail::zero_of<T>());
    x1_.fill(detail::zero_of<T>());
    x2_.fill(detail::zero_of<T>());
  }
  T step(const T& x) {
    if (samples_ == 0) {
      y_.fill(x);
      x1_.fill(x);
      x2_.fill(x);
      samples_ = 1;
      return x;
    }
    T u = x;
    if (samples_ == 1) {  // no earlier sample yet: the line through x[n−1], x[n]
      for (int i = 0; i < IirLowpass5Design::kStages; ++i) {
        const T out = a_ * y_[i] + (1.0 - a_) * x1_[i] + kl_ * (u - x1_[i]);
        x2_[i] = x1_[i];
        x1_[i] = u;
        y_[i] = out;
        u = out;
      }
      samples_ = 2;
      return u;
    }
    for (int i = 0; i < IirLowpass5Design::kStages; ++i) {
      const T out = a_ * y_[i] + (1.0 - a_) * x1_[i] + kb_ * (u - x2_[i]) + kc_ * (u - 2.0 * x1_[i] + x2_[i]);
      x2_[i] = x1_[i];
      x1_[i] = u;
      y_[i] = out;
      u = out;
    }
    return u;
  }
  void reset() { samples_ = 0; }
  bool primed() const { return samples_ > 0; }

 private:
  double a_ = 0, kb_ = 0, kc_ = 0, kl_ = 0;
  int samples_ = 0;
  std::array<T, IirLowpass5Design::kStages> y_{}, x1_{}, x2_{};
};

}  // namespace auvgrav::models
