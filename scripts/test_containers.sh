#!/usr/bin/env bash
# make test-containers: the image of deploy/Dockerfile built with podman and the deployment of
# deploy/compose.yaml run with podman-compose on this machine, tested through the containers.
#
#   scripts/test_containers.sh [--keep] [--no-build]     # as root (or through sudo), Debian 12
#
#   --keep       leave the containers, networks and volume of the last check up
#   --no-build   test the image uwb-autocal:0.1 as it is (no podman build)
#
# 1. installs what is missing (podman, runc, podman-compose, debootstrap, netavark, aardvark-dns,
#    catatonit, iptables for netavark, openssl for the test's certificates) and writes the engine's
#    settings into build-containers/containers.conf, used through CONTAINERS_CONF (never the
#    machine's /etc/containers/containers.conf);
# 2. makes the base image debian:bookworm when it is absent (debootstrap from this machine's apt
#    source, podman import; no image registry needed), kept in podman's store between runs;
# 3. builds uwb-autocal:0.1 from deploy/Dockerfile (podman build, nice -n 10);
# 4. runs the compose deployment and asserts, through the containers: see the checks below.
#
# Everything it starts is named uwbtest_* and on podman networks of its own (uwbtest_uwb,
# uwbtest_secure); all of it is removed at the end (--keep leaves it up until the next run).
# Logs: build-containers/logs/.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
STATE=$ROOT/build-containers          # not in the build context (.dockerignore: build*/)
LOGS=$STATE/logs
IMAGE=uwb-autocal:0.1
KEEP=0
BUILD=1
for a in "$@"; do
  case $a in
    --keep) KEEP=1 ;;
    --no-build) BUILD=0 ;;
    *) echo "usage: test_containers.sh [--keep] [--no-build]" >&2; exit 2 ;;
  esac
done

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
PACKAGES=(podman runc podman-compose debootstrap netavark aardvark-dns catatonit iptables openssl)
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
b0=$(date +%s)
if ((BUILD)); then
  say "podman build -f deploy/Dockerfile -t $IMAGE . (log: $LOGS/build.log)"
  if ! nice -n 10 podman build --layers -f deploy/Dockerfile -t "$IMAGE" . >"$LOGS/build.log" 2>&1; then
    tail -30 "$LOGS/build.log"
    echo "test_containers: podman build failed (log: $LOGS/build.log)" >&2
    exit 1
  fi
else
  podman image exists "$IMAGE" || { echo "test_containers: --no-build, but there is no image $IMAGE" >&2; exit 1; }
  say "--no-build: testing the image $IMAGE as it is"
fi
BUILD_S=$(($(date +%s) - b0))
SIZE=$(podman image inspect --format '{{.Size}}' "$IMAGE")
say "image $IMAGE built in ${BUILD_S}s, $((SIZE / 1000000)) MB"

# ---- 4. the deployment, tested through the containers --------------------------------------------
PROJECT=uwbtest
NET=${PROJECT}_uwb                    # podman-compose 1.0.3: <project>_<network>
SECURE_NET=${PROJECT}_secure
COMPOSE=(podman-compose -p "$PROJECT" -f deploy/compose.yaml)
DS_COMPOSE=(podman-compose -p "$PROJECT" -f deploy/compose.yaml -f deploy/compose.discovery-server.yaml)
PARTICIPANTS=(devices calibrator localizer)
cnt() { echo "${PROJECT}_$1_1"; }     # podman-compose 1.0.3's container names

# Everything of an earlier run goes: containers, the state volume, the networks.
cleanup() {
  local ids
  ids=$(podman ps -aq --filter "label=io.podman.compose.project=$PROJECT"; podman ps -aq --filter "name=^${PROJECT}_")
  [[ -z $ids ]] || podman rm -f -t 2 $ids >/dev/null 2>&1 || true
  podman volume rm -f "${PROJECT}_calibrator-state" >/dev/null 2>&1 || true
  podman network rm -f "$NET" "$SECURE_NET" >/dev/null 2>&1 || true
}
finish() {
  local rc=$?
  for c in $(podman ps -aq --filter "name=^${PROJECT}_" 2>/dev/null); do
    podman logs "$c" >"$LOGS/$(podman inspect -f '{{.Name}}' "$c").log" 2>&1 || true
  done
  ((KEEP)) || cleanup
  exit $rc
}
cleanup
trap finish EXIT

