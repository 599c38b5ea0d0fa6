# strong_motion.yaml — a large nearby earthquake on a seafloor triax (issue 3, scenario 5).
#
# [seed]: the triax's range (±2–3 G) means "earthquakes measured with the AOBS never clipped"; with the
# alignment matrix applied "the aligned measurement ... is invariant before and after the earthquake"
# (Figure 4). Here: 30 min on the seafloor, ±1 g horizontal shaking for 2 minutes at 0.5–5 Hz starting at
# minute 10; the aligned gravity vector V = |f_s| before and after must agree.
#
# Peak specific force: vertical 0.6 × 9.81 m/s² on top of g gives ~1.6 g on Z and 1 g on X/Y, well inside
# the 3 G full scale, so nothing may clip.
#
# Everything not given here takes the default of scenarios/scenario.hpp; survey_lawnmower.yaml lists every
# key with the source of its value. Sources: [seed] the seed paper, [physics] shared/reference/physics.md,
# [hpp] scenario.hpp's illustrative default.

name: strong_motion
description: >-
  A seafloor triax off northeast Japan through 2 minutes of +-1 g shaking (0.5-5 Hz), logged at 20 Hz with
  the IIR corner raised to 5 Hz; the aligned gravity vector must be the same before and after.
seed: 20110311

trajectory:
  # Off Miyagi, near where the seed's AOBS was deployed (close to the 2011 Tohoku-Oki epicentre, about
  # 38.3° N, 142.4° E). The start is set 10 min before the 2011 mainshock's origin time (05:46:24 UTC) so the
  # synthetic shaking starts at that time; the shaking itself is synthetic, not a record.
  origin_lat_deg: 38.3
  origin_lon_deg: 142.4
  start_time_utc: 2011-03-11T05:36:24Z

plan:
  # 30 min on the seafloor (depth = seafloor depth).
  - static: {label: seafloor, duration_s: 1800, depth_m: 2000, tie: false}

motion:
  heave: {enabled: false}
  pitch: {enabled: false}
  roll: {enabled: false}
  heading_wander: {enabled: false}

shaking:
  enabled: true
  start_s: 600                    # minute 10
  duration_s: 120                 # "minutes" of strong shaking [issue3]
  peak_accel_mps2: 9.80665        # ±1 g horizontal (standard gravity, conventions.hpp)
  vertical_ratio: 0.6             # [hpp] vertical peak ≈ 2/3 of horizontal, the usual engineering ratio
  f_min_hz: 0.5                   # strong-motion band of a large nearby event
  f_max_hz: 5.0

anomaly:
  seafloor_depth_m: 2000.0        # assumed depth at the site
  prisms: []
  point_masses: []

environment:
  deep_temp_degC: 2.0             # assumed bottom water, constant
  daily_temp_amplitude_degC: 0.0

sensor:
  log_rate_hz: 20.0               # [issue3] 10–100 Hz logging possible; 20 Hz resolves the 5 Hz shaking
  internal_rate_hz: 100.0
  # A lower IA setting than the seed's IA=13: the corner is raised from 0.16 Hz to 5 Hz so the shaking
  # passes (still below the 50 Hz internal Nyquist frequency and the 10 Hz output Nyquist).
  iir_corner_hz: 5.0
  full_scale_g: 3.0               # [seed] ±3 G
  clipping_enabled: true          # on: the test is that it never triggers
  # bias, scale, misalignment, mount, drift, thermal, noise: scenario.hpp defaults (survey_lawnmower.yaml).

navigation:
  errors_enabled: false           # a seafloor frame has a surveyed position and no INS

expect:
  - {metric: gravity_vector_change_mgal, max: 0.5}   # [seed] Figure 4: invariant before vs after

# How `auvgrav scenario run` processes the simulated mission (keys: io/process_config.hpp; a key not given
# takes the default of engine/config.hpp or CalibrationPlan). The installation keys (mount_*_deg,
# lever_arm_m, iir_corner_hz, full_scale_g) are deliberately not given: scenario run takes them from
# sensor: above.
# This scenario is evaluated on the gravity vector before vs after the shaking
# (gravity_vector_change_mgal), not on gravity anomalies.
process:
  mode: risg                      # the aligned vector's magnitude |f| [seed] Figure 4: needs no attitude
  filter:
    kind: boxcar                  # 10 s averages (200 samples at 20 Hz), non-overlapping: 60 before the
    length_s: 10                  # sthe triax's range (±2–3 G) means "earthquakes measured with the AOBS never clipped"; with the
# alignment matrix applied "the aligned measurement ... is invariant before and after the earng by
                                  # < 0.1 mGal in the 30 min, inside the 0.5 mGal bound
