#!/usr/bin/env bash
# Several hosts: network namespaces joined by veth pairs and a bridge. Host 1 runs the devices
# (uwb_sim's DWM1001 emulators and uwb_bridge, as the compose file's "devices" service), host 2 the
# calibrator, host 3 the localizer. From host 3, `uwb_ctl calibrate` sends START (to the bridge on
# host 1 and the calibrator on host 2) and must print the calibrated map; from host 2,
# `uwb_ctl echo tags` must print fixes of the tag near its true position.
#
#   several_hosts_test.sh multicast DOMAIN [PROFILE]         SIMPLE discovery over multicast
#   several_hosts_test.sh discovery_server DOMAIN [PROFILE]  multicast off on every host; a Fast
#       DDS Discovery Server (fastdds discovery) on host 4, every participant with
#       ROS_DISCOVERY_SERVER. First proves that discovery cannot happen without the server
#       (uwb_ctl without ROS_DISCOVERY_SERVER finds no calibrator).
#   PROFILE: the participant profile, "default" (none named: UDPv4 only; the default
#   for multicast) or a name of qos/uwb_profiles.xml (udp_only: the default for the Discovery
#   Server, as deploy/compose.yaml runs the participants).
#
# Exit 0 pass, 1 fail, 77 skipped (no privilege for namespaces). UWB_BIN_DIR, UWB_SOURCE_DIR.
mode=${1:?mode: multicast or discovery_server}
domain=${2:?domain id}
# Participant profile: "default" (none named: UDPv4 only) or a profile name.
profile=${3:-$([[ $mode == multicast ]] && echo default || echo udp_only)}
profile_line=()
[[ $profile == default ]] || profile_line=("participant_profile: $profile")
source "$(dirname "$0")/netns_lib.sh"

require_netns
case $mode in
  multicast)
    make_hosts on 3
    write_deployment "$domain" "${profile_line[@]}" >/dev/null
    EXTRA_ENV=""
    ;;
  discovery_server)
    command -v fastdds >/dev/null || fail "fastdds (fastdds-tools) is not installed"
    make_hosts off 4
    write_deployment "$domain" "${profile_line[@]}" >/dev/null
    server="$(host_ip 4):11811"
    UWB_DISCOVERY_LISTEN=$(host_ip 4) start discovery ip netns exec "$(host_ns 4)" -- discovery
    EXTRA_ENV="ROS_DISCOVERY_SERVER=$server"
    wait_for 10 "Discovery Server on $server" grep -q "Server is running" "$WORK/discovery.log"
    ;;
  *) fail "unknown mode '$mode'" ;;
esac
log "mode $mode, profile $profile, domain $domain, namespaces ${NAMESPACES[*]}"

start devices ip netns exec "$(host_ns 1)" -- devices
DEVICES_PID=${PIDS[-1]}
wait_for 20 "device ports from uwb_sim" ports_exist
start calibrator ip netns exec "$(host_ns 2)" -- calibrator
start localizer ip netns exec "$(host_ns 3)" -- localizer

if [[ $mode == discovery_server ]]; then
  # Without the server nobody is found: multicast is off, so discovery below went through it.
  rc=0
  EXTRA_ENV="" run_role ctl_no_server ip netns exec "$(host_ns 3)" -- ctl calibrate --timeout 3 || rc=$?
  ((rc == 1)) || fail "uwb_ctl without ROS_DISCOVERY_SERVER exited $rc (expected 1: no calibrator)"
  grep -q "no calibrator on domain $domain" "$WORK/ctl_no_server.log" ||
    fail "uwb_ctl without ROS_DISCOVERY_SERVER did not report 'no calibrator'"
  log "without the server: no calibrator found (as expected)"
fi

devices_ready ip netns exec "$(host_ns 3)"

# START -> map, first time: uwb_ctl repeats START until the calibrator and the origin's bridge answer.
run_role ctl_calibrate ip netns exec "$(host_ns 3)" -- ctl calibrate --timeout 25 ||
  fail "uwb_ctl calibrate did not get a map: $(tail -n 1 "$WORK/ctl_calibrate.log")"
grep -q "DONE" "$WORK/ctl_calibrate.log" || fail "no DONE status"
check_map "$WORK/ctl_calibrate.log"
log "map from host 2 received on host 3: $(tr '\n' ';' <"$WORK/map.rows")"

# map -> fixes: the localizer on host 3 got the map and the bridge's tag ranges from host 1.
run_role ctl_echo_tags ip netns exec "$(host_ns 2)" -- ctl echo tags --count 5 --timeout 15 ||
  fail "uwb_ctl echo tags on host 2 got no 5 fixes"
check_fixes "$WORK/ctl_echo_tags.log" 5
log "fixes on host 2: $(head -n 1 "$WORK/ctl_echo_tags.log")"
# Separate hosts never take the shared-memory path: nobody reports the /dev/shm trap.
for f in calibrator localizer ctl_echo_tags; do
  ! grep -q "participant_profile: udp_only" "$WORK/$f.log" || fail "$f reported the /dev/shm trap across hosts"
done
log "PASSED ($mode)"
