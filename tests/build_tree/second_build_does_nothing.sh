#!/usr/bin/env bash
# second_build_does_nothing.sh BUILD_DIR: after a complete build, a dry run (make -n) of the whole
# tree must list no step that builds, links or generates anything.
set -euo pipefail
build_dir=$1
steps=$(cmake --build "$build_dir" -- -n 2>&1 | grep -E "Building (C|CXX) object|Linking (C|CXX)|fastddsgen|idlc" || true)
if [[ -n "$steps" ]]; then
  echo "a build with nothing changed would still run:" >&2
  echo "$steps" | head -20 >&2
  exit 1
fi
echo "a second build does nothing"