# wait_for SECONDS COMMAND...: until the command succeeds.
wait_for() {
  local deadline=$(($(date +%s) + $1))
  shift
  until "$@" >/dev/null 2>&1; do
    (($(date +%s) < deadline)) || return 1
    sleep 1
  done
}
logs_have() { podman logs "$1" 2>&1 | grep -qE "$2"; }
# ctl ARGS...: uwb_ctl in a container of its own (compose's one-off `run`); its output in $OUT, its
# exit code returned (podman-compose 1.0.3 exits 0 and prints "exit code: N").
ctl() {
  local raw rc
  raw=$("${COMPOSE_NOW[@]}" run --rm -T --no-deps ctl "$@" 2>&1 </dev/null) || true
  printf '%s\n' "$raw" >>"$LOGS/ctl.log"
  rc=$(grep -oE '^exit code: -?[0-9]+' <<<"$raw" | tail -1 | grep -oE -- '-?[0-9]+$' || true)
  OUT=$(grep -vE '^(podman |exit code:|\*\* |time=)' <<<"$raw" || true)
  return "${rc:-1}"
}

# The runtime image has no compiler; the participants are not root.
compilers=$(podman run --rm --entrypoint sh "$IMAGE" -c 'for c in cc gcc g++ c++ clang cmake make ld; do command -v $c; done' || true)
[[ -z $compilers ]] && pass "the runtime image has no compiler or build tool" || fail "the runtime image has: $compilers"

# Every role of the entrypoint starts its program (the ones the deployment below does not run too).
for role in bridge sim calibrator localizer ctl launch; do
  out=$(podman run --rm "$IMAGE" "$role" --help 2>&1) && grep -q "uwb_" <<<"$out" ||
    fail "entrypoint role $role --help: $(head -2 <<<"$out")"
done
pass "the entrypoint's roles bridge, sim, calibrator, localizer, ctl, launch start their programs"

# -- multicast discovery (the default)
COMPOSE_NOW=("${COMPOSE[@]}")
say "podman-compose up -d ${PARTICIPANTS[*]}"
"${COMPOSE[@]}" up -d --no-build "${PARTICIPANTS[@]}" >"$LOGS/up.log" 2>&1 || { cat "$LOGS/up.log"; fail "podman-compose up"; }
for s in "${PARTICIPANTS[@]}"; do
  [[ $(podman inspect -f '{{.State.Running}}' "$(cnt "$s")" 2>/dev/null) == true ]] || fail "container $(cnt "$s") is not running"
done
[[ $(podman network inspect -f '{{range .Subnets}}{{.Subnet}}{{end}}' "$NET" 2>/dev/null) ]] &&
  pass "devices, calibrator, localizer each in a container of its own on network $NET"

if wait_for 90 logs_have "$(cnt localizer)" 'anchor map [0-9]+ with'; then
  pass "the map reached the localizer's container: $(podman logs "$(cnt localizer)" 2>&1 | grep -oE 'anchor map [0-9]+ with [0-9]+ anchors' | head -1)"
else
  fail "no anchor map in the localizer's container within 90 s"
fi

if ctl echo tags --count 10 --timeout 30 && (($(grep -cE '^.* tag [0-9a-f]{4} x ' <<<"$OUT") >= 10)); then
  pass "ctl echo tags (own container): $(grep -cE ' tag [0-9a-f]{4} x ' <<<"$OUT") fixes, e.g. $(grep -E ' tag ' <<<"$OUT" | tail -1 | cut -c1-90)"
else
  fail "ctl echo tags: no fixes flow: $(tail -3 <<<"$OUT")"
fi

if ctl calibrate --timeout 40 && grep -qE '^map [0-9]+ \(request [0-9]+\)' <<<"$OUT"; then
  pass "ctl calibrate (own container): $(grep -E '^map [0-9]+' <<<"$OUT" | head -1)"
else
  fail "ctl calibrate: $(tail -3 <<<"$OUT")"
fi

# Every process of every participant runs as the image's user (podman top: the container's view).
for s in "${PARTICIPANTS[@]}"; do
  users=$(podman top "$(cnt "$s")" user comm 2>/dev/null | tail -n +2)
  if [[ -n $users ]] && ! awk '{print $1}' <<<"$users" | grep -qv '^uwb$'; then
    pass "$s runs as uwb: $(awk '{print $2}' <<<"$users" | sort -u | tr '\n' ' ')"
  else
    fail "$s: processes not all of user uwb: $(tr '\n' ';' <<<"$users")"
  fi
done

