#!/usr/bin/env bash
# make test-containers: the image of deploy/Dockerfile built with podman and the deployment of
# deploy/compose.yaml run with podman-compose on this machine, tested through the containers.
#
#   scripts/test_containers.sh [--keep]     # as root (or through sudo), Debian 12
#
# 1. installs what is missing (podman, runc, podman-compose, debootstrap, netavark, aardvark-dns,
#    catatonit, iptables for netavark) and writes the engine's settings into build-containers/containers.conf, used
#    through CONTAINERS_CONF (never the machine's /etc/containers/containers.conf);
# 2. makes the base image debian:bookworm when it is absent (debootstrap from this machine's apt
#    source, podman import; no image registry needed), kept in podman's store between runs;
# 3. builds uwb-autocal:0.1 from deploy/Dockerfile (podman build, nice -n 10);
# 4. runs the compose deployment and asserts, through the containers: see the checks below.
#
# Everything it starts is on podman networks of its own (project names uwbtest-*); they are
# removed at the end (--keep leaves the last project up). Logs: build-containers/logs/.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
STATE=$ROOT/build-containers          # not in the build context (.dockerignore: build*/)
LOGS=$STATE/logs
IMAGE=uwb-autocal:0.1
KEEP=0
[[ ${1:-} == --keep ]] && KEEP=1

T0=$(date +%s)
say() { printf '[%4ds] %s\n' $(($(date +%s) - T0)) "$*"; }
fail() { say "FAIL: $*"; FAILED+=("$*"); }
pass() { say "ok: $*"; PASSED+=("$*"); }
PASSED=()
FAILED=()

if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "test_containers: needs root (podman as root, apt-get)" >&2; exit 1; }
  exec sudo -E bash "$0" "$@"
fi

# ---- 1. packages and the engine's settings -------------------------------------------------------
PACKAGES=(podman runc podman-compose debootstrap netavark aardvark-dns catatonit iptables)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

mkdir -p "$STATE" "$LOGS"
# crun (podman's default runtime) fails here: setrlimit RLIMIT_NOFILE / RLIMIT_NPROC, then "cgroups
# in hybrid mode not supported"; runc with cgroupfs and explicit ulimits runs.
cat >"$STATE/containers.conf" <<'EOF'
# Written by scripts/test_containers.sh; used through CONTAINERS_CONF.
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=4096:4096"]

[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"

[network]
network_backend = "netavark"
EOF
export CONTAINERS_CONF=$STATE/containers.conf

# ---- 2. the base image ---------------------------------------------------------------------------
# No registry is reachable: debian:bookworm is made from this machine's own Debian package source.
apt_mirror() {
  local uri=""
  if [[ -r /etc/apt/sources.list.d/debian.sources ]]; then
    uri=$(awk '/^URIs:/ {u=$2} /^Suites:/ && $0 ~ /bookworm( |$)/ {print u; exit}' /etc/apt/sources.list.d/debian.sources)
  fi
  if [[ -z $uri ]]; then
    uri=$(grep -hE '^deb\s+(\[[^]]*\]\s+)?\S+\s+bookworm\s' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
          sed -E 's/^deb\s+(\[[^]]*\]\s+)?(\S+).*/\2/' | head -1)
  fi
  echo "${uri:-http://deb.debian.org/debian}"
}
if ! podman image exists debian:bookworm; then
  mirror=$(apt_mirror)
  say "making debian:bookworm (debootstrap --variant=minbase bookworm from $mirror)"
  rootfs=$(mktemp -d /var/tmp/uwb-bookworm.XXXXXX)
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$LOGS/debootstrap.log" 2>&1 ||
    { tail -20 "$LOGS/debootstrap.log"; rm -rf "$rootfs"; exit 1; }
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
  # The machine's Debian sources (bookworm, -updates, -security), so that the image's packages are
  # the versions this machine has; debootstrap wrote bookworm alone.
  if [[ -r /etc/apt/sources.list.d/debian.sources ]]; then
    cp /etc/apt/sources.list.d/debian.sources "$rootfs/etc/apt/sources.list.d/debian.sources"
    rm -f "$rootfs/etc/apt/sources.list"
  fi
  tar -C "$rootfs" -c . | podman import --quiet - debian:bookworm >/dev/null
  rm -rf "$rootfs"
fi
say "base image debian:bookworm: $(podman image inspect --format '{{.Id}}' debian:bookworm | cut -c1-12)"

# ---- 3. the project's image ----------------------------------------------------------------------
# nice: the machine's cores are shared. The layers are cached in podman's store: a second run with
# unchanged sources takes seconds, a change of the sources rebuilds from the source copy on.
say "podman build -f deploy/Dockerfile -t $IMAGE . (log: $LOGS/build.log)"
b0=$(date +%s)
if ! nice -n 10 podman build --layers -f deploy/Dockerfile -t "$IMAGE" . >"$LOGS/build.log" 2>&1; then
  tail -30 "$LOGS/build.log"
  echo "test_containers: podman build failed (log: $LOGS/build.log)" >&2
  exit 1
fi
BUILD_S=$(($(date +%s) - b0))
SIZE=$(podman image inspect --format '{{.Size}}' "$IMAGE")
say "image $IMAGE built in ${BUILD_S}s, $((SIZE / 1000000)) MB"
