#!/usr/bin/env bash
# Installs the Debian 12 packages uwb-autocal needs, and nothing else: setup.sh [build|demo].
# Idempotent: when every package is present it returns at once without touching the network.
set -euo pipefail

# `setup.sh build`: what building the executables needs (deploy/Dockerfile's build stage).
# `setup.sh demo`: what `make demo` needs (build the executables, run the demo, plot its report).
# `setup.sh` (make test): also the tests' (GoogleTest, Cyclone DDS for interop, clang for the
# fuzzers, network namespaces, openssl for DDS Security), the benchmarks' and the container's tools.
PACKAGES=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen
  libceres-dev libeigen3-dev libyaml-cpp-dev libsqlite3-dev
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
)
if [[ ${1:-all} != build ]]; then
  PACKAGES+=(python3 python3-matplotlib python3-numpy python3-yaml)
fi
if [[ ${1:-all} != demo && ${1:-all} != build ]]; then
  PACKAGES+=(
    fastdds-tools
    googletest libgtest-dev libgmock-dev libbenchmark-dev
    cyclonedds-dev cyclonedds-tools
    clang libclang-rt-14-dev
    iproute2 util-linux openssl tcpdump
  )
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: not root and no sudo; install as root: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
