// auvgrav::crossovers: detection geometry and conventions against closed-form cases, and the adjustment
// against known biases and drifts.

#include "auvgrav/crossovers/crossovers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace xo = auvgrav::crossovers;

namespace {

constexpr std::int64_t kT0 = 1767225600LL * 1000000000LL;  // 2026-01-01T00:00:00Z

// A straight track from (lon0, lat0) to (lon1, lat1), n records, 1 s apart from t0_s, value f(lon, lat).
template <class F>
xo::Track line_track(std::string name, double lon0, double lat0, double lon1, double lat1, int n, double t0_s, F f,
                     std::int64_t line = xo::kNoLine) {
  xo::Track t;
  t.name = std::move(name);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    double lon = lon0 + s * (lon1 - lon0);
    const double lat = lat0 + s * (lat1 - lat0);
    t.value.push_back(f(lon, lat));
    if (lon >= 180.0) lon -= 360.0;
    t.lon_deg.push_back(lon);
    t.lat_deg.push_back(lat);
    t.t_ns.push_back(kT0 + static_cast<std::int64_t>((t0_s + i) * 1e9));
    t.line_id.push_back(line);
  }
  return t;
}

void append(xo::Track& a, const xo::Track& b) {
  a.lon_deg.insert(a.lon_deg.end(), b.lon_deg.begin(), b.lon_deg.end());
  a.lat_deg.insert(a.lat_deg.end(), b.lat_deg.begin(), b.lat_deg.end());
  a.t_ns.insert(a.t_ns.end(), b.t_ns.begin(), b.t_ns.end());
  a.value.insert(a.value.end(), b.value.begin(), b.value.end());
  a.line_id.insert(a.line_id.end(), b.line_id.begin(), b.line_id.end());
}

}  // namespace

TEST(Crossovers, TwoLinesCrossWhereGeometrySays) {
  // East-going line along lat 10 (value 100 + 1000·lon), north-going line along lon 0.00123 (value 50).
  auto a = line_track("a", -0.01, 10.0, 0.01, 10.0, 201, 0, [](double lon, double) { return 100 + 1000 * lon; });
  auto b = line_track("b", 0.00123, 9.99, 0.00123, 10.01, 201, 1000, [](double, double) { return 50.0; });
  const auto xs = xo::find_crossings({a, b}, {});
  ASSERT_EQ(xs.size(), 1u);
  const auto& c = xs[0];
  EXPECT_EQ(c.track[0], 0u);
  EXPECT_EQ(c.track[1], 1u);
  EXPECT_NEAR(c.lon_deg, 0.00123, 1e-12);
  EXPECT_NEAR(c.lat_deg, 10.0, 1e-12);
  // Track a: record spacing 1e-4°: crossing at fractional record (0.00123 + 0.01) / 1e-4 = 112.3.
  EXPECT_NEAR(c.node[0], 112.3, 1e-8);
  EXPECT_NEAR(c.node[1], 100.0, 1e-8);
  EXPECT_NEAR(static_cast<double>(c.t_ns[0] - kT0) * 1e-9, 112.3, 1e-6);
  EXPECT_NEAR(static_cast<double>(c.t_ns[1] - kT0) * 1e-9, 1100.0, 1e-6);
  EXPECT_NEAR(c.heading_deg[0], 90.0, 1e-3);
  EXPECT_NEAR(std::fmod(c.heading_deg[1] + 180.0, 360.0) - 180.0, 0.0, 1e-9);
  // Speed: 1e-4° of longitude at lat 10 on the 6371008.7714 m sphere per second.
  EXPECT_NEAR(c.speed_mps[0], 6371008.7714 * 1e-4 * M_PI / 180 * std::cos(10 * M_PI / 180), 1e-3);
  EXPECT_NEAR(c.speed_mps[1], 6371008.7714 * 1e-4 * M_PI / 180, 1e-3);
  EXPECT_NEAR(c.value[0], 100 + 1.23, 1e-9);
  EXPECT_NEAR(c.value[1], 50.0, 1e-12);
  EXPECT_NEAR(c.coe, 51.23, 1e-9);  // track 1 − track 2
  EXPECT_NEAR(c.mean, 0.5 * (101.23 + 50.0), 1e-9);
  EXPECT_NEAR(c.dist_m[0], 112.3 * 6371008.7714 * 1e-4 * M_PI / 180 * std::cos(10 * M_PI / 180), 0.01);
}

