# tumble_calibration.yaml — the seed's "24 position tumble test ... in Earth's 1G gravity field" on a
# rotation table in a thermal chamber (issue 12, item 2).
#
# [seed]: "A 24 position tumble test is performed in Earth's 1G gravity field and an alignment matrix is
# derived to mathematically align the internal orthogonal axes". The seed does not list the 24 positions;
# models::default_tumble_positions() (models/triax_alignment.hpp) says which we use and why: the 6 axis
# directions, the 12 directions at 45° between two axes (they resolve the non-orthogonality) and the 6
# axis directions again (each axis's drift).
#
# The design is run twice, at 25 °C and at 5 °C (a thermal chamber; 4 h soak before each run, 8 housing
# time constants), so each axis's thermal coefficient is observed: the mission sees 4–15 °C, and a bias
# known only at the lab's temperature would be off by c·ΔT (0.5 mGal/K × 10 K = 5 mGal on X and Y).
# The sensor error model is the simulator's full one (scenario.hpp defaults: bias, scale, misalignment,
# drift, thermal, white + 1/f noise, 5-stage IIR at IA = 13, quantisation), plus a non-orthogonality of a
# few tens of µrad (a residual after the factory alignment). The settling term is off: a lab sensor has
# been powered for days before its tumble, and the settling is a power-up transient.
# The bounds on what the fit recovers (≤ 0.5 mGal bias, ≤ 0.5 ppm scale, ≤ 2 µrad non-orthogonality,
# issue 12) are checked over several seeds by tests/tumble/tumble_scenario_test.cpp (ctest label scenario).
#
# Run: auvgrav simulate scenarios/tumble_calibration.yaml --out OUT
#      auvgrav calibrate tumble --triax OUT/triax.csv --lat-deg 47.674 --lon-deg -122.121 --out tumble.json

name: tumble_calibration
description: >-
  A 24-position tumble on a rotation table in a thermal chamber at 25 and 5 degC, in a lab at the sea
  surface (Redmond, WA); 5 min per position, 10 deg/s rotations, 1 Hz log, IA = 13.
seed: 20260612

trajectory:
  origin_lat_deg: 47.674          # Redmond, WA (the seed's maker); any site works, its normal gravity is the reference
  origin_lon_deg: -122.121
  start_time_utc: 2026-06-12T06:00:00Z

plan:
  # The lab: at rest at the sea surface for the whole tumble (2 × (4 h soak + 24 positions)).
  - static: {label: lab, duration_s: 45000, depth_m: 0, tie: false}

motion:
  heave: {enabled: false}
  pitch: {enabled: false}
  roll: {enabled: false}
  heading_wander: {enabled: false}

tumble:
  enabled: true
  start_s: 60
  dwell_s: 300                    # 5 min per position: 4.4 min after the IIR settling skip (36 s)
  rotation_rate_deg_per_s: 10     # peak rate of the table
  repeats: 2
  soak_s: 14400                   # 4 h at each chamber temperature before its positions
  chamber_enabled: true
  chamber_temp_degC: 25
  chamber_temp_step_degC: -20     # the second run at 5 °C

environment:
  tide_enabled: true              # the fit corrects the tide (models/tide.hpp)

sensor:
  log_rate_hz: 1.0                # [seed] logged at 1 Hz, IA = 13
  internal_rate_hz: 20.0
  nonorthogonality_urad: [30.0, -20.0, 25.0]
  settling_mgal: [0.0, 0.0, 0.0]  # see the header
  mount_enabled: false            # the table holds the triax by its own axes
  lever_arm_m: [0.0, 0.0, 0.0]    # at the table's centre of rotation

navigation:
  errors_enabled: false           # no navigation in a lab; nav.csv carries the table's attitude
