#pragma once
/// @file normal_gravity.hpp
/// WGS84 normal gravity above the ellipsoid, and its reduction through a water column.
///
/// Two deliberately different types:
///   - NormalGravity evaluates the *exterior* closed-form field (GeographicLib NormalGravity::WGS84(),
///     Heiskanen & Moritz 1967 §2-7; Somigliana at h = 0). It takes an EllipsoidalHeight, a point in
///     air or at the surface; it is not valid inside the water layer.
///   - WaterColumn evaluates normal gravity *below the sea surface* with the free-water gradient
///     (0.3086 − 4πGρ_w) mGal/m (physics.md §4; shipgrav uses 0.22242 mGal/m for ρ_w = 1027).
///     It takes a WaterDepth. Because the two take different argument types, a depth can never be
///     passed to the exterior formula by accident (there is no implicit conversion).

#include "auvgrav/models/conventions.hpp"

#include <memory>

namespace auvgrav::models {

/// Ellipsoidal height, metres, up positive. Explicit construction only.
struct EllipsoidalHeight {
  explicit constexpr EllipsoidalHeight(double m) : value_m(m) {}
  double value_m;
};

/// Depth below the sea surface, metres, down positive (must be ≥ 0). Explicit construction only.
struct WaterDepth {
  explicit constexpr WaterDepth(double m) : value_m(m) {}
  double value_m;
};

/// Exterior WGS84 normal gravity (includes the centrifugal term). Immutable; thread-safe.
class NormalGravity {
 public:
  /// The standard WGS84 instance.
  static const NormalGravity& WGS84();

  /// Magnitude of normal gravity, m/s², at geodetic latitude lat_deg ∈ [−90, 90] and height h.
  /// @throws std::invalid_argument for non-finite input or |lat_deg| > 90.
  double gamma_mps2(double lat_deg, EllipsoidalHeight h) const;

  /// Normal gravity vector in local ENU, m/s² (up component negative), as GeographicLib's
  /// NormalGravity::Gravity gives it (east component is zero by symmetry).
  void gamma_enu_mps2(double lat_deg, EllipsoidalHeight h, double& gx, double& gy, double& gz) const;

  /// Somigliana closed form at h = 0, m/s² (NIMA TR8350.2 eq. 4-1).
  double gamma_surface_mps2(double lat_deg) const;

  /// Normal gravity vector in ECEF, m/s², at an ECEF point (includes centrifugal acceleration).
  /// Used by the simulator to compute the true field independently of the engine's reductions.
  void gravity_ecef_mps2(double X_m, double Y_m, double Z_m, double& gX, double& gY, double& gZ) const;

  /// Gravitational attraction only (no centrifugal term) in ECEF, m/s², of the normal field
  /// (GeographicLib NormalGravity::V0). gravity = gravitation + ω²(X, Y, 0).
  void gravitation_ecef_mps2(double X_m, double Y_m, double Z_m, double& gX, double& gY, double& gZ) const;

  /// Meridian radius of curvature R_M and prime-vertical radius R_N of the WGS84 ellipsoid, metres.
  double meridian_radius_m(double lat_deg) const;
  double prime_vertical_radius_m(double lat_deg) const;
  /// Both radii from sin φ (the caller has it and has checked φ): the same expressions, the same bits.
  struct Radii {
    double meridian_m;
    double prime_vertical_m;
  };
  Radii radii_from_sin_lat(double sin_lat) const;

  ~NormalGravity();
  NormalGravity(const NormalGravity&) = delete;
  NormalGravity& operator=(const NormalGravity&) = delete;

 private:
  NormalGravity();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Normal gravity inside the water column, reduced to the sea surface with the free-water gradient.
/// The sea surface sits at ellipsoidal height N (geoid height, configurable, default 0 m).
class WaterColumn {
 public:
  /// @param rho_w_kgm3 sea-water density, kg/m³, in [900, 1100] (default 1027).
  /// @param geoid_height_m geoid height N of the mean sea surface above the ellipsoid, m, |N| ≤ 200.
  /// @param exterior_gradient_mgal_per_m the free-air gradient the free-water one derives from
  ///        (default 0.3086 mGal/m; Hinze et al. 2005).
  /// @throws std::invalid_argument naming the parameter when a value is out of range or non-finite.
  explicit WaterColumn(double rho_w_kgm3 = 1027.0, double geoid_height_m = 0.0,
                       double exterior_gradient_mgal_per_m = 0.3086,
                       const NormalGravity& field = NormalGravity::WGS84());

  /// Free-water gradient dγ/dd, (m/s²)/m, positive: gravity increases with depth in the water layer.
  /// = exterior gradient − 4πGρ_w.
  double free_water_gradient_mps2_per_m() const { return gradient_mps2_per_m_; }

  /// γ at the sea surface above (lat_deg), m/s²: the exterior field at h = N.
  double gamma_sea_surface_mps2(double lat_deg) const;

  /// Normal gravity expected at depth d inside the water layer, m/s²: γ(N) + gradient · d.
  /// @throws std::invalid_argument if depth < 0 or non-finite.
  double gamma_at_depth_mps2(double lat_deg, WaterDepth depth) const;

  /// Free-water correction, m/s², to be *added* to g observed at depth d to reduce it to the sea
  /// surface: −gradient · d (negative below the surface).
  /// @throws std::invalid_argument if depth < 0 or non-finite.
  double free_water_correction_mps2(WaterDepth depth) const;

  double rho_w_kgm3() const { return rho_w_kgm3_; }
  double geoid_height_m() const { return geoid_height_m_; }

 private:
  const NormalGravity* field_;
  double rho_w_kgm3_;
  double geoid_height_m_;
  double gradient_mps2_per_m_;
};

/// Normal gravity at the sea surface against latitude, linearly interpolated between exact values on a
/// 0.001° grid, refreshed only when the latitude leaves its cell (an AUV crosses one in ~70 s): for the
/// per-sample hot paths of the engine and the simulator. Interpolation error
/// ≤ h²/8·max|∂²γ/∂φ²| = (1.745e-5 rad)²/8 × 0.104 m/s² ≈ 4e-12 m/s² (4e-7 mGal). Not thread-safe.
class SurfaceGammaGrid {
 public:
  static constexpr double kStepDeg = 1e-3;
  double operator()(const WaterColumn& water, double lat_deg);

 private:
  long long cell_ = -(1LL << 62);
  double g0_ = 0, g1_ = 0;
};

}  // namespace auvgrav::models
