// Least-squares adjustment of per-line / per-track biases and per-mission drifts from crossover errors.
//
// Model: the corrected value is v + c, with c = b_unit + d_mission · (t − t_ref,mission) [days]. At a
// crossing the corrected COE should vanish: (b1 − b2) + d1·τ1 − d2·τ2 = −COE. The biases of a connected
// group of units are defined only up to a common constant: the datum is either a known (fixed) unit in the
// group or Σ b = 0 over the group (added as the penalty (Σ b)², which constrains only that direction, so
// the solution meets Σ b = 0 exactly; its covariance is corrected back to the constrained one). Blunders:
// Huber weights by iteratively reweighted least squares, the threshold k·σ with σ from the median absolute
// residual. 1σ: the inverse normal matrix × the a-posteriori variance of unit weight.

#include "auvgrav/crossovers/crossovers.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

namespace auvgrav::crossovers {
namespace {

constexpr double kNsPerDay = 86400e9;
constexpr std::size_t kMaxParameters = 4000;

struct UnitKey {
  std::uint32_t track;
  std::int64_t line;
  bool operator<(const UnitKey& o) const { return track != o.track ? track < o.track : line < o.line; }
};

std::string mission_of(const Track& t) { return t.mission.empty() ? t.name : t.mission; }

struct Dsu {
  std::vector<std::size_t> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::size_t find(std::size_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) { p[find(a)] = find(b); }
};

}  // namespace

std::string unit_name(const Track& track, std::int64_t line, Unit unit) {
  if (unit == Unit::kTrack || line == kNoLine) return track.name;
  return track.name + ":" + std::to_string(line);
}

AdjustResult adjust(const std::vector<Track>& tracks, const std::vector<Crossing>& xs, const AdjustOptions& opt) {
  if (xs.empty()) throw std::invalid_argument("adjust: no crossings to adjust");
  const bool drift = opt.model == Model::kBiasDrift;
  AdjustResult res;

  // Units (bias parameters) that appear in a crossing.
  std::map<UnitKey, std::size_t> units;
  auto key_of = [&](const Crossing& c, int k) {
    return UnitKey{c.track[k], opt.unit == Unit::kTrack ? kNoLine : c.line[k]};
  };
  for (const auto& c : xs) {
    for (int k = 0; k < 2; ++k) units.emplace(key_of(c, k), 0);
  }
  std::size_t nb = 0;
  for (auto& [k, idx] : units) idx = nb++;
  // Missions (drift parameters).
  std::map<std::string, std::size_t> missions;
  std::vector<double> t_sum;
  std::vector<std::size_t> t_count;
  if (drift) {
    for (const auto& c : xs) {
      for (int k = 0; k < 2; ++k) {
        const Track& t = tracks[c.track[k]];
        if (!t.has_time()) throw std::invalid_argument("adjust: bias+drift needs times; track '" + t.name + "' has none");
        const auto [it, added] = missions.emplace(mission_of(t), missions.size());
        if (added) {
          t_sum.push_back(0);
          t_count.push_back(0);
        }
        t_sum[it->second] += static_cast<double>(c.t_ns[k]) * 1e-9;
        ++t_count[it->second];
      }
    }
  }
  const std::size_t nd = missions.size();
  std::vector<std::int64_t> t_ref(nd);
  for (std::size_t m = 0; m < nd; ++m) {
    t_ref[m] = static_cast<std::int64_t>(std::llround(t_sum[m] / static_cast<double>(t_count[m]) * 1e9));
  }
  const std::size_t n = nb + nd;
  if (n > kMaxParameters) {
    throw std::invalid_argument("adjust: " + std::to_string(n) + " parameters (more than " +
                                std::to_string(kMaxParameters) + "); adjust per track instead of per line");
  }

  // Fixed units (ties).
  std::vector<char> fixed(nb, 0);
  std::vector<double> fixed_value(nb, 0.0);
  for (const auto& [name, value] : opt.fixed_bias_mgal) {
    bool found = false;
    for (const auto& [k, idx] : units) {
      if (unit_name(tracks[k.track], k.line, opt.unit) == name) {
        fixed[idx] = 1;
        fixed_value[idx] = value;
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("adjust: fixed unit '" + name + "' has no crossing (or does not exist)");
  }

  // Observation rows.
  struct Row {
    std::size_t u[2];
    std::size_t m[2];
    double tau[2];
    double y;
  };
  std::vector<Row> rows;
  rows.reserve(xs.size());
  Dsu dsu(nb);
  for (const auto& c : xs) {
    Row r{};
    for (int k = 0; k < 2; ++k) {
      r.u[k] = units.at(key_of(c, k));
      if (drift) {
        r.m[k] = missions.at(mission_of(tracks[c.track[k]]));
        r.tau[k] = static_cast<double>(c.t_ns[k] - t_ref[r.m[k]]) / kNsPerDay;
      }
    }
    r.y = -c.coe;
    dsu.join(r.u[0], r.u[1]);
    rows.push_back(r);
  }
  // Datum groups: connected units without a fixed one get Σ b = 0.
  std::map<std::size_t, std::vector<std::size_t>> groups;
  for (std::size_t u = 0; u < nb; ++u) groups[dsu.find(u)].push_back(u);
  std::vector<std::uint32_t> track_of(nb);
  for (const auto& [k, idx] : units) track_of[idx] = k.track;
  auto is_datum = [&](std::size_t u) {
    return std::find(opt.datum_tracks.begin(), opt.datum_tracks.end(), track_of[u]) != opt.datum_tracks.end();
  };
  std::vector<std::vector<std::size_t>> free_groups;  // all units of the group
  std::vector<std::vector<std::size_t>> datum_of;     // the units the group's Σ b = 0 runs over
  for (auto& [root, members] : groups) {
    const bool has_fixed = std::any_of(members.begin(), members.end(), [&](std::size_t u) { return fixed[u] != 0; });
    if (has_fixed) continue;
    free_groups.push_back(members);
    std::vector<std::size_t> d;
    for (std::size_t u : members) {
      if (is_datum(u)) d.push_back(u);
    }
    datum_of.push_back(d.empty() ? members : d);
  }

  std::vector<char> drift_fixed(nd, 0);
  for (std::uint32_t ti : opt.datum_tracks) {
    if (drift && ti < tracks.size()) {
      const auto it = missions.find(mission_of(tracks[ti]));
      if (it != missions.end()) drift_fixed[it->second] = 1;
    }
  }
  // Parameter vector x: biases (fixed ones kept, with a hard row) then drifts.
  auto predict = [&](const Row& r, const Eigen::VectorXd& x) {
    double p = x[static_cast<Eigen::Index>(r.u[0])] - x[static_cast<Eigen::Index>(r.u[1])];
    if (drift) p += x[static_cast<Eigen::Index>(nb + r.m[0])] * r.tau[0] - x[static_cast<Eigen::Index>(nb + r.m[1])] * r.tau[1];
    return p;
  };
  std::vector<double> w(rows.size(), 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  Eigen::MatrixXd N;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  int it = 0;
  for (; it < std::max(1, opt.max_iterations); ++it) {
    N = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      Eigen::Index idx[4];
      double a[4];
      int na = 0;
      idx[na] = static_cast<Eigen::Index>(r.u[0]);
      a[na++] = 1.0;
      idx[na] = static_cast<Eigen::Index>(r.u[1]);
      a[na++] = -1.0;
      if (drift) {
        idx[na] = static_cast<Eigen::Index>(nb + r.m[0]);
        a[na++] = r.tau[0];
        idx[na] = static_cast<Eigen::Index>(nb + r.m[1]);
        a[na++] = -r.tau[1];
      }
      for (int p = 0; p < na; ++p) {
        rhs[idx[p]] += w[i] * a[p] * r.y;
        for (int q = 0; q < na; ++q) N(idx[p], idx[q]) += w[i] * a[p] * a[q];
      }
    }
    // Fixed units: their value moves to the right-hand side; row and column become the identity's.
    for (std::size_t u = 0; u < nb; ++u) {
      if (!fixed[u]) continue;
      const auto iu = static_cast<Eigen::Index>(u);
      rhs -= N.col(iu) * fixed_value[u];
      N.row(iu).setZero();
      N.col(iu).setZero();
      N(iu, iu) = 1.0;
      rhs[iu] = fixed_value[u];
    }
    for (const auto& g : datum_of) {  // the penalty (Σ_datum b)²: it constrains only the group's common offset
      for (std::size_t p : g) {
        for (std::size_t q : g) N(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(q)) += 1.0;
      }
    }
    // Missions of datum tracks are the reference in time too: their drift is held at 0.
    for (std::size_t m = 0; m < nd; ++m) {
      if (!drift_fixed[m]) continue;
      const auto im = static_cast<Eigen::Index>(nb + m);
      N.row(im).setZero();
      N.col(im).setZero();
      N(im, im) = 1.0;
      rhs[im] = 0.0;
    }
    ldlt.compute(N);
    if (ldlt.info() != Eigen::Success) throw std::runtime_error("adjust: the normal equations could not be factored");
    // Rank check: a pivot tiny against the largest means a parameter the crossings cannot observe.
    const Eigen::VectorXd d = ldlt.vectorD().cwiseAbs();
    const double dmax = d.maxCoeff();
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (d[i] <= 1e-11 * dmax) {
        throw std::invalid_argument(
            "adjust: the crossings cannot separate all corrections (singular normal equations); with "
            "bias+drift each mission needs crossings spread in time, or use --adjust bias");
      }
    }
    const Eigen::VectorXd xn = ldlt.solve(rhs);
    const double change = (xn - x).cwiseAbs().maxCoeff();
    x = xn;
    if (opt.huber_k <= 0) break;
    // Huber weights from the residuals.
    std::vector<double> absr(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) absr[i] = std::fabs(predict(rows[i], x) - rows[i].y);
    std::vector<double> tmp = absr;
    std::nth_element(tmp.begin(), tmp.begin() + static_cast<std::ptrdiff_t>(tmp.size() / 2), tmp.end());
    const double sigma = std::max(1.4826 * tmp[tmp.size() / 2], 1e-6);
    const double k = opt.huber_k * sigma;
    for (std::size_t i = 0; i < rows.size(); ++i) w[i] = absr[i] <= k ? 1.0 : k / absr[i];
    if (it > 0 && change < 1e-6) break;
  }
  res.iterations = it + 1;

  // Covariance: N⁻¹ with the datum penalty's contribution removed (constrained covariance), scaled by σ0².
  Eigen::MatrixXd C = ldlt.solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
  // (N + g gᵀ)⁻¹ = C_constrained + n nᵀ / (gᵀn)², n = the group's all-ones null vector, gᵀn = datum units.
  for (std::size_t gi = 0; gi < free_groups.size(); ++gi) {
    const auto& g = free_groups[gi];
    const double k2 = static_cast<double>(datum_of[gi].size()) * static_cast<double>(datum_of[gi].size());
    for (std::size_t p : g) {
      for (std::size_t q : g) C(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(q)) -= 1.0 / k2;
    }
  }
  double ss = 0, sw = 0, s_before = 0, s_after = 0;
  res.coe_after.resize(xs.size());
  res.weight = w;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double resid = predict(rows[i], x) - rows[i].y;  // = corrected COE
    res.coe_after[i] = resid;
    ss += w[i] * resid * resid;
    sw += w[i];
    s_before += xs[i].coe * xs[i].coe;
    s_after += resid * resid;
    if (w[i] < 0.5) ++res.downweighted;
  }
  std::size_t n_free = n;
  for (std::size_t u = 0; u < nb; ++u) n_free -= fixed[u] ? 1 : 0;
  for (std::size_t m = 0; m < nd; ++m) n_free -= drift_fixed[m] ? 1 : 0;
  const double dof = static_cast<double>(rows.size()) - static_cast<double>(n_free) + static_cast<double>(free_groups.size());
  res.sigma0 = dof > 0 ? std::sqrt(ss / dof) : std::nan("");
  (void)sw;
  res.coe_rms_before = std::sqrt(s_before / static_cast<double>(xs.size()));
  res.coe_rms_after = std::sqrt(s_after / static_cast<double>(xs.size()));
  const double s0 = std::isfinite(res.sigma0) ? res.sigma0 : 0.0;

  std::vector<std::uint64_t> count(nb, 0);
  for (const auto& r : rows) {
    ++count[r.u[0]];
    if (r.u[1] != r.u[0]) ++count[r.u[1]];
  }
  for (const auto& [k, idx] : units) {
    Correction c;
    c.track = k.track;
    c.line = k.line;
    c.unit = unit_name(tracks[k.track], k.line, opt.unit);
    c.bias_mgal = x[static_cast<Eigen::Index>(idx)];
    const double var = fixed[idx] ? 0.0 : C(static_cast<Eigen::Index>(idx), static_cast<Eigen::Index>(idx));
    c.bias_sigma_mgal = s0 * std::sqrt(std::max(0.0, var));
    c.crossings = count[idx];
    res.biases.push_back(c);
  }
  for (const auto& [name, m] : missions) {
    DriftCorrection d;
    d.mission = name;
    d.t_ref_ns = t_ref[m];
    d.drift_mgal_per_day = x[static_cast<Eigen::Index>(nb + m)];
    d.drift_sigma_mgal_per_day =
        drift_fixed[m] ? 0.0 : s0 * std::sqrt(std::max(0.0, C(static_cast<Eigen::Index>(nb + m), static_cast<Eigen::Index>(nb + m))));
    res.drifts.push_back(d);
  }
  // Units of the tracks that no crossing reached.
  for (std::uint32_t ti = 0; ti < tracks.size(); ++ti) {
    const Track& t = tracks[ti];
    std::int64_t last = kNoLine - 1;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::int64_t l = opt.unit == Unit::kTrack ? kNoLine : t.line_at(i);
      if (l == last) continue;
      last = l;
      if (units.count(UnitKey{ti, l}) == 0) {
        const std::string nm = unit_name(t, l, opt.unit);
        if (std::find(res.unobservable.begin(), res.unobservable.end(), nm) == res.unobservable.end()) {
          res.unobservable.push_back(nm);
        }
      }
    }
  }
  return res;
}

