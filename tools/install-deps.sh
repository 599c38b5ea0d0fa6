#!/usr/bin/env bash
# Installs every Debian 12 package auvgrav needs to build, test and run.
#   tools/install-deps.sh [--sanitize]
# Idempotent: does nothing when everything is already installed. Needs root (or sudo) for apt.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgeographiclib-dev libceres-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libsqlite3-dev sqlite3 libnetcdf-dev libfmt-dev
  libssl-dev  # SHA-256 (libcrypto) of the RIHS01 type hashes in recordings
  libgtest-dev libgmock-dev libbenchmark-dev
  # Test-only: Eclipse Cyclone DDS (library + idlc) for the interoperability test tests/dds_interop
  # (a second DDS implementation talking to auvgrav); auvgrav itself does not link it.
  cyclonedds-dev cyclonedds-tools
  # tools/make-dds-pki.sh (DDS-Security PKI)
  openssl
  # Test-only: the field's own tools read our outputs in tests/tools (GMT mgd77, GDAL ogr2ogr, ncdump,
  # xarray / netCDF4 from Debian's Python).
  gmt gdal-bin netcdf-bin python3-xarray python3-netcdf4
  # The HTML QC report (`auvgrav report`): Chart.js and Leaflet, inlined at build time; its browser test
  # runs headless Chromium through a Python (standard library) DevTools client.
  libjs-chart.js libjs-leaflet chromium python3
  # Test-only: `ip netns` for the network-partition test (tests/dds_cli/live_loss_test.cpp).
  iproute2
  # Test-only: script(1) (util-linux, in bsdutils) gives the progress test a terminal (tests/cli/progress_test.cpp).
  bsdutils
  # Test-only: GMT 6 (x2sys_cross, mgd77convert) for the crossover comparison tests/gmt.
  gmt gmt-dcw gmt-gshhg-low
)
# `install-deps.sh --sanitize` (tools/test.sh --sanitize, tools/fuzz.sh): also clang with its runtime
# libraries (ASan, UBSan, LSan, libFuzzer), for the sanitizer build and the fuzz harnesses.
if [ "${1:-}" = "--sanitize" ]; then
  PACKAGES+=(clang libclang-rt-14-dev lld)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "auvgrav: installing missing Debian packages: ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "auvgrav: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
