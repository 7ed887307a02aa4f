#!/usr/bin/env bash
# make soak: the simulated deployment (sim, bridges, calibrator, 3 localizer shards) under a seeded
# schedule of faults for SOAK_MINUTES (default 10), its invariants checked by scripts/soak.py;
# writes build/soak/report.json. SOAK_SEED (default 34) picks the schedule.
#   SOAK_MINUTES=60 make soak      # the hour of docs/reliability.md
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${SOAK_MINUTES:-10}
seed=${SOAK_SEED:-34}
exec python3 scripts/soak.py --minutes "$minutes" --seed "$seed" --bin build/bin --out build/soak