CorrectionModel::CorrectionModel(const std::vector<Track>& tracks, const AdjustResult& result, const AdjustOptions& options)
    : tracks_(&tracks), result_(&result), unit_(options.unit), bias_index_(tracks.size()), drift_index_(tracks.size(), -1) {
  for (std::size_t i = 0; i < result.biases.size(); ++i) {
    bias_index_[result.biases[i].track].emplace_back(result.biases[i].line, i);
  }
  for (std::uint32_t ti = 0; ti < tracks.size(); ++ti) {
    const std::string m = tracks[ti].mission.empty() ? tracks[ti].name : tracks[ti].mission;
    for (std::size_t d = 0; d < result.drifts.size(); ++d) {
      if (result.drifts[d].mission == m) drift_index_[ti] = static_cast<int>(d);
    }
  }
}

namespace {
const Correction* find_bias(const std::vector<std::pair<std::int64_t, std::size_t>>& idx, const AdjustResult& r,
                            std::int64_t line) {
  for (const auto& [l, i] : idx) {
    if (l == line) return &r.biases[i];
  }
  return nullptr;
}
}  // namespace

double CorrectionModel::at(std::uint32_t track, std::size_t record) const {
  const Track& t = (*tracks_)[track];
  const std::int64_t line = unit_ == Unit::kTrack ? kNoLine : t.line_at(record);
  const Correction* b = find_bias(bias_index_[track], *result_, line);
  if (b == nullptr) return std::nan("");  // a unit no crossing reached: not corrected
  double c = b->bias_mgal;
  const int d = drift_index_[track];
  if (d >= 0 && t.has_time()) {
    c += result_->drifts[static_cast<std::size_t>(d)].drift_mgal_per_day *
         static_cast<double>(t.t_ns[record] - result_->drifts[static_cast<std::size_t>(d)].t_ref_ns) / kNsPerDay;
  }
  return c;
}

double CorrectionModel::sigma_at(std::uint32_t track, std::size_t record) const {
  const Track& t = (*tracks_)[track];
  const std::int64_t line = unit_ == Unit::kTrack ? kNoLine : t.line_at(record);
  const Correction* b = find_bias(bias_index_[track], *result_, line);
  if (b == nullptr) return std::nan("");
  double v = b->bias_sigma_mgal * b->bias_sigma_mgal;
  const int d = drift_index_[track];
  if (d >= 0 && t.has_time()) {
    const auto& dr = result_->drifts[static_cast<std::size_t>(d)];
    const double tau = static_cast<double>(t.t_ns[record] - dr.t_ref_ns) / kNsPerDay;
    v += tau * tau * dr.drift_sigma_mgal_per_day * dr.drift_sigma_mgal_per_day;  // (bias–drift covariance left out)
  }
  return std::sqrt(v);
}

}  // namespace auvgrav::crossovers
