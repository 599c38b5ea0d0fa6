#include "auvgrav/models/normal_gravity.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace auvgrav::models {
namespace {

void check_finite(double v, const char* name) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must be finite");
}

void check_lat(double lat_deg) {
  check_finite(lat_deg, "lat_deg");
  if (std::abs(lat_deg) > 90.0) {
    throw std::invalid_argument("lat_deg = " + std::to_string(lat_deg) + " is outside [-90, 90]");
  }
}

}  // namespace

struct NormalGravity::Impl {
  const GeographicLib::NormalGravity& field = GeographicLib::NormalGravity::WGS84();
  double a = GeographicLib::Constants::WGS84_a();
  double f = GeographicLib::Constants::WGS84_f();
  double e2 = f * (2 - f);
};

NormalGravity::NormalGravity() : impl_(std::make_unique<Impl>()) {}
NormalGravity::~NormalGravity() = default;

const NormalGravity& NormalGravity::WGS84() {
  static const NormalGravity instance;
  return instance;
}

double NormalGravity::gamma_mps2(double lat_deg, EllipsoidalHeight h) const {
  check_lat(lat_deg);
  check_finite(h.value_m, "height_m");
  double gy = 0, gz = 0;
  // GeographicLib NormalGravity::Gravity: closed-form exterior field incl. centrifugal (H&M 1967 §2-7).
  impl_->field.Gravity(lat_deg, h.value_m, gy, gz);
  return std::hypot(gy, gz);
}

void NormalGravity::gamma_enu_mps2(double lat_deg, EllipsoidalHeight h, double& gx, double& gy, double& gz) const {
  check_lat(lat_deg);
  check_finite(h.value_m, "height_m");
  gx = 0.0;
  impl_->field.Gravity(lat_deg, h.value_m, gy, gz);
}

double NormalGravity::gamma_surface_mps2(double lat_deg) const {
  check_lat(lat_deg);
  // Somigliana (TR8350.2 eq. 4-1), via GeographicLib's closed form at h = 0.
  return impl_->field.SurfaceGravity(lat_deg);
}

void NormalGravity::gravity_ecef_mps2(double X_m, double Y_m, double Z_m, double& gX, double& gY,
                                      double& gZ) const {
  check_finite(X_m, "X_m");
  check_finite(Y_m, "Y_m");
  check_finite(Z_m, "Z_m");
  // Gravity = gravitation + centrifugal, in ECEF (GeographicLib NormalGravity::U returns both).
  impl_->field.U(X_m, Y_m, Z_m, gX, gY, gZ);
}

void NormalGravity::gravitation_ecef_mps2(double X_m, double Y_m, double Z_m, double& gX, double& gY,
                                          double& gZ) const {
  check_finite(X_m, "X_m");
  check_finite(Y_m, "Y_m");
  check_finite(Z_m, "Z_m");
  impl_->field.V0(X_m, Y_m, Z_m, gX, gY, gZ);
}

double NormalGravity::meridian_radius_m(double lat_deg) const {
  check_lat(lat_deg);
  return radii_from_sin_lat(std::sin(rad_from_deg(lat_deg))).meridian_m;
}

double NormalGravity::prime_vertical_radius_m(double lat_deg) const {
  check_lat(lat_deg);
  return radii_from_sin_lat(std::sin(rad_from_deg(lat_deg))).prime_vertical_m;
}

NormalGravity::Radii NormalGravity::radii_from_sin_lat(double s) const {
  const double w2 = 1.0 - impl_->e2 * s * s;
  // R_M = a (1 − e²) / (1 − e² sin²φ)^{3/2}, R_N = a / (1 − e² sin²φ)^{1/2} (Torge & Müller 2012 eq. 4.15)
  return {impl_->a * (1.0 - impl_->e2) / (w2 * std::sqrt(w2)), impl_->a / std::sqrt(w2)};
}

WaterColumn::WaterColumn(double rho_w_kgm3, double geoid_height_m, double exterior_gradient_mgal_per_m,
                         const NormalGravity& field)
    : field_(&field), rho_w_kgm3_(rho_w_kgm3), geoid_height_m_(geoid_height_m) {
  if (!std::isfinite(rho_w_kgm3) || rho_w_kgm3 < 900.0 || rho_w_kgm3 > 1100.0) {
    throw std::invalid_argument("rho_w_kgm3 = " + std::to_string(rho_w_kgm3) + " is outside [900, 1100] kg/m^3");
  }
  if (!std::isfinite(geoid_height_m) || std::abs(geoid_height_m) > 200.0) {
    throw std::invalid_argument("geoid_height_m = " + std::to_string(geoid_height_m) + " is outside [-200, 200] m");
  }
  if (!std::isfinite(exterior_gradient_mgal_per_m) || exterior_gradient_mgal_per_m < 0.25 ||
      exterior_gradient_mgal_per_m > 0.35) {
    throw std::invalid_argument("exterior_gradient_mgal_per_m = " + std::to_string(exterior_gradient_mgal_per_m) +
                                " is outside [0.25, 0.35] mGal/m");
  }
  // Poisson: inside a layer of density ρ the vertical gradient of g changes by 4πGρ relative to the
  // exterior free-air gradient (physics.md §4; Hinze et al. 2005).
  gradient_mps2_per_m_ =
      mps2_from_mgal(exterior_gradient_mgal_per_m) - 4.0 * kPi * kGravitationalConstant * rho_w_kgm3;
}

double WaterColumn::gamma_sea_surface_mps2(double lat_deg) const {
  return field_->gamma_mps2(lat_deg, EllipsoidalHeight(geoid_height_m_));
}

namespace {
void check_depth(WaterDepth d) {
  if (!std::isfinite(d.value_m) || d.value_m < 0.0) {
    throw std::invalid_argument("depth_m = " + std::to_string(d.value_m) +
                                " must be finite and >= 0 (metres below the sea surface)");
  }
}
}  // namespace

double WaterColumn::gamma_at_depth_mps2(double lat_deg, WaterDepth depth) const {
  check_depth(depth);
  return gamma_sea_surface_mps2(lat_deg) + gradient_mps2_per_m_ * depth.value_m;
}

double WaterColumn::free_water_correction_mps2(WaterDepth depth) const {
  check_depth(depth);
  return -gradient_mps2_per_m_ * depth.value_m;
}

double SurfaceGammaGrid::operator()(const WaterColumn& water, double lat_deg) {
  const double x = lat_deg / kStepDeg;
  const double f = std::floor(x);
  const auto k = static_cast<long long>(f);
  if (k != cell_) {
    cell_ = k;
    g0_ = water.gamma_sea_surface_mps2(std::max(-90.0, static_cast<double>(k) * kStepDeg));
    g1_ = water.gamma_sea_surface_mps2(std::min(90.0, static_cast<double>(k + 1) * kStepDeg));
  }
  return g0_ + (g1_ - g0_) * (x - f);
}

}  // namespace auvgrav::models
