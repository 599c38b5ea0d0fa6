#pragma once
/// @file plan.hpp
/// Pure mission-plan expansion: survey patterns and the return leg become plain cruise legs
/// (scenario.hpp `Leg`). No I/O, no simulation; io/scenario_file.cpp calls these while reading a
/// scenario file, and tests/scenarios/plan_test.cpp checks the geometry.
///
/// Geometry is in the local horizontal plane at the origin (ENU, metres); a leg of heading ψ
/// (clockwise from true north, conventions.hpp) and horizontal length L moves the vehicle by
/// (east, north) = L · (sin ψ, cos ψ).

#include "auvgrav/scenarios/scenario.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvgrav::scenarios {

/// A lawnmower (boustrophedon) survey pattern.
///
/// Expands into 2·lines − 1 cruise legs: survey lines of length line_length_m alternating between
/// heading h = first_heading_deg and h + 180°, joined by cross-track legs of length line_spacing_m
/// that all have the same heading, h + 90° (turn right) or h − 90° (turn left), so the pattern
/// advances to the right (left) of the first line. Line legs carry line_id = first_line_id + i
/// (i = 0 … lines − 1) and the label "line <id>"; cross-track legs carry line_id −1 and the label
/// "cross-track <id>-<id+1>". Every leg has the same speed and depth.
struct Lawnmower {
  enum class Turn { kLeft, kRight };
  int lines = 1;                   ///< number of survey lines, ≥ 1
  double line_length_m = 0.0;      ///< > 0
  double line_spacing_m = 0.0;     ///< > 0 (ignored when lines == 1)
  double first_heading_deg = 0.0;  ///< heading of the first line, [0, 360)
  double speed_mps = 0.0;          ///< > 0
  double depth_m = 0.0;            ///< ≥ 0, below the sea surface
  Turn turn = Turn::kRight;        ///< direction of the first turn
  int first_line_id = 0;           ///< ≥ 0
};

/// Expands a lawnmower into cruise legs (see Lawnmower).
/// @throws std::invalid_argument naming the field when a value is out of range or non-finite.
std::vector<Leg> expand_lawnmower(const Lawnmower& pattern);

/// Horizontal track length of a leg, m: length_m when set (> 0), otherwise speed_mps × duration_s
/// (0 for static legs).
double horizontal_length_m(const Leg& leg);

/// Horizontal displacement of the vehicle, local ENU, metres.
struct Displacement {
  double east_m = 0.0;
  double north_m = 0.0;
};

/// Dead-reckoned end point of `legs` relative to the start, treating every leg as a straight segment
/// of horizontal_length_m along its heading. This ignores the finite turn radius and the speed ramps at
/// leg starts (the simulator flies both), so the simulated end point differs from this one by up to
/// about a turn radius per heading change; for planning a return leg that is good enough (the return
/// leg is a plan, not a navigation solution).
Displacement dead_reckon(const std::vector<Leg>& legs);

/// A straight cruise leg from the dead-reckoned end of `previous` back to the origin, label "return",
/// line_id −1: heading = atan2(−east, −north) in [0, 360), length = √(east² + north²).
/// @throws std::invalid_argument if speed_mps ≤ 0, depth_m < 0, an input is non-finite, or the plan
///         already ends within 1 mm of the origin (nothing to return).
Leg return_leg(const std::vector<Leg>& previous, double speed_mps, double depth_m);

/// Least time a tie leg must spend *settled* at its station, s: after its own transitions (the turn, the
/// speed change to 0 and the depth change, e.g. the ascent to the dock: scenarios/src/profile.hpp) are
/// complete. The simulator's tie value is the mean of the true |g| over that settled time, and the engine's
/// tie window is the same; a tie leg the transitions use up would record no tie at all (the engine then
/// fits from the remaining ties without a word), and one of a few seconds would be a tie in name only.
/// 60 s is the seed's one-minute average (one 60-s mean of a 1 Hz log), the least a station reading is.
inline constexpr double kMinTieSettledS = 60.0;

/// A leg of Trajectory::legs that cannot be flown as planned. what() is "trajectory.legs[i] (static
/// \"label\"): reason"; reason() is the part after the colon, for callers that name the leg their own way.
class LegError : public std::invalid_argument {
 public:
  LegError(std::size_t leg_index, const std::string& leg_name, const std::string& reason)
      : std::invalid_argument("trajectory.legs[" + std::to_string(leg_index) + "] (" + leg_name + "): " + reason),
        leg_index_(leg_index),
        reason_(reason) {}
  std::size_t leg_index() const { return leg_index_; }
  const std::string& reason() const { return reason_; }

 private:
  std::size_t leg_index_;
  std::string reason_;
};

/// Lays the legs out in time as the simulator flies them (speed, turn and depth transitions) and checks
/// what only the timeline shows: every tie leg keeps at least kMinTieSettledS after its transitions.
/// @throws LegError naming the leg, the transition times against its duration and the duration it needs;
///         std::invalid_argument for a trajectory the simulator refuses otherwise.
void check_timeline(const Trajectory& trajectory);

/// Wraps a heading into [0, 360) degrees.
double wrap_heading_deg(double heading_deg);

}  // namespace auvgrav::scenarios
