#!/usr/bin/env bash
# Builds auvgrav and runs every test (ctest). The README's test command.
#   tools/test.sh                 Release build in build/, all tests
#   tools/test.sh --sanitize      ASan + UBSan build in build-asan/, all tests
#   tools/test.sh -L unit         extra arguments go to ctest (here: only the unit label)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh

build=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build=build-asan
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUVGRAV_SANITIZE=ON)
fi
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B "$build" -G Ninja "${cmake_args[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
