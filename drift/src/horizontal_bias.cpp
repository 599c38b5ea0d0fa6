#include "auvgrav/drift/horizontal_bias.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace auvgrav::drift {

namespace {

constexpr double kMgal = 1e5;  // mGal per m/s² (for messages)

struct Window {
  std::size_t first = 0, last = 0;  // sample indices, inclusive
  double t0 = 0, t1 = 0;
  int intervals = 1;
  int offset = 0;  // first nuisance column
};

// Uniform cubic B-spline on [t0, t1] with `intervals` intervals: the four non-zero basis values at t and the
// index of the first.
int bspline(const Window& w, double t, double b[4]) {
  const double h = (w.t1 - w.t0) / w.intervals;
  double u = h > 0 ? (t - w.t0) / h : 0.0;
  int i = static_cast<int>(std::floor(u));
  i = std::clamp(i, 0, w.intervals - 1);
  const double f = std::clamp(u - i, 0.0, 1.0);
  const double g = 1.0 - f;
  b[0] = g * g * g / 6.0;
  b[1] = (3 * f * f * f - 6 * f * f + 4) / 6.0;
  b[2] = (-3 * f * f * f + 3 * f * f + 3 * f + 1) / 6.0;
  b[3] = f * f * f / 6.0;
  return i;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

HorizontalBiasEstimate estimate_horizontal_bias(const std::vector<TiltSample>& s, const HorizontalBiasOptions& o) {
  if (!(o.prior_sigma_mps2 > 0) || !(o.knot_spacing_s > 0) || !(o.pad_s >= 0) || !(o.correlation_s > 0) ||
      !(o.max_gap_s > 0) || !(o.event_threshold > 0) || !(o.huber_k > 0))
    throw std::invalid_argument("estimate_horizontal_bias: spacings, sigma and thresholds must be > 0");
  HorizontalBiasEstimate r;
  const double sp = o.prior_sigma_mps2;
  for (int k = 0; k < 2; ++k) {
    r.b_mps2[k] = o.prior_mps2[k];
    r.data_b_mps2[k] = o.prior_mps2[k];
    r.sigma_mps2[k] = sp;
    r.source[k] = o.prior_source;
  }
  r.cov_mps2sq[0] = r.cov_mps2sq[3] = sp * sp;

  // Attitude events: runs of |d| above the threshold; windows around them, cut at gaps, merged when they
  // overlap.
  std::vector<Window> win;
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    if (std::hypot(s[i].dx, s[i].dy) <= o.event_threshold) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && std::hypot(s[j + 1].dx, s[j + 1].dy) > o.event_threshold &&
           s[j + 1].t_s - s[j].t_s <= o.max_gap_s)
      ++j;
    ++r.events;
    std::size_t a = i, b = j;
    while (a > 0 && s[a - 1].t_s >= s[i].t_s - o.pad_s && s[a].t_s - s[a - 1].t_s <= o.max_gap_s) --a;
    while (b + 1 < n && s[b + 1].t_s <= s[j].t_s + o.pad_s && s[b + 1].t_s - s[b].t_s <= o.max_gap_s) ++b;
    if (!win.empty() && a <= win.back().last + 1 && s[a].t_s - s[win.back().last].t_s <= o.max_gap_s) {
      win.back().last = std::max(win.back().last, b);
    } else {
      Window w;
      w.first = a;
      w.last = b;
      win.push_back(w);
    }
    i = j + 1;
  }
  if (win.empty()) {
    for (int k = 0; k < 2; ++k) r.source[k] += " (no attitude change in the mission)";
    return r;
  }
  int cols = 2;
  double n_eff = 0;
  int n_points = 0;
  for (auto& w : win) {
    w.t0 = s[w.first].t_s;
    w.t1 = s[w.last].t_s;
    w.intervals = std::max(1, static_cast<int>(std::ceil((w.t1 - w.t0) / o.knot_spacing_s - 1e-9)));
    w.offset = cols;
    cols += w.intervals + 3;
    int m = 0;
    for (std::size_t i = w.first; i <= w.last; ++i) m += s[i].usable ? 1 : 0;
    n_points += m;
    n_eff += std::min(static_cast<double>(m), (w.t1 - w.t0) / o.correlation_s + 1.0);
  }
  r.windows = static_cast<int>(win.size());
  r.points = n_points;
  r.nuisance_parameters = cols - 2;
  r.n_effective = n_eff;
  const double dof = n_eff - (cols - 2) - 2;
  if (n_points < 4 || dof < o.min_dof) {
    for (int k = 0; k < 2; ++k)
      r.source[k] += fmt(" (the data add nothing: %.0f effective residuals for %.0f nuisance parameters)", n_eff,
                         cols - 2.0);
    return r;
  }
  const double inflate = n_points / n_eff;  // ≥ 1

