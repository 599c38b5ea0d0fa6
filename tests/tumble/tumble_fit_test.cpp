// The tumble fit on synthetic static positions made from a known error model (models/triax_alignment.hpp),
// its refusals, and the IIR settling time.

#include "auvgrav/tumble/tumble_fit.hpp"

#include "auvgrav/models/normal_gravity.hpp"
#include "auvgrav/models/triax_alignment.hpp"
#include "auvgrav/models/tide.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace {

using namespace auvgrav;

constexpr double kLat = 47.674, kLon = -122.121;
constexpr std::int64_t kT0 = 1781244000LL * 1000000000LL;  // 2026-06-12T06:00:00Z

models::TriaxErrorModel<double> truth_model() {
  models::TriaxErrorModel<double> m;
  m.bias_mps2 = {2e-4, -1.5e-4, 8e-5};
  m.scale = {5e-6, -3e-6, 2e-6};
  m.alpha = {40e-6, -25e-6, 30e-6};
  return m;
}

// Static positions from the model: up directions of the default design, rotated by an unknown small
// rotation (the table is not aligned with the triax), two temperatures, linear drift, noise σ per axis.
std::vector<tumble::StaticPosition> make_positions(const std::vector<models::TumblePosition>& design, double noise,
                                                   std::uint64_t seed, const std::array<double, 3>& c,
                                                   const std::array<double, 3>& r) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const auto m = truth_model();
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<tumble::StaticPosition> out;
  std::int64_t t = kT0;
  for (double temp : {25.0, 5.0}) {
    for (const auto& p : design) {
      t += 330LL * 1000000000LL;
      const double gref = models::NormalGravity::WGS84().gamma_mps2(kLat, models::EllipsoidalHeight(0.0)) +
                          models::longman_tide(t, kLat, kLon, 0.0).total_mps2;
      const Eigen::Vector3d f = q * p.up * gref;
      Eigen::Vector3d raw = m.raw_from_true(f);
      const double dt_day = static_cast<double>(t - kT0) / 86400e9;
      for (int i = 0; i < 3; ++i) raw[i] += c[i] * (temp - 15.0) + r[i] * dt_day + noise * g(rng);
      tumble::StaticPosition sp;
      sp.t_start_ns = t - 100000000000LL;
      sp.t_end_ns = t + 100000000000LL;
      sp.t_mean_ns = t;
      sp.mean_mps2 = raw;
      sp.sigma_mps2 = Eigen::Vector3d::Constant(noise > 0 ? noise : 1e-9);
      sp.temp_degC = temp;
      sp.n_samples = 200;
      out.push_back(sp);
    }
  }
  return out;
}

tumble::TumbleFitOptions options() {
  tumble::TumbleFitOptions o;
  o.site.lat_deg = kLat;
  o.site.lon_deg = kLon;
  o.t_ref_degC = 15.0;
  o.t0_ns = kT0;
  return o;
}

