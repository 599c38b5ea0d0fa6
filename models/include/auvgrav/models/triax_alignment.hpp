#pragma once
/// @file triax_alignment.hpp
/// The triax's internal alignment (seed appendix: "an alignment matrix is calculated that provides the
/// outputs along true orthogonal Cartesian axes") as a pure model: per-axis bias, scale factor and
/// non-orthogonality, and the matrix that undoes them.
///
/// Raw-output model, f the specific force in the aligned (orthogonal) frame, m/s²:
///   raw = K·f + b,   K = diag(1 + s) · U(α),
///   U = | 1            0                 0                |
///       | α_yx         √(1 − α_yx²)      0                |
///       | α_zx         α_zy              √(1 − α_zx² − α_zy²) |
/// Row i of U is the unit sensitive axis of accelerometer i in the aligned frame; α are the sines of
/// its tilts out of the aligned axes (α_yx: Y's sensitive axis toward X, so the X–Y angle is
/// 90° − asin α_yx). The aligned frame is *defined* by the triax: aligned X along the X sensitive axis,
/// the X–Y plane through the Y sensitive axis. The other three of the six axis angles are a rotation of
/// the whole triad, which no static test in gravity can see (|f| is the same in every frame); that
/// rotation belongs to the external alignment (the mount angles, rotation.hpp). decompose_sensitivity()
/// splits any K into this form and that rotation.
/// Correction (the internal alignment matrix A = K⁻¹, lower triangular): f = A·(raw − b).
/// The thermal and drift parts of b are the tumble fit's (tumble/tumble_fit.hpp):
///   b(t, T) = b0 + r·(t − t0)[day] + c·(T − T_ref), per axis.
/// Templated on the scalar so Ceres Jets pass through; no allocation.

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace auvgrav::models {

/// Bias, scale and non-orthogonality of one triax (see the file comment), SI: m/s², dimensionless, sines.
template <typename S>
struct TriaxErrorModel {
  std::array<S, 3> bias_mps2{S(0), S(0), S(0)};
  std::array<S, 3> scale{S(0), S(0), S(0)};  ///< s_i: K_ii = (1 + s_i)·U_ii
  std::array<S, 3> alpha{S(0), S(0), S(0)};  ///< α_yx, α_zx, α_zy

  /// K = diag(1 + s)·U(α).
  Eigen::Matrix<S, 3, 3> sensitivity() const {
    using std::sqrt;
    Eigen::Matrix<S, 3, 3> u = Eigen::Matrix<S, 3, 3>::Zero();
    u(0, 0) = S(1);
    u(1, 0) = alpha[0];
    u(1, 1) = sqrt(S(1) - alpha[0] * alpha[0]);
    u(2, 0) = alpha[1];
    u(2, 1) = alpha[2];
    u(2, 2) = sqrt(S(1) - alpha[1] * alpha[1] - alpha[2] * alpha[2]);
    for (int i = 0; i < 3; ++i) u.row(i) *= (S(1) + scale[i]);
    return u;
  }
  /// raw = K·f + b.
  Eigen::Matrix<S, 3, 1> raw_from_true(const Eigen::Matrix<S, 3, 1>& f) const {
    Eigen::Matrix<S, 3, 1> r = sensitivity() * f;
    for (int i = 0; i < 3; ++i) r[i] += bias_mps2[i];
    return r;
  }
  /// f = K⁻¹·(raw − b) by forward substitution (K is lower triangular).
  Eigen::Matrix<S, 3, 1> true_from_raw(const Eigen::Matrix<S, 3, 1>& raw) const {
    const Eigen::Matrix<S, 3, 3> k = sensitivity();
    Eigen::Matrix<S, 3, 1> d;
    for (int i = 0; i < 3; ++i) d[i] = raw[i] - bias_mps2[i];
    Eigen::Matrix<S, 3, 1> f;
    f[0] = d[0] / k(0, 0);
    f[1] = (d[1] - k(1, 0) * f[0]) / k(1, 1);
    f[2] = (d[2] - k(2, 0) * f[0] - k(2, 1) * f[1]) / k(2, 2);
    return f;
  }
};

/// The internal alignment matrix A = K⁻¹ of `model` (row-major use: f = A·(raw − b)).
Eigen::Matrix3d alignment_from_model(const TriaxErrorModel<double>& model);

/// Any raw-model matrix K_any (raw = K_any·f_s + b in some orthogonal sensor frame s; e.g. the
/// simulator's I + diag(s) + misalignment) split as K_any = K(s, α)·Q, Q a rotation (det +1): the scale
/// and non-orthogonality a tumble can recover, and the rotation from frame s to the aligned frame
/// (f_aligned = Q·f_s). An LQ decomposition with a positive diagonal.
/// @throws std::invalid_argument if K_any is not finite or is singular.
struct SensitivitySplit {
  std::array<double, 3> scale{};
  std::array<double, 3> alpha{};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};
SensitivitySplit decompose_sensitivity(const Eigen::Matrix3d& k_any);

/// One static position of a tumble: the up direction (−gravity, i.e. the specific force at rest)
/// in the sensor's nominal axes, unit vector, and a label.
struct TumblePosition {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::string label;
};

/// The default 24-position design. The seed names "a 24 position tumble test" without listing the
/// positions; the 24 rotations of a cube (each face down, four headings) put gravity along only the six
/// axis directions, which cannot resolve non-orthogonality (each static position gives one equation,
/// |A(raw − b)| = g, and six directions give six equations for nine unknowns). This design therefore
/// takes the 6 axis directions (+X, −X, +Y, −Y, +Z, −Z), the 12 edge directions at 45° between two
/// axes (which resolve α), and the 6 axis directions again at the end (the revisit resolves each
/// axis's drift rate).
std::vector<TumblePosition> default_tumble_positions();

}  // namespace auvgrav::models
