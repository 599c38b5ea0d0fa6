#!/usr/bin/env bash
# Builds auvgrav and runs every test (ctest). The README's test command.
#   tools/test.sh                 Release build in build/ (gcc), all tests
#   tools/test.sh --sanitize      ASan + UBSan (leak checking on) build in build-asan/ with clang, the fuzz
#                                 harnesses as libFuzzer programs (-DAUVGRAV_FUZZ=ON), all tests; the
#                                 sanitizer options and the one library suppression: tools/sanitizers/
#   tools/test.sh -L unit         extra arguments go to ctest (here: only the unit label)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
deps_args=()
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build=build-asan
  deps_args=(--sanitize)
  # clang: libFuzzer (-fsanitize=fuzzer) is clang's; Debian 12's clang 14 and libclang-rt-14-dev
  # (tools/install-deps.sh) bring ASan, UBSan, LSan and libFuzzer.
  # What keeps the cold build affordable on 2 cores (tools/sanitizers/README.md, "Cost"): -O2 with line
  # tables only (stack traces keep file:line; no variable info), lld to link the ~130 instrumented
  # executables, and no benchmark program (io_bench: EXCLUDE_FROM_ALL in this build).
  fl="-O2 -gline-tables-only -DNDEBUG"
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
              "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$fl" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$fl"
              -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld
              -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=lld
              -DAUVGRAV_SANITIZE=ON -DAUVGRAV_FUZZ=ON)
fi
bash tools/install-deps.sh "${deps_args[@]}"
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B "$build" -G Ninja "${cmake_args[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
