#!/usr/bin/env bash
# Fuzzing the readers (tests/fuzz; README "Tests", "Fuzzing"). Uses the sanitizer build of
# tools/test.sh --sanitize (build-asan/: clang, ASan + UBSan, -DAUVGRAV_FUZZ=ON); installs what it needs.
#   tools/fuzz.sh                     the short run of the test suite: ctest -L fuzz (each harness
#                                     a fixed number of inputs, AUVGRAV_FUZZ_RUNS_<name> in
#                                     tests/fuzz/CMakeLists.txt, -seed=1, from the seed corpus: reproducible)
#   tools/fuzz.sh --long [SECONDS] [HARNESS...]
#                                     each harness (default: all) SECONDS long (default 600), from the seed
#                                     corpus plus what earlier long runs found (out-fuzz/corpus/<name>, kept),
#                                     crashes saved as out-fuzz/artifacts/<name>-crash-…; then the new
#                                     corpus is minimised (-merge=1) into out-fuzz/corpus/<name>.
# A crash reproduces with `build-asan/tests/fuzz/fuzz_<name> out-fuzz/artifacts/<file>`. Once fixed, copy the
# input to tests/fuzz/corpus/<name>/ (as regress-<what>.<ext>): both builds replay the corpus in ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --sanitize
build=build-asan
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_COMPILER=clang -DAUVGRAV_SANITIZE=ON -DAUVGRAV_FUZZ=ON >/dev/null
harnesses=(csv_triax csv_nav csv_ties binary time number process_config scenario_file calibration checkpoint cdr)

if [ "${1:-}" != "--long" ]; then
  cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" $(printf -- '--target fuzz_%s ' "${harnesses[@]}")
  exec ctest --test-dir "$build" --output-on-failure -L fuzz
fi
shift
seconds=600
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi
[ $# -gt 0 ] && harnesses=("$@")
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" $(printf -- '--target fuzz_%s ' "${harnesses[@]}")
# The same sanitizer options as the ctest runs (cmake/AuvgravHelpers.cmake), leak checking on.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
out=out-fuzz
mkdir -p "$out/artifacts"
failed=()
for h in "${harnesses[@]}"; do
  exe="$build/tests/fuzz/fuzz_$h"
  [ -x "$exe" ] || { echo "fuzz.sh: no harness '$h' (known: csv_triax csv_nav csv_ties binary time number process_config scenario_file calibration checkpoint cdr)" >&2; exit 2; }
  mkdir -p "$out/corpus/$h" "$out/new/$h"
  echo "== fuzz_$h: $seconds s"
  if ! "$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2560 -print_final_stats=1 \
       -artifact_prefix="$out/artifacts/$h-" "$out/new/$h" "$out/corpus/$h" "tests/fuzz/corpus/$h"; then
    failed+=("$h")
  fi
  # Keep a minimal corpus for the next long run.
  "$exe" -merge=1 "$out/corpus/$h" "$out/new/$h" >/dev/null 2>&1 || true
  rm -rf "$out/new/$h"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]} (inputs in $out/artifacts/)" >&2
  exit 1
fi
echo "fuzz.sh: ${#harnesses[@]} harnesses, $seconds s each, no crash"