TEST(Crossovers, DatelineIsNotAWall) {
  // Across ±180°: a: 179.99 → 180.01 (written −179.99) along lat −20; b: along lon 180.002 (−179.998).
  auto a = line_track("a", 179.99, -20.0, 180.01, -20.0, 201, 0, [](double lon, double) { return lon; });
  auto b = line_track("b", 180.002, -20.01, 180.002, -19.99, 201, 500, [](double, double) { return 180.0; });
  const auto xs = xo::find_crossings({a, b}, {});
  ASSERT_EQ(xs.size(), 1u);
  EXPECT_NEAR(xs[0].lon_deg, -179.998, 1e-9);
  EXPECT_NEAR(xs[0].lat_deg, -20.0, 1e-9);
  EXPECT_NEAR(xs[0].coe, 0.002, 1e-9);  // value a (unwrapped lon 180.002) − 180
}

TEST(Crossovers, GridCountsInternalAndExternal) {
  // 5 east-west lines and 4 north-south lines: 20 crossings, as external (two tracks) or internal (one).
  auto field = [](double lon, double lat) { return 10 * std::sin(lon * 300) + 7 * std::cos(lat * 200); };
  xo::Track ew, ns;
  double t = 0;
  for (int i = 0; i < 5; ++i) {
    const double lat = 45.0 + 0.002 * i;
    const bool east = i % 2 == 0;
    auto l = line_track("ew", east ? -0.001 : 0.011, lat, east ? 0.011 : -0.001, lat, 400, t, field, i);
    t += 500;
    if (i == 0) ew = l; else append(ew, l);
  }
  for (int j = 0; j < 4; ++j) {
    const double lon = 0.0025 * (3 - j) + 0.001;  // east to west, starting south next to ew's end
    const bool north = j % 2 == 1;
    auto l = line_track("ns", lon, north ? 44.999 : 45.009, lon, north ? 45.009 : 44.999, 300, t, field, 10 + j);
    t += 500;
    if (j == 0) ns = l; else append(ns, l);
  }
  ew.name = "ew";
  ns.name = "ns";
  xo::DetectOptions ext;
  ext.kind = xo::Kind::kExternal;
  const auto xe = xo::find_crossings({ew, ns}, ext);
  EXPECT_EQ(xe.size(), 20u);
  xo::DetectOptions in;
  in.kind = xo::Kind::kInternal;
  EXPECT_EQ(xo::find_crossings({ew, ns}, in).size(), 0u);  // the connecting legs are the lines' ends: no crossing
  xo::Track both = ew;
  append(both, ns);
  both.name = "both";
  const auto xi = xo::find_crossings({both}, in);
  // The connecting legs run along the box's edges: only the 20 grid crossings.
  ASSERT_EQ(xi.size(), 20u);
  std::size_t grid = 0;
  for (const auto& c : xi) grid += ((c.line[0] < 10) != (c.line[1] < 10)) ? 1 : 0;
  EXPECT_EQ(grid, 20u);
  // The field is smooth and the same for both: |COE| is the linear interpolation error only (< 0.05 mGal
  // for this field's curvature over 3e-5° records).
  for (const auto& c : xe) EXPECT_LT(std::fabs(c.coe), 0.05);
}

TEST(Crossovers, GapRefusesLongSegments) {
  auto a = line_track("a", -0.01, 10.0, 0.01, 10.0, 3, 0, [](double, double) { return 1.0; });  // 1.1 km records
  auto b = line_track("b", 0.001, 9.99, 0.001, 10.01, 201, 100, [](double, double) { return 0.0; });
  xo::DetectOptions o;
  EXPECT_EQ(xo::find_crossings({a, b}, o).size(), 1u);
  o.max_gap_m = 500;  // the crossing is ~0.1 km from a's middle record and ~1 km from its last
  xo::DetectStats st;
  EXPECT_EQ(xo::find_crossings({a, b}, o, &st).size(), 0u);
  EXPECT_EQ(st.dropped_gap, 1u);
  o.max_gap_m = 1200;
  EXPECT_EQ(xo::find_crossings({a, b}, o).size(), 1u);
}

