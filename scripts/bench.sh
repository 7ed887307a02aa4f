#!/usr/bin/env bash
# make bench: every benchmark, then docs/performance.md from their JSON output.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
OUT=build/bench
mkdir -p "$OUT" docs
ran=()
for b in bench_calibrator bench_localizer uwb_sim_bench; do
  if [[ -x $BIN/$b ]]; then
    echo "bench: $b"
    "$BIN/$b" --benchmark_format=console --benchmark_out="$OUT/$b.json" --benchmark_out_format=json
    ran+=("$OUT/$b.json")
  fi
done
if [[ -x $BIN/bench_pipeline ]]; then
  echo "bench: bench_pipeline"
  "$BIN/bench_pipeline" --samples "${PIPELINE_SAMPLES:-10000}" --json "$OUT/bench_pipeline.json" | tee "$OUT/bench_pipeline.txt"
fi
/usr/bin/python3 scripts/performance_report.py "$OUT" docs/performance.md
echo "bench: wrote docs/performance.md"
