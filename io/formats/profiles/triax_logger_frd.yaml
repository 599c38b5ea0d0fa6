# A generic triax logger export (not a vendor format: Paroscientific's triaxial ASCII output layout is
# not found in a public source, README "Real loggers' files"): whitespace-separated columns with a header line, '#' comments, the
# time as one field "YYYY-MM-DD_hh:mm:ss.fffffffff" (UTC),
# accelerations in micro-g on forward-right-down axes, the temperature in kelvin. A template to copy.
stream: triax
description: "generic whitespace triax log, FRD axes in ug, temperature in K"
delimiter: whitespace
comment: "#"
time: {format: strftime, column: UTC, pattern: "%Y-%m-%d_%H:%M:%S"}
sensor_frame: frd
columns:
  ax_mps2: "AX_F[ug]"
  ay_mps2: "AY_R[ug]"
  az_mps2: "AZ_D[ug]"
  temp_degC: {column: T_K, unit: K}
