#!/usr/bin/env bash
# Installs the built auvgrav into a fresh prefix, then configures, builds and runs a consumer project
# (tests/package/consumer) against it with find_package(auvgrav): the package is complete when this passes.
#   consumer_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/auvgrav/auvgrav-config.cmake"
test -f "$work/prefix/lib/cmake/auvgrav/auvgrav-config-version.cmake"
cmake -S "$src/tests/package/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/consumer" "$work/track"
rm -rf "$work"
