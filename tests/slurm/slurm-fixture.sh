#!/usr/bin/env bash
# slurm-fixture.sh up|down - the test fixture around scripts/slurm-up.sh / slurm-down.sh.
# up: starts the loopback cluster (idempotent); if it was not running, remembers that the tests started
# it. down: stops it only if the tests started it (a cluster a developer runs is left alone).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
scripts=$here/../../scripts
D=${SLURM_CI_DIR:-/tmp/slurm-ci}
mark=$D/started-by-tests
running() {
  [ -f "$D/pids" ] || return 1
  local pid
  pid=$(awk '$1=="slurmctld" {print $2}' "$D/pids" | tail -n1)
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null
}
case "${1:-}" in
  up)
    if running; then "$scripts/slurm-up.sh"; else "$scripts/slurm-up.sh"; touch "$mark"; fi ;;
  down)
    if [ -f "$mark" ]; then rm -f "$mark"; "$scripts/slurm-down.sh"; else echo "slurm-fixture: cluster not started by the tests, left running"; fi ;;
  *) echo "usage: $0 up|down" >&2; exit 2 ;;
esac
