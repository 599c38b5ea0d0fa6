# survey_crosslines.yaml — main lines plus cross lines, for crossover analysis (issue 13).
#
# The survey_lawnmower site, sensor, motion and processing (see that file for the sources of every value),
# on a smaller box flown twice over: 6 main lines north-south of 3 km, 500 m apart, then 5 cross lines
# east-west of 3 km, 600 m apart, across all of them: 30 internal crossings between main and cross lines.
# `auvgrav crossovers OUT/track/anomaly.csv --kind internal --adjust bias` measures the crossover errors and
# fits a bias per line.
#
# The repeat mission over the same box (a second mission of the campaign) is this file with, per the
# ctest scenario_survey_crosslines (tests/scenario_crosslines):
#   --set trajectory.start_time_utc=2026-06-03T06:00:00Z   two days later
#   --set "sensor.drift_mgal_per_day=[0.5,-0.4,1.6]"       a different drift (e.g. after a power cycle)
#   --set plan.8.static.tie=false                          and no end tie: the drift rate is the bench's
# so that its track carries a residual drift that only the crossovers with the first mission can reveal;
# `auvgrav crossovers A/track/anomaly.csv B/track/anomaly.csv --adjust bias+drift` fits it.

name: survey_crosslines
description: >-
  7 h survey at 1.5 m/s and 200 m depth: 6 north-south lines of 3 km, then 5 east-west cross lines of 3 km
  over them, with surface gravity ties at the launch point before and after.
seed: 20261218

trajectory:
  origin_lat_deg: 63.5
  origin_lon_deg: 5.0
  start_time_utc: 2026-06-01T06:00:00Z
  turn_radius_m: 250.0
  max_accel_mps2: 0.05
  max_vertical_speed_mps: 0.5

plan:
  - static: {label: dock before, duration_s: 1800, depth_m: 0, tie: true}
  - cruise: {label: descent, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 1000}
  # Main lines: x 0…2500 m, y 1000…4000 m, ids 0…5; the last one ends going south at about (2500, 1000).
  - lawnmower:
      lines: 6
      line_length_m: 3000
      line_spacing_m: 500
      first_heading_deg: 0
      speed_mps: 1.5
      depth_m: 200
      turn: right
      first_line_id: 0
  # Out of the box to the east, then north to the first cross line.
  - cruise: {label: to cross lines, heading_deg: 90, speed_mps: 1.5, depth_m: 200, length_m: 500}
  - cruise: {label: to cross lines, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 400}
  # Cross lines: west from x ≈ 3000 to 0 − 0, y ≈ 1400…3800, ids 100…104.
  - lawnmower:
      lines: 5
      line_length_m: 3500
      line_spacing_m: 600
      first_heading_deg: 270
      speed_mps: 1.5
      depth_m: 200
      turn: right
      first_line_id: 100
  - cruise: {label: clear, heading_deg: 0, speed_mps: 1.5, depth_m: 200, length_m: 300}
  - return: {speed_mps: 1.5, depth_m: 200}
  - static: {label: dock after, duration_s: 1800, depth_m: 0, tie: true}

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
  # Flat seafloor 800 m below the vehicle. Positions are local ENU metres from the origin; depths are below
  # the seafloor. Vertical attraction at the vehicle (200 m depth), computed beforehand with a point-mass
  # discretisation of the prisms: basement high up to +8 mGal, basin down to −4 mGal, the compact dense
  # body +17 mGal peak, the light one −0.3 mGal; together about −3.4 … +17 mGal over the box.
  seafloor_depth_m: 1000.0
  prisms:
    # Basement high: crystalline rock (2.67 g/cm³) against sediments (~2.2): +450 kg/m³.
    - {west_m: 1000, east_m: 4000, south_m: 2000, north_m: 4500, top_below_seafloor_m: 50,
       thickness_m: 2000, density_contrast_kgm3: 450}
    # Sedimentary basin: young sediments lighter than their surroundings by 300 kg/m³.
    - {west_m: 5500, east_m: 9000, south_m: 500, north_m: 3500, top_below_seafloor_m: 0,
       thickness_m: 800, density_contrast_kgm3: -300}
  point_masses:
    - {east_m: 7000, north_m: 4800, depth_below_seafloor_m: 250, mass_kg: 3.0e12}   # dense intrusion
    - {east_m: 2500, north_m: 5600, depth_below_seafloor_m: 400, mass_kg: -1.0e12}  # light body (salt)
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
expect:
  - {metric: rms_error_mgal, max: 1.0}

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
    drift_rate: true              # 24 h between the two ties: the drift rate is what they measure
    thermal: true                 # estimated, but held near the bench value by the prior: both ties are at
                                  # the surface temperature and cannot determine it alone
    settling: false               # two tie windows cannot tell a 0.5-day settling from linear drift
