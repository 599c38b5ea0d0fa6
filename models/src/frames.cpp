#include "auvgrav/models/frames.hpp"

#include "auvgrav/models/conventions.hpp"

#include <cmath>

namespace auvgrav::models {
namespace {

// T maps NED → ENU and FRD → RFU (swap the first two axes, flip the third); T = Tᵀ = T⁻¹.
Eigen::Matrix3d swap_flip() {
  Eigen::Matrix3d t;
  t << 0, 1, 0,  //
      1, 0, 0,   //
      0, 0, -1;
  return t;
}

}  // namespace

Eigen::Vector3d enu_from_ned(const Eigen::Vector3d& v_ned) { return {v_ned.y(), v_ned.x(), -v_ned.z()}; }
Eigen::Vector3d ned_from_enu(const Eigen::Vector3d& v_enu) { return {v_enu.y(), v_enu.x(), -v_enu.z()}; }

Eigen::Matrix3d body_to_enu(double heading_rad, double pitch_rad, double roll_rad) {
  // Titterton & Weston 2004 eq. 3.48: C_b^n = C1ᵀ·C2ᵀ·C3ᵀ = Rz(ψ)·Ry(θ)·Rx(φ), body FRD → NED; then
  // T·C·T (RFU → FRD, FRD → NED, NED → ENU; T = swap_flip: C_enu(i, j) = s_i s_j C(p_i, p_j) with
  // p = (1, 0, 2), s = (1, 1, −1)). Written out, the products rounded as the matrix products round
  // them ((cψ·sθ)·sφ: Rz·Ry first): the same values as rot_z(ψ)·rot_y(θ)·rot_x(φ) sandwiched by T,
  // checked on 10⁶ attitudes (frames_test), at a third of the cost (the engine calls this per nav fix).
  const double cpsi = std::cos(heading_rad), spsi = std::sin(heading_rad);
  const double cth = std::cos(pitch_rad), sth = std::sin(pitch_rad);
  const double cphi = std::cos(roll_rad), sphi = std::sin(roll_rad);
  const double a02 = cpsi * sth, a12 = spsi * sth;  // (Rz·Ry)(0, 2), (1, 2)
  // B = Rz·Ry·Rx (FRD → NED)
  const double b00 = cpsi * cth, b01 = -spsi * cphi + a02 * sphi, b02 = spsi * sphi + a02 * cphi;
  const double b10 = spsi * cth, b11 = cpsi * cphi + a12 * sphi, b12 = -(cpsi * sphi) + a12 * cphi;
  const double b20 = -sth, b21 = cth * sphi, b22 = cth * cphi;
  Eigen::Matrix3d c;
  c << b11, b10, -b12,  //
      b01, b00, -b02,   //
      -b21, -b20, b22;
  return c;
}

MarineAttitude attitude_from_body_to_enu(const Eigen::Matrix3d& C_b_n) {
  const Eigen::Matrix3d t = swap_flip();
  const Eigen::Matrix3d C = t * C_b_n * t;  // C_frd_ned = Rz(ψ)·Ry(θ)·Rx(φ)
  MarineAttitude att{};
  // Column 0 is the forward axis in NED: (cθ cψ, cθ sψ, −sθ).
  const double horiz = std::hypot(C(0, 0), C(1, 0));
  // Below this the forward axis is vertical to rounding: heading is undetermined (gimbal lock).
  constexpr double kGimbalLock = 1e-12;
  double psi = horiz > kGimbalLock ? std::atan2(C(1, 0), C(0, 0)) : 0.0;
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  // Rz(ψ)ᵀ·C = Ry(θ)·Rx(φ) = [cθ, sθ sφ, sθ cφ; 0, cφ, −sφ; −sθ, cθ sφ, cθ cφ].
  att.pitch_rad = std::atan2(-C(2, 0), cpsi * C(0, 0) + spsi * C(1, 0));
  double phi = std::atan2(spsi * C(0, 2) - cpsi * C(1, 2), cpsi * C(1, 1) - spsi * C(0, 1));
  if (phi <= -kPi) phi = kPi;  // roll in (−π, π]
  if (psi < 0.0) psi += 2.0 * kPi;
  if (psi >= 2.0 * kPi) psi = 0.0;  // −tiny + 2π rounds to 2π; heading in [0, 2π)
  att.heading_rad = psi;
  att.roll_rad = phi;
  return att;
}

}  // namespace auvgrav::models
