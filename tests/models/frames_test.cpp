// Frame adapters: models/include/auvgrav/models/frames.hpp (conventions in conventions.hpp:
// ENU navigation frame, RFU body frame, marine attitude heading cw from north / pitch nose-up /
// roll starboard-down). Euler sequence: Titterton & Weston 2004 §3.6.3.2, eqs. 3.47–3.49.
#include "auvgrav/models/frames.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::models;

namespace {

const Eigen::Vector3d kRight(1, 0, 0), kForward(0, 1, 0), kUp(0, 0, 1);  // body RFU axes
const Eigen::Vector3d kEast(1, 0, 0), kNorth(0, 1, 0), kUpN(0, 0, 1);    // ENU axes

// Difference of two angles folded into (−π, π].
double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

double max_abs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(Frames, NedEnuSwapAndFlip) {
  EXPECT_EQ(enu_from_ned(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(2, 1, -3));  // N=1,E=2,D=3 → E,N,U
  EXPECT_EQ(ned_from_enu(Eigen::Vector3d(2, 1, -3)), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(enu_from_ned(Eigen::Vector3d(0, 0, 9.8)).z(), -9.8);  // gravity points down = negative up
}

TEST(Frames, NedEnuRoundTrip) {
  std::mt19937 gen(1);
  std::normal_distribution<double> n(0.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d v(n(gen), n(gen), n(gen));
    EXPECT_EQ(ned_from_enu(enu_from_ned(v)), v);
    EXPECT_EQ(enu_from_ned(ned_from_enu(v)), v);
    EXPECT_DOUBLE_EQ(enu_from_ned(v).norm(), v.norm());
  }
}

TEST(Frames, ZeroAttitudeIsIdentity) {
  // conventions.hpp: heading 0 (north), pitch 0, roll 0 → the body frame coincides with ENU.
  EXPECT_EQ(body_to_enu(0, 0, 0), Eigen::Matrix3d::Identity());
}

TEST(Frames, HeadingRotatesForwardClockwiseFromNorth) {
  const double tol = 1e-15;
  EXPECT_LT((body_to_enu(0, 0, 0) * kForward - kNorth).norm(), tol);
  EXPECT_LT((body_to_enu(rad_from_deg(90), 0, 0) * kForward - kEast).norm(), tol);    // heading 90° → east
  EXPECT_LT((body_to_enu(rad_from_deg(180), 0, 0) * kForward + kNorth).norm(), tol);  // south
  EXPECT_LT((body_to_enu(rad_from_deg(270), 0, 0) * kForward + kEast).norm(), tol);   // west
  // Heading 90°: the starboard side points south; up stays up.
  EXPECT_LT((body_to_enu(rad_from_deg(90), 0, 0) * kRight + kNorth).norm(), tol);
  EXPECT_LT((body_to_enu(rad_from_deg(90), 0, 0) * kUp - kUpN).norm(), tol);
  // Heading 45°: forward is NE.
  const Eigen::Vector3d ne = body_to_enu(rad_from_deg(45), 0, 0) * kForward;
  EXPECT_NEAR(ne.x(), std::sqrt(0.5), tol);
  EXPECT_NEAR(ne.y(), std::sqrt(0.5), tol);
}

TEST(Frames, PitchUpRaisesTheNose) {
  const double th = rad_from_deg(10);
  const Eigen::Vector3d fwd = body_to_enu(0, th, 0) * kForward;
  EXPECT_GT(fwd.z(), 0.0);
  EXPECT_NEAR(fwd.z(), std::sin(th), 1e-15);
  EXPECT_NEAR(fwd.y(), std::cos(th), 1e-15);
  // Heading east and pitched up: forward = (cos θ, 0, sin θ).
  const Eigen::Vector3d fwd_e = body_to_enu(rad_from_deg(90), th, 0) * kForward;
  EXPECT_LT((fwd_e - Eigen::Vector3d(std::cos(th), 0, std::sin(th))).norm(), 1e-15);
  // Pitch does not move the starboard axis.
  EXPECT_LT((body_to_enu(0, th, 0) * kRight - kEast).norm(), 1e-15);
}

TEST(Frames, RollStarboardDownLowersTheRightSide) {
  const double ph = rad_from_deg(10);
  const Eigen::Vector3d right = body_to_enu(0, 0, ph) * kRight;
  EXPECT_LT(right.z(), 0.0);
  EXPECT_NEAR(right.z(), -std::sin(ph), 1e-15);
  EXPECT_LT((body_to_enu(0, 0, ph) * kForward - kNorth).norm(), 1e-15);  // roll is about the forward axis
  // Heading east, starboard down: the right side points south and down.
  const Eigen::Vector3d right_e = body_to_enu(rad_from_deg(90), 0, ph) * kRight;
  EXPECT_LT((right_e - Eigen::Vector3d(0, -std::cos(ph), -std::sin(ph))).norm(), 1e-15);
}

TEST(Frames, StaticSpecificForceMatchesAccelerometerTiltFormulas) {
  // At rest f_n = (0, 0, g) in ENU (specific force points up). The standard FRD accelerometer relations
  // f_frd = (g sin θ, −g cos θ sin φ, −g cos θ cos φ) become, in RFU, f_b = (−g cos θ sin φ, g sin θ,
  // g cos θ cos φ), independent of heading.
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double g = 9.81;
  for (int i = 0; i < 500; ++i) {
    const double psi = kPi * (1 + u(gen)), th = 0.5 * kPi * u(gen), ph = kPi * u(gen);
    const Eigen::Vector3d f_b = body_to_enu(psi, th, ph).transpose() * Eigen::Vector3d(0, 0, g);
    const Eigen::Vector3d expected(-g * std::cos(th) * std::sin(ph), g * std::sin(th), g * std::cos(th) * std::cos(ph));
    EXPECT_LT((f_b - expected).norm(), 1e-13);
  }
}

TEST(Frames, SeedPitchMatchesMarinePitchAndSeedRollIsItsOpposite) {
  // With an identity mount (sensor = body) the seed's levelling pitch (tan θ = ay/az, positive when the
  // north/forward axis points up) equals the marine pitch; its roll (positive when ax, the starboard axis,
  // points up) is minus the marine roll (starboard-down positive).
  const double g = 9.81;
  const double th = rad_from_deg(3.0), ph = rad_from_deg(-2.0);
  const Eigen::Vector3d f_pitch = body_to_enu(0, th, 0).transpose() * Eigen::Vector3d(0, 0, g);
  EXPECT_NEAR(level_from_static(f_pitch).pitch_rad, th, 1e-15);
  const Eigen::Vector3d f_roll = body_to_enu(0, 0, ph).transpose() * Eigen::Vector3d(0, 0, g);
  EXPECT_NEAR(level_from_static(f_roll).roll_rad, -ph, 1e-15);
}

TEST(Frames, BodyToEnuIsARotation) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d C = body_to_enu(u(gen), u(gen), u(gen));
    EXPECT_TRUE(is_rotation(C));
  }
}

// body_to_enu is written out element by element (frames.cpp); it must equal Titterton & Weston's
// product Rz(ψ)·Ry(θ)·Rx(φ) between the NED↔ENU / FRD↔RFU swaps, as Eigen multiplies the matrices, to
// the last bit (the track files depend on it; a zero's sign aside, which no later step can see).
TEST(Frames, BodyToEnuEqualsTheProductOfTheThreeRotationsBitForBit) {
  const auto rz = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  const auto ry = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return m;
  };
  const auto rx = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return m;
  };
  Eigen::Matrix3d t;
  t << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  std::mt19937_64 gen(20261225);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * kPi), pitch(-0.5 * kPi, 0.5 * kPi), roll(-kPi, kPi);
  std::uniform_real_distribution<double> wide(-10.0, 10.0);
  const double special[] = {0.0, -0.0, 0.5 * kPi, -0.5 * kPi, kPi, -kPi, 1e-300, 2.0 * kPi};
  int mismatches = 0;
  for (int i = 0; i < 1000000; ++i) {
    double h, p, r;
    if (i < 512) {  // every triple of the special angles
      h = special[i % 8];
      p = special[(i / 8) % 8];
      r = special[(i / 64) % 8];
    } else if (i % 2 == 0) {
      h = heading(gen), p = pitch(gen), r = roll(gen);
    } else {
      h = wide(gen), p = wide(gen), r = wide(gen);
    }
    const Eigen::Matrix3d want = t * (rz(h) * ry(p) * rx(r)) * t;
    const Eigen::Matrix3d got = body_to_enu(h, p, r);
    for (int k = 0; k < 9; ++k)
      if (!(got(k) == want(k))) {
        if (++mismatches <= 5) ADD_FAILURE() << "h " << h << " p " << p << " r " << r << " element " << k << ": " << got(k) << " vs " << want(k);
      }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Frames, AttitudeRoundTripRandom) {
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> heading(-4 * kPi, 4 * kPi);  // wraps several times
  std::uniform_real_distribution<double> pitch(rad_from_deg(-89.9), rad_from_deg(89.9));
  std::uniform_real_distribution<double> roll(-kPi, kPi);
  for (int i = 0; i < 5000; ++i) {
    const double psi = heading(gen), th = pitch(gen), ph = roll(gen);
    const Eigen::Matrix3d C = body_to_enu(psi, th, ph);
    const MarineAttitude a = attitude_from_body_to_enu(C);
    EXPECT_GE(a.heading_rad, 0.0);
    EXPECT_LT(a.heading_rad, 2 * kPi);
    EXPECT_NEAR(angle_diff(a.heading_rad, psi), 0.0, 1e-9) << psi << " " << th << " " << ph;
    EXPECT_NEAR(a.pitch_rad, th, 1e-9);
    EXPECT_NEAR(angle_diff(a.roll_rad, ph), 0.0, 1e-9);
    EXPECT_GT(a.roll_rad, -kPi);
    EXPECT_LE(a.roll_rad, kPi);
    EXPECT_LT(max_abs(body_to_enu(a.heading_rad, a.pitch_rad, a.roll_rad) - C), 1e-14);
  }
}

