#include "auvgrav/models/triax_alignment.hpp"

#include <Eigen/Dense>

#include <stdexcept>

namespace auvgrav::models {

Eigen::Matrix3d alignment_from_model(const TriaxErrorModel<double>& model) {
  return model.sensitivity().inverse();
}

SensitivitySplit decompose_sensitivity(const Eigen::Matrix3d& k_any) {
  if (!k_any.allFinite()) throw std::invalid_argument("decompose_sensitivity: matrix is not finite");
  if (!(std::abs(k_any.determinant()) > 1e-12))
    throw std::invalid_argument("decompose_sensitivity: matrix is singular");
  // K_any = L·Q  ⇔  K_anyᵀ = Qᵀ·Lᵀ (a QR decomposition of the transpose; Lᵀ upper triangular).
  Eigen::HouseholderQR<Eigen::Matrix3d> qr(k_any.transpose());
  Eigen::Matrix3d q = qr.householderQ();
  Eigen::Matrix3d r = qr.matrixQR().triangularView<Eigen::Upper>();
  // Make the diagonal of R positive: R ← D·R, Q ← Q·D with D = diag(sign(R_ii)).
  for (int i = 0; i < 3; ++i) {
    if (r(i, i) < 0) {
      r.row(i) *= -1.0;
      q.col(i) *= -1.0;
    }
  }
  const Eigen::Matrix3d l = r.transpose();  // lower triangular, positive diagonal
  SensitivitySplit out;
  out.rotation = q.transpose();
  if (out.rotation.determinant() < 0)
    throw std::invalid_argument("decompose_sensitivity: matrix has negative determinant (a reflection)");
  for (int i = 0; i < 3; ++i) out.scale[i] = l.row(i).norm() - 1.0;
  out.alpha[0] = l(1, 0) / l.row(1).norm();
  out.alpha[1] = l(2, 0) / l.row(2).norm();
  out.alpha[2] = l(2, 1) / l.row(2).norm();
  return out;
}

std::vector<TumblePosition> default_tumble_positions() {
  std::vector<TumblePosition> p;
  const char* axis_name[3] = {"X", "Y", "Z"};
  auto faces = [&](const char* suffix) {
    for (int i = 0; i < 3; ++i)
      for (int sgn : {1, -1}) {
        Eigen::Vector3d u = Eigen::Vector3d::Zero();
        u[i] = sgn;
        p.push_back({u, std::string(sgn > 0 ? "+" : "-") + axis_name[i] + " up" + suffix});
      }
  };
  faces("");
  const double h = std::sqrt(0.5);
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      for (int si : {1, -1})
        for (int sj : {1, -1}) {
          Eigen::Vector3d u = Eigen::Vector3d::Zero();
          u[i] = si * h;
          u[j] = sj * h;
          p.push_back({u, std::string(si > 0 ? "+" : "-") + axis_name[i] + (sj > 0 ? "+" : "-") + axis_name[j] +
                              " up (45 deg)"});
        }
  faces(" (revisit)");
  return p;
}

}  // namespace auvgrav::models
