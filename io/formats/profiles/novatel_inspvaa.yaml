# NovAtel SPAN (OEM6/OEM7) INSPVAA: the ASCII form of the INSPVA log (INS position, velocity and
# attitude), one line per epoch:
#   #INSPVAA, port, sequence, % idle, time status, week, seconds, receiver status, reserved,
#   receiver software build ; week, seconds of week, latitude, longitude (deg), ellipsoidal height (m),
#   north, east, up velocity (m/s), roll, pitch, azimuth (deg), INS status *xxxxxxxx (CRC-32).
# Where the layout comes from (README, "Real loggers' files: input profiles"): NovAtel's OEM7 / SPAN logs reference (INSPVA); the
# field order as in the public ROS message novatel_gps_msgs/Inspva (week, seconds, latitude, longitude,
# height, north/east/up velocity, roll, pitch, azimuth, status) and the gearbox InsPvaData docs
# (IMU axes X right, Y forward, Z up; roll right-handed about Y, pitch right-handed about X, azimuth
# clockwise from north), i.e. roll starboard-down, pitch nose-up, heading clockwise: our convention.
# The CRC is the 32-bit CRC of the bytes between '#' and '*' (polynomial 0xEDB88320, reflected,
# initial 0): checked here, and checked against public sample lines in tests/io/input_profile_test.cpp.
# Height is up: depth_m = -height. The header's own week and seconds are the log's transmit time; the
# body's are the solution's, used here.
stream: nav
description: "NovAtel INSPVAA (INSPVA log, ASCII)"
delimiter: ",;"
names: [sync, port, sequence, idle_pct, time_status, hdr_week, hdr_seconds, rx_status, reserved, sw_build,
        week, seconds, lat_deg, lon_deg, height_m, vel_n_mps, vel_e_mps, vel_u_mps, roll_deg, pitch_deg,
        azimuth_deg, ins_status]
sentence: "#INSPVAA"
checksum: novatel_crc32
time: {format: gps_week_seconds, column: seconds, week_column: week}
velocity_frame: enu
columns:
  lat_deg: lat_deg
  lon_deg: lon_deg
  depth_m: {column: height_m, scale: -1}
  v_north_mps: vel_n_mps
  v_east_mps: vel_e_mps
  v_up_mps: vel_u_mps
  heading_deg: azimuth_deg
  pitch_deg: pitch_deg
  roll_deg: roll_deg
