# survey_deep_3000m.yaml — a survey at 3000 m depth with long pitched descents and ascents (issue 12).
#
# The survey_lawnmower site, sensor, motion, navigation and processing (see that file for the sources of
# every value), flown at 3000 m: the vehicle descends from the dock tie at its survey speed and the
# simulator's 0.5 m/s vertical limit, i.e. at 18.4° for 100 min over 9 km, flies 8 lines of 5 km, and
# ascends the same way (heading south, 100 min) to the second tie. The horizontal-axis biases
# (±20 mGal) leak into gravity by b·(ū − u_ref) over the whole descent and ascent: 3–6 mGal for 3.4 h of
# the 13.6-h mission. `process` estimates b from the starts and ends of the descent and ascent
# (calibration.horizontal_bias, drift/horizontal_bias.hpp) and removes the leak.

name: survey_deep_3000m
description: >-
  13.6 h survey at 1.5 m/s and 3000 m depth: 100-min descent and ascent at 18.4°, 8 lines of 5 km, 500 m
  apart, over a buried basement high, a basin and a dense body 1 km below the vehicle, with surface ties
  before the descent and after the ascent.
seed: 20261212

trajectory:
  origin_lat_deg: 63.5
  origin_lon_deg: 5.0
  start_time_utc: 2026-06-01T06:00:00Z
  turn_radius_m: 250.0
  max_accel_mps2: 0.05
  max_vertical_speed_mps: 0.5    # as the survey: with 1.5 m/s forward, an 18.4° descent

plan:
  - static: {label: dock before, duration_s: 3600, depth_m: 0, tie: true}
  # 3000 m at 0.5 m/s: 6000 s, 9 km north; the leg is 10 km so that the last km is level.
  - cruise: {label: descent, heading_deg: 0, speed_mps: 1.5, depth_m: 3000, length_m: 10000}
  # Lines x 0…3500 m, y 10…15 km, ids 0…7; line 7 ends going south at about (3500, 10000).
  - lawnmower:
      lines: 8
      line_length_m: 5000
      line_spacing_m: 500
      first_heading_deg: 0
      speed_mps: 1.5
      depth_m: 3000
      turn: right
      first_line_id: 0
  # Ascent south along x = 3500 m: 100 min at 18.4°, then 1 km at the surface, to the second tie.
  - cruise: {label: ascent, heading_deg: 180, speed_mps: 1.5, depth_m: 0, length_m: 10000}
  - static: {label: dock after, duration_s: 3600, depth_m: 0, tie: true}

motion:
  # Band-limited random motion with the amplitudes of [issue3] (AUV depth-keeping and attitude control).
  heave: {enabled: true, amplitude_m: 0.3, f_min_hz: 0.02, f_max_hz: 0.1}
  pitch: {enabled: true, amplitude_deg: 1.0, f_min_hz: 0.02, f_max_hz: 0.1}
  roll: {enabled: true, amplitude_deg: 0.5, f_min_hz: 0.02, f_max_hz: 0.1}
  heading_wander: {enabled: true, amplitude_deg: 1.0, f_min_hz: 0.002, f_max_hz: 0.02}  # crab, currents
  tilt_pitch_deg_per_day: 0.0    # slow tilt is for seafloor frames only
  tilt_roll_deg_per_day: 0.0

shaking:
  enabled: false                 # no earthquake on this mission (see strong_motion.yaml)

anomaly:
  # Flat seafloor 1000 m below the survey depth. Positions are local ENU metres from the origin; depths are
  # below the seafloor. The bodies lie under the box (y 10…15 km); the descent and ascent tracks pass
  # beside them, so the field changes under the vehicle while it is pitched.
  seafloor_depth_m: 4000.0
  prisms:
    - {west_m: 500, east_m: 3000, south_m: 11000, north_m: 13500, top_below_seafloor_m: 50,
       thickness_m: 2000, density_contrast_kgm3: 450}
    - {west_m: 2000, east_m: 5000, south_m: 12500, north_m: 15500, top_below_seafloor_m: 0,
       thickness_m: 800, density_contrast_kgm3: -300}
  point_masses:
    - {east_m: 1500, north_m: 14000, depth_below_seafloor_m: 250, mass_kg: 3.0e12}
  gradient_east_mgal_per_km: 0.0
  gradient_north_mgal_per_km: 0.0

environment:
  water_density_kgm3: 1027.0     # [physics] §4: free-water gradient 0.3086 − 4πGρ_w = 0.2225 mGal/m
  geoid_height_m: 0.0            # sea surface on the ellipsoid (the reduction takes it as configured)
  tide_enabled: true             # [physics] §4: Longman (1959) solid-earth tide, ±0.15 mGal
  surface_temp_degC: 12.0        # assumed summer surface water at 63° N
  temp_gradient_degC_per_m: -0.01  # [hpp] simple linear thermocline
  deep_temp_degC: 4.0            # [hpp] deep water temperature floor
  daily_temp_amplitude_degC: 0.5 # [hpp] daily cycle of the water temperature

