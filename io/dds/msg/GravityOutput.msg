# One point of the gravity track, every term separate. Topic /auvgrav/gravity.
# All gravity terms in m/s^2 (SI; 1 mGal = 1e-5 m/s^2). Every correction is the amount added:
#   anomaly = g_obs + eotvos + free_water - gamma_surface + tide - drift - thermal
# Same fields as io/dds/idl/GravityOutput.idl.
int64 t_ns                  # UTC, ns since 1970-01-01
float64 lat_deg
float64 lon_deg
float64 depth_m             # down positive
int32 line_id               # survey line, -1 = none
float64 heading_deg
float64 speed_mps
float64 g_obs_mps2          # observed gravity after motion removal
float64 kinematic_mps2      # kinematic acceleration removed
float64 eotvos_mps2         # Eotvos correction (added)
float64 gamma_surface_mps2  # normal gravity at the sea surface (subtracted)
float64 free_water_mps2     # free-water correction (added)
float64 tide_mps2           # tide correction (added)
float64 drift_mps2          # drift model value (subtracted)
float64 thermal_mps2        # thermal model value (subtracted)
float64 anomaly_mps2        # free-water anomaly at the sensor depth
float64 sigma_mps2          # 1 sigma of the anomaly
float64 half_wavelength_m   # resolution
uint32 flags                # bit 0 nav gap, 1 clipped, 2 filter edge, 3 turn, 4 static,
                            # 5 rejected input, 6 no calibration, 7 tilt leak (128),
                            # 8 calibration provisional (256), 9 calibration uncertain (512)
                            # (engine/track.hpp)