TEST(Crossovers, MissingValuesUseTheNextValidRecords) {
  auto a = line_track("a", -0.01, 10.0, 0.01, 10.0, 201, 0, [](double lon, double) { return 1000 * lon; });
  // Record 112 and 113 (either side of the crossing at 112.3) have no value: the interpolation uses 111, 114.
  a.value[112] = std::nan("");
  a.value[113] = std::nan("");
  auto b = line_track("b", 0.00123, 9.99, 0.00123, 10.01, 201, 1000, [](double, double) { return 0.0; });
  const auto xs = xo::find_crossings({a, b}, {});
  ASSERT_EQ(xs.size(), 1u);
  EXPECT_NEAR(xs[0].value[0], 1.23, 1e-9);  // linear field: exact from any two bracketing points
}

TEST(Crossovers, AkimaIsExactOnLinesAndCloseOnSmoothData) {
  const double x[6] = {0, 1, 2, 3, 4, 5};
  double y[6];
  for (int i = 0; i < 6; ++i) y[i] = 3 - 2 * x[i];
  EXPECT_NEAR(xo::interpolate(x, y, 6, 2.4, xo::Interp::kAkima), 3 - 4.8, 1e-12);
  for (int i = 0; i < 6; ++i) y[i] = std::sin(0.3 * x[i]);
  // Akima's error on sin(0.3x) with unit spacing is far below linear's (0.3²/8 ≈ 0.011 × |sin|).
  const double ua = xo::interpolate(x, y, 6, 2.5, xo::Interp::kAkima);
  const double ul = xo::interpolate(x, y, 6, 2.5, xo::Interp::kLinear);
  EXPECT_NEAR(ua, std::sin(0.75), 2e-3);
  EXPECT_GT(std::fabs(ul - std::sin(0.75)), 5e-3);
}

TEST(Crossovers, RefusesBadTracks) {
  auto a = line_track("a", 0, 0, 0.01, 0, 10, 0, [](double, double) { return 0.0; });
  a.lat_deg[3] = 91;
  EXPECT_THROW(xo::find_crossings({a}, {}), std::invalid_argument);
  a.lat_deg[3] = 0;
  a.t_ns[5] = a.t_ns[4] - 1;
  EXPECT_THROW(xo::find_crossings({a}, {}), std::invalid_argument);
}

namespace {

// A grid survey of one mission: ew lines (ids 0..) and ns cross lines (ids 100..), each line with its own
// bias and the mission a drift; values = field + bias(line) + drift·t + noise.
struct Survey {
  std::vector<xo::Track> tracks;
  std::map<std::string, double> bias;  // unit name → true bias
};

Survey make_survey(const std::vector<double>& line_bias, double drift_mgal_per_day, double noise, unsigned seed, bool blunder) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  auto field = [](double lon, double lat) { return 20 * std::sin(lon * 500) * std::cos(lat * 400); };
  Survey s;
  xo::Track t;
  t.name = "m";
  double time = 0;
  const int n_ew = 6, n_ns = 6;
  for (int i = 0; i < n_ew + n_ns; ++i) {
    const bool ew = i < n_ew;
    const int k = ew ? i : i - n_ew;
    const std::int64_t id = ew ? k : 100 + k;
    const double b = line_bias[static_cast<std::size_t>(i)];
    // Boustrophedon: the connecting legs run outside the box of the lines they join.
    const bool fwd = k % 2 == 0;
    xo::Track l = ew ? line_track("m", fwd ? -0.001 : 0.011, 45.0 + 0.002 * k, fwd ? 0.011 : -0.001, 45.0 + 0.002 * k, 600, time, field, id)
                     : line_track("m", 0.002 * k, fwd ? 45.011 : 44.999, 0.002 * k, fwd ? 44.999 : 45.011, 600, time, field, id);
    for (std::size_t r = 0; r < l.size(); ++r) {
      const double tday = static_cast<double>(l.t_ns[r] - kT0) / 86400e9;
      l.value[r] += b + drift_mgal_per_day * tday + noise * g(rng);
    }
    if (blunder && i == 2) l.value[300] += 80;  // one spike on line 2
    time += 3600;
    if (i == 0) t = l; else append(t, l);
    s.bias["m:" + std::to_string(id)] = b;
  }
  t.name = "m";
  s.tracks.push_back(t);
  return s;
}

}  // namespace

