# VectorNav VN-200 / VN-300 GNSS/INS: the ASCII asynchronous output $VNINS ("INS Solution - LLA",
# register 63 of the VN-200 user manual), one NMEA-style sentence per line, fields in this order:
#   $VNINS, GPS time of week (s), GPS week, INS status (hex), yaw, pitch, roll (deg), latitude,
#   longitude (deg), altitude (m above the WGS-84 ellipsoid), velocity north, east, down (m/s),
#   attitude, position, velocity uncertainty, then *hh = the XOR of the bytes between '$' and '*'.
# Where the layout comes from (README, "Real loggers' files: input profiles"): the VN-200 user manual (register 63); the same field
# order in public drivers' message definitions, e.g. github.com/dawonn/vectornav msg/Ins.msg (time,
# week, status, yaw, pitch, roll, latitude, longitude, altitude, velocities N/E/D, uncertainties).
# VectorNav's body frame is forward-right-down and its yaw/pitch/roll the 3-2-1 Euler angles (heading
# clockwise from north, pitch nose-up, roll right-wing-down): our attitude convention, so no change.
# Altitude is up: depth_m = -altitude (a vehicle at depth whose INS reports altitude). Lines of other
# sentences in the same log are not data and are passed over.
stream: nav
description: "VectorNav $VNINS (INS Solution - LLA), ASCII"
names: [sentence, tow_s, week, status, yaw_deg, pitch_deg, roll_deg, lat_deg, lon_deg, alt_m,
        vel_n_mps, vel_e_mps, vel_d_mps, att_unc_deg, pos_unc_m, vel_unc_mps]
sentence: "$VNINS"
checksum: nmea
time: {format: gps_week_seconds, column: tow_s, week_column: week}
velocity_frame: ned
angles: deg
columns:
  lat_deg: lat_deg
  lon_deg: lon_deg
  depth_m: {column: alt_m, scale: -1}
  v_north_mps: vel_n_mps
  v_east_mps: vel_e_mps
  v_down_mps: vel_d_mps
  heading_deg: yaw_deg
  pitch_deg: pitch_deg
  roll_deg: roll_deg