# kill -9 of the calibrator's container (its init, hence every process in it): the restart policy
# brings it back, and it continues the map ids from its state volume.
C=$(cnt calibrator)
ctl echo anchors --count 1 --timeout 20 || true
before=$(grep -oE ' map [0-9]+ \(request' <<<"$OUT" | grep -oE '[0-9]+' | head -1)
restarts=$(podman inspect -f '{{.RestartCount}}' "$C")
pid=$(podman inspect -f '{{.State.Pid}}' "$C")
kill -9 "$pid"
killed_at=$(date -u +%Y-%m-%dT%H:%M:%S.%NZ)   # what the container logs after this is the restart's
say "kill -9 $pid (the calibrator's container, last map ${before:-none})"
if wait_for 60 sh -c "[ \$(podman inspect -f '{{.RestartCount}}' $C) -gt $restarts ] && [ \$(podman inspect -f '{{.State.Running}}' $C) = true ]"; then
  pass "the calibrator's container was restarted by its restart policy ($(podman inspect -f '{{.HostConfig.RestartPolicy.Name}}' "$C"), restarts $(podman inspect -f '{{.RestartCount}}' "$C"))"
else
  fail "the calibrator's container was not restarted within 60 s ($(podman inspect -f '{{.State.Status}}' "$C"))"
fi
since() { podman logs --since "$killed_at" "$C" 2>&1; }
restored=""
if wait_for 30 sh -c "podman logs --since $killed_at $C 2>&1 | grep -q 'restored anchor map'"; then
  restored=$(since | grep -oE 'restored anchor map [0-9]+' | grep -oE '[0-9]+$' | head -1)
fi
if [[ -n $restored && -n $before ]] && ((restored >= before)); then
  next=""
  # The next map of any kind: a round's ("map N from round ...") or one refined from the tags'
  # traffic ("map N refined ..."), whichever comes first; not the stats line "map N | commands ..."...
  wait_for 60 sh -c "podman logs --since $killed_at $C 2>&1 | grep -qE '\[info\] map [0-9]+ (from|refined) '" &&
    next=$(since | grep -oE '\[info\] map [0-9]+ (from|refined) ' | grep -oE '[0-9]+' | head -1)
  if [[ -n $next ]] && ((next == restored + 1)); then
    pass "after the restart: map $restored restored from the state volume, the next map is $next (before the kill: $before)"
  else
    fail "after the restart: restored map $restored, but the next map is ${next:-missing}"
  fi
else
  fail "after the restart: no map restored from the state volume (restored '${restored}', before '${before}')"
fi

# -- a Discovery Server (compose.discovery-server.yaml): every participant is its client.
for s in "${PARTICIPANTS[@]}"; do podman logs "$(cnt "$s")" >"$LOGS/multicast_$s.log" 2>&1 || true; done
say "podman-compose down; up -d with deploy/compose.discovery-server.yaml"
"${DS_COMPOSE[@]}" down -t 2 >"$LOGS/down.log" 2>&1 || true
podman rm -f $(podman ps -aq --filter "label=io.podman.compose.project=$PROJECT") >/dev/null 2>&1 || true
COMPOSE_NOW=("${DS_COMPOSE[@]}")
"${DS_COMPOSE[@]}" up -d --no-build discovery "${PARTICIPANTS[@]}" >"$LOGS/up-ds.log" 2>&1 || { cat "$LOGS/up-ds.log"; fail "podman-compose up (discovery server)"; }
for s in "${PARTICIPANTS[@]}"; do
  env=$(podman inspect -f '{{range .Config.Env}}{{println .}}{{end}}' "$(cnt "$s")" | grep '^ROS_DISCOVERY_SERVER=' || true)
  [[ $env == ROS_DISCOVERY_SERVER=?* ]] || fail "$s has no ROS_DISCOVERY_SERVER in Discovery Server mode"
done
if ctl calibrate --timeout 60 && map=$(grep -oE '^map [0-9]+' <<<"$OUT") &&
   ctl echo tags --count 5 --timeout 30 && (($(grep -cE ' tag [0-9a-f]{4} x ' <<<"$OUT") >= 5)); then
  pass "Discovery Server: ctl calibrate gets ${map%%$'\n'*}, ctl echo tags fixes; every participant a client ($env)"
else
  fail "Discovery Server: $(tail -3 <<<"$OUT")"
fi
"${DS_COMPOSE[@]}" down -t 2 >>"$LOGS/down.log" 2>&1 || true
podman rm -f $(podman ps -aq --filter "label=io.podman.compose.project=$PROJECT") >/dev/null 2>&1 || true

