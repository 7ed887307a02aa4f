#!/bin/sh
# Regenerates docs/results.md and docs/results/ (CSV, PNG) with uwb_study: the paper's evaluation
# (20 runs x 1000 steps per method and case) through the project's calibrator and localizer.
#   scripts/study.sh            # builds uwb_study in $BUILD_DIR (default: build) and runs it
#   BUILD_DIR=build-study scripts/study.sh
set -eu
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
RUNS=${RUNS:-20}
STEPS=${STEPS:-1000}
SEED=${SEED:-1}
OUT=docs/results

if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" -DUWB_WITH_DDS=OFF
fi
cmake --build "$BUILD_DIR" -j2 --target uwb_study

start=$(date +%s.%N)
"$BUILD_DIR/bin/uwb_study" --runs "$RUNS" --steps "$STEPS" --seed "$SEED" --out "$OUT" > /dev/null
end=$(date +%s.%N)
/usr/bin/python3 study/plot_study.py "$OUT"
runtime=$(echo "$end - $start" | bc)

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
{
  cat study/results_intro.md
  echo
  echo "## Results"
  echo
  cat "$OUT/tables.md"
  echo
  echo "## Plots"
  echo
  echo "![tag error over time](results/tag_error_timeseries.png)"
  echo
  echo "![anchor error over time](results/anchor_error_timeseries.png)"
  echo
  echo "![tag error CDF](results/tag_error_cdf.png)"
  echo
  echo "![calibration cost vs tag error](results/cost_vs_error.png)"
  echo
  echo "## How this was made"
  echo
  echo "- Command: \`scripts/study.sh\` (runs \`uwb_study --runs $RUNS --steps $STEPS --seed $SEED --out $OUT\`, then \`/usr/bin/python3 study/plot_study.py $OUT\`)."
  echo "- Machine: $cpu, $(nproc) cores, $(uname -sr); build type $(grep -m1 CMAKE_BUILD_TYPE: "$BUILD_DIR/CMakeCache.txt" | cut -d= -f2)."
  echo "- Runtime of uwb_study: $(printf '%.1f' "$runtime") s (single thread; the limit is 5 minutes)."
  echo "- Data: [summary.csv](results/summary.csv), [timeseries.csv](results/timeseries.csv), [tag_error_quantiles.csv](results/tag_error_quantiles.csv)."
} > docs/results.md
echo "study.sh: wrote docs/results.md ($(printf '%.1f' "$runtime") s)"
