// Tests for models/eotvos.hpp: the Eötvös correction, Coriolis/transport terms, SISG/RISG, the lever arm
// and Harlan's (1968) complete correction along a trajectory.
// External references:
//   - SEG published approximation E[mGal] = 7.503·V·cos φ·sin α + 0.004154·V², V in knots
//     (tests/data/reference/README.md; physics.md §2): 45° N, due east, 10 kn → 53.47 mGal.
//   - NOAA-NGS MATLAB calc_eotvos_full (S. Preaux 2009) output on 10 Hz GPS positions, as shipped with
//     DynamicGravitySystems/DGP tests/sample_data (tests/data/reference/eotvos/, Apache-2.0).
//   - WGS84 (NIMA TR8350.2): a = 6378137 m, b = 6356752.3142 m, ω_e = 7.292115e-5 rad/s.
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/eotvos.hpp"
#include "auvgrav/models/normal_gravity.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using auvgrav::kOmegaEarth_radps;
using auvgrav::mgal_from_mps2;
using auvgrav::rad_from_deg;
namespace m = auvgrav::models;

constexpr double kMpsPerKnot = 1852.0 / 3600.0;  // international knot, exact
constexpr double kA = 6378137.0;                 // WGS84 semi-major axis, m (TR8350.2)
constexpr double kB = 6356752.3142;              // WGS84 semi-minor axis, m (TR8350.2, 4 decimals)

// ---------------------------------------------------------------------------------------------
// SEG published formula
// ---------------------------------------------------------------------------------------------

// Accuracy of the published approximation relative to the full formula, mGal, V in knots:
//  - 7.503 is 2ω_e·(1852/3600)·1e5 = 7.50284 rounded to 4 digits: at most 0.0005·V (we allow that);
//  - 0.004154 is (1852/3600)²·1e5/R with a spherical R = 6371.1 km; the true radius of curvature in the
//    direction of travel lies between R_M(0°) = b²/a = 6335.4 km and c = a²/b = 6399.6 km, i.e. within
//    0.56 % of R, so the V² term errs by ≤ 0.0056·0.004154·V² = 2.3e-5·V² (we allow 3e-5·V²).
double approx_accuracy_mgal(double speed_kn) { return 0.0005 * speed_kn + 3.0e-5 * speed_kn * speed_kn; }

TEST(EotvosSeg, PublishedWorkedExample) {
  // SEG: 45° N, heading due east (90°), 10 kn → 53.47 mGal (printed to 0.01: ±0.005).
  const double published_mgal = 53.47;
  EXPECT_NEAR(m::eotvos_approx_mgal(45.0, 10.0, 90.0), published_mgal, 0.005);
  const double v_e = 10.0 * kMpsPerKnot;
  const double full_mgal = mgal_from_mps2(m::eotvos_mps2(45.0, 0.0, v_e, 0.0));
  EXPECT_NEAR(full_mgal, published_mgal, 0.005 + approx_accuracy_mgal(10.0));
}