  // The field's roughness from level flight: pairs one knot spacing apart, both outside every window's
  // events (|d| under the threshold), usable, with no gap between them.
  double step_sigma = o.field_step_sigma_mps2;
  if (step_sigma == 0.0) {
    double ss = 0;
    int pairs = 0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!s[i].usable || std::hypot(s[i].dx, s[i].dy) > o.event_threshold) continue;
      if (j < i) j = i;
      while (j + 1 < n && s[j + 1].t_s <= s[i].t_s + o.knot_spacing_s) ++j;
      if (s[j].t_s < s[i].t_s + 0.9 * o.knot_spacing_s) continue;
      bool ok = s[j].usable && std::hypot(s[j].dx, s[j].dy) <= o.event_threshold;
      for (std::size_t q = i + 1; ok && q <= j; ++q) ok = s[q].t_s - s[q - 1].t_s <= o.max_gap_s;
      if (!ok) continue;
      const double dv = s[j].value_mps2 - s[i].value_mps2;
      ss += dv * dv;
      ++pairs;
    }
    r.field_step_pairs = pairs;
    // One knot spacing apart are two correlated samples; at least ~10 independent pairs are wanted.
    step_sigma = pairs * o.correlation_s >= 10 * o.knot_spacing_s ? std::sqrt(ss / pairs) : -1.0;
  }
  r.field_step_sigma_mps2 = step_sigma > 0 ? step_sigma : 0.0;

  // Scaled unknowns: b in units of the prior σ (the track values are ~1e-5 m/s²; keeps N well scaled).
  std::vector<double> w_huber(n, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cols);
  x(0) = o.prior_mps2[0];
  x(1) = o.prior_mps2[1];
  double sigma_r = 0;
  Eigen::MatrixXd N(cols, cols);
  Eigen::VectorXd rhs(cols);
  auto row = [&](const Window& w, std::size_t i, double* vals, int* idx) {
    vals[0] = s[i].dx;
    vals[1] = s[i].dy;
    idx[0] = 0;
    idx[1] = 1;
    double b[4];
    const int k = bspline(w, s[i].t_s, b);
    for (int q = 0; q < 4; ++q) {
      vals[2 + q] = b[q];
      idx[2 + q] = w.offset + k + q;
    }
  };
  auto residuals = [&](const Eigen::VectorXd& p, std::vector<double>& res) {
    res.clear();
    for (const auto& w : win)
      for (std::size_t i = w.first; i <= w.last; ++i) {
        if (!s[i].usable) continue;
        double v[6];
        int id[6];
        row(w, i, v, id);
        double pred = 0;
        for (int q = 0; q < 6; ++q) pred += v[q] * p(id[q]);
        res.push_back(s[i].value_mps2 - pred);
      }
  };
  // Assemble with b fixed (fix_b) or free; the data's weight 1/(σ_r²·inflate), Huber weights.
  auto assemble = [&](bool fix_b, double sr) {
    N.setZero();
    rhs.setZero();
    const double wd = 1.0 / (sr * sr * inflate);
    std::size_t m = 0;
    for (const auto& w : win)
      for (std::size_t i = w.first; i <= w.last; ++i) {
        if (!s[i].usable) continue;
        double v[6];
        int id[6];
        row(w, i, v, id);
        double y = s[i].value_mps2;
        if (fix_b) {
          y -= v[0] * x(0) + v[1] * x(1);
          v[0] = v[1] = 0;
        }
        const double ww = wd * w_huber[m++];
        for (int a = 0; a < 6; ++a) {
          rhs(id[a]) += ww * v[a] * y;
          for (int c = 0; c < 6; ++c) N(id[a], id[c]) += ww * v[a] * v[c];
        }
      }
    if (step_sigma > 0) {
      const double wr = 1.0 / (step_sigma * step_sigma);
      for (const auto& w : win)
        for (int c = w.offset; c + 1 < w.offset + w.intervals + 3; ++c) {
          N(c, c) += wr;
          N(c + 1, c + 1) += wr;
          N(c, c + 1) -= wr;
          N(c + 1, c) -= wr;
        }
    }
    double tr = 0;
    for (int c = 2; c < cols; ++c) tr += N(c, c);
    const double ridge = 1e-10 * tr / std::max(1, cols - 2);
    for (int c = 2; c < cols; ++c) N(c, c) += ridge;
    if (fix_b) {
      N(0, 0) = N(1, 1) = 1.0;
      rhs(0) = x(0);
      rhs(1) = x(1);
      N(0, 1) = N(1, 0) = 0;
    }
  };
  auto robust_sigma = [&](const std::vector<double>& res) {
    std::vector<double> a(res.size());
    for (std::size_t i = 0; i < res.size(); ++i) a[i] = std::fabs(res[i]);
    std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2), a.end());
    const double mad = 1.4826 * a[a.size() / 2];
    double ss = 0;
    for (double v : res) ss += v * v;
    const double rms = std::sqrt(ss / static_cast<double>(res.size()));
    // The spline and b follow part of the correlated noise: n_eff/(n_eff − p) restores the scatter.
    return std::max(mad, 0.5 * rms) * std::sqrt(n_eff / dof);
  };
  // Start: the nuisance alone with b at the prior's mean, for the residual scale.
  std::vector<double> res;
  assemble(true, 1e-5);
  x = N.ldlt().solve(rhs);
  residuals(x, res);
  sigma_r = robust_sigma(res);
  if (!(sigma_r > 0)) sigma_r = 1e-8;
  Eigen::Matrix2d Ib = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rb = Eigen::Vector2d::Zero();
  const Eigen::Vector2d prior(o.prior_mps2[0], o.prior_mps2[1]);
  const double ip = 1.0 / (sp * sp);
  // The residual scale and the Huber weights come from the data with a loose prior (100 mGal at least):
  // a tight prior that the data contradict must not inflate σ_r until the data look uninformative.
  const double ip_loose = 1.0 / std::pow(std::max(sp, 1e-3), 2);
  for (int it = 0; it < 6; ++it) {
    assemble(false, sigma_r);
    // The data's information on b with the nuisance marginalised (Schur complement).
    const int P = cols - 2;
    const Eigen::MatrixXd Nss = N.bottomRightCorner(P, P);
    const Eigen::MatrixXd Nsb = N.bottomLeftCorner(P, 2);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Nss);
    const Eigen::MatrixXd X = ldlt.solve(Nsb);
    const Eigen::VectorXd z = ldlt.solve(rhs.tail(P));
    Ib = N.topLeftCorner(2, 2) - Nsb.transpose() * X;
    Ib = 0.5 * (Ib + Ib.transpose());
    rb = rhs.head(2) - Nsb.transpose() * z;
    const Eigen::Matrix2d Npost = Ib + ip_loose * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d bpost = Npost.ldlt().solve(rb + ip_loose * prior);
    x.head(2) = bpost;
    x.tail(P) = z - X * bpost;
    residuals(x, res);
    const double sr_new = robust_sigma(res);
    std::size_t m = 0;
    for (double v : res) {
      const double a = std::fabs(v) / sr_new;
      w_huber[m++] = a <= o.huber_k ? 1.0 : o.huber_k / a;
    }
    const bool done = std::fabs(sr_new - sigma_r) < 1e-3 * sigma_r && it > 0;
    sigma_r = sr_new;
    if (done) break;
  }
  // Final information with the last σ_r (rescaled: Ib ∝ 1/σ_r²).
  assemble(false, sigma_r);
  {
    const int P = cols - 2;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(N.bottomRightCorner(P, P));
    const Eigen::MatrixXd X = ldlt.solve(N.bottomLeftCorner(P, 2));
    const Eigen::VectorXd z = ldlt.solve(rhs.tail(P));
    Ib = N.topLeftCorner(2, 2) - N.bottomLeftCorner(P, 2).transpose() * X;
    Ib = 0.5 * (Ib + Ib.transpose());
    rb = rhs.head(2) - N.bottomLeftCorner(P, 2).transpose() * z;
  }
  r.ran = true;
  r.residual_sigma_mps2 = sigma_r;
  const Eigen::Matrix2d Npost = Ib + ip * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d C = Npost.inverse();
  const Eigen::Vector2d bpost = C * (rb + ip * prior);
  // The data alone, regularised in directions they do not see; χ² of data vs prior.
  const Eigen::Matrix2d Ireg = Ib + 1e-6 * ip * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d bdata = Ireg.ldlt().solve(rb);
  const Eigen::Matrix2d Cd = Ireg.inverse();
  const Eigen::Vector2d dlt = bdata - prior;
  r.chi2_vs_prior = dlt.dot((Cd + sp * sp * Eigen::Matrix2d::Identity()).ldlt().solve(dlt));
  for (int k = 0; k < 2; ++k) {
    r.information_ratio[k] = Ib(k, k) / ip;
    r.data_b_mps2[k] = Ib(k, k) > 0.1 * ip ? bdata(k) : bpost(k);
  }
  if (!std::isfinite(r.chi2_vs_prior) || !bpost.allFinite() || !C.allFinite()) {
    r.refused = true;
    r.warnings.push_back("horizontal bias: the estimate is not finite (degenerate data); the prior stands");
    return r;
  }
  if (r.chi2_vs_prior > o.plausible_chi2) {
    // The data contradict the prior: nothing is applied, and the leak's σ is widened to cover what the
    // data say on the axes they observe (|b_data| + 2σ_data), so the outputs are flagged, not wrong.
    r.refused = true;
    std::string what;
    double widened = sp;
    const char* axis[2] = {"b_x", "b_y"};
    for (int k = 0; k < 2; ++k) {
      if (!(Ib(k, k) > 0.1 * ip)) continue;
      const double sd = std::sqrt(Cd(k, k));
      what += std::string(what.empty() ? "" : ", ") + axis[k] + fmt(" %.2f +- %.2f mGal", bdata(k) * kMgal, sd * kMgal);
      widened = std::max(widened, std::fabs(bdata(k) - prior(k)) + 2.0 * sd);
    }
    for (int k = 0; k < 2; ++k) {
      r.sigma_mps2[k] = widened;
      r.source[k] = o.prior_source + " (refused: the mission contradicts it)";
    }
    r.cov_mps2sq[0] = r.cov_mps2sq[3] = widened * widened;
    r.warnings.push_back("horizontal bias: the mission's estimate (" + what + ") is implausible against " +
                         o.prior_source +
                         fmt(" (chi2 %.1f > %.1f, 2 dof): not applied; the tilt-leak sigma is widened to %.3g mGal",
                             r.chi2_vs_prior, o.plausible_chi2, widened * kMgal));
    return r;
  }
  for (int k = 0; k < 2; ++k) {
    r.b_mps2[k] = bpost(k);
    r.sigma_mps2[k] = std::sqrt(C(k, k));
    if (r.sigma_mps2[k] < 0.7 * sp) {
      r.source[k] = "mission attitude changes (" + std::to_string(r.events) + " event(s)), prior " + o.prior_source;
    } else {
      r.source[k] = o.prior_source + fmt(" (the data add little: sigma %.3g -> %.3g mGal)", sp * kMgal,
                                         r.sigma_mps2[k] * kMgal);
    }
  }
  r.cov_mps2sq[0] = C(0, 0);
  r.cov_mps2sq[1] = C(0, 1);
  r.cov_mps2sq[2] = C(1, 0);
  r.cov_mps2sq[3] = C(1, 1);
  return r;
}

}  // namespace auvgrav::drift
