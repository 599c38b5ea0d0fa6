#include "profile.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/scenarios/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace auvgrav::scenarios {
namespace {

constexpr double kPeakOverMean = 1.875;  // max of S'(x) = 30x²(1−x)² at x = 1/2

// A value for messages: 6 significant digits, no trailing zeros.
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double wrap_pi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

Jet2 Transition::at(double t) const {
  if (T <= 0.0 || t >= t0 + T) return Jet2(from + delta);
  if (t <= t0) return Jet2(from);
  const double x = (t - t0) / T;
  const double s = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
  const double s1 = 30.0 * x * x * (1.0 - x) * (1.0 - x);
  const double s2 = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x);
  return {from + delta * s, delta * s1 / T, delta * s2 / (T * T)};
}

double Transition::third(double t) const {
  if (T <= 0.0 || t >= t0 + T || t <= t0) return 0.0;
  const double x = (t - t0) / T;
  return delta * (60.0 - 360.0 * x + 360.0 * x * x) / (T * T * T);  // S'''(x) = 60 - 360x + 360x^2
}

MissionProfile::MissionProfile(const Trajectory& traj) {
  if (traj.legs.empty()) throw std::invalid_argument("trajectory.legs: the plan is empty");
  if (!(traj.turn_radius_m > 0)) throw std::invalid_argument("trajectory.turn_radius_m must be > 0");
  if (!(traj.max_accel_mps2 > 0)) throw std::invalid_argument("trajectory.max_accel_mps2 must be > 0");
  if (!(traj.max_vertical_speed_mps > 0)) throw std::invalid_argument("trajectory.max_vertical_speed_mps must be > 0");
  double t = 0.0;
  double speed = 0.0;
  double course = rad_from_deg(traj.legs.front().heading_deg);
  double depth = traj.legs.front().depth_m;
  for (std::size_t i = 0; i < traj.legs.size(); ++i) {
    const Leg& leg = traj.legs[i];
    const std::string where = "trajectory.legs[" + std::to_string(i) + "]";
    if (leg.depth_m < 0) throw std::invalid_argument(where + ".depth_m must be >= 0");
    LegTiming lt;
    lt.t0 = t;
    lt.line_id = leg.line_id;
    lt.tie = leg.tie;
    lt.is_static = leg.kind == Leg::Kind::kStatic;
    const double target_speed = lt.is_static ? 0.0 : leg.speed_mps;
    if (!lt.is_static && !(target_speed > 0)) throw std::invalid_argument(where + ".speed_mps must be > 0");
    lt.speed = {t, kPeakOverMean * std::abs(target_speed - speed) / traj.max_accel_mps2, speed, target_speed - speed};
    const double dpsi = lt.is_static ? 0.0 : wrap_pi(rad_from_deg(leg.heading_deg) - course);
    const double mean_speed = 0.5 * (speed + target_speed);
    lt.course = {t, std::abs(dpsi) * traj.turn_radius_m / std::max(mean_speed, 0.1), course, dpsi};
    lt.depth = {t, kPeakOverMean * std::abs(leg.depth_m - depth) / traj.max_vertical_speed_mps, depth,
                leg.depth_m - depth};
    double duration = leg.duration_s;
    if (!lt.is_static && leg.length_m > 0) {
      // Track covered during the speed transition is (u0 + u1)/2 · T (S is antisymmetric about 1/2).
      const double d_transition = mean_speed * lt.speed.T;
      duration = lt.speed.T + std::max(0.0, leg.length_m - d_transition) / target_speed;
    }
    duration = std::max({duration, lt.speed.T, lt.course.T, lt.depth.T});
    if (!(duration > 0)) throw std::invalid_argument(where + ": needs duration_s or length_m > 0");
    lt.t1 = t + duration;
    lt.settled_t = t + std::max({lt.speed.T, lt.course.T, lt.depth.T});
    if (lt.tie && lt.t1 - lt.settled_t < kMinTieSettledS) {
      // The leg is stretched to its transitions when they outlast duration_s: then nothing is settled.
      const double transitions_s = lt.settled_t - t;
      std::string parts;
      const auto part = [&](const std::string& what, double T) {
        if (T > 0.0) parts += (parts.empty() ? "" : ", ") + what + " " + number(T) + " s";
      };
      part("depth " + number(depth) + " m -> " + number(leg.depth_m) + " m at max_vertical_speed_mps " +
               number(traj.max_vertical_speed_mps) + ":",
           lt.depth.T);
      part("speed " + number(speed) + " m/s -> 0 at max_accel_mps2 " + number(traj.max_accel_mps2) + ":", lt.speed.T);
      part("turn:", lt.course.T);
      throw LegError(i, "static \"" + leg.label + "\"",
                     "a tie leg needs at least " + number(kMinTieSettledS) +
                         " s settled at the station after its transitions, but they take " + number(transitions_s) +
                         " s (" + parts + ") of its duration_s " + number(leg.duration_s) + " s, leaving " +
                         number(std::max(0.0, leg.duration_s - transitions_s)) +
                         " s settled (a tie of that, or none). Give duration_s >= " +
                         number(transitions_s + kMinTieSettledS) +
                         " s, or give the transitions a leg of their own (a static leg without tie before it)");
    }
    legs_.push_back(lt);
    t = lt.t1;
    speed = target_speed;
    course = wrap_pi(course + dpsi);
    depth = leg.depth_m;
  }
}

void check_timeline(const Trajectory& trajectory) {
  const MissionProfile profile(trajectory);  // the constructor checks
  (void)profile;
}

double MissionProfile::depth_third(double t) const {
  at(t);  // positions the cursor
  return legs_[cursor_].depth.third(t);
}

MissionProfile::State MissionProfile::at(double t) const {
  if (cursor_ >= legs_.size() || t < legs_[cursor_].t0) cursor_ = 0;
  while (cursor_ + 1 < legs_.size() && t >= legs_[cursor_].t1) ++cursor_;
  const LegTiming& lt = legs_[cursor_];
  return {lt.speed.at(t), lt.course.at(t), lt.depth.at(t), &lt};
}

}  // namespace auvgrav::scenarios
