// A scenario with every error source and every motion off, shared by the simulator and round-trip tests:
// only the physics of the trajectory remains. The sensor's IIR filter stays on (the engine models it);
// tests that check the raw specific force switch it off themselves.
#pragma once

#include "auvgrav/scenarios/simulator.hpp"

namespace auvgrav::test {

inline scenarios::Scenario quiet_scenario() {
  scenarios::Scenario s;
  s.name = "quiet";
  s.trajectory.origin_lat_deg = 45.0;
  s.trajectory.origin_lon_deg = -125.0;
  s.trajectory.start_time_utc = "2015-04-23T00:00:00Z";
  s.motion.heave.enabled = s.motion.pitch.enabled = s.motion.roll.enabled = s.motion.heading_wander.enabled = false;
  scenarios::Sensor& n = s.sensor;
  n.clipping_enabled = false;
  n.quantum_mps2 = 0;
  n.bias_enabled = n.scale_enabled = n.misalignment_enabled = n.mount_enabled = false;
  n.drift_enabled = n.thermal_enabled = n.noise_enabled = false;
  n.lever_arm_m[0] = n.lever_arm_m[1] = n.lever_arm_m[2] = 0;
  s.navigation.errors_enabled = false;
  s.ties.errors_enabled = false;
  return s;
}

/// A leg of the trajectory plan: kind, heading (deg), speed (m/s), depth (m), duration (s).
inline scenarios::Leg leg(scenarios::Leg::Kind kind, double heading, double speed, double depth, double duration) {
  scenarios::Leg l;
  l.kind = kind;
  l.heading_deg = heading;
  l.speed_mps = speed;
  l.depth_m = depth;
  l.duration_s = duration;
  return l;
}

}  // namespace auvgrav::test