TEST(CrossoverAdjust, RecoversLineBiasesWithTheSumZeroDatum) {
  const std::vector<double> b = {3, -1, 0.5, 2, -4, 1, -2, 0, 1.5, -0.5, 2.5, -3};
  Survey s = make_survey(b, 0.0, 0.0, 1, false);
  xo::DetectOptions d;
  d.kind = xo::Kind::kInternal;
  const auto xs = xo::find_crossings(s.tracks, d);
  ASSERT_EQ(xs.size(), 36u + 0u) << "6 × 6 grid crossings (the connecting legs run outside the box)";
  xo::AdjustOptions a;
  a.model = xo::Model::kBias;
  a.huber_k = 0;
  const auto r = xo::adjust(s.tracks, xs, a);
  double mean_true = 0;
  for (double v : b) mean_true += v / static_cast<double>(b.size());
  ASSERT_EQ(r.biases.size(), 12u);
  double sum = 0;
  for (const auto& c : r.biases) {
    // Correction = −(true bias − mean bias): the datum is Σ corrections = 0.
    EXPECT_NEAR(c.bias_mgal, -(s.bias.at(c.unit) - mean_true), 0.02) << c.unit;
    sum += c.bias_mgal;
  }
  EXPECT_NEAR(sum, 0.0, 1e-9);
  EXPECT_GT(r.coe_rms_before, 1.0);
  EXPECT_LT(r.coe_rms_after, 0.02);
}

TEST(CrossoverAdjust, DriftAndSigmaAndBlunder) {
  const std::vector<double> b(12, 0.0);
  Survey s = make_survey(b, 2.0, 0.05, 7, true);  // 2 mGal/day over 12 h of lines, 0.05 mGal noise, one blunder
  xo::DetectOptions d;
  d.kind = xo::Kind::kInternal;
  const auto xs = xo::find_crossings(s.tracks, d);
  xo::AdjustOptions a;
  a.model = xo::Model::kBiasDrift;
  a.unit = xo::Unit::kTrack;  // one bias (datum-fixed) + the drift
  const auto r = xo::adjust(s.tracks, xs, a);
  ASSERT_EQ(r.drifts.size(), 1u);
  // The correction removes the drift: −2 mGal/day, within 3σ and σ itself plausible (> 0, < 0.5).
  EXPECT_NEAR(r.drifts[0].drift_mgal_per_day, -2.0, 3 * r.drifts[0].drift_sigma_mgal_per_day + 1e-3);
  EXPECT_GT(r.drifts[0].drift_sigma_mgal_per_day, 0.0);
  EXPECT_LT(r.drifts[0].drift_sigma_mgal_per_day, 0.5);
  EXPECT_GE(r.downweighted, 0u);
  // σ0 is the crossing noise: √2 × 0.05 × (linear-interpolation averaging ≈ 1), to within a factor 2.
  EXPECT_GT(r.sigma0, 0.03);
  EXPECT_LT(r.sigma0, 0.15);
  // Plain least squares on the same data with the blunder is pulled further from −2 than the robust fit.
  xo::AdjustOptions plain = a;
  plain.huber_k = 0;
  const auto rp = xo::adjust(s.tracks, xs, plain);
  EXPECT_LE(std::fabs(r.drifts[0].drift_mgal_per_day + 2.0), std::fabs(rp.drifts[0].drift_mgal_per_day + 2.0) + 1e-6);
}

TEST(CrossoverAdjust, FixedUnitIsTheDatum) {
  const std::vector<double> b = {3, -1, 0.5, 2, -4, 1, -2, 0, 1.5, -0.5, 2.5, -3};
  Survey s = make_survey(b, 0.0, 0.0, 1, false);
  xo::DetectOptions d;
  d.kind = xo::Kind::kInternal;
  const auto xs = xo::find_crossings(s.tracks, d);
  xo::AdjustOptions a;
  a.huber_k = 0;
  a.fixed_bias_mgal = {{"m:0", -3.0}};  // line 0's true correction is −3
  const auto r = xo::adjust(s.tracks, xs, a);
  for (const auto& c : r.biases) EXPECT_NEAR(c.bias_mgal, -s.bias.at(c.unit), 0.02) << c.unit;
  a.fixed_bias_mgal = {{"nope", 0.0}};
  EXPECT_THROW(xo::adjust(s.tracks, xs, a), std::invalid_argument);
}
