#!/usr/bin/env bash
# make bench: every benchmark, then docs/performance.md (and docs/performance/*.png) from their output.
# BUILD=<dir> runs another build's executables (default: build). PIPELINE_SAMPLES, CALIBRATION_REPETITIONS
# and CALIBRATION_TIERS_ANCHORS (default "4,16": a 16-anchor emulated round takes ~20 s) shorten or
# lengthen the process benchmarks.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
BIN=$BUILD/bin
OUT=$BUILD/bench
mkdir -p "$OUT" docs
rm -f "$OUT"/*.json "$OUT"/*.md "$OUT"/commands.txt
{
  echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min)"
  echo "build: $BUILD ($(grep -m1 '^CMAKE_BUILD_TYPE:' "$BUILD/CMakeCache.txt" 2>/dev/null | cut -d= -f2 || echo unknown))"
} >"$OUT/machine.txt"
started=$(date +%s)

run() {  # run NAME ARGS...: echo the command into commands.txt, then run it
  echo "$*" >>"$OUT/commands.txt"
  echo "bench: $*"
  "$@"
}

for b in bench_calibrator bench_localizer uwb_sim_bench; do
  if [[ -x $BIN/$b ]]; then
    run "$BIN/$b" --benchmark_format=console --benchmark_out="$OUT/$b.json" --benchmark_out_format=json
  fi
done
if [[ -x $BIN/bench_pipeline ]]; then
  run "$BIN/bench_pipeline" --samples "${PIPELINE_SAMPLES:-10000}" --json "$OUT/bench_pipeline.json" | tee "$OUT/bench_pipeline.txt"
fi
# The levers of the pipeline latency (shorter runs): SCHED_FIFO against the run queue, QoS variants
# (the built-in profiles with one change each, through FASTRTPS_DEFAULT_PROFILES_FILE, whose
# profiles win), UDP only; and perf's count of system calls per hop. LEVERS=0 skips them.
if [[ -x $BIN/bench_pipeline && ${LEVERS:-1} != 0 ]]; then
  mkdir -p "$OUT/levers"
  rm -f "$OUT"/levers/*
  /usr/bin/python3 - "$OUT/levers" <<'PY'
import re, sys
base = open("qos/uwb_profiles.xml").read()
def sub(x, profile, pattern, repl):
    y = re.sub(r'(<data_(?:reader|writer) profile_name="%s">.*?)%s' % (profile, pattern), r'\g<1>' + repl, x, count=1, flags=re.S)
    if y == x:
        sys.exit(f"bench.sh: cannot make the lever variant ({profile}: {pattern})")
    return y
variants = {
    "best_effort_readers": [(p, r"<kind>RELIABLE</kind>", "<kind>BEST_EFFORT</kind>") for p in ("ranges_reader", "tags_reader")],
    "async_writers": [(p, r"<qos>", "<qos><publishMode><kind>ASYNCHRONOUS</kind></publishMode>") for p in ("ranges_writer", "tags_writer")],
    "depth_1": [(p, r"<depth>100</depth>", "<depth>1</depth>") for p in ("ranges_writer", "ranges_reader", "tags_writer", "tags_reader")],
}
for name, changes in variants.items():
    x = base
    for c in changes:
        x = sub(x, *c)
    open(f"{sys.argv[1]}/{name}.xml", "w").write(x)
PY
  fifo=(); chrt -f 10 true 2>/dev/null && fifo=(chrt -f 10)
  lever() {  # lever NAME [VAR=VALUE...] [-- PREFIX...]
    local name=$1; shift
    local envs=() pre=()
    while [[ $# -gt 0 && $1 != -- ]]; do envs+=("$1"); shift; done
    [[ ${1:-} == -- ]] && { shift; pre=("$@"); }
    echo "env ${envs[*]} ${pre[*]} $BIN/bench_pipeline --samples ${LEVER_SAMPLES:-2000} --domain 94 --json $OUT/levers/$name.json" >>"$OUT/commands.txt"
    echo "bench: lever $name"
    # A lever that loses samples exits 1: that is its result (the report counts them), not a failure.
    env "${envs[@]}" "${pre[@]}" "$BIN/bench_pipeline" --samples "${LEVER_SAMPLES:-2000}" --domain 94 --json "$OUT/levers/$name.json" | tail -3 || true
  }
  lever baseline
  if [[ ${#fifo[@]} -gt 0 ]]; then
    lever fifo -- "${fifo[@]}"
    for v in best_effort_readers async_writers depth_1; do
      lever "fifo+$v" "FASTRTPS_DEFAULT_PROFILES_FILE=$OUT/levers/$v.xml" -- "${fifo[@]}"
    done
    lever fifo+shared_memory UWB_PARTICIPANT_PROFILE=shared_memory -- "${fifo[@]}"
  fi
  if command -v perf >/dev/null && perf stat -e syscalls:sys_enter_gettid true >/dev/null 2>&1; then
    lever syscalls -- perf stat -x, -o "$OUT/levers/syscalls.perf.csv" -e raw_syscalls:sys_enter,syscalls:sys_enter_gettid,context-switches
  fi
fi
if [[ -x $BIN/bench_calibration ]]; then
  run "$BIN/bench_calibration" --anchors 4,16,64 --repetitions "${CALIBRATION_REPETITIONS:-100}" \
    --tiers-anchors "${CALIBRATION_TIERS_ANCHORS:-4,16}" --tiers-repetitions 2 --json "$OUT/bench_calibration.json" | tee "$OUT/bench_calibration.txt"
fi
if [[ -x $BIN/bench_scale ]]; then
  run "$BIN/bench_scale" --json "$OUT/scale.json" --markdown "$OUT/scale.md"
fi
echo "whole run: $(( $(date +%s) - started )) s" >>"$OUT/machine.txt"
/usr/bin/python3 scripts/performance_report.py "$OUT" docs/performance.md
echo "bench: wrote docs/performance.md"
