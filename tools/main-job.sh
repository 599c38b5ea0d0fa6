#!/usr/bin/env bash
# The main job, end to end, on a fresh machine: installs what is missing, builds, then
#   1. calibrates the sensor on a simulated bench (72 h, the seed's strap-down test) with `auvgrav fit`; the
#      bench ends three days before launch (it starts six days before the mission), as on a real campaign;
#   2. starts `auvgrav live` (the onboard engine: DDS subscriber, causal processing, gravity publisher,
#      recorder) with the mission's dock tie (`--ties`: at the end of the tie live re-estimates the bench
#      calibration's b0 there) and streams a simulated 3.5-hour AUV survey into it over DDS (`simulate --publish`).
#      The tie file is the mission plan's (dock window and station g, known before launch): it is written by a
#      `simulate` of the same scenario and seed without --publish (deterministic: the streamed run's
#      ties.csv is checked to be byte-identical afterwards);
#   3. prints the accuracy of the live gravity track against the simulator's truth (`evaluate`), and how often
#      the error is within the track's stated 1σ / 2σ (tools/track-coverage.sh);
#   4. replays the recording through the same causal path and checks the track is identical, bit for bit.
# Fast DDS runs embedded in both processes on this host (shared memory + UDP): no broker or daemon.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target auvgrav
A=build/io/auvgrav
OUT=${OUT:-out/main-job}
# A DDS domain id of its own: 225..232, reserved with the lock files the tests use
# (tests/support/dds_domain.hpp), held by descriptor 9 until this script exits.
if [ -z "${AUVGRAV_DOMAIN_ID:-}" ]; then
  for d in $(seq 225 232); do
    exec 9>"/tmp/auvgrav_dds_domain_$d.lock"
    if flock -n 9; then DOMAIN=$d; break; fi
    exec 9>&-
  done
  [ -n "${DOMAIN:-}" ] || { echo "main-job: no free DDS domain id in 225..232 (/tmp/auvgrav_dds_domain_*.lock)" >&2; exit 1; }
else
  DOMAIN=$AUVGRAV_DOMAIN_ID
fi
rm -rf "$OUT"
mkdir -p "$OUT"
step() { echo; echo "== $*"; }

step "1/4 bench calibration (simulated 72 h bench, then auvgrav fit)"
# The mission starts 2026-06-01T06:00:00Z (scenarios/demo_live.yaml); the 72-h bench ends 3 days before it.
$A simulate scenarios/bench_calibration.yaml --out "$OUT/bench" --set trajectory.start_time_utc=2026-05-26T06:00:00Z >/dev/null
# (the same installation as on the vehicle: the triax is calibrated in its mount)
$A fit --config scenarios/demo_live_processing.yaml --triax "$OUT/bench/triax.csv" --nav "$OUT/bench/nav.csv" \
  --ties "$OUT/bench/ties.csv" --out "$OUT/bench/calibration.json"

step "2/4 live processing over DDS (domain $DOMAIN): auvgrav live <- auvgrav simulate --publish"
# The mission's tie file before the mission (the plan's dock window and station value).
$A simulate scenarios/demo_live.yaml --out "$OUT/plan" >/dev/null
$A live --config scenarios/demo_live_processing.yaml --calibration "$OUT/bench/calibration.json" \
  --ties "$OUT/plan/ties.csv" --out "$OUT/live" --domain-id "$DOMAIN" --idle-exit-s 3 > "$OUT/live.txt" &
LIVE=$!
trap 'kill $LIVE 2>/dev/null || true' EXIT
$A simulate scenarios/demo_live.yaml --publish --rate max --out "$OUT/sim" --domain-id "$DOMAIN"
wait $LIVE
trap - EXIT
cat "$OUT/live.txt"
cmp "$OUT/plan/ties.csv" "$OUT/sim/ties.csv" || { echo "main-job: the plan's ties.csv differs from the streamed run's" >&2; exit 1; }

step "3/4 accuracy of the live track against the truth (same causal low-pass)"
$A evaluate --truth "$OUT/sim/truth.csv" --track "$OUT/live/anomaly.csv" --errors-out "$OUT/live/errors.csv"
# Does the stated sigma hold? |error| within 1σ / 2σ of anomaly.csv's sigma_mgal.
bash tools/track-coverage.sh "$OUT/live/anomaly.csv" "$OUT/live/errors.csv"

step "4/4 replay of the recording through the same causal path"
$A replay --record "$OUT/live/recording" --config scenarios/demo_live_processing.yaml \
  --calibration "$OUT/bench/calibration.json" --ties "$OUT/plan/ties.csv" --out "$OUT/replay"
if cmp -s "$OUT/live/anomaly.csv" "$OUT/replay/anomaly.csv"; then
  echo "replay: identical to the live track ($(($(wc -l < "$OUT/live/anomaly.csv") - 1)) points)"
else
  echo "replay: DIFFERS from the live track" >&2
  exit 1
fi
