# seafloor_rests.yaml — static periods as calibration data (issue #4, part A).
#
# A 30-hour mission with a single dock tie at the start: after it the vehicle never comes back to a station
# of known gravity. Between survey boxes at 200 m it rests on the seafloor (600 m) five times, 3.4–3.6 h
# each (planned at sites A, A, B, B, A). The true gravity at a resting site is unknown but constant, so each
# rest constrains the change of the sensor error (here 0.1 mGal of drift against 2.6 mGal of thermal change
# while the housing cools after the descent); the one tie fixes the level b0.
#
# Revisits: the simulated boxes do not close exactly (the turns and speed ramps of the profile), so the
# revisits land ~250 m from the first visit (A1/A2, B1/B2; the last rest, planned at A, lands 2 km away and
# is a site of its own). The bodies are placed 4 km and more from the rest sites, so that the true anomaly
# differs by only 0.002–0.005 mGal between visits, and site_radius_m is 400 m (process: below): 5 rests in
# 3 sites.
#
# Measured (seeds 20260415, 2, 3; the true drift of V is 0.795 mGal/day):
#   fit ties+static, offsets per site:   RMS 0.121 / 0.066 / 0.069 mGal, error drift 0.070 / 0.011 / 0.027
#                                        mGal/day, b1 = 0.721 / 0.784 / 0.811 ± 0.021 mGal/day
#   the same, offsets per period:        RMS 0.096 / 0.067 / 0.085 mGal, b1 = 0.773 / 0.781 / 0.870 ± 0.07
#   The bins' σ is inflated for their correlation (AR(1) from the first fit's residuals, lag-1 ≈ 0.5;
#   mission_processing.hpp); even so, with site offsets b1 scatters by ~0.04, about 2× its stated σ: each
#   rest carries a slow residual of a few 0.01 mGal (the motion removal of the hovering vehicle, see
#   motion:) that one offset per site turns into drift.
#   fit ties (the one tie only, seed 20260415): RMS 1.09 mGal, error drift 1.43 mGal/day (b1 = −0.65 ± 0.70
#   from the hour at the dock).
#   fit static (no tie, seed 20260415): b0 reported not observable and left at 0, so the track is off by b0
#   (RMS 19.9 mGal) while its drift is right (0.066 mGal/day).
# The detector's thresholds (calibration.static below) are the documented defaults (static_detector.hpp).
# The motion is calm (see motion: below, and why).
#
# Everything not given here takes the default of scenarios/scenario.hpp; survey_lawnmower.yaml lists every key
# with the source of its value. Sources: [physics] shared/reference/physics.md, [hpp] scenario.hpp's default.

name: seafloor_rests
description: >-
  30 hours: one dock tie, then survey boxes at 200 m depth with five rests on the seafloor (600 m) at two
  sites; the drift between the rests is fitted from them (one free offset per site), b0 from the tie.
seed: 20260415

trajectory:
  origin_lat_deg: 58.0             # assumed site (not a real survey)
  origin_lon_deg: 10.0
  start_time_utc: 2026-04-15T06:00:00Z
  turn_radius_m: 250.0
  max_accel_mps2: 0.05
  max_vertical_speed_mps: 0.5

plan:
  # Descents and ascents happen in place (static legs change depth at 0.5 m/s), so that the horizontal legs
  # are at constant depth and the boxes close: every box leg starts with the same 90° left turn at full
  # speed, which makes the rectangle close up to the speed ramps at its ends (the detector reports the
  # positions; the revisits land within ~100 m of the first visit).
  - static: {label: dock, duration_s: 3600, depth_m: 0, tie: true}
  - cruise: {label: to site A, heading_deg: 90, speed_mps: 1.5, depth_m: 0, length_m: 1000}
  - static: {label: rest A1, duration_s: 14400, depth_m: 600}
  - static: {label: up at A, duration_s: 1500, depth_m: 200}
  # Box 1 at 200 m: north, west, south, east (4 km × 3 km), left turns, back over A.
  - cruise: {label: box 1 north, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 3000}
  - cruise: {label: box 1 west, heading_deg: 270, speed_mps: 1.5, depth_m: 200, length_m: 4000}
  - cruise: {label: box 1 south, heading_deg: 180, speed_mps: 1.5, depth_m: 200, length_m: 3000}
  - cruise: {label: box 1 east, heading_deg: 90, speed_mps: 1.5, depth_m: 200, length_m: 4000}
  - static: {label: rest A2, duration_s: 14400, depth_m: 600}
  - static: {label: up at A, duration_s: 1500, depth_m: 200}
  # Over to site B, 5 km east (no turn: the course is already east).
  - cruise: {label: to site B, heading_deg: 90, speed_mps: 1.5, depth_m: 200, length_m: 5000}
  - static: {label: rest B1, duration_s: 14400, depth_m: 600}
  - static: {label: up at B, duration_s: 1500, depth_m: 200}
  # Box 2 from B, the same shape: back over B.
  - cruise: {label: box 2 north, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 3000}
  - cruise: {label: box 2 west, heading_deg: 270, speed_mps: 1.5, depth_m: 200, length_m: 4000}
  - cruise: {label: box 2 south, heading_deg: 180, speed_mps: 1.5, depth_m: 200, length_m: 3000}
  - cruise: {label: box 2 east, heading_deg: 90, speed_mps: 1.5, depth_m: 200, length_m: 4000}
  - static: {label: rest B2, duration_s: 14400, depth_m: 600}
  - static: {label: up at B, duration_s: 1500, depth_m: 200}
  # Box 1 again from A: west to A first (a U-turn), then the box.
  - cruise: {label: back to A, heading_deg: 270, speed_mps: 1.5, depth_m: 200, length_m: 5000}
  - static: {label: rest A3, duration_s: 14400, depth_m: 600}
  - static: {label: up at A, duration_s: 1500, depth_m: 200}
  - cruise: {label: last line, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 6000}

