#!/usr/bin/env bash
# The container /dev/shm trap: every participant shares one network (one namespace here, as
# `docker run --net=host` containers share the host's) but has a /dev/shm of its own
# (`unshare --ipc --mount` with a tmpfs on /dev/shm, which is what a container without
# --ipc=host gets).
#
#   shm_trap_test.sh shared_memory DOMAIN   participant_profile: shared_memory (shared memory +
#       UDPv4, Fast DDS's own default): Fast DDS 2.9 believes the peers are on this host, sends even
#       endpoint discovery through shared memory that the peer cannot see, so nothing matches and
#       nothing flows (uwb_ctl calibrate finds no calibrator). Passes when that failure is detected:
#       each participant logs the warning that names `participant_profile: udp_only`.
#   shm_trap_test.sh udp_only DOMAIN   participant_profile: udp_only in the deployment file, and
#   shm_trap_test.sh default DOMAIN    no profile named (ours is UDPv4 only): the whole pipeline
#       (START -> map -> fixes) works, and nobody warns.
#
# Exit 0 pass, 1 fail, 77 skipped (no privilege). UWB_BIN_DIR, UWB_SOURCE_DIR.
mode=${1:?mode: shared_memory, udp_only or default}
domain=${2:?domain id}
source "$(dirname "$0")/netns_lib.sh"

require_netns
require_private_shm
make_hosts on 1       # one "host": its own namespace, so nothing else on the domain can answer
case $mode in
  shared_memory | udp_only) write_deployment "$domain" "participant_profile: $mode" >/dev/null ;;
  default) write_deployment "$domain" >/dev/null ;;
  *) fail "unknown mode '$mode'" ;;
esac
host=$(host_ns 1)
private=(ip netns exec "$host" unshare --ipc --mount "$UWB_SOURCE_DIR/tests/deploy/private_shm.sh")
warning="participant_profile: udp_only"
log "mode $mode, domain $domain, every participant with a private /dev/shm in $host"

start devices "${private[@]}" -- devices
DEVICES_PID=${PIDS[-1]}
wait_for 20 "device ports from uwb_sim" ports_exist
start calibrator "${private[@]}" -- calibrator
start localizer "${private[@]}" -- localizer

# The bridge runs as a child of uwb_launch: its warnings land in uwb_launch's log folder.
bridge_log() { cat "$WORK/devices.log" "$(bridge_log_file)" 2>/dev/null; }

if [[ $mode == shared_memory ]]; then
  rc=0
  run_role ctl_calibrate "${private[@]}" -- ctl calibrate --timeout 8 || rc=$?
  ((rc == 1)) || fail "uwb_ctl calibrate exited $rc across private /dev/shm with the shared_memory profile (expected 1)"
  grep -q "no calibrator on domain $domain" "$WORK/ctl_calibrate.log" ||
    fail "expected 'no calibrator' from uwb_ctl: endpoints should not have matched"
  grep -q "$warning" "$WORK/ctl_calibrate.log" || fail "uwb_ctl did not warn about the /dev/shm trap"
  wait_for 10 "trap warning from uwb_calibrator" grep -q "$warning" "$WORK/calibrator.log"
  wait_for 10 "trap warning from uwb_localizer" grep -q "$warning" "$WORK/localizer.log"
  wait_for 10 "trap warning from uwb_bridge" eval 'bridge_log | grep -q "$warning"'
  log "detected: $(grep -m 1 "$warning" "$WORK/calibrator.log")"
  # And indeed nothing flows: no fix reaches a reader.
  rc=0
  run_role ctl_echo_tags "${private[@]}" -- ctl echo tags --count 1 --timeout 3 || rc=$?
  ((rc == 1)) || fail "a tag fix crossed private /dev/shm with the shared_memory profile (exit $rc)"
  log "PASSED (shared_memory profile: the failure is detected and named)"
  exit 0
fi

devices_ready "${private[@]}"
run_role ctl_calibrate "${private[@]}" -- ctl calibrate --timeout 25 ||
  fail "uwb_ctl calibrate did not get a map with profile $mode: $(tail -n 1 "$WORK/ctl_calibrate.log")"
check_map "$WORK/ctl_calibrate.log"
run_role ctl_echo_tags "${private[@]}" -- ctl echo tags --count 5 --timeout 15 || fail "no 5 tag fixes with profile $mode"
check_fixes "$WORK/ctl_echo_tags.log" 5
for f in calibrator localizer ctl_calibrate ctl_echo_tags; do
  ! grep -q "$warning" "$WORK/$f.log" || fail "$f warned about the trap although profile $mode avoids it"
done
! bridge_log | grep -q "$warning" || fail "the bridge warned about the trap although profile $mode avoids it"
log "PASSED ($mode: map $(tr '\n' ';' <"$WORK/map.rows") and fixes across private /dev/shm)"
