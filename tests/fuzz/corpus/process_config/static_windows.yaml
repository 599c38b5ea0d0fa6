mode: risg
nav_time_offset_s: -0.25
estimate_time_offset: true
filter: {kind: boxcar, length_s: 60, output_interval_s: 60, mode: zero_phase, emit_edges: false}
noise: {sensor_white_mps2_per_rthz: 3e-7, tilt_leak_flag_mps2: 2e-5}
calibration:
  fit: ties+static
  settling: true
  prior: {b1_sigma_mgal_per_day: 0.5, settling_tau_day: 0.25}
  static:
    detect: false
    offsets: period
    windows: [["2026-03-01T01:00:00Z", "2026-03-01T03:00:00Z"], [1772334000, 1772341200]]
