#!/usr/bin/env bash
# demo_sequence.sh [RUNS] [FIRST_DOMAIN] [DELAY_S]: the check of issue #21 with the real demo. RUNS
# times (default 20), one after another: `uwb_launch deploy/demo.yaml` on domain FIRST_DOMAIN + i % 5
# (default 80), `uwb_ctl --domain <d> calibrate` DELAY_S (default 0.2) after it started, then the launch is stopped
# (SIGTERM) and waited for before the next starts. Then two demos at once on two domains, each
# calibrated. Prints one line per calibration and the count of DONE; exit 0 when all were DONE and
# no log says a port was in use.
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20}
first=${2:-80}
delay=${3:-0.2}
bin=build/bin
work=$(mktemp -d /tmp/uwb_demo_sequence.XXXXXX)
done_count=0
fights=0

# launch_and_calibrate NAME DOMAIN: start a demo, calibrate 0.2 s later; leaves the launch's pid in $launch_pid.
launch_and_calibrate() {
  local name=$1 domain=$2
  ROS_DOMAIN_ID=$domain "$bin/uwb_launch" deploy/demo.yaml --quiet >"$work/$name.launch.log" 2>&1 &
  launch_pid=$!
  sleep "$delay"
  if "$bin/uwb_ctl" --domain "$domain" calibrate --timeout 30 >"$work/$name.ctl.log" 2>&1; then
    echo "$name (domain $domain): DONE"
    done_count=$((done_count + 1))
  else
    echo "$name (domain $domain): $(tail -n 1 "$work/$name.ctl.log")"
  fi
}

stop_launch() {
  local pid=$1 name=$2 folder
  kill -TERM "$pid" 2>/dev/null
  wait "$pid"
  folder=$(sed -n 's/.*logs in \(\S*\)\/logs.*/\1/p' "$work/$name.launch.log" | head -n 1)
  if [[ -n $folder ]] && grep -l "in use" "$folder"/logs/*.log 2>/dev/null; then fights=$((fights + 1)); fi
  [[ -n $folder ]] && rm -rf "$folder"
}

for ((i = 0; i < runs; ++i)); do
  launch_and_calibrate "run$i" $((first + i % 5))
  stop_launch "$launch_pid" "run$i"
done

launch_and_calibrate side_a "$first"
pid_a=$launch_pid
launch_and_calibrate side_b $((first + 1))
pid_b=$launch_pid
stop_launch "$pid_a" side_a
stop_launch "$pid_b" side_b

total=$((runs + 2))
echo "calibrations DONE: $done_count of $total; logs with a port in use: $fights (logs: $work)"
((done_count == total && fights == 0))
