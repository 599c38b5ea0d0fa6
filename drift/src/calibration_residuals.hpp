#pragma once
/// @file calibration_residuals.hpp
/// Private to auvgrav::drift (includes Ceres): the residual functors of fit_calibration, in the style
/// of the Ceres examples (templated operator(), static Create). Also used by tests/drift to check
/// their Jacobians with ceres::GradientChecker.
///
/// Parameter blocks are scalars in solver units chosen so that they are O(1) for a typical sensor:
/// b0, a and the group offsets in mGal, b1 in mGal/day, c in mGal/K, d in mGal/(K/h), τ in days.
/// The functors convert to SI and evaluate DriftModel + ThermalModel (physics.md §5).

#include "auvgrav/drift/drift_model.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/thermal/thermal_model.hpp"

#include <ceres/ceres.h>

namespace auvgrav::drift::detail {

/// SI value of one unit of each solver block (index = Parameter), and of a group offset.
inline constexpr double kBlockToSI[6] = {kMps2PerMgal, kMps2PerMgal, kMps2PerMgal,
                                         kMps2PerMgal * 3600.0,  // mGal/(K/h) → (m/s²)/(K/s)
                                         kMps2PerMgal, 1.0};
inline constexpr double kOffsetToSI = kMps2PerMgal;

/// Residual of one observation, whitened:
///   r = (b0 + b1·Δt + a·(1 − e^{−Δt/τ}) + c·(T − T_ref) + d·dT/dt + offset − error) / σ
/// `offset` is the observation's group offset (a constant zero block for known-reference data).
struct ObservationResidual {
  ObservationResidual(double dt_day, double temp_degC, double dtemp_dt_Kps, double t_ref_degC,
                      double error_mps2, double sigma_mps2)
      : dt_day_(dt_day),
        temp_degC_(temp_degC),
        dtemp_dt_Kps_(dtemp_dt_Kps),
        t_ref_degC_(t_ref_degC),
        error_mps2_(error_mps2),
        sigma_mps2_(sigma_mps2) {}

  template <typename T>
  bool operator()(const T* const b0, const T* const b1, const T* const c, const T* const d,
                  const T* const a, const T* const tau, const T* const offset, T* residual) const {
    DriftModel<T> drift;
    drift.b0_mps2 = T(kBlockToSI[0]) * b0[0];
    drift.b1_mps2_per_day = T(kBlockToSI[1]) * b1[0];
    drift.a_mps2 = T(kBlockToSI[4]) * a[0];
    drift.tau_day = T(kBlockToSI[5]) * tau[0];
    thermal::ThermalModel<T> thermal;
    thermal.c_mps2_per_K = T(kBlockToSI[2]) * c[0];
    thermal.d_mps2_per_Kps = T(kBlockToSI[3]) * d[0];
    thermal.t_ref_degC = t_ref_degC_;
    residual[0] = (drift.error_mps2(dt_day_) + thermal.error_mps2(temp_degC_, dtemp_dt_Kps_) +
                   T(kOffsetToSI) * offset[0] - T(error_mps2_)) /
                  T(sigma_mps2_);
    return true;
  }

  static ceres::CostFunction* Create(double dt_day, double temp_degC, double dtemp_dt_Kps, double t_ref_degC,
                                     double error_mps2, double sigma_mps2) {
    return new ceres::AutoDiffCostFunction<ObservationResidual, 1, 1, 1, 1, 1, 1, 1, 1>(
        new ObservationResidual(dt_day, temp_degC, dtemp_dt_Kps, t_ref_degC, error_mps2, sigma_mps2));
  }

 private:
  double dt_day_, temp_degC_, dtemp_dt_Kps_, t_ref_degC_, error_mps2_, sigma_mps2_;
};

/// Gaussian prior on (c, d) in solver units: r = R · ([c, d] − [c0, d0]), R upper triangular with
/// RᵀR = the prior's information matrix (R = [[1/σ_c, 0], [0, 0]] for a prior on c alone).
struct ThermalPriorResidual {
  ThermalPriorResidual(double c0, double d0, double r00, double r01, double r11)
      : c0_(c0), d0_(d0), r00_(r00), r01_(r01), r11_(r11) {}

  template <typename T>
  bool operator()(const T* const c, const T* const d, T* residual) const {
    const T dc = c[0] - T(c0_);
    const T dd = d[0] - T(d0_);
    residual[0] = T(r00_) * dc + T(r01_) * dd;
    residual[1] = T(r11_) * dd;
    return true;
  }

  static ceres::CostFunction* Create(double c0, double d0, double r00, double r01, double r11) {
    return new ceres::AutoDiffCostFunction<ThermalPriorResidual, 2, 1, 1>(
        new ThermalPriorResidual(c0, d0, r00, r01, r11));
  }

 private:
  double c0_, d0_, r00_, r01_, r11_;
};

/// Gaussian prior on one parameter block in solver units: r = (p − p0) / σ.
struct ScalarPriorResidual {
  ScalarPriorResidual(double p0, double sigma) : p0_(p0), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    residual[0] = (p[0] - T(p0_)) / T(sigma_);
    return true;
  }
  static ceres::CostFunction* Create(double p0, double sigma) {
    return new ceres::AutoDiffCostFunction<ScalarPriorResidual, 1, 1>(new ScalarPriorResidual(p0, sigma));
  }

 private:
  double p0_, sigma_;
};

}  // namespace auvgrav::drift::detail
