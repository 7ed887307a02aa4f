#!/usr/bin/env bash
# unknown_key_exits_2.sh BIN_DIR: every executable that reads the deployment file refuses a misspelt
# key with status 2 and one line "<program>: <file>: <key path>: unknown key (did you mean <key>?)".
set -uo pipefail
bin=$(cd "$1" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0

# check FILE_BODY EXPECTED_TAIL PROGRAM ARGS... (the deployment file is $dir/deploy.yaml: @F in ARGS)
check() {
  local body=$1 expected=$2 program=$3
  shift 3
  printf 'anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n%s\n' "$body" >"$dir/deploy.yaml"
  local args=()
  for a in "$@"; do args+=("${a//@F/$dir/deploy.yaml}"); done
  local err status
  err=$(cd "$dir" && UWB_RUN_DIR=$dir timeout 20 "$bin/$program" "${args[@]}" 2>&1 >/dev/null)
  status=$?
  local want="$program: $dir/deploy.yaml: $expected"
  if [[ $status -ne 2 || "$err" != "$want" ]]; then
    echo "FAIL $program ${args[*]} with '$body': status $status, stderr:"
    echo "$err" | head -5
    echo "  expected status 2 and: $want"
    failures=$((failures + 1))
  else
    echo "ok   $program: $expected"
  fi
}

typos=("calibrator: {perod_s: 10}|calibrator.perod_s: unknown key (did you mean period_s?)"
       "localizer: {tag_hieght: 1.0}|localizer.tag_hieght: unknown key (did you mean tag_height?)"
       "range_model: {systematic_sigma: 0.05}|range_model.systematic_sigma: unknown key (did you mean systematic_sigma_m?)")
for t in "${typos[@]}"; do
  body=${t%%|*} expected=${t#*|}
  check "$body" "$expected" uwb_bridge --config @F
  check "$body" "$expected" uwb_calibrator --config @F
  check "$body" "$expected" uwb_localizer --config @F
  check "$body" "$expected" uwb_sim --config @F
  check "$body" "$expected" uwb_launch @F
  check "$body" "$expected" uwb_ctl --config @F echo anchors --count 1
done
# The sections their owners read.
check "sim: {seeed: 4}" "sim.seeed: unknown key (did you mean seed?)" uwb_sim --config @F
check "launch: {grace: 1, processes: [{executable: true}]}" "launch.grace: unknown key (did you mean grace_s?)" \
  uwb_launch @F

((failures == 0)) || { echo "$failures of the runs above did not refuse the key as expected"; exit 1; }
