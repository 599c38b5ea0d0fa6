# A 30-minute mission for CLI tests: dock tie, a short line over one prism, every error source at its
# default. Not one of the shipped scenarios (those live in scenarios/).
name: short_survey
description: CLI test mission
seed: 7
trajectory:
  origin_lat_deg: 36.8
  origin_lon_deg: -122.0
  start_time_utc: "2026-03-01T00:00:00Z"
anomaly:
  seafloor_depth_m: 1000
  prisms:
    - {west_m: 200, east_m: 800, south_m: 300, north_m: 900, top_below_seafloor_m: 50, thickness_m: 400, density_contrast_kgm3: 300}
plan:
  - static: {label: dock, duration_s: 900, depth_m: 0, tie: true}
  - cruise: {heading_deg: 45, speed_mps: 1.5, depth_m: 50, length_m: 1200}
