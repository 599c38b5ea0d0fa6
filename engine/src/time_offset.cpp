#include "auvgrav/engine/time_offset.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/frames.hpp"
#include "iir_model.hpp"

#include <algorithm>
#include <cmath>

namespace auvgrav::engine {

namespace {
// The samples whose time is after every one before them: duplicated and out-of-order stamps dropped, as
// the pipeline drops them (Reject::kNavDuplicate, …). Kept, a duplicated fix had made the IIR model below
// skip a step without its time (1 % of the fixes twice: 0.173 s estimated for a true 0, which the check of
// the configured offset then applied).
template <typename S>
std::vector<S> increasing(const std::vector<S>& in) {
  std::vector<S> out;
  out.reserve(in.size());
  for (const S& s : in)
    if (out.empty() || s.t_ns > out.back().t_ns) out.push_back(s);
  return out;
}
}  // namespace

TimeOffsetEstimate estimate_time_offset(const std::vector<TriaxSample>& triax_in, const std::vector<NavSample>& nav_in,
                                        double max_offset_s, double iir_corner_hz) {
  TimeOffsetEstimate r;
  if (triax_in.size() < 100 || nav_in.size() < 100) {
    r.message = "too few samples (need >= 100 triax and nav)";
    return r;
  }
  // The mean triax interval sets the 120-s window below; a file whose last time is not after its first
  // (reversed, or all one time) has none, and 60 / dt_mean would not fit a size_t (UB; UBSan found it on a
  // reversed triax file, tests/cli/process_checks_test.cpp).
  const double span_s = seconds_from_ns(triax_in.back().t_ns - triax_in.front().t_ns);
  if (!(span_s > 0) || !std::isfinite(span_s)) {
    r.message = "the triax times do not increase (the last is not after the first)";
    return r;
  }
  const std::vector<TriaxSample> triax = increasing(triax_in);
  const std::vector<NavSample> nav = increasing(nav_in);
  if (triax.size() < 100 || nav.size() < 100) {
    r.message = "too few samples in increasing time (need >= 100 triax and nav)";
    return r;
  }
  // Predicted change of V at nav epochs: the vertical acceleration a_U = −d̈ (3-point, uneven grid)
  // through the IIR model, plus what the IIR does to a turning sensor: it reads the body's up vector
  // C^T ẑ through its sections, whose length |IIR[C^T ẑ]| < 1 falls with the attitude rate, so V reads
  // g·|IIR[C^T ẑ]| (a constant mount rotation leaves that length as it is). Without this term a 10°
  // roll (0.02–0.1 Hz) moved V as much as the heave did and put the peak 60 ms off a true offset of 0,
  // which the engine then applied: 0.84 mGal RMS with error-free data, 0.21 with the term
  // (tests/roundtrip/sim_engine_test.cpp, TimeOffsetEstimateUnderHarshRoll).
  std::vector<double> tn, an;
  tn.reserve(nav.size());
  an.reserve(nav.size());
  IirModel5<1> iir(iir_corner_hz);
  IirModel5Quadratic<3> iir_up(iir_corner_hz);
  for (std::size_t i = 1; i + 1 < nav.size(); ++i) {
    const double h1 = seconds_from_ns(nav[i].t_ns - nav[i - 1].t_ns), h2 = seconds_from_ns(nav[i + 1].t_ns - nav[i].t_ns);
    if (!(h1 > 0) || !(h2 > 0)) continue;
    const double d2 = 2.0 * (h1 * nav[i + 1].depth_m - (h1 + h2) * nav[i].depth_m + h2 * nav[i - 1].depth_m) /
                      (h1 * h2 * (h1 + h2));
    std::array<double, 1> x{-d2};
    iir.step(h1, x);
    const Eigen::Matrix3d C = models::body_to_enu(rad_from_deg(nav[i].heading_deg), rad_from_deg(nav[i].pitch_deg),
                                                  rad_from_deg(nav[i].roll_deg));
    std::array<double, 3> up{C(2, 0), C(2, 1), C(2, 2)};  // C^T ẑ
    iir_up.step(h1, up);
    const double up_len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    tn.push_back(seconds_from_ns(nav[i].t_ns - triax.front().t_ns));
    an.push_back(x[0] + kStandardGravity_mps2 * (up_len - 1.0));
  }
  // Measured: V minus its 120-s running mean (the vertical specific force dominates V).
  const std::size_t n = triax.size();
  std::vector<double> tt(n), fm(n);
  const double dt_mean = seconds_from_ns(triax.back().t_ns - triax.front().t_ns) / static_cast<double>(n - 1);
  const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(60.0 / dt_mean));
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + triax[i].v_mps2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i > half ? i - half : 0, b = std::min(n, i + half + 1);
    tt[i] = seconds_from_ns(triax[i].t_ns - triax.front().t_ns);
    fm[i] = triax[i].v_mps2 - (prefix[b] - prefix[a]) / static_cast<double>(b - a);
  }
  // Correlation at lag τ: measured at t vs predicted at nav time t + τ (nav clock = triax clock + τ).
  auto corr = [&](double lag) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    std::size_t m = 0, j = 0;
    for (std::size_t i = half; i + half < n; ++i) {
      const double t = tt[i] + lag;
      while (j + 1 < tn.size() && tn[j + 1] < t) ++j;
      if (j + 1 >= tn.size() || tn[j] > t) continue;
      const double w = (t - tn[j]) / (tn[j + 1] - tn[j]);
      const double y = an[j] + w * (an[j + 1] - an[j]);
      const double x = fm[i];
      sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
      ++m;
    }
    if (m < 50) return 0.0;
    const double dm = static_cast<double>(m);
    const double cov = sxy - sx * sy / dm, vx = sxx - sx * sx / dm, vy = syy - sy * sy / dm;
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : 0.0;
  };
  const double step = 0.05;
  const int k = static_cast<int>(std::ceil(max_offset_s / step));
  int best = -k;
  double best_c = -2;
  std::vector<double> cs(2 * k + 1);
  for (int i = -k; i <= k; ++i) {
    cs[i + k] = corr(i * step);
    if (cs[i + k] > best_c) {
      best_c = cs[i + k];
      best = i;
    }
  }
  double offset = best * step;
  if (best > -k && best < k) {
    const double c0 = cs[best + k - 1], c1 = cs[best + k], c2 = cs[best + k + 1];
    const double den = c0 - 2 * c1 + c2;
    if (den < 0) offset += step * 0.5 * (c0 - c2) / den;
  }
  r.offset_s = offset;
  r.correlation = best_c;
  r.reliable = best_c >= 0.5 && best > -k && best < k;
  if (!r.reliable) {
    r.message = best_c < 0.5 ? "weak correlation (peak " + std::to_string(best_c) + " < 0.5): not enough vertical motion"
                             : "peak at the edge of the search range";
  }
  return r;
}

}  // namespace auvgrav::engine
