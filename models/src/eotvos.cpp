#include "auvgrav/models/eotvos.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/normal_gravity.hpp"

#include <GeographicLib/Constants.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace auvgrav::models {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_lat(double lat_deg) {
  if (!std::isfinite(lat_deg) || std::abs(lat_deg) > 90.0) {
    throw std::invalid_argument("lat_deg = " + std::to_string(lat_deg) + " must be finite and in [-90, 90]");
  }
}

/// Difference b − a of two angles in radians, reduced to [−π, π] (longitude steps across ±180°).
double angle_step_rad(double a, double b) {
  double d = b - a;
  if (d > kPi) d -= 2.0 * kPi;
  if (d < -kPi) d += 2.0 * kPi;
  return d;
}

/// First and second central differences at the middle of three samples y0, y1, y2 given as the two
/// steps d_minus = y1 − y0 and d_plus = y2 − y1 (NGS/DGP `derivative`, n = 1 and n = 2).
struct Derivs {
  double d1;
  double d2;
};
Derivs central(double d_minus, double d_plus, double dt) {
  return {(d_plus + d_minus) / (2.0 * dt),  // ẏ ≈ (y₂ − y₀)/(2dt)
          (d_plus - d_minus) / (dt * dt)};  // ÿ ≈ (y₂ − 2y₁ + y₀)/dt²
}

// ω_ie^n = ω_e (0, cos φ, sin φ): the Earth axis seen in ENU (Titterton & Weston 2004 §3.5.3, NED→ENU)
Eigen::Vector3d earth_rate_from(double sin_lat, double cos_lat) {
  return {0.0, kOmegaEarth_radps * cos_lat, kOmegaEarth_radps * sin_lat};
}

// ω_en^n = (−φ̇, λ̇ cos φ, λ̇ sin φ) with φ̇ = v_N/(R_M + h), λ̇ = v_E/((R_N + h) cos φ)
// (Titterton & Weston 2004 §3.5.3 with ellipsoidal radii, §3.7.2; written in ENU)
Eigen::Vector3d transport_rate_from(double tan_lat, const NormalGravity::Radii& r, double h_m, const Eigen::Vector3d& v_enu) {
  return {-v_enu.y() / (r.meridian_m + h_m), v_enu.x() / (r.prime_vertical_m + h_m),
          v_enu.x() * tan_lat / (r.prime_vertical_m + h_m)};
}

}  // namespace

double eotvos_mps2(double lat_deg, double h_m, double v_east_mps, double v_north_mps) {
  const auto& field = NormalGravity::WGS84();
  const double R_N = field.prime_vertical_radius_m(lat_deg);  // throws on a bad latitude
  const double R_M = field.meridian_radius_m(lat_deg);
  const double cos_lat = std::cos(rad_from_deg(lat_deg));
  // Harlan 1968 (level flight); Jekeli 2001 eq. 10.29; = −(up component of (2ω_ie + ω_en) × v):
  // E = 2ω_e cos φ v_E + v_E²/(R_N + h) + v_N²/(R_M + h)
  return 2.0 * kOmegaEarth_radps * cos_lat * v_east_mps + v_east_mps * v_east_mps / (R_N + h_m) +
         v_north_mps * v_north_mps / (R_M + h_m);
}

Eigen::Vector3d earth_rate_enu(double lat_deg) {
  check_lat(lat_deg);
  const double phi = rad_from_deg(lat_deg);
  return earth_rate_from(std::sin(phi), std::cos(phi));
}

Eigen::Vector3d transport_rate_enu(double lat_deg, double h_m, const Eigen::Vector3d& v_enu) {
  const auto& field = NormalGravity::WGS84();
  const NormalGravity::Radii r{field.meridian_radius_m(lat_deg), field.prime_vertical_radius_m(lat_deg)};  // throw on a bad latitude
  return transport_rate_from(std::tan(rad_from_deg(lat_deg)), r, h_m, v_enu);
}

