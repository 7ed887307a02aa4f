#!/usr/bin/env bash
# Localizer shards on several hosts: network namespaces without multicast and a Fast DDS Discovery
# Server, as several_hosts_test.sh has them. Host 1 runs the devices (uwb_sim emulating PANS tags,
# and the bridges), hosts 2-4 one localizer shard each, host 5 the benchmark (it publishes the
# anchor map, as a calibrator would, and counts every fix), host 6 the Discovery Server.
# bench_scale starts the processes in their namespaces, kills shard 1 (-9) and starts it again,
# and counts the updates fixed twice or not at all, outside and inside the two takeover windows:
# the second after the kill, and the second after the restarted shard is back (its first word on
# /uwb/localizer/shards: until then the others serve its tags as they did).
#
#   shard_hosts_test.sh DOMAIN [TAGS] [DURATION_S] [KILL_AT_S] [RESTART_AT_S] [MIN_RATIO] [REPORT.md]
#   (defaults 120 tags, 20 s, kill at 6 s, restart at 12 s, 0.99: the ctest run; the issue's run is
#   shard_hosts_test.sh 189 600 60 20 40 0.999 docs/performance/shards_hosts.md)
#
# Passes when every update outside the takeover windows (1 s each) is fixed exactly once and at
# least MIN_RATIO of the updates due over the whole run are (the updates of the killed shard's
# tags until the others notice are lost: ~0.2 s of a third of the tags). Exit 0 pass, 1 fail, 77 skipped (no
# privilege for namespaces). UWB_BIN_DIR, UWB_SOURCE_DIR.
domain=${1:?domain id}
tags=${2:-120}
duration=${3:-20}
kill_at=${4:-6}
restart_at=${5:-12}
min_ratio=${6:-0.99}
report=${7:-}
source "$(dirname "$0")/netns_lib.sh"

require_netns
command -v fastdds >/dev/null || fail "fastdds (fastdds-tools) is not installed"
make_hosts off 6
server="$(host_ip 6):11811"
UWB_DISCOVERY_LISTEN=$(host_ip 6) start discovery ip netns exec "$(host_ns 6)" -- discovery
wait_for 10 "Discovery Server on $server" grep -q "Server is running" "$WORK/discovery.log"
log "hosts ${NAMESPACES[*]}; Discovery Server on $server"

args=(--domain "$domain" --anchors 16 --tags "$tags" --rate-hz 10 --duration-s "$duration" --shards 3
      --kill-shard 1 --kill-at-s "$kill_at" --restart-at-s "$restart_at" --takeover-s 1
      --devices-netns "$(host_ns 1)" --shard-netns "$(host_ns 2),$(host_ns 3),$(host_ns 4)"
      --json "$WORK/result.json" --plot-dir "" --keep-logs --log-level info)
[[ -n $report ]] && args+=(--markdown "$report")
rc=0
ip netns exec "$(host_ns 5)" env ROS_DISCOVERY_SERVER="$server" UWB_PARTICIPANT_PROFILE=udp_only \
  "$UWB_BIN_DIR/bench_scale" "${args[@]}" >"$WORK/bench.log" 2>&1 || rc=$?
cat "$WORK/bench.log"
((rc == 0)) || fail "bench_scale exited $rc"

python3 - "$WORK/result.json" "$min_ratio" <<'PY' || fail "takeover accounting"
import json, sys
r = json.load(open(sys.argv[1]))
t = r["takeover"]
outside_missing = r["fixes_missing_from_gaps"] - t["missing_in_windows"]
print(f"delivered/due {r['delivered_ratio']:.4f}; outside the windows: missing {outside_missing}, "
      f"fixed twice {r['fixes_repeated']}; inside: missing {t['missing_in_windows']}, twice {t['repeated_in_windows']}")
ok = r["delivered_ratio"] >= float(sys.argv[2]) and outside_missing == 0 and r["fixes_repeated"] == 0
sys.exit(0 if ok else 1)
PY
# The log says who serves what: a survivor took shard 1's part (the logs bench_scale kept: removed).
kept=$(sed -n 's/^logs kept: //p' "$WORK/bench.log")
survivors=$(tr ' ' '\n' <<<"$kept" | grep -E 'localizer[02]_' || true)
found=0
for f in $survivors; do grep -q "taking its part of the tags of shards 1 (gone)" "$f" && found=1; done
rm -f $kept
((found)) || fail "no surviving shard logged taking shard 1's tags"
log "PASSED (3 shards on 3 hosts, $tags tags)"