sensor:
  # The triax as in the seed's strap-down gravimeter test [seed], with an error model of the size
  # physics.md §5 describes.
  log_rate_hz: 1.0               # [seed] "Data was logged at 1 Hz"
  internal_rate_hz: 20.0         # [hpp] assumed rate of the electronics' IIR (not given in the seed)
  iir_corner_hz: 0.16            # [seed] "IIR filter was set at IA=13 (0.16 Hz corner frequency)"
  iir_enabled: true
  full_scale_g: 3.0              # [seed] "+/- 3G full-scale triaxial accelerometer"
  clipping_enabled: true
  quantum_mps2: 3.0e-8           # [seed] parts-per-billion resolution: ~1e-9 of the 29.4 m/s² full scale
  bias_enabled: true
  bias_mgal: [20.0, -15.0, 8.0]  # [hpp] tens of mGal (a few ppm of full scale): unknown until tied
  scale_enabled: true
  scale_ppm: [5.0, -3.0, 2.0]    # [hpp] ppm-level scale-factor error after calibration
  misalignment_enabled: true
  misalignment_urad: [20.0, -10.0, 15.0]  # [hpp] residual after the factory 24-position tumble test [seed]
  mount_enabled: true
  mount_pitch_deg: 0.3           # [seed] appendix: the external alignment is "within about 1 degree or less"
  mount_roll_deg: -0.2
  mount_yaw_deg: 0.5
  lever_arm_m: [0.0, 0.5, -0.2]  # [hpp] nav reference → sensor, body RFU (a metre-scale vehicle)
  drift_enabled: true
  drift_mgal_per_day: [0.5, -0.4, 0.8]  # [seed] inside the 1 mGal/day strap-down goal
  settling_mgal: [0.0, 0.0, 1.5]        # [physics] §5: linear + exponential drift of quartz triaxes
  settling_tau_day: 0.5
  thermal_enabled: true
  thermal_mgal_per_degC: [0.5, 0.5, 1.0]  # [hpp] residual after factory compensation; [seed] needed a
                                          # linear thermal correction for 2 °C
  t_ref_degC: 10.0
  housing_time_constant_s: 1800.0  # [hpp] pressure housing: sensor temperature lags the water by ~30 min
  noise_enabled: true
  white_mps2_per_rthz: 2.0e-7    # [physics] §6: precision ~1e-8 of full scale; 0.02 mGal/√Hz
  flicker_mps2_per_rthz_at_1mhz: 1.0e-6  # [hpp] 1/f component, 0.1 mGal/√Hz at 1 mHz

navigation:
  # DVL-aided INS with a pressure depth sensor and periodic USBL fixes [issue3], [auv].
  rate_hz: 10.0                  # [issue3] nav.csv at its own rate, 10 Hz default
  time_offset_s: 0.0
  time_jitter_s: 0.0             # stamp jitter, off here: each fix's stamp errs by uniform ±time_jitter_s
                                 # (1σ = time_jitter_s/√3), its values are of the true time; < 0.25/rate_hz
  errors_enabled: true
  position_drift_fraction: 0.001 # [issue3] random walk ~0.1 % of distance travelled
  fix_interval_s: 600.0          # [hpp] USBL-like fix every 10 min resets the position error
  fix_sigma_m: 2.0               # [hpp] USBL fix accuracy at ~1–2 km slant range
  velocity_noise_mps: 0.01       # [issue3], [auv] DVL white noise ~0.01 m/s
  velocity_bias_mps: 0.002       # [hpp]
  heading_noise_deg: 0.05        # [issue3], [auv] INS heading ~0.05°
  heading_bias_deg: 0.05
  pitch_roll_noise_deg: 0.01     # [issue3] pitch/roll ~0.01°
  pitch_roll_bias_deg: 0.01
  depth_noise_m: 0.01            # [issue3] pressure depth ~0.01 m
  dropout_probability: 0.0

ties:
  sigma_mgal: 0.02               # [hpp] a land/dock tie to an absolute station: ~0.02 mGal
  errors_enabled: true

# What the engine must achieve here against truth (the crossover bounds are checked by the ctest
# scenario_survey_crosslines, tests/scenario_crosslines, which runs auvgrav crossovers on the track).
# The issue's target: 0.8 mGal RMS over all outputs, descents and ascents included. Measured with the
# in-mission bias estimate 0.39-0.42 mGal on seeds 3001, 3002, 3101-3105 (2.45 without it, seed 3101).
# The pitched transits carry a systematic error of about -8.5 mGal per unit |u_h|^2 (-0.85 mGal at 18
# degrees): the Z bias and the scale factors leak at second order in the tilt, which neither the ties
# (level) nor the first-order bias estimate take. Sigma carries it (EngineConfig::scale_sigma: 1.1 mGal
# at 18 degrees for an uncalibrated triax), so those outputs are flagged tilt leak and within 2 sigma;
# the unflagged outputs meet the survey's coverage bounds: 0.57-0.65 within 1 sigma, 0.93-0.95 within 2
# (seeds 3001, 3002, 3101-3105; 0.50-0.54 / 0.78-0.80 before sigma carried the second-order term).
expect:
  - {metric: rms_error_mgal, max: 0.8}
  - {metric: within_1sigma_fraction, min: 0.5, max: 0.92}
  - {metric: within_2sigma_fraction, min: 0.85, max: 1.0}

process:
  mode: sisg                      # attitude-based scalar gravity with the INS attitude (physics.md §2)
  filter:
    kind: blackman                # [physics] §3: Blackman-windowed sinc, -3 dB at ~0.97/L = 3.2 mHz, i.e.
    length_s: 300                 # a half-wavelength resolution of 1.5 m/s x 300 s / 2 = 225 m
    output_interval_s: 10         # 15 m along track
    mode: zero_phase              # reprocessing after recovery
  calibration:
    fit: ties                     # the dock ties before and after fit the bias and the linear drift
    prior_scenario: bench_calibration.yaml   # the bench fit supplies the thermal coefficient (same sensor
                                  # model); relative to this file
    drift_rate: true              # 13.6 h between the two ties: the drift rate is what they measure
    thermal: true                 # estimated, but held near the bench value by the prior: both ties are at
                                  # the surface temperature and cannot determine it alone
    settling: false               # two tie windows cannot tell a 0.5-day settling from linear drift
