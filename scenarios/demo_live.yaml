# The main job's mission (README quick start): a 3.5-hour AUV survey streamed over DDS into
# `auvgrav live`. It is survey_lawnmower.yaml made short: the same site, bodies, vehicle and sensor
# (scenario.hpp defaults), four 3-km lines 500 m apart at 200 m depth, a dock tie before and after.
# Differences, and why: the sensor does not settle (settling_mgal 0), because the onboard engine applies a
# bench calibration from days before the dive whose level b0 it re-estimates at the first dock tie
# (`live --ties`): a level, not a settling curve that begins at deployment; everything else is the
# realistic default.
name: demo_live
description: >-
  3.5 h survey at 1.5 m/s and 200 m depth over a basement high and a basin, processed onboard over DDS.
seed: 42

trajectory:
  origin_lat_deg: 63.5
  origin_lon_deg: 5.0
  start_time_utc: 2026-06-01T06:00:00Z
  turn_radius_m: 250.0
  max_accel_mps2: 0.05
  max_vertical_speed_mps: 0.5

plan:
  - static: {label: dock, duration_s: 900, depth_m: 0, tie: true}
  - cruise: {label: transit out, heading_deg: 60, speed_mps: 1.5, depth_m: 200, length_m: 2000}
  - lawnmower: {lines: 4, line_length_m: 3000, line_spacing_m: 500, first_heading_deg: 0, speed_mps: 1.5,
                depth_m: 200, turn: right, first_line_id: 0}
  - return: {speed_mps: 1.5, depth_m: 200}
  - static: {label: dock, duration_s: 900, depth_m: 0, tie: true}

anomaly:
  seafloor_depth_m: 1000.0
  prisms:
    - {west_m: 1000, east_m: 4000, south_m: 2000, north_m: 4500, top_below_seafloor_m: 50,
       thickness_m: 2000, density_contrast_kgm3: 450}
    - {west_m: 5500, east_m: 9000, south_m: 500, north_m: 3500, top_below_seafloor_m: 0,
       thickness_m: 800, density_contrast_kgm3: -300}

environment:
  surface_temp_degC: 12.0
  temp_gradient_degC_per_m: -0.01
  deep_temp_degC: 4.0
  daily_temp_amplitude_degC: 0.5

sensor:
  settling_mgal: [0.0, 0.0, 0.0]

expect:
  - {metric: rms_error_mgal, max: 1.0}

process:
  mode: sisg
  filter: {kind: blackman, length_s: 300, output_interval_s: 10, mode: zero_phase}
  # Two dock ties 3.5 h apart cannot resolve a drift rate: with it free, the fit gave b1 = 28 ± 15
  # mGal/day (seed 42), i.e. ±2 mGal over the mission against a true drift of 0.12 mGal over it. So b1 is
  # not fitted here: the ties give b0, the bench prior the thermal terms.
  calibration: {fit: ties, prior_scenario: bench_calibration.yaml, drift_rate: false}