# -- DDS Security: deploy/security.yaml (the secured demo) in one container with the deployment's
# certificates, on a network of its own; a container without them sees no map and no fix, one with
# the operator's identity sees both.
KEYS=$STATE/security
bash scripts/make_security.sh "$KEYS" >"$LOGS/make_security.log" 2>&1 || { cat "$LOGS/make_security.log"; fail "make_security.sh"; }
uwb_uid=$(podman run --rm --entrypoint id "$IMAGE" -u)
chown -R "$uwb_uid" "$KEYS"           # the keys are 0600: readable by the image's user only
podman network create "$SECURE_NET" >/dev/null
secure=(--network "$SECURE_NET" --init -v "$ROOT/deploy/security.yaml:/etc/uwb/deployment.yaml:ro")
with_keys=(-v "$KEYS:/tmp/uwb-demo/security:ro")
podman run -d --name "${PROJECT}_secure_demo" "${secure[@]}" "${with_keys[@]}" "$IMAGE" launch --quiet >/dev/null
# The operator's listener starts with it (the demo's sim runs 60 steps, 30 s, then the launch
# ends; under load a late join's handshakes can take most of that), the two without certificates
# once its localizer has a map, so that they listen while maps and fixes flow.
podman run --rm --name "${PROJECT}_operator_tags" "${secure[@]}" "${with_keys[@]}" "$IMAGE" ctl echo tags --count 3 --timeout 45 \
  >"$LOGS/operator_tags.log" 2>&1 & p3=$!
demo_logs() { podman exec "${PROJECT}_secure_demo" sh -c 'cat /tmp/uwb_launch_*/logs/uwb_localizer.log' 2>/dev/null; }
wait_for 40 sh -c "podman exec ${PROJECT}_secure_demo sh -c 'cat /tmp/uwb_launch_*/logs/uwb_localizer.log' 2>/dev/null | grep -qE 'anchor map [0-9]+ with'" ||
  fail "security: the secured demo's localizer got no map within 40 s"
say "the secured demo runs in ${PROJECT}_secure_demo ($(demo_logs | grep -oE 'anchor map [0-9]+ with [0-9]+ anchors' | head -1)); two ctl containers without certificates listen"
# Without certificates: the image's own deployment file (no security: section).
podman run --rm --name "${PROJECT}_nokeys_anchors" --network "$SECURE_NET" "$IMAGE" ctl echo anchors --count 1 --timeout 20 \
  >"$LOGS/nokeys_anchors.log" 2>&1 & p1=$!
podman run --rm --name "${PROJECT}_nokeys_tags" --network "$SECURE_NET" "$IMAGE" ctl echo tags --count 1 --timeout 20 \
  >"$LOGS/nokeys_tags.log" 2>&1 & p2=$!
sleep 5
podman exec "${PROJECT}_secure_demo" sh -c 'tail -n 30 /tmp/uwb_launch_*/logs/*.log' >"$LOGS/secure_demo_processes.log" 2>&1 ||
  fail "security: the secured demo ended before the listeners without certificates had listened 5 s"
rc1=0 rc2=0 rc3=0
wait $p1 || rc1=$?
wait $p2 || rc2=$?
wait $p3 || rc3=$?
if ((rc3 == 0)) && grep -qE ' tag [0-9a-f]{4} x ' "$LOGS/operator_tags.log"; then
  pass "security: the operator's container (the deployment's certificates) gets fixes"
else
  fail "security: the operator's container got no fixes (exit $rc3): $(tail -2 "$LOGS/operator_tags.log")"
fi
if ((rc1 == 1 && rc2 == 1)) && ! grep -qE ' map [0-9]+ | tag [0-9a-f]{4} x ' "$LOGS/nokeys_anchors.log" "$LOGS/nokeys_tags.log"; then
  pass "security: a container without the certificates sees no map and no fix ($(tail -1 "$LOGS/nokeys_anchors.log"))"
else
  fail "security: the container without certificates: exits $rc1, $rc2: $(tail -1 "$LOGS/nokeys_anchors.log"; tail -1 "$LOGS/nokeys_tags.log")"
fi
podman rm -f -t 2 "${PROJECT}_secure_demo" >/dev/null 2>&1 || true

# ---- the result -----------------------------------------------------------------------------------
say "image build ${BUILD_S}s, runtime image $((SIZE / 1000000)) MB, total $(($(date +%s) - T0))s"
echo "test-containers: ${#PASSED[@]} passed, ${#FAILED[@]} failed"
for f in "${FAILED[@]}"; do echo "  FAILED: $f"; done
((${#FAILED[@]} == 0))
