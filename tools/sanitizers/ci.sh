#!/usr/bin/env bash
# The sanitizer pass that .ci/run calls after the README's test command: `tools/test.sh --sanitize` (clang
# 14, ASan + UBSan with leak checking on, build-asan/, -O1 -gline-tables-only, lld) over the labels unit,
# dds and fuzz in full and over a subset of scenario. Extra arguments go to ctest (after the selection).
#
# Why a subset of scenario (figures and commands: tools/sanitizers/README.md, "Cost"): every scenario test
# is one `auvgrav scenario run` of a day-long simulated mission, and under ASan + UBSan one costs about 9x
# its Release CPU time; the whole label would add about 15 min on 2 cores to a CI that already spends
# about 14.5 min on the Release pass. Further seeds of the same scenario and most stress variants run
# exactly the same code with other random numbers (they are statistical checks, which the Release pass
# makes); the sanitizers look for memory and UB errors, which depend on the code path. So the pass keeps
# one seed of every shipped scenario but survey_lawnmower, the crossover and tumble scenarios, and the
# stress variants that take other code paths (30 % nav dropout: nav gaps; the lost end tie: the fit
# without it; the 500 ms clock offset: the time-offset estimate), and leaves out:
#   survey_lawnmower itself (every seed): the three stress variants kept each run survey_lawnmower.yaml
#                  end to end (simulation, ties, the fit, the bounds) with one key changed,
#                  so its plain run takes no code path they do not;
#   further seeds: bench_calibration 2, 3; transit_eotvos 2; seafloor_rests 2; demo_live 1;
#                  strong_motion 2 is kept (1 s);
#   stress variants whose path a kept one already takes: nav_dropout_1pct, nav_jitter_20ms,
#                  nav_dropout_jitter, end_tie_lost_no_drift_rate, end_tie_lost_b1_changed, unseen_seed,
#                  multi_day_4_7d (the same survey, 4.7 days long: the most expensive test), dvl_noise_5x,
#                  roll_10deg, pitch_5deg, attitude_noise_0_05deg (roll_5deg takes their path: the
#                  turning up vector's IIR model, the lever arm's fit, the clock-offset check),
#                  triax_20hz, attitude_bias_0_05deg, nav_1hz_triax_10hz (the survey's own path with
#                  other rates and draws; nav_1hz is kept);
#   scenario_ensemble_coverage: 16 short surveys of the kept code paths (a statistical check of sigma over
#                  seeds, ~3 min in Release, ~25 min under the sanitizers).
# The whole scenario label under the sanitizers: `tools/test.sh --sanitize -L scenario`.
# Every dds test runs (dds_cli_security_live_test and dds_cli_live_resume_test included since san11:
# tools/sanitizers/README.md, "Fixed for this pass").
set -euo pipefail
cd "$(dirname "$0")/../.."
left_out='^scenario_(bench_calibration_seed[23]|survey_lawnmower_seed[0-9]+|transit_eotvos_seed2|seafloor_rests_seed2'
left_out+='|demo_live_seed1|stress_(nav_dropout_1pct|nav_jitter_20ms|nav_dropout_jitter|end_tie_lost_no_drift_rate'
left_out+='|end_tie_lost_b1_changed|unseen_seed|multi_day_4_7d|dvl_noise_5x|roll_10deg|pitch_5deg'
left_out+='|attitude_noise_0_05deg|triax_20hz|attitude_bias_0_05deg|nav_1hz_triax_10hz)_seed[0-9]+)$'
left_out+='|^scenario_ensemble_coverage$'
exec bash tools/test.sh --sanitize -L '^(unit|dds|fuzz|scenario)$' -E "$left_out" "$@"