Eigen::Vector3d coriolis_transport_enu(double lat_deg, double h_m, const Eigen::Vector3d& v_enu) {
  // (2ω_ie + ω_en) × v (Jekeli 2001 eq. 4.88; Titterton & Weston 2004 §3.5.3), with one sin φ for the Earth
  // rate and both radii (the engine calls this at every navigation node): the same bits as composing
  // earth_rate_enu and transport_rate_enu (eotvos_test).
  check_lat(lat_deg);
  const double phi = rad_from_deg(lat_deg);
  const double s = std::sin(phi);
  const auto r = NormalGravity::WGS84().radii_from_sin_lat(s);
  return (2.0 * earth_rate_from(s, std::cos(phi)) + transport_rate_from(std::tan(phi), r, h_m, v_enu)).cross(v_enu);
}

Eigen::Vector3d kinematic_acceleration_enu(double lat_deg, double h_m, const Eigen::Vector3d& v_enu,
                                           const Eigen::Vector3d& vdot_enu) {
  // a = v̇ + (2ω_ie + ω_en) × v = f + g_vec (velocity equation rearranged; physics.md §2)
  return vdot_enu + coriolis_transport_enu(lat_deg, h_m, v_enu);
}

double gravity_sisg_mps2(double f_up_mps2, const Eigen::Vector3d& a_enu) {
  // Up component of f = a − g_vec with g_vec = (0, 0, −g): f_U = a_U + g (physics.md §2, SISG)
  return f_up_mps2 - a_enu.z();
}

double gravity_risg_mps2(double V_mps2, const Eigen::Vector3d& a_enu) {
  // |f|² = a_E² + a_N² + (a_U + g)²  ⇒  g = √(V² − a_E² − a_N²) − a_U (physics.md §2, RISG)
  const double s = V_mps2 * V_mps2 - a_enu.x() * a_enu.x() - a_enu.y() * a_enu.y();
  if (!(s >= 0.0)) return kNaN;  // inconsistent: horizontal acceleration exceeds |f| (or NaN input)
  return std::sqrt(s) - a_enu.z();
}

Eigen::Vector3d lever_arm_acceleration_b(const Eigen::Vector3d& omega_b, const Eigen::Vector3d& omegadot_b,
                                         const Eigen::Vector3d& lever_b) {
  // Acceleration of a point fixed on a rotating rigid body relative to the reference point:
  // Euler term ω̇ × l plus centripetal ω × (ω × l) (Harlan 1968; Jekeli 2001 §4.3; physics.md §2)
  return omegadot_b.cross(lever_b) + omega_b.cross(omega_b.cross(lever_b));
}

double eotvos_approx_mgal(double lat_deg, double speed_kn, double heading_deg) {
  check_lat(lat_deg);
  // SEG published formula (tests/data/reference/README.md): E = 7.503 V cos φ sin α + 0.004154 V², V in kn
  return 7.503 * speed_kn * std::cos(rad_from_deg(lat_deg)) * std::sin(rad_from_deg(heading_deg)) +
         0.004154 * speed_kn * speed_kn;
}