TEST(TumbleFit, RecoversTheModelFromTheDefaultDesign) {
  const std::array<double, 3> c = {5e-6, 5e-6, 1e-5}, r = {5e-6, -4e-6, 8e-6};
  const auto pos = make_positions(models::default_tumble_positions(), 1e-8, 1, c, r);
  const auto cal = tumble::fit_tumble(pos, options());
  const auto m = truth_model();
  EXPECT_EQ(cal.n_positions, 48);
  EXPECT_EQ(cal.n_directions, 18);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(cal.model.bias_mps2[i], m.bias_mps2[i], 5e-8) << i;  // 5 µGal
    EXPECT_NEAR(cal.model.scale[i], m.scale[i], 1e-8) << i;          // 0.01 ppm
    EXPECT_NEAR(cal.model.alpha[i], m.alpha[i], 2e-8) << i;          // 0.02 µrad
    EXPECT_NEAR(cal.thermal_mps2_per_K[i], c[i], 5e-9) << i;
    // The drift rate is partly collinear with the thermal term (the 5 °C run follows the 25 °C one): within
    // 4 of its own σ, and that σ well under the prior's 1e-5.
    const double sr = std::sqrt(cal.covariance(12 + i, 12 + i));
    EXPECT_NEAR(cal.drift_mps2_per_day[i], r[i], 4 * sr) << i;
    EXPECT_LT(sr, 1e-6) << i;
    // σ consistent with the 1e-8 m/s² noise: of that order, not zero, not huge.
    const double sb = std::sqrt(cal.covariance(i, i));
    EXPECT_GT(sb, 1e-10);
    EXPECT_LT(sb, 5e-8);
    EXPECT_EQ(cal.source[9 + i], "tumble");
  }
  // The corrected vector of every position has the reference length.
  for (std::size_t k = 0; k < pos.size(); ++k) EXPECT_LT(std::abs(cal.residuals_mps2[k]), 6e-8);
  // A⁻¹ = K; A·K = I.
  EXPECT_LT((cal.alignment_matrix() * cal.model.sensitivity() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(TumbleFit, RobustToOneBadPosition) {
  auto pos = make_positions(models::default_tumble_positions(), 1e-8, 2, {0, 0, 0}, {0, 0, 0});
  pos[10].mean_mps2.x() += 5e-4;  // 50 mGal: a bump during the dwell
  const auto cal = tumble::fit_tumble(pos, options());
  EXPECT_GE(cal.n_downweighted, 1);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(cal.model.bias_mps2[i], truth_model().bias_mps2[i], 3e-6) << i;
}

TEST(TumbleFit, ThermalFromThePriorAtOneTemperature) {
  auto pos = make_positions(models::default_tumble_positions(), 1e-8, 3, {0, 0, 0}, {0, 0, 0});
  for (auto& p : pos) p.temp_degC = 20.0;
  const auto cal = tumble::fit_tumble(pos, options());
  for (int i = 0; i < 3; ++i) EXPECT_NE(cal.source[9 + i].find("prior"), std::string::npos) << cal.source[9 + i];
  // The bias at another temperature carries the prior's thermal σ (2 mGal/K × 10 K = 20 mGal).
  // At least σ_c·10 K; at most 20 % more (the χ² scaling of the covariance, the drift prior's share).
  const double sb = cal.bias_sigma_mps2(0, kT0, 10.0);
  EXPECT_GE(sb, 0.99 * 2e-4);
  EXPECT_LE(sb, 1.2 * 2e-4);
}

TEST(TumbleFit, RefusesTooFewPositions) {
  auto pos = make_positions(models::default_tumble_positions(), 1e-8, 4, {0, 0, 0}, {0, 0, 0});
  pos.resize(8);
  try {
    tumble::fit_tumble(pos, options());
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8 static positions"), std::string::npos) << e.what();
  }
}

TEST(TumbleFit, RefusesAxisOnlyDirectionsNamingTheAngles) {
  // The 24 rotations of a cube: gravity only along ±X, ±Y, ±Z.
  std::vector<models::TumblePosition> faces;
  for (const auto& p : models::default_tumble_positions())
    if (p.up.cwiseAbs().maxCoeff() > 0.99) faces.push_back(p);
  const auto pos = make_positions(faces, 1e-8, 5, {0, 0, 0}, {0, 0, 0});
  ASSERT_GE(pos.size(), 9u);
  try {
    tumble::fit_tumble(pos, options());
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("only 6 distinct up directions"), std::string::npos) << w;
    EXPECT_NE(w.find("alpha_yx"), std::string::npos) << w;
    EXPECT_NE(w.find("alpha_zy"), std::string::npos) << w;
  }
}

TEST(TumbleFit, RefusesADegeneratePlanarDesign) {
  // Nine or more directions, but all in the X–Y plane: Z's bias, scale and the Z angles cannot be resolved.
  std::vector<models::TumblePosition> ring;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * 3.14159265358979 * k / 12;
    ring.push_back({Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), "ring"});
  }
  const auto pos = make_positions(ring, 1e-8, 6, {0, 0, 0}, {0, 0, 0});
  try {
    tumble::fit_tumble(pos, options());
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("cannot resolve"), std::string::npos) << w;
  }
}

TEST(TumbleFit, IirSettlingTime) {
  // 1 − y = e^{−x}(1 + x + x²/2 + x³/6 + x⁴/24) (the regularized upper incomplete gamma Q(5, x)) = 1e-10 at
  // x = 34.0838 (solved separately in Python by bisection of that sum); τ = 1/(2π·0.16) s → 33.90 s.
  EXPECT_NEAR(tumble::iir_settling_s(0.16, 1e-10), 34.0838 / (2 * 3.14159265358979 * 0.16), 0.01);
  EXPECT_THROW(tumble::iir_settling_s(0.0, 1e-10), std::invalid_argument);
}

}  // namespace
