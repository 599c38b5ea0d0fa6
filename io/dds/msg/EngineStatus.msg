# The live engine's health, 1 Hz. Topic /auvgrav/status (reliable, transient local, depth 1).
# Same fields as io/dds/idl/EngineStatus.idl.
# rejected[i] counts input samples rejected for reason i:
#   0 triax non-finite, 1 triax out of range, 2 triax clipped, 3 triax time backwards,
#   4 triax duplicate, 5 triax without navigation, 6 nav non-finite, 7 nav out of range,
#   8 nav time backwards, 9 nav duplicate, 10 triax outlier.
int64 t_ns                      # UTC, ns since 1970-01-01, when the status was formed
int64 triax_in
int64 triax_used
int64 nav_in
int64 nav_used
int64[11] rejected
int64 triax_gaps
int64 nav_gaps
int64 outputs
int64 outputs_flagged
float64 lag_s                   # newest output time behind wall clock, s
string<=128 health              # "ok", or a short human-readable problem
float64 drift_b0_mps2           # current calibration: drift offset
float64 drift_b1_mps2_per_day   # drift rate
float64 thermal_c_mps2_per_k    # thermal coefficient
float64 thermal_d_mps2_per_kps  # thermal rate coefficient
uint32 triax_publishers         # writers currently matched on /auvgrav/triax
uint32 nav_publishers           # writers currently matched on /auvgrav/nav
int64 triax_lost                # triax samples that never arrived: seq gaps + tail
int64 nav_lost                  # nav samples that never arrived: interval gaps + tail
int64 triax_tail_lost           # of triax_lost: written by a source after the last one received
int64 nav_tail_lost             # of nav_lost: the same for nav
int64 triax_duplicates          # re-sent triax already recorded (dropped)
int64 nav_duplicates            # re-sent nav already recorded (dropped)
uint32 sources                  # input publishers known from /auvgrav/source_status
uint32 sources_ended            # of them: sent their end-of-stream status
uint32 sources_lost             # of them: left without one
