#!/usr/bin/env bash
# Installs uwb-autocal into a temporary prefix, builds examples/embed_localizer against it with
# find_package(uwb_autocal) (no path into the source tree), and runs it against a simulated
# deployment whose bridge and calibrator are the installed executables.
#   install_test.sh <build dir> <source dir> <domain id> [<CXX flags> <linker flags>]
# The flags are the build's own (a sanitizer build's installed libraries need the same to link).
set -euo pipefail
build=$1 src=$2 domain=$3 cxx_flags=${4:-} link_flags=${5:-}
work=$(mktemp -d /tmp/uwb_install_XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/uwb_autocal/uwb_autocalConfig.cmake"
test -x "$work/prefix/bin/uwb_calibrator"
test -f "$work/prefix/include/uwb_msgs/msg/AnchorMap.h"
test -f "$work/prefix/share/uwb_autocal/idl/uwb_msgs/msg/AnchorMap.idl"

cp -r "$src/examples/embed_localizer" "$work/example"   # built away from the source tree
cmake -S "$work/example" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >"$work/cfg.log"
cmake --build "$work/example-build" -j2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }

cat >"$work/deploy.yaml" <<YAML
domain_id: $domain
network: installnet
anchors:
  - {id: 1, height: 0.3}
  - {id: 2, height: 0.3}
  - {id: 3, height: 0.3}
  - {id: 4, height: 0.3}
calibrator: {dimensions: 2, period_s: 2}
localizer: {dimensions: 2, tag_height: 1.0}
devices:
  - {port: $work/ports/anchor1, protocol: tiers-autocal, role: anchor, id: 1}
  - {port: $work/ports/tag1, protocol: pans-tlv, role: tag, id: 0x1A01}
sim:
  seed: 3
  step_s: 0.5
  steps: 0
  ground_truth: $work/truth.csv
  anchors:
    - {id: 1, position: [0, 0, 0.3], motion: static}
    - {id: 2, position: [8, 0, 0.3], motion: static}
    - {id: 3, position: [8, 6, 0.3], motion: static}
    - {id: 4, position: [0, 6, 0.3], motion: static}
  tags:
    - {id: 0x1A01, position: [3, 2, 1.0], motion: static}
YAML
export ROS_DOMAIN_ID=$domain
bin=$work/prefix/bin
"$bin/uwb_sim" --config "$work/deploy.yaml" >"$work/sim.log" 2>&1 & pids+=($!)
for _ in $(seq 50); do [[ -e $work/ports/tag1 ]] && break; sleep 0.1; done
"$bin/uwb_bridge" --config "$work/deploy.yaml" >"$work/bridge.log" 2>&1 & pids+=($!)
"$bin/uwb_calibrator" --config "$work/deploy.yaml" >"$work/cal.log" 2>&1 & pids+=($!)
if ! timeout 60 "$work/example-build/embed_localizer" --config "$work/deploy.yaml" --count 20 >"$work/example.log" 2>&1; then
  echo "embed_localizer did not print 20 fixes"; cat "$work/example.log" "$work/cal.log" "$work/bridge.log"
  exit 1
fi
head -3 "$work/example.log"
echo "install test: 20 fixes from the embedded localizer built against the installed package"