TEST(EotvosSeg, FullFormulaAgreesWithinTheApproximationsAccuracy) {
  int checked = 0;
  for (double lat : {-60.0, 0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 89.0}) {
    for (double heading : {0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 300.0}) {
      for (double speed_kn : {0.5, 1.0, 5.0, 10.0, 20.0, 100.0}) {
        const double a = rad_from_deg(heading);
        const double v = speed_kn * kMpsPerKnot;
        const double full = mgal_from_mps2(m::eotvos_mps2(lat, 0.0, v * std::sin(a), v * std::cos(a)));
        const double approx = m::eotvos_approx_mgal(lat, speed_kn, heading);
        EXPECT_NEAR(full, approx, approx_accuracy_mgal(speed_kn))
            << "lat " << lat << " heading " << heading << " speed " << speed_kn << " kn";
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 8 * 8 * 6);
}

TEST(EotvosSeg, DifferenceDueToTheSphericalRadiusIsWhereExpected) {
  // Heading north at the equator only the V² term is left, and the true radius is R_M(0) = b²/a.
  // E_full − E_approx = V²·((1852/3600)²·1e5·a/b² − 0.004154) = +0.2334 mGal at 100 kn.
  // (b is printed to 0.1 mm: that changes the expectation by < 1e-7 mGal.)
  const double speed_kn = 100.0;
  const double v = speed_kn * kMpsPerKnot;
  const double expected = speed_kn * speed_kn * (kMpsPerKnot * kMpsPerKnot * 1e5 * kA / (kB * kB) - 0.004154);
  EXPECT_NEAR(expected, 0.2334, 0.0001);
  const double full = mgal_from_mps2(m::eotvos_mps2(0.0, 0.0, 0.0, v));
  EXPECT_NEAR(full - m::eotvos_approx_mgal(0.0, speed_kn, 0.0), expected, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Properties of E (style.md §9)
// ---------------------------------------------------------------------------------------------

TEST(EotvosProperties, ZeroAtRest) {
  for (double lat = -90.0; lat <= 90.0; lat += 7.5) {
    for (double h : {-6000.0, 0.0, 10000.0}) {
      EXPECT_EQ(m::eotvos_mps2(lat, h, 0.0, 0.0), 0.0) << lat << " " << h;
    }
  }
}

TEST(EotvosProperties, SymmetricInTheSignOfNorthVelocity) {
  for (double lat : {-80.0, -30.0, 0.0, 12.0, 45.0, 89.0}) {
    for (double v_e : {-7.0, 0.0, 2.5}) {
      for (double v_n : {0.3, 4.0, 250.0}) {
        EXPECT_EQ(m::eotvos_mps2(lat, -500.0, v_e, v_n), m::eotvos_mps2(lat, -500.0, v_e, -v_n));
      }
    }
  }
}

TEST(EotvosProperties, SlopeInEastVelocityAtRestIsTwiceEarthRateCosLat) {
  // ∂E/∂v_E at v = 0 is 2ω_e cos φ. E is quadratic in v_E, so a central difference is exact up to
  // rounding (E(±1 mm/s) ≈ 1.5e-7 m/s², ulp 3e-23): we allow 1e-12 relative.
  const double dv = 1e-3;
  for (double lat : {0.0, 20.0, 45.0, -60.0, 85.0}) {
    const double slope = (m::eotvos_mps2(lat, 0.0, dv, 0.0) - m::eotvos_mps2(lat, 0.0, -dv, 0.0)) / (2.0 * dv);
    const double expected = 2.0 * kOmegaEarth_radps * std::cos(rad_from_deg(lat));
    EXPECT_NEAR(slope, expected, 1e-12 * expected) << lat;
  }
  // physics.md §2: "≈ 14.6 mGal per m/s at the equator" (3 digits: ±0.05); exactly 2·7.292115e-5·1e5.
  const double slope_eq_mgal =
      mgal_from_mps2((m::eotvos_mps2(0.0, 0.0, dv, 0.0) - m::eotvos_mps2(0.0, 0.0, -dv, 0.0)) / (2.0 * dv));
  EXPECT_NEAR(slope_eq_mgal, 14.6, 0.05);
  EXPECT_NEAR(slope_eq_mgal, 14.58423, 1e-5);
}

TEST(EotvosProperties, IsotropicAtThePoles) {
  // At φ = ±90° cos φ = 0 and R_M = R_N = c = a²/b = 6399593.6258 m (TR8350.2 polar radius of curvature),
  // so E = v²/(c + h) whatever "east" means there. c is printed to 0.1 mm: 1e-11 relative.
  const double c = 6399593.6258;
  for (double lat : {90.0, -90.0}) {
    const double e_east = m::eotvos_mps2(lat, 0.0, 10.0, 0.0);
    const double e_north = m::eotvos_mps2(lat, 0.0, 0.0, 10.0);
    // cos(π/2) is 6e-17 in double, leaving a Coriolis residue 2ω·6e-17·10 m/s ≈ 1e-19 m/s².
    EXPECT_NEAR(e_east, e_north, 1e-18 + 1e-14 * e_north);
    EXPECT_NEAR(e_north, 100.0 / c, 1e-10 * e_north);
  }
}

TEST(EotvosProperties, UpComponentOfCoriolisTransportIsMinusEotvos) {
  for (double lat : {-75.0, -10.0, 0.0, 33.3, 60.0}) {
    for (double h : {-3000.0, 0.0, 2000.0}) {
      for (const Eigen::Vector3d& v : {Eigen::Vector3d(5.14, 0.0, 0.0), Eigen::Vector3d(-1.0, 2.0, 0.0),
                                       Eigen::Vector3d(0.0, -3.0, 0.5), Eigen::Vector3d(80.0, 60.0, -2.0)}) {
        const double e = m::eotvos_mps2(lat, h, v.x(), v.y());
        const Eigen::Vector3d c = m::coriolis_transport_enu(lat, h, v);
        EXPECT_NEAR(c.z(), -e, 1e-18 + 1e-13 * std::abs(e)) << lat << " " << h << " " << v.transpose();
        // Level, steady motion: g = f_U − v̇_U + E, i.e. the SISG estimate is f_U + E.
        const Eigen::Vector3d a = m::kinematic_acceleration_enu(lat, h, v, Eigen::Vector3d::Zero());
        EXPECT_NEAR(m::gravity_sisg_mps2(9.8, a), 9.8 + e, 1e-14) << lat;
      }
    }
  }
}

// coriolis_transport_enu shares one sin φ between the Earth rate and the radii: it must stay the
// composition of earth_rate_enu and transport_rate_enu bit for bit (the track files depend on it).
TEST(EotvosProperties, CoriolisTransportIsTheCompositionBitForBit) {
  std::uint64_t state = 88172645463325252ULL;  // xorshift64: reproducible, no <random> distribution
  const auto uniform = [&](double lo, double hi) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 200000; ++i) {
    const double lat = i == 0 ? 90.0 : i == 1 ? -90.0 : i == 2 ? 0.0 : uniform(-90.0, 90.0);
    const double h = uniform(-11000.0, 3000.0);
    const Eigen::Vector3d v(uniform(-30.0, 30.0), uniform(-30.0, 30.0), uniform(-3.0, 3.0));
    const Eigen::Vector3d composed = (2.0 * m::earth_rate_enu(lat) + m::transport_rate_enu(lat, h, v)).cross(v);
    const Eigen::Vector3d c = m::coriolis_transport_enu(lat, h, v);
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(composed[k])) {
        EXPECT_TRUE(std::isnan(c[k])) << lat;
      } else {
        ASSERT_EQ(c[k], composed[k]) << "lat " << lat << " h " << h << " v " << v.transpose() << " axis " << k;
      }
    }
  }
  for (double lat : {90.5, -91.0, std::nan("")})
    EXPECT_THROW(m::coriolis_transport_enu(lat, 0.0, Eigen::Vector3d(1, 1, 0)), std::invalid_argument) << lat;
}

TEST(EotvosProperties, BadLatitudeThrows) {
  for (double lat : {90.5, -91.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(m::eotvos_mps2(lat, 0.0, 1.0, 1.0), std::invalid_argument) << lat;
    EXPECT_THROW(m::earth_rate_enu(lat), std::invalid_argument) << lat;
    EXPECT_THROW(m::transport_rate_enu(lat, 0.0, Eigen::Vector3d(1, 1, 0)), std::invalid_argument) << lat;
    EXPECT_THROW(m::eotvos_approx_mgal(lat, 1.0, 0.0), std::invalid_argument) << lat;
  }
}

// ---------------------------------------------------------------------------------------------
// Frame rates, checked against the geometry of the ENU basis (independent of the formulas)
// ---------------------------------------------------------------------------------------------

struct EnuBasis {
  Eigen::Vector3d e, n, u;  // ECEF components of the local east, north and up unit vectors
};
EnuBasis enu_basis(double phi, double lam) {
  return {{-std::sin(lam), std::cos(lam), 0.0},
          {-std::sin(phi) * std::cos(lam), -std::sin(phi) * std::sin(lam), std::cos(phi)},
          {std::cos(phi) * std::cos(lam), std::cos(phi) * std::sin(lam), std::sin(phi)}};
}

TEST(EotvosFrames, EarthRateIsTheEarthAxisSeenInEnu) {
  for (double lat : {-90.0, -45.0, 0.0, 30.0, 90.0}) {
    const EnuBasis b = enu_basis(rad_from_deg(lat), 0.7);
    const Eigen::Vector3d w_ecef(0.0, 0.0, kOmegaEarth_radps);
    const Eigen::Vector3d expected(w_ecef.dot(b.e), w_ecef.dot(b.n), w_ecef.dot(b.u));
    const Eigen::Vector3d w = m::earth_rate_enu(lat);
    EXPECT_LT((w - expected).norm(), 1e-20) << lat;
    EXPECT_NEAR(w.norm(), kOmegaEarth_radps, 1e-20);
  }
}

TEST(EotvosFrames, TransportRateIsTheRotationRateOfTheEnuBasis) {
  // Move along a track with φ̇ = v_N/(R_M+h), λ̇ = v_E/((R_N+h) cos φ) (definition of the geodetic velocity)
  // and differentiate the ENU basis numerically: ė_i = ω × e_i gives ω_E = ṅ·u, ω_N = u̇·e, ω_U = ė·n.
  // Central differences over ±0.01 s: truncation O(ω³dt²/6) < 1e-16 rad/s (ω ≤ 1.4e-4 rad/s here),
  // rounding ≈ 1e-16/(2 dt) = 5e-15 rad/s; we allow 2e-14 rad/s (rates are 1e-6 … 1e-4 rad/s).
  const auto& field = m::NormalGravity::WGS84();
  for (double lat : {-70.0, -20.0, 0.0, 37.0, 80.0}) {
    for (const Eigen::Vector3d& v :
         {Eigen::Vector3d(10.0, 0.0, 0.0), Eigen::Vector3d(0.0, 10.0, 0.0), Eigen::Vector3d(-150.0, 40.0, 0.0)}) {
      const double h = -800.0;
      const double phi0 = rad_from_deg(lat);
      const double phi_dot = v.y() / (field.meridian_radius_m(lat) + h);
      const double lam_dot = v.x() / ((field.prime_vertical_radius_m(lat) + h) * std::cos(phi0));
      const double dt = 0.01;
      const EnuBasis p = enu_basis(phi0 + phi_dot * dt, 1.0 + lam_dot * dt);
      const EnuBasis q = enu_basis(phi0 - phi_dot * dt, 1.0 - lam_dot * dt);
      const EnuBasis c = enu_basis(phi0, 1.0);
      const Eigen::Vector3d de = (p.e - q.e) / (2 * dt), dn = (p.n - q.n) / (2 * dt), du = (p.u - q.u) / (2 * dt);
      const Eigen::Vector3d expected(dn.dot(c.u), du.dot(c.e), de.dot(c.n));
      const Eigen::Vector3d w = m::transport_rate_enu(lat, h, v);
      EXPECT_LT((w - expected).norm(), 2e-14) << lat << " v " << v.transpose() << "\n"
                                              << w.transpose() << "\n"
                                              << expected.transpose();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// SISG / RISG and the lever arm
// ---------------------------------------------------------------------------------------------

TEST(EotvosGravity, SisgAndRisgAgreeForLevelMotionWithoutHorizontalAcceleration) {
  // Level triax, no horizontal kinematic acceleration: f = (0, 0, g + a_U), V = f_U.
  for (double g : {9.78, 9.8321849378}) {
    for (double a_u : {-0.3, 0.0, 0.05}) {
      const Eigen::Vector3d a(0.0, 0.0, a_u);
      const double f_u = g + a_u;
      EXPECT_NEAR(m::gravity_sisg_mps2(f_u, a), g, 1e-14);
      EXPECT_NEAR(m::gravity_risg_mps2(f_u, a), g, 1e-14);
    }
  }
}

TEST(EotvosGravity, BothRecoverGravityFromAConsistentSpecificForce) {
  // A moving vehicle: f = a − g_vec with a = v̇ + (2ω_ie + ω_en) × v; SISG sees f_U, RISG only |f|.
  const double g = 9.806;
  for (double lat : {-40.0, 0.0, 52.0}) {
    for (const Eigen::Vector3d& v : {Eigen::Vector3d(1.5, 0.3, -0.1), Eigen::Vector3d(-2.0, 1.0, 0.2)}) {
      const Eigen::Vector3d vdot(0.02, -0.15, 0.01);
      const Eigen::Vector3d a = m::kinematic_acceleration_enu(lat, -200.0, v, vdot);
      const Eigen::Vector3d f = a + Eigen::Vector3d(0.0, 0.0, g);
      EXPECT_NEAR(m::gravity_sisg_mps2(f.z(), a), g, 1e-14);
      EXPECT_NEAR(m::gravity_risg_mps2(f.norm(), a), g, 1e-14);
    }
  }
}

TEST(EotvosGravity, RisgHorizontalAccelerationEntersQuadratically) {
  // If the horizontal acceleration a_h is in |f| but ignored (a_E = a_N = 0 given), RISG overestimates
  // g by V − √(V² − a_h²) ≈ a_h²/(2V): 0.1 m/s² → 51 mGal (physics.md §2).
  const double g = 9.8;
  const double a_h = 0.1;
  const double V = std::hypot(a_h, g);
  const double err = m::gravity_risg_mps2(V, Eigen::Vector3d::Zero()) - g;
  EXPECT_NEAR(err, a_h * a_h / (2.0 * g), 1e-3 * a_h * a_h / (2.0 * g));
  EXPECT_NEAR(mgal_from_mps2(err), 51.0, 0.1);
}

TEST(EotvosGravity, RisgIsNaNWhenHorizontalAccelerationExceedsTheTotal) {
  EXPECT_TRUE(std::isnan(m::gravity_risg_mps2(1.0, Eigen::Vector3d(1.0, 0.1, 0.0))));
  EXPECT_TRUE(std::isnan(m::gravity_risg_mps2(0.5, Eigen::Vector3d(0.0, -0.6, 0.3))));
  EXPECT_TRUE(std::isnan(m::gravity_risg_mps2(std::nan(""), Eigen::Vector3d::Zero())));
  // On the boundary V² = a_E² + a_N² the root is 0, not NaN.
  EXPECT_DOUBLE_EQ(m::gravity_risg_mps2(5.0, Eigen::Vector3d(3.0, 4.0, -1.0)), 1.0);
}

TEST(EotvosLeverArm, ZeroWithoutRotation) {
  for (const Eigen::Vector3d& l : {Eigen::Vector3d(0.5, -1.2, 0.3), Eigen::Vector3d(10, 0, 0)}) {
    EXPECT_TRUE(m::lever_arm_acceleration_b(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), l).isZero(0.0));
  }
}

TEST(EotvosLeverArm, PureSpinGivesCentripetalAcceleration) {
  // Spin Ω about body z; lever with a component along the axis that must not contribute.
  const double spin = 0.3;  // rad/s
  const Eigen::Vector3d l(3.0, 4.0, 5.0);
  const Eigen::Vector3d acc = m::lever_arm_acceleration_b(Eigen::Vector3d(0, 0, spin), Eigen::Vector3d::Zero(), l);
  const Eigen::Vector3d l_perp(3.0, 4.0, 0.0);            // r = 5 m from the axis
  EXPECT_NEAR(acc.norm(), spin * spin * 5.0, 1e-15);      // ω²·r
  EXPECT_LT((acc + spin * spin * l_perp).norm(), 1e-15);  // pointing at the axis
  // Euler term alone: ω̇ × l, tangential.
  const Eigen::Vector3d euler = m::lever_arm_acceleration_b(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.2), l);
  EXPECT_LT((euler - Eigen::Vector3d(-0.8, 0.6, 0.0)).norm(), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Harlan (1968) complete correction: DGP/NGS regression and consistency with E
// ---------------------------------------------------------------------------------------------

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

TEST(Harlan, ReproducesNgsMatlabOnDgpShortTrack) {
  const std::string dir = std::string(AUVGRAV_REFERENCE_DIR) + "/eotvos/";
  std::ifstream in(dir + "dgp_eotvos_short_input.txt");
  std::ifstream res(dir + "dgp_eotvos_short_result_matlab.csv");
  ASSERT_TRUE(in && res) << dir;
  std::string line;
  std::getline(in, line);  // GPS Date,GPS Time, Lattitude, Longitude, Orthometric Heigth,Elipsoidal Height,...
  std::vector<double> lat, lon, h;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \r\n") == std::string::npos) continue;
    const auto f = split(line);
    ASSERT_GE(f.size(), 6u) << line;
    lat.push_back(std::stod(f[2]));
    lon.push_back(std::stod(f[3]));
    h.push_back(std::stod(f[5]));  // ellipsoidal height
  }
  std::getline(res, line);  // Longitude,latitude,Elipsoidal h,Eotvos_full
  ASSERT_EQ(split(line).at(3), "Eotvos_full");
  std::vector<double> expected_mgal;
  while (std::getline(res, line)) {
    if (line.find_first_not_of(" \r\n") == std::string::npos) continue;
    expected_mgal.push_back(std::stod(split(line).at(3)));
  }
  ASSERT_EQ(lat.size(), 100u);
  ASSERT_EQ(expected_mgal.size(), lat.size());

  const std::vector<double> c = m::harlan_total_correction_mps2(lat, lon, h, 0.1);  // 10 Hz
  ASSERT_EQ(c.size(), lat.size());
  const std::size_t n = lat.size();
  // No central difference at the ends: we return NaN there. (The MATLAB file pads row 0 with row 1's
  // value and row n−1 with 0; neither is a computed value.)
  EXPECT_TRUE(std::isnan(c.front()));
  EXPECT_TRUE(std::isnan(c.back()));
  // Every row that has a central difference (1 … n−2, which includes the README's rows 2 … n−3).
  // Tolerance 0.01 mGal (README); the file prints ~10 significant digits (1e-5 mGal at 1e5 mGal).
  double max_diff = 0.0, max_abs = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ours = mgal_from_mps2(c[i]);
    EXPECT_NEAR(ours, expected_mgal[i], 0.01) << "row " << i;
    max_diff = std::max(max_diff, std::abs(ours - expected_mgal[i]));
    max_abs = std::max(max_abs, std::abs(expected_mgal[i]));
  }
  EXPECT_GT(max_abs, 1e5);  // the test really exercises the ±1e5 mGal double-differenced heights
  std::printf("DGP/NGS regression: rows 1..%zu, max |ours - MATLAB| = %.3g mGal (values up to %.6g mGal)\n", n - 2,
              max_diff, max_abs);
}

// Synthetic steady track through (lat, lon = 10°, h) with constant φ̇, λ̇, ḣ and ḧ; 3 samples dt apart.
struct Track {
  std::vector<double> lat, lon, h;
};
Track steady_track(double lat, double h, double v_e, double v_n, double v_u, double a_u, double dt) {
  const auto& field = m::NormalGravity::WGS84();
  const double phi_dot_deg = auvgrav::deg_from_rad(v_n / (field.meridian_radius_m(lat) + h));
  const double lam_dot_deg =
      auvgrav::deg_from_rad(v_e / ((field.prime_vertical_radius_m(lat) + h) * std::cos(rad_from_deg(lat))));
  Track t;
  for (int k = -1; k <= 1; ++k) {
    const double s = k * dt;
    t.lat.push_back(lat + phi_dot_deg * s);
    t.lon.push_back(10.0 + lam_dot_deg * s);
    t.h.push_back(h + v_u * s + 0.5 * a_u * s * s);
  }
  return t;
}

TEST(Harlan, AgreesWithEotvosForSteadyLevelMotion) {
  // Harlan's geometry is first order in the flattening f (r′ = a(1 − f sin²φ), D = atan(f sin 2φ));
  // the neglected O(f²) = 1.1e-5 terms, with coefficients of a few, bound the relative difference from
  // the exact-radius formula: |ΔE| ≤ 5e-5·(|2ω_e cos φ v_E| + v²/a). dt = 1 s keeps the rounding of
  // second differences (≈ 1e-16 rad·a/dt² ≈ 6e-10 m/s²) far below that.
  for (double lat : {-60.0, 0.0, 10.0, 30.0, 45.0, 60.0, 80.0}) {
    for (double h : {-1000.0, 0.0, 5000.0}) {
      for (const auto& v : std::vector<std::pair<double, double>>{
               {10, 0}, {0, 10}, {-10, 0}, {7, 7}, {0, -10}, {100, 0}, {0, 100}, {3, 0}, {-2, 1.5}}) {
        const Track t = steady_track(lat, h, v.first, v.second, 0.0, 0.0, 1.0);
        const double c = m::harlan_total_correction_mps2(t.lat, t.lon, t.h, 1.0)[1];
        const double e = m::eotvos_mps2(lat, h, v.first, v.second);
        const double tol = 5e-5 * (std::abs(2.0 * kOmegaEarth_radps * std::cos(rad_from_deg(lat)) * v.first) +
                                   (v.first * v.first + v.second * v.second) / kA);
        EXPECT_NEAR(c, e, tol) << "lat " << lat << " h " << h << " v " << v.first << "," << v.second;
      }
    }
  }
}

TEST(Harlan, VerticalAccelerationEntersAsMinusHddot) {
  // C = −a_U of the kinematic acceleration: E − v̇_U (the vertical velocity adds no vertical Coriolis).
  // h quadratic in t ⇒ the central second difference is exact.
  for (double lat : {0.0, 45.0}) {
    for (double a_u : {-0.2, 0.0, 0.05}) {
      const double v_e = 2.0, v_n = -1.0, v_u = 0.4, h = -300.0;
      const Track t = steady_track(lat, h, v_e, v_n, v_u, a_u, 1.0);
      const double c = m::harlan_total_correction_mps2(t.lat, t.lon, t.h, 1.0)[1];
      const Eigen::Vector3d a =
          m::kinematic_acceleration_enu(lat, h, Eigen::Vector3d(v_e, v_n, v_u), Eigen::Vector3d(0, 0, a_u));
      const double tol = 1e-10 + 5e-5 * (2.0 * kOmegaEarth_radps * std::abs(v_e) + (v_e * v_e + v_n * v_n) / kA);
      EXPECT_NEAR(c, -a.z(), tol) << lat << " " << a_u;
    }
  }
}

TEST(Harlan, LongitudeStepsAcrossTheAntimeridianAreWrapped) {
  const Track t = steady_track(20.0, 0.0, 50.0, 3.0, 0.0, 0.0, 1.0);
  Track shifted = t;
  for (auto& lon : shifted.lon) {
    lon += 170.0 - 0.0001;  // 180.0 − 1e-4 at the middle sample: the track crosses ±180°
    if (lon > 180.0) lon -= 360.0;
  }
  ASSERT_LT(shifted.lon[2], 0.0);
  const double c0 = m::harlan_total_correction_mps2(t.lat, t.lon, t.h, 1.0)[1];
  const double c1 = m::harlan_total_correction_mps2(shifted.lat, shifted.lon, shifted.h, 1.0)[1];
  EXPECT_NEAR(c1, c0, 1e-11);  // ≈ 1e-6 mGal: rounding of the shifted longitudes only
}

TEST(Harlan, BadInput) {
  const std::vector<double> three{1.0, 1.0, 1.0}, two{1.0, 1.0};
  EXPECT_THROW(m::harlan_total_correction_mps2(three, three, two, 0.1), std::invalid_argument);
  EXPECT_THROW(m::harlan_total_correction_mps2(two, two, two, 0.1), std::invalid_argument);
  EXPECT_THROW(m::harlan_total_correction_mps2(three, three, three, 0.0), std::invalid_argument);
  EXPECT_THROW(m::harlan_total_correction_mps2(three, three, three, std::nan("")), std::invalid_argument);
  // A bad sample poisons only the windows that contain it.
  std::vector<double> lat(7, 45.0), lon(7, 0.0), h(7, 0.0);
  lat[3] = std::nan("");
  const auto c = m::harlan_total_correction_mps2(lat, lon, h, 0.1);
  EXPECT_EQ(c[1], 0.0);  // at rest
  EXPECT_TRUE(std::isnan(c[2]) && std::isnan(c[3]) && std::isnan(c[4]));
  EXPECT_EQ(c[5], 0.0);
  lat[3] = 91.0;
  EXPECT_TRUE(std::isnan(m::harlan_total_correction_mps2(lat, lon, h, 0.1)[3]));
}

}  // namespace