TEST(Frames, AttitudeRoundTripEdgeCases) {
  struct Case {
    double psi, th, ph;
  };
  const double eps = 1e-9;
  const std::vector<Case> cases = {
      {0, 0, 0},
      {2 * kPi, 0, 0},  // heading 360° → 0
      {-1e-17, 0, 0},   // just west of north: must still land in [0, 2π)
      {2 * kPi - 1e-15, 0.1, 0.1},
      {rad_from_deg(359.999999), 0, 0},
      {0.3, 0, kPi},  // roll ±180° (inverted)
      {0.3, 0, -kPi},
      {0.3, 0.5 * kPi - eps, 0.2},  // near gimbal lock
      {0.3, -0.5 * kPi + eps, 0.2},
      {1.0, 0.5 * kPi - 1e-6, -2.0},
      {1.0, 0.5 * kPi, 0.4},  // gimbal lock: heading is not observable
      {1.0, -0.5 * kPi, 0.4},
      {5.0, 0.5 * kPi, -3.0},
  };
  for (const auto& c : cases) {
    const Eigen::Matrix3d C = body_to_enu(c.psi, c.th, c.ph);
    const MarineAttitude a = attitude_from_body_to_enu(C);
    EXPECT_GE(a.heading_rad, 0.0) << c.psi;
    EXPECT_LT(a.heading_rad, 2 * kPi) << c.psi;
    EXPECT_GE(a.pitch_rad, -0.5 * kPi);
    EXPECT_LE(a.pitch_rad, 0.5 * kPi);
    EXPECT_GT(a.roll_rad, -kPi);
    EXPECT_LE(a.roll_rad, kPi);
    // The matrix always round-trips, gimbal lock included.
    EXPECT_LT(max_abs(body_to_enu(a.heading_rad, a.pitch_rad, a.roll_rad) - C), 1e-13)
        << c.psi << " " << c.th << " " << c.ph;
    EXPECT_NEAR(a.pitch_rad, c.th, 1e-7);
  }
  // Away from the lock the angles themselves round-trip, wrapped into their ranges.
  EXPECT_EQ(attitude_from_body_to_enu(body_to_enu(2 * kPi, 0, 0)).heading_rad, 0.0);
  EXPECT_NEAR(attitude_from_body_to_enu(body_to_enu(rad_from_deg(-90), 0, 0)).heading_rad, rad_from_deg(270), 1e-14);
  EXPECT_NEAR(attitude_from_body_to_enu(body_to_enu(0.3, 0, -kPi)).roll_rad, kPi, 1e-14);
  // At ±90° pitch only ψ ∓ φ is defined; heading is reported as 0 and roll absorbs it: φ' = φ − ψ at +90°,
  // φ' = φ + ψ at −90° (Rz(ψ)·Ry(±π/2)·Rx(φ) = Ry(±π/2)·Rx(φ ∓ ψ)).
  const MarineAttitude up = attitude_from_body_to_enu(body_to_enu(1.0, 0.5 * kPi, 0.4));
  EXPECT_EQ(up.heading_rad, 0.0);
  EXPECT_NEAR(up.pitch_rad, 0.5 * kPi, 1e-15);
  EXPECT_NEAR(angle_diff(up.roll_rad, 0.4 - 1.0), 0.0, 1e-14);
  const MarineAttitude down = attitude_from_body_to_enu(body_to_enu(1.0, -0.5 * kPi, 0.4));
  EXPECT_EQ(down.heading_rad, 0.0);
  EXPECT_NEAR(down.pitch_rad, -0.5 * kPi, 1e-15);
  EXPECT_NEAR(angle_diff(down.roll_rad, 0.4 + 1.0), 0.0, 1e-14);
}
