#!/usr/bin/env bash
# Short libFuzzer runs of every parser fuzzer (clang, ASan+UBSan), part of `make test`.
# Longer runs: FUZZ_RUNS=1000000 bash scripts/fuzz_smoke.sh
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${FUZZ_RUNS:-20000}
if [[ ! -f fuzz/CMakeLists.txt ]]; then
  echo "fuzz: no fuzzers in this tree"
  exit 0
fi
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target uwb_fuzzers >/dev/null
shopt -s nullglob
fuzzers=(build-fuzz/bin/fuzz_*)
if ((${#fuzzers[@]} == 0)); then
  echo "fuzz: no fuzz_* executables were built" >&2
  exit 1
fi
for f in "${fuzzers[@]}"; do
  name=$(basename "$f")
  corpus=fuzz/corpus/${name#fuzz_}
  work=$(mktemp -d)
  [[ -d $corpus ]] && cp -r "$corpus"/. "$work"/
  if ! "$f" -runs="$RUNS" -max_len=4096 "$work" >"$work.log" 2>&1; then
    echo "fuzz: $name FAILED (log: $work.log)" >&2
    tail -40 "$work.log" >&2
    exit 1
  fi
  echo "fuzz: $name $(grep -o 'Done [0-9]* runs' "$work.log" || echo "ran") without a finding"
  rm -rf "$work" "$work.log"
done