motion:
  # The simulator applies one motion model to the whole mission, static legs included, so on the seafloor
  # the vehicle "hovers" with this motion. At survey_lawnmower.yaml's amplitudes (heave ±0.3 m, pitch ±1°,
  # roll ±0.5°, heading ±1°) the motion-removal residual at rest is ±0.5 mGal over minutes (rectified
  # attitude motion), which the 60-s bins' scatter does not see, and the fitted drift rate is biased
  # (measured: b1 = −0.37 ± 0.15 mGal/day against the true ~0.8). A vehicle resting on the seafloor does not
  # move; at depth, away from the waves, the lines are flown calmly too. Calm motion (a fifth to a sixth of
  # the survey's) stands for both here.
  heave: {enabled: true, amplitude_m: 0.05, f_min_hz: 0.02, f_max_hz: 0.1}
  pitch: {enabled: true, amplitude_deg: 0.2, f_min_hz: 0.02, f_max_hz: 0.1}
  roll: {enabled: true, amplitude_deg: 0.1, f_min_hz: 0.02, f_max_hz: 0.1}
  heading_wander: {enabled: true, amplitude_deg: 0.3, f_min_hz: 0.002, f_max_hz: 0.02}

anomaly:
  seafloor_depth_m: 600.0
  prisms:
    # A basement high west of box 1 and a dense body east of site B, 4 km and more from the rest sites (see
    # the top): a flank signal of a few tenths of a mGal along the lines.
    - {west_m: -7000, east_m: -4500, south_m: 1000, north_m: 3000, top_below_seafloor_m: 50,
       thickness_m: 1500, density_contrast_kgm3: 400}
  point_masses:
    - {east_m: 10500, north_m: 2500, depth_below_seafloor_m: 300, mass_kg: 2.0e12}

environment:
  tide_enabled: true
  surface_temp_degC: 12.0
  temp_gradient_degC_per_m: -0.01  # 10 degC at 200 m, 6 degC on the seafloor at 600 m
  deep_temp_degC: 4.0
  daily_temp_amplitude_degC: 0.5

sensor:
  # The survey's instrument (survey_lawnmower.yaml) with linear drift plus a slow settling on Z.
  drift_enabled: true
  drift_mgal_per_day: [0.5, -0.4, 0.8]
  settling_mgal: [0.0, 0.0, 0.0]
  thermal_enabled: true
  thermal_mgal_per_degC: [0.5, 0.5, 1.0]
  t_ref_degC: 10.0
  housing_time_constant_s: 1800.0

navigation:
  rate_hz: 2.0                     # 2 Hz keeps the test short; the engine interpolates the nav

ties:
  sigma_mgal: 0.02
  errors_enabled: true

expect:
  - {metric: rms_error_mgal, max: 0.3}      # fit ties alone (one tie) measured 1.09: this needs the rests
  - {metric: drift_mgal_per_day, max: 0.2}  # fit ties alone measured 1.43 mGal/day

process:
  mode: sisg
  filter: {kind: blackman, length_s: 300, output_interval_s: 10, mode: zero_phase}
  calibration:
    fit: ties+static               # the dock tie fixes b0; the rests give b1 (and with the prior, c)
    prior_scenario: bench_calibration.yaml
    drift_rate: true
    thermal: true
    settling: false
    static:
      detect: true                 # the rests are found in the data (defaults: static_detector.hpp)
      offsets: site                # one unknown gravity per site: the revisits constrain the drift
      site_radius_m: 400           # the simulated revisits land 250 m from the first visit (see the top)
