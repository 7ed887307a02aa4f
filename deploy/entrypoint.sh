#!/bin/sh
# uwb-autocal container entrypoint: one participant (role) per container.
#
#   entrypoint.sh ROLE [ARGS...]
#
#   devices      uwb_launch over the deployment file's launch: section (uwb_sim and uwb_bridge:
#                the emulated or real serial devices and the bridge that owns them)
#   bridge       uwb_bridge          calibrator   uwb_calibrator      localizer    uwb_localizer
#   sim          uwb_sim             launch       uwb_launch          ctl          uwb_ctl ARGS
#   discovery    a Fast DDS Discovery Server (`fastdds discovery`): -i $UWB_DISCOVERY_ID
#                -l $UWB_DISCOVERY_LISTEN -p $UWB_DISCOVERY_PORT (defaults 0, 0.0.0.0, 11811)
#
# Every role but ctl and discovery gets --config $UWB_CONFIG (default /etc/uwb/deployment.yaml);
# ARGS follow. ctl gets --config only when the file exists. The programs come from $UWB_BIN_DIR
# (default /opt/uwb/bin): the tests in tests/deploy run this script with the build's bin folder,
# so a container runs exactly the binaries and command lines they test.
set -eu

bin_dir=${UWB_BIN_DIR:-/opt/uwb/bin}
config=${UWB_CONFIG:-/etc/uwb/deployment.yaml}

usage() {
  echo "usage: entrypoint.sh devices|bridge|calibrator|localizer|sim|launch|ctl|discovery [ARGS...]" >&2
  exit 2
}

[ $# -ge 1 ] || usage
role=$1
shift

run() {
  program=$bin_dir/$1
  shift
  [ -x "$program" ] || { echo "entrypoint.sh: $program is not an executable (UWB_BIN_DIR?)" >&2; exit 2; }
  exec "$program" "$@"
}

with_config() {
  [ -r "$config" ] || { echo "entrypoint.sh: no deployment file $config (mount one or set UWB_CONFIG)" >&2; exit 2; }
}

case $role in
  devices)    with_config; run uwb_launch "$config" --quiet "$@" ;;
  launch)     with_config; run uwb_launch "$config" "$@" ;;
  bridge)     with_config; run uwb_bridge --config "$config" "$@" ;;
  calibrator) with_config; run uwb_calibrator --config "$config" "$@" ;;
  localizer)  with_config; run uwb_localizer --config "$config" "$@" ;;
  sim)        with_config; run uwb_sim --config "$config" "$@" ;;
  ctl)
    if [ -r "$config" ]; then run uwb_ctl --config "$config" "$@"; else run uwb_ctl "$@"; fi ;;
  discovery)
    # fast-discovery-server is what `fastdds discovery` runs (both from fastdds-tools); started
    # directly so that SIGTERM reaches it, with line-buffered output for the logs.
    command -v fast-discovery-server >/dev/null ||
      { echo "entrypoint.sh: fast-discovery-server (fastdds-tools) is not installed" >&2; exit 2; }
    exec stdbuf -oL fast-discovery-server -i "${UWB_DISCOVERY_ID:-0}" -l "${UWB_DISCOVERY_LISTEN:-0.0.0.0}" \
      -p "${UWB_DISCOVERY_PORT:-11811}" "$@" ;;
  -h|--help|help) sed -n '2,17p' "$0"; exit 0 ;;
  *) echo "entrypoint.sh: unknown role '$role'" >&2; usage ;;
esac
