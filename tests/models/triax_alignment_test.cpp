// The internal-alignment model (models/triax_alignment.hpp): round trip, the LQ split, the default design.

#include "auvgrav/models/triax_alignment.hpp"

#include "auvgrav/models/rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace {

using namespace auvgrav::models;

TEST(TriaxAlignment, RawAndTrueRoundTrip) {
  TriaxErrorModel<double> m;
  m.bias_mps2 = {2e-4, -1e-4, 5e-5};
  m.scale = {5e-6, -3e-6, 2e-6};
  m.alpha = {1e-3, -2e-3, 3e-3};
  const Eigen::Vector3d f(1.2, -3.4, 9.1);
  const Eigen::Vector3d raw = m.raw_from_true(f);
  EXPECT_LT((m.true_from_raw(raw) - f).norm(), 1e-14);
  // Rows of K/(1 + s) are unit vectors (the sensitive axes).
  const Eigen::Matrix3d k = m.sensitivity();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(k.row(i).norm(), 1.0 + m.scale[i], 1e-15);
  // Upper triangle zero: aligned X along sensitive X, Y in the aligned X–Y plane.
  EXPECT_EQ(k(0, 1), 0.0);
  EXPECT_EQ(k(0, 2), 0.0);
  EXPECT_EQ(k(1, 2), 0.0);
  // The X–Y angle is 90° − asin(α_yx).
  EXPECT_NEAR(std::acos(k.row(0).normalized().dot(k.row(1).normalized())), std::acos(-1.0) / 2 - std::asin(1e-3), 1e-15);
}

TEST(TriaxAlignment, DecomposeRecoversScaleAngleAndRotation) {
  TriaxErrorModel<double> m;
  m.scale = {4e-6, -2e-6, 7e-6};
  m.alpha = {3e-5, -1e-5, 2e-5};
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  const SensitivitySplit s = decompose_sensitivity(m.sensitivity() * q);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.scale[i], m.scale[i], 1e-14);
    EXPECT_NEAR(s.alpha[i], m.alpha[i], 1e-14);
  }
  EXPECT_TRUE(is_rotation(s.rotation, 1e-12));
  EXPECT_LT((s.rotation - q).norm(), 1e-12);
  // A pure small rotation (I + [δ]×, first order) has no non-orthogonality to first order.
  Eigen::Matrix3d r;
  const double d = 2e-5;
  r << 1, -d, 0, d, 1, 0, 0, 0, 1;
  const SensitivitySplit sr = decompose_sensitivity(r);
  EXPECT_LT(std::abs(sr.alpha[0]), 1e-15);
  EXPECT_THROW(decompose_sensitivity(Eigen::Matrix3d::Zero()), std::invalid_argument);
  EXPECT_THROW(decompose_sensitivity(-Eigen::Matrix3d::Identity()), std::invalid_argument);
}

TEST(TriaxAlignment, DefaultDesign) {
  const auto p = default_tumble_positions();
  ASSERT_EQ(p.size(), 24u);
  int faces = 0, edges = 0;
  for (const auto& x : p) {
    EXPECT_NEAR(x.up.norm(), 1.0, 1e-15);
    if (x.up.cwiseAbs().maxCoeff() > 0.99) ++faces;
    else ++edges;
  }
  EXPECT_EQ(faces, 12);
  EXPECT_EQ(edges, 12);
}

}  // namespace
