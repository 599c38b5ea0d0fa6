#include "auvgrav/engine/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "auvgrav/models/conventions.hpp"

namespace auvgrav::engine {

void ErrorStatsAccumulator::add(std::int64_t t_ns, double error, double heading_rad, double speed_mps, double sigma,
                                bool flagged) {
  if (!std::isfinite(error)) {
    ++n_nonfinite_;
    return;
  }
  if (!have_ref_) {
    have_ref_ = true;
    t_ref_ns_ = t_ns;
  }
  const double t_day = seconds_from_ns(t_ns - t_ref_ns_) / kSecondsPerDay;
  te_.add({t_day, error});
  if (!flagged) {
    td_.add({t_day, error});
    if (have_prev_) lag_.add({t_day, error, prev_t_day_, prev_e_});
    have_prev_ = true;
    prev_t_day_ = t_day;
    prev_e_ = error;
    if (std::isfinite(sigma) && sigma > 0.0) {
      const double z = error / sigma;
      ++n_cov_;
      if (std::fabs(z) <= 1.0) ++n_within1_;
      if (std::fabs(z) <= 2.0) ++n_within2_;
      sum_z2_ += z * z;
    }
  }
  const double a = std::fabs(error);
  if (a > max_abs_) {
    max_abs_ = a;
    t_max_abs_ns_ = t_ns;
  }
  if (std::isfinite(heading_rad)) hsc_.add({error, std::sin(heading_rad), std::cos(heading_rad)});
  if (std::isfinite(speed_mps)) ve_.add({speed_mps, error});
}

ErrorStats ErrorStatsAccumulator::result() const {
  ErrorStats r;
  r.n = te_.n;
  r.n_nonfinite = n_nonfinite_;
  r.t_ref_ns = t_ref_ns_;
  if (r.n == 0) return r;
  const double n = static_cast<double>(r.n);
  r.mean = te_.mean[1];
  const double var = te_.m2[1][1] / n;
  r.std = std::sqrt(var);
  r.rms = std::sqrt(r.mean * r.mean + var);
  r.max_abs = max_abs_;
  r.t_max_abs_ns = t_max_abs_ns_;

  // Drift over the unflagged samples: slope = S_te / S_tt; RSS = S_ee − S_te²/S_tt.
  r.n_drift = td_.n;
  const double nd = static_cast<double>(td_.n);
  const double stt = td_.m2[0][0], ste = td_.m2[0][1], see = td_.m2[1][1];
  if (td_.n >= 2 && stt > 0.0) {
    const double c1 = ste / stt;
    r.drift_per_day = c1;
    r.drift_intercept = td_.mean[1] - c1 * td_.mean[0];
    const double rss = std::max(0.0, see - ste * ste / stt);
    r.rms_detrended = std::sqrt(rss / nd);
    if (td_.n >= 3) {
      r.drift_per_day_sigma_iid = std::sqrt(rss / (nd - 2.0) / stt);
      // Σ r_k r_{k−1} with r = (e − ē) − c1 (t − t̄), the means over all fit samples. The pair co-moments are
      // about the pair means p; Σ(x − X)(y − Y) = Σ(x − x̄)(y − ȳ) + n (x̄ − X)(ȳ − Y) moves them (exact).
      const auto& a = lag_.m2;
      const auto& p = lag_.mean;
      const double np = static_cast<double>(lag_.n);
      const double mean_of[4] = {td_.mean[0], td_.mean[1], td_.mean[0], td_.mean[1]};
      const auto S = [&](std::size_t i, std::size_t j) { return a[i][j] + np * (p[i] - mean_of[i]) * (p[j] - mean_of[j]); };
      const double s_rr = S(1, 3) - c1 * S(1, 2) - c1 * S(0, 3) + c1 * c1 * S(0, 2);
      if (rss > 0.0) {
        r.residual_lag1_corr = s_rr / rss;
        const double rho = std::clamp(r.residual_lag1_corr, 0.0, 1.0);
        r.n_effective = nd * (1.0 - rho) / (1.0 + rho);  // AR(1): Bayley & Hammersley 1946
        r.drift_per_day_sigma = rho < 1.0 ? r.drift_per_day_sigma_iid * std::sqrt((1.0 + rho) / (1.0 - rho))
                                          : std::numeric_limits<double>::infinity();
      } else {
        // A perfect line: no residual, no correlation to speak of.
        r.residual_lag1_corr = 0.0;
        r.n_effective = nd;
        r.drift_per_day_sigma = r.drift_per_day_sigma_iid;
      }
    }
  }

  r.n_coverage = n_cov_;
  if (n_cov_ > 0) {
    const double nc = static_cast<double>(n_cov_);
    r.within_1sigma_fraction = static_cast<double>(n_within1_) / nc;
    r.within_2sigma_fraction = static_cast<double>(n_within2_) / nc;
    r.sigma_ratio_rms = std::sqrt(sum_z2_ / nc);
  }

  // Heading: centred normal equations [Sss Ssc; Ssc Scc]·[a1 a2] = [Ses Sec], a0 = ē − a1 s̄ − a2 c̄.
  r.n_heading = hsc_.n;
  if (hsc_.n >= 1) {
    const double ses = hsc_.m2[0][1], sec = hsc_.m2[0][2];
    const double sss = hsc_.m2[1][1], scc = hsc_.m2[2][2], ssc = hsc_.m2[1][2];
    const double nh = static_cast<double>(hsc_.n);
    // Variance below (1e-9 rad)² per sample counts as none: a regressor constant to rounding.
    const double tiny = 1e-18 * nh;
    const double det = sss * scc - ssc * ssc;
    double a1 = 0.0, a2 = 0.0;
    if (sss > tiny && scc > tiny && det > 1e-9 * sss * scc) {
      r.heading_rank = 2;
      a1 = (ses * scc - sec * ssc) / det;
      a2 = (sec * sss - ses * ssc) / det;
    } else if (sss > tiny || scc > tiny) {
      r.heading_rank = 1;  // keep the regressor with the larger variance
      if (sss >= scc) {
        a1 = ses / sss;
      } else {
        a2 = sec / scc;
      }
    }
    if (r.heading_rank > 0) {
      r.heading_a1_sin = a1;
      r.heading_a2_cos = a2;
      r.heading_a0 = hsc_.mean[0] - a1 * hsc_.mean[1] - a2 * hsc_.mean[2];
      r.heading_amplitude = std::hypot(a1, a2);
    }
  }

  // Speed: b1 = S_ve / S_vv, speed-correlated RMS |b1|·√(S_vv/n).
  r.n_speed = ve_.n;
  if (ve_.n >= 1) {
    const double nv = static_cast<double>(ve_.n);
    r.speed_mean_mps = ve_.mean[0];
    r.speed_std_mps = std::sqrt(ve_.m2[0][0] / nv);
    r.speed_b0 = ve_.mean[1];
    const double tiny = 1e-18 * nv * std::max(1.0, ve_.mean[0] * ve_.mean[0]);
    if (ve_.n >= 2 && ve_.m2[0][0] > tiny) {
      r.speed_b1_per_mps = ve_.m2[0][1] / ve_.m2[0][0];
      r.speed_rms = std::fabs(r.speed_b1_per_mps) * r.speed_std_mps;
    }
  }
  return r;
}

ErrorStats compute_error_stats(const std::vector<ErrorSample>& samples) {
  ErrorStatsAccumulator acc;
  for (const auto& s : samples) acc.add(s);
  return acc.result();
}

}  // namespace auvgrav::engine
