#!/usr/bin/env bash
# Installs the Debian 12 packages uwb-autocal needs, and nothing else.
# Idempotent: when every package is present it returns at once without touching the network.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libceres-dev libeigen3-dev libyaml-cpp-dev libsqlite3-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  clang libclang-rt-14-dev
  iproute2 util-linux openssl tcpdump
  python3 python3-matplotlib python3-numpy python3-yaml
)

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
