#!/usr/bin/env bash
# The sanitizer pass meant for CI after the README's test command (.ci/run does not call it yet; its header
# says why): `tools/test.sh --sanitize` (clang,
# ASan + UBSan with leak checking, build-asan/) over the labels unit, dds and fuzz in full and over a
# subset of scenario. Extra arguments go to ctest (after the selection).
#
# Why a subset of scenario (figures and commands: tools/sanitizers/README.md, "Cost"): every scenario test
# is one `auvgrav scenario run` of a day-long simulated mission, and under ASan + UBSan one costs about 3x
# its Release CPU time; the 26 `auvgrav scenario run` tests would add about 15 min on 2 cores to a CI that
# already spends about 13 min on the Release pass. Further seeds of the same scenario and most stress
# variants run exactly the same code with other random numbers (they are statistical checks, which the
# Release pass makes); the sanitizers look for memory and UB errors, which depend on the code path. So the
# pass keeps one seed of every shipped scenario, the crossover and tumble scenarios, and the stress
# variants that take other code paths (30 % nav dropout: nav gaps; the lost end tie: the fit without it;
# the 500 ms clock offset: the time-offset estimate), and leaves out:
#   further seeds: bench_calibration 2, 3; survey_lawnmower 2, 3; transit_eotvos 2; seafloor_rests 2;
#                  demo_live 1; strong_motion 2 is kept (1 s);
#   stress variants whose path a kept one already takes: nav_dropout_1pct, nav_jitter_20ms,
#                  nav_dropout_jitter, end_tie_lost_no_drift_rate, end_tie_lost_b1_changed, unseen_seed,
#                  multi_day_4_7d (the same survey, 4.7 days long: the most expensive test), dvl_noise_5x;
#   scenario_ensemble_coverage: 16 short surveys of the kept code paths (a statistical check of sigma over
#                  seeds, ~3 min in Release, ~25 min under the sanitizers).
# The whole scenario label under the sanitizers: `tools/test.sh --sanitize -L scenario`.
#
# Two dds tests are left out of this pass for now, because they failed under the sanitizers for reasons
# that are not yet fixed (tools/sanitizers/README.md, "Open"); they still run in the README's test command:
#   dds_cli_security_live_test: its expired-certificate intruder runs with libfaketime preloaded, which
#     cannot initialise inside an ASan process ("Unexpected recursive calls to clock_gettime()"), so that
#     case fails every time under ASan; once, Fast DDS 2.9 also aborted on an assertion in its statistics
#     code (RTPSStatisticsMessages.hpp:100) with the XML security profile.
#   dds_cli_live_resume_test: under ASan on a loaded machine the resumed live lost 109 nav samples in
#     steady state (counted as lost, so not silently), where the test expects the kept history to cover all.
set -euo pipefail
cd "$(dirname "$0")/../.."
left_out='^scenario_(bench_calibration_seed[23]|survey_lawnmower_seed[23]|transit_eotvos_seed2|seafloor_rests_seed2'
left_out+='|demo_live_seed1|stress_(nav_dropout_1pct|nav_jitter_20ms|nav_dropout_jitter|end_tie_lost_no_drift_rate'
left_out+='|end_tie_lost_b1_changed|unseen_seed|multi_day_4_7d|dvl_noise_5x)_seed[0-9]+)$'
left_out+='|^scenario_ensemble_coverage$'
left_out+='|^dds_cli_security_live_test$|^dds_cli_live_resume_test$'
exec bash tools/test.sh --sanitize -L '^(unit|dds|fuzz|scenario)$' -E "$left_out" "$@"
