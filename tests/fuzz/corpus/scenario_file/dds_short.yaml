# A 29-minute mission for the live-over-DDS CLI tests (tests/dds_cli): dock tie 900 s, then a short line over
# one prism, every error source at its default. The tests place their faults by time (s after the first
# sample): keep the dock at 900 s and the line at 1200 m, or update tests/dds_cli/live_cli_test.cpp.
name: dds_short
description: live-over-DDS CLI test mission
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
