# Onboard processing configuration for the main job (`auvgrav live --config`): keys as a scenario's
# process: section (README, "Processing configuration"). The installation is the surveyed one of the
# demo vehicle (scenario.hpp sensor defaults: mount 0.3/-0.2/0.5 deg, lever arm 0, 0.5, -0.2 m).
mode: sisg
mount_pitch_deg: 0.3
mount_roll_deg: -0.2
mount_yaw_deg: 0.5
mount_sigma_deg: 0.02   # 1σ of pitch and roll from the vehicle's alignment survey (0.5 if not measured)
lever_arm_m: [0.0, 0.5, -0.2]
iir_corner_hz: 0.16
filter:
  kind: blackman
  length_s: 300
  output_interval_s: 10
  mode: causal          # onboard: outputs as soon as their window is complete, 150 s behind
calibration:
  fit: none             # live fits nothing; the bench calibration is applied (with `live --ties`, its b0
                        # is re-estimated at the end of each tie window; live cannot wait for the end tie)