std::vector<double> harlan_total_correction_mps2(const std::vector<double>& lat_deg, const std::vector<double>& lon_deg,
                                                 const std::vector<double>& h_m, double dt_s) {
  const std::size_t n = lat_deg.size();
  if (lon_deg.size() != n || h_m.size() != n) {
    throw std::invalid_argument("harlan_total_correction_mps2: lat_deg, lon_deg and h_m differ in length (" +
                                std::to_string(n) + ", " + std::to_string(lon_deg.size()) + ", " +
                                std::to_string(h_m.size()) + ")");
  }
  if (n < 3) {
    throw std::invalid_argument("harlan_total_correction_mps2: needs at least 3 samples for central differences, got " +
                                std::to_string(n));
  }
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw std::invalid_argument("dt_s = " + std::to_string(dt_s) + " must be finite and > 0");
  }

  // Harlan 1968 eq. 5: ε = (a − b)/a, i.e. the flattening f (NGS/DGP use b = 6356752.3142 m).
  const double a = GeographicLib::Constants::WGS84_a();
  const double eps = GeographicLib::Constants::WGS84_f();
  const double we = kOmegaEarth_radps;

  std::vector<double> out(n, kNaN);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    bool ok = true;
    for (std::size_t k = i - 1; k <= i + 1; ++k) {
      ok = ok && std::isfinite(lat_deg[k]) && std::abs(lat_deg[k]) <= 90.0 && std::isfinite(lon_deg[k]) &&
           std::isfinite(h_m[k]);
    }
    if (!ok) continue;

    const double phi = rad_from_deg(lat_deg[i]);
    const Derivs lat = central(phi - rad_from_deg(lat_deg[i - 1]), rad_from_deg(lat_deg[i + 1]) - phi, dt_s);
    const Derivs lon = central(angle_step_rad(rad_from_deg(lon_deg[i - 1]), rad_from_deg(lon_deg[i])),
                               angle_step_rad(rad_from_deg(lon_deg[i]), rad_from_deg(lon_deg[i + 1])), dt_s);
    const Derivs ht = central(h_m[i] - h_m[i - 1], h_m[i + 1] - h_m[i], dt_s);
    const double h = h_m[i];

    const double s = std::sin(phi), c = std::cos(phi);
    const double s2 = std::sin(2.0 * phi), c2 = std::cos(2.0 * phi);

    // Harlan 1968: geocentric radius to first order in ε, r′ = a(1 − ε sin²φ), and its time derivatives.
    const double rp = a * (1.0 - eps * s * s);
    const double drp = -a * lat.d1 * eps * s2;
    const double ddrp = -a * lat.d2 * eps * s2 - 2.0 * a * lat.d1 * lat.d1 * eps * c2;

    // Harlan 1968: deviation D of the normal from the geocentric radius, D = atan(ε sin 2φ), and derivatives
    // (the derivatives drop the 1/(1 + ε² sin² 2φ) factor, O(ε²), as NGS/DGP do).
    const double D = std::atan(eps * s2);
    const double dD = 2.0 * lat.d1 * eps * c2;
    const double ddD = 2.0 * lat.d2 * eps * c2 - 4.0 * lat.d1 * lat.d1 * eps * s2;
    const double sD = std::sin(D), cD = std::cos(D);

    // Harlan's local frame: x north, y east, z down. Position r of the vehicle from the Earth's centre
    // and its derivatives relative to that rotating frame.
    const Eigen::Vector3d r(-rp * sD, 0.0, -rp * cD - h);
    const Eigen::Vector3d rdot(-drp * sD - rp * dD * cD, 0.0, -drp * cD + rp * dD * sD - ht.d1);
    const Eigen::Vector3d r2dot(-ddrp * sD - 2.0 * drp * dD * cD - rp * (ddD * cD - dD * dD * sD), 0.0,
                                -ddrp * cD + 2.0 * drp * dD * sD + rp * (ddD * sD + dD * dD * cD) - ht.d2);

    // Inertial angular rate of the local frame and its derivative (Harlan 1968):
    // ω = ((λ̇ + ω_e) cos φ, −φ̇, −(λ̇ + ω_e) sin φ).
    // (DGP writes λ̇ for λ̈ in ω̇_x; ω̇_x does not reach the vertical since r_y = 0.)
    const double lam_rate = lon.d1 + we;
    const Eigen::Vector3d w(lam_rate * c, -lat.d1, -lam_rate * s);
    const Eigen::Vector3d wdot(lon.d2 * c - lam_rate * lat.d1 * s, -lat.d2, -lon.d2 * s - lam_rate * lat.d1 * c);

    // Total inertial acceleration of the vehicle in the rotating frame (Harlan 1968):
    // r̈ + 2ω×ṙ + ω̇×r + ω×(ω×r)
    const Eigen::Vector3d acc = r2dot + (2.0 * w).cross(rdot) + wdot.cross(r) + w.cross(w.cross(r));

    // Minus the Earth's own centrifugal acceleration at r, which normal gravity already contains.
    const Eigen::Vector3d w_e(we * c, 0.0, -we * s);
    const Eigen::Vector3d centrifugal = w_e.cross(w_e.cross(r));

    // Down component of (acc − centrifugal) = correction added to f_U (NGS calc_eotvos_full, "E").
    out[i] = acc.z() - centrifugal.z();
  }
  return out;
}

}  // namespace auvgrav::models
