# Shared by the tests in tests/deploy (sourced, bash): emulated hosts in network namespaces, private
# /dev/shm, the short deployment, the participants started through deploy/entrypoint.sh, and a
# cleanup that always runs. Everything a test creates carries its pid in the name and is removed
# on exit; the root namespace's interfaces and routes are never touched (the bridge lives in a
# namespace of its own, veth pairs are created inside the namespaces).
#
# Needs: UWB_BIN_DIR (the build's bin folder), UWB_SOURCE_DIR (the repository), SKIP_CODE (77).

set -euo pipefail

: "${UWB_BIN_DIR:?UWB_BIN_DIR (the bin folder of the build)}"
: "${UWB_SOURCE_DIR:?UWB_SOURCE_DIR: the repository}"
SKIP_CODE=77
ENTRYPOINT="$UWB_SOURCE_DIR/deploy/entrypoint.sh"
TAG="uwbd$$"                       # namespace names: uwbd<pid>h1 ...
WORK=$(mktemp -d "/tmp/uwb_deploy_$$.XXXXXX")
NAMESPACES=()
PIDS=()

log() { echo "[$(date +%H:%M:%S)] $*"; }
# Fails the test; the logs are shown by cleanup once the processes stopped (and flushed them).
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
show_logs() {
  local f
  for f in "$WORK"/*.log ${DEVICES_PID:+/tmp/uwb_launch_$DEVICES_PID/logs/*.log}; do
    [[ -f $f ]] || continue
    echo "----- $(basename "$f") (last 25 lines)" >&2
    tail -n 25 "$f" >&2
  done
}
skip() { echo "SKIPPED: $*"; exit "$SKIP_CODE"; }

cleanup() {
  local rc=$?
  set +e
  # Our processes, by pid (entrypoint.sh execs the program, so these are the programs), then any
  # process still inside our namespaces (children of uwb_launch).
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 30); do
    local alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for ns in "${NAMESPACES[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
  done
  wait 2>/dev/null
  ((rc == 0 || rc == SKIP_CODE)) || show_logs
  for ns in "${NAMESPACES[@]}"; do ip netns delete "$ns" 2>/dev/null; done
  # uwb_launch (the devices role) keeps its children's logs in /tmp/uwb_launch_<its pid>.
  [[ -n ${DEVICES_PID:-} && ${UWB_KEEP_WORK:-0} != 1 ]] && rm -rf "/tmp/uwb_launch_$DEVICES_PID"
  [[ ${UWB_KEEP_WORK:-0} == 1 ]] && echo "kept $WORK" || rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Skips (exit 77) with the reason when network namespaces cannot be made here.
require_netns() {
  [[ $(id -u) -eq 0 ]] || skip "not root: network namespaces and veth pairs need CAP_SYS_ADMIN and CAP_NET_ADMIN"
  command -v ip >/dev/null || skip "no ip (iproute2)"
  local probe="${TAG}probe" err
  if ! err=$(ip netns add "$probe" 2>&1); then skip "cannot create a network namespace: $err"; fi
  NAMESPACES+=("$probe")
  if ! err=$(ip -n "$probe" link add p0 type veth peer name p1 2>&1); then skip "cannot create a veth pair: $err"; fi
  if ! err=$(ip -n "$probe" link add b0 type bridge 2>&1); then skip "cannot create a bridge: $err"; fi
  ip netns delete "$probe"
  NAMESPACES=()
}

# Skips when a private /dev/shm (unshare --ipc --mount, a tmpfs) cannot be made here.
require_private_shm() {
  [[ $(id -u) -eq 0 ]] || skip "not root: unshare --mount needs CAP_SYS_ADMIN"
  command -v unshare >/dev/null || skip "no unshare (util-linux)"
  local err
  if ! err=$(unshare --ipc --mount sh -c 'mount -t tmpfs -o size=16m tmpfs /dev/shm' 2>&1); then
    skip "cannot give a process a private /dev/shm: $err"
  fi
}

# make_hosts MULTICAST(on|off) N: namespaces ${TAG}h1..hN with eth0 = 10.77.0.<i>/24 on a bridge in
# ${TAG}br. With multicast on: a route for 224.0.0.0/4; off: the interface flag off, no route,
# so only unicast reaches another host.
make_hosts() {
  local mcast=$1 n=$2 br="${TAG}br" i ns
  ip netns add "$br"
  NAMESPACES+=("$br")
  ip -n "$br" link add br0 type bridge
  ip -n "$br" link set br0 type bridge mcast_snooping 0
  ip -n "$br" link set br0 up
  for i in $(seq "$n"); do
    ns="${TAG}h$i"
    ip netns add "$ns"
    NAMESPACES+=("$ns")
    ip -n "$ns" link set lo up
    ip -n "$br" link add "v$i" type veth peer name eth0 netns "$ns"
    ip -n "$br" link set "v$i" master br0
    ip -n "$br" link set "v$i" up
    ip -n "$ns" addr add "10.77.0.$i/24" dev eth0
    ip -n "$ns" link set eth0 multicast "$mcast"
    ip -n "$ns" link set eth0 up
    if [[ $mcast == on ]]; then ip -n "$ns" route add 224.0.0.0/4 dev eth0; fi
  done
}
host_ip() { echo "10.77.0.$1"; }
host_ns() { echo "${TAG}h$1"; }

# The short deployment: 4 static anchors (TIERS firmware), one PANS shell tag, calibration only on
# START (period_s: 0), the sim stepping until stopped. launch: runs the sim and the bridge (the
# "devices" role). Extra top-level YAML lines (e.g. participant_profile) come as arguments.
write_deployment() {
  local file=$WORK/deployment.yaml domain=$1
  shift
  {
    echo "domain_id: $domain"
    echo "network: deploytest"
    for line in "$@"; do echo "$line"; done
    cat <<EOF
anchors:
  - {id: 1, height: 0.3}
  - {id: 2, height: 0.3}
  - {id: 3, height: 0.3}
  - {id: 4, height: 0.3}
calibrator: {dimensions: 2, measurements_per_pair: 3, estimate_bias: false, period_s: 0, round_timeout_s: 6}
localizer: {dimensions: 2, tag_height: 1.0}
devices:
  - {port: $WORK/dev/anchor1, protocol: tiers-autocal, role: anchor, id: 1}
  - {port: $WORK/dev/anchor2, protocol: tiers-autocal, role: anchor, id: 2}
  - {port: $WORK/dev/anchor3, protocol: tiers-autocal, role: anchor, id: 3}
  - {port: $WORK/dev/anchor4, protocol: tiers-autocal, role: anchor, id: 4}
  - {port: $WORK/dev/tag1, protocol: pans-shell, role: tag, id: 0x1A01}
sim:
  seed: 5
  step_s: 0.5
  steps: 0
  anchors:
    - {id: 1, position: [0.0, 0.0, 0.3], motion: static}
    - {id: 2, position: [8.0, 0.0, 0.3], motion: static}
    - {id: 3, position: [8.0, 6.0, 0.3], motion: static}
    - {id: 4, position: [0.0, 6.0, 0.3], motion: static}
  tags:
    - {id: 0x1A01, position: [3.0, 2.0, 1.0], motion: static}
  ranging:
    anchors: {sigma: 0.03, quantum: 0.01}
    tags: {sigma: 0.04, quantum: 0.001}
launch:
  grace_s: 3
  processes:
    - {name: sim, executable: uwb_sim, restart: never, ends_launch: true}
    - {name: bridge, executable: uwb_bridge, wait_for_ports: true}
EOF
  } >"$file"
  echo "$file"
}

# start NAME WRAPPER... -- ROLE ARGS...: runs deploy/entrypoint.sh ROLE ARGS under the wrapper
# command (e.g. `ip netns exec NS`, or nothing), output to $WORK/NAME.log, pid in PIDS.
start() {
  local name=$1
  shift
  local wrapper=()
  while [[ $1 != -- ]]; do wrapper+=("$1"); shift; done
  shift
  "${wrapper[@]}" env UWB_BIN_DIR="$UWB_BIN_DIR" UWB_CONFIG="$WORK/deployment.yaml" ${EXTRA_ENV:-} \
    "$ENTRYPOINT" "$@" >"$WORK/$name.log" 2>&1 &
  PIDS+=($!)
}

# run_role NAME WRAPPER... -- ROLE ARGS...: the same, in the foreground; returns its exit status.
run_role() {
  local name=$1
  shift
  local wrapper=()
  while [[ $1 != -- ]]; do wrapper+=("$1"); shift; done
  shift
  local rc=0
  "${wrapper[@]}" env UWB_BIN_DIR="$UWB_BIN_DIR" UWB_CONFIG="$WORK/deployment.yaml" ${EXTRA_ENV:-} \
    "$ENTRYPOINT" "$@" >"$WORK/$name.log" 2>&1 || rc=$?
  return "$rc"
}

# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND every 0.2 s.
wait_for() {
  local seconds=$1 what=$2
  shift 2
  local until=$((SECONDS + seconds))
  while ((SECONDS < until)); do
    if "$@"; then return 0; fi
    sleep 0.2
  done
  "$@" || fail "no $what within $seconds s"
}

ports_exist() {
  local p
  for p in anchor1 anchor2 anchor3 anchor4 tag1; do [[ -e $WORK/dev/$p ]] || return 1; done
}

# The rows "id x y z sx sy sz" of `uwb_ctl calibrate`'s map in LOG, checked against the truth of
# write_deployment (paper's gauge: 1 at the origin, 2 on +x; within 0.15 m = 5 sigma of 3 cm).
check_map() {
  local log=$1
  awk 'NF == 7 && $1 ~ /^[0-9]+$/ { print }' "$log" >"$WORK/map.rows"
  [[ $(wc -l <"$WORK/map.rows") -eq 4 ]] || fail "uwb_ctl calibrate printed no 4-anchor map"
  awk 'BEGIN { tx[1]=0; ty[1]=0; tx[2]=8; ty[2]=0; tx[3]=8; ty[3]=6; tx[4]=0; ty[4]=6; bad=0 }
       { dx = $2 - tx[$1]; dy = $3 - ty[$1]; if (dx*dx + dy*dy > 0.15*0.15) { print "anchor " $1 " off by " sqrt(dx*dx+dy*dy) " m"; bad=1 } }
       END { exit bad }' "$WORK/map.rows" || fail "the calibrated map is off the true layout"
}

# At least N fixes of tag 1a01 within 0.3 m of its true position (3, 2) in LOG (`uwb_ctl echo tags`).
check_fixes() {
  local log=$1 n=$2
  local good
  good=$(awk '$2 == "tag" && $3 == "1a01" { dx = $5 - 3.0; dy = $7 - 2.0; if (dx*dx + dy*dy < 0.09) n++ } END { print n + 0 }' "$log")
  ((good >= n)) || fail "$good of the $n tag fixes expected near (3, 2)"
}

bridge_log_file() { echo "/tmp/uwb_launch_$DEVICES_PID/logs/bridge.log"; }

# devices_ready WRAPPER...: the bridge streams the tag, and its ranges reach a uwb_ctl run under
# WRAPPER (another host): the data path works before START is sent.
devices_ready() {
  wait_for 20 "tag stream in the bridge" grep -q "streaming" "$(bridge_log_file)"
  run_role ctl_echo_ranges "$@" -- ctl echo ranges --count 1 --timeout 15 ||
    fail "no /uwb/ranges from the bridge reached uwb_ctl on another host"
}
