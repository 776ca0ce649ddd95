#!/usr/bin/env bash
# test-bare-debian.sh - the README's two commands on a bare Debian 12: a podman container made from a
# debootstrap'd Debian 12 minbase (no compiler, no node, no curl), the repository's committed HEAD copied
# in, then `bash scripts/main-job.sh` and `bash scripts/test.sh` run in it as root. Not part of CI
# (about an hour on 2 cores: install, two builds, every suite); see docs/testing.md.
#
# Needs: apt-get install -y podman runc debootstrap
# The container uses the host's network (loopback only for the tests) and, so that apt and npm reach
# their registries as they do on this machine, the host's apt sources and its extra CA certificates
# (/usr/local/share/ca-certificates; Debian's ca-certificates package, which install-deps.sh installs,
# adds them). --privileged: munged and slurmd of the Slurm suite need it inside a container.
# Env: CTR_DIR (default /tmp/wetgran-bare), KEEP=1 keeps the container's work tree ($CTR_DIR/src),
#      SLURM_CI_CTLD_PORT / SLURM_CI_SLURMD_PORT (default 16917 / 16918, away from a host's Slurm).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
W=${CTR_DIR:-/tmp/wetgran-bare}
export CONTAINERS_CONF=$here/docker/containers.conf
NAME=wetgran-bare-$$
mkdir -p "$W"
t_start=$(date +%s)
stamp() { echo "test-bare-debian: [$(( $(date +%s) - t_start )) s] $*"; }

for b in podman debootstrap git; do
  command -v "$b" >/dev/null || { echo "test-bare-debian: $b not found (apt-get install -y podman runc debootstrap)" >&2; exit 1; }
done

# 1. Debian 12 minbase from the apt mirror (no container registry), cached in $W
source "$here/scripts/deb12-minbase.sh"
deb12_minbase "$W"
stamp "base image localhost/deb12-minbase ready"

# 2. the committed tree, as a fresh clone would have it
rm -rf "$W/src"
mkdir -p "$W/src"
git -C "$here" archive HEAD | tar -x -C "$W/src"
commit=$(git -C "$here" rev-parse --short HEAD)
stamp "copied HEAD $commit to $W/src"

mounts=(-v "$W/src":/root/wetgran)
[ -d /usr/local/share/ca-certificates ] && mounts+=(-v /usr/local/share/ca-certificates:/usr/local/share/ca-certificates:ro)
[ -d /etc/apt/sources.list.d ] && mounts+=(-v /etc/apt/sources.list.d:/etc/apt/sources.list.d:ro)
for f in /etc/apt/apt.conf.d/99artifact-registry; do [ -f "$f" ] && mounts+=(-v "$f:$f:ro"); done

cleanup() {
  podman rm -f "$NAME" > /dev/null 2>&1 || true
  [ "${KEEP:-0}" = 1 ] || rm -rf "$W/src"
}
trap cleanup EXIT

# 3. the two commands, one after the other, in one container; their output goes to $W/*.log
run_in() {
  podman exec -w /root/wetgran \
    -e SLURM_CI_CTLD_PORT="${SLURM_CI_CTLD_PORT:-16917}" -e SLURM_CI_SLURMD_PORT="${SLURM_CI_SLURMD_PORT:-16918}" \
    "$NAME" bash -c "$1"
}
podman run -d --network=host --privileged --name "$NAME" "${mounts[@]}" \
  localhost/deb12-minbase:latest sleep infinity > /dev/null
# The listen address keeps the main job's daemon off a port the host may use; the store stays ./wetgran.db.
# From here on a failing step is reported and the next one still runs.
set +e
status=0
stamp "bash scripts/main-job.sh (log: $W/main-job.log)"
if run_in 'WETGRAN_LISTEN=127.0.0.1:18091 bash scripts/main-job.sh' > "$W/main-job.log" 2>&1; then
  stamp "main job: passed"
else
  status=1; stamp "main job: FAILED"; tail -30 "$W/main-job.log"
fi
run_in 'kill "$(cat build/wgserverd.pid)" 2>/dev/null; true'
stamp "bash scripts/test.sh (log: $W/test.log)"
if run_in 'bash scripts/test.sh' > "$W/test.log" 2>&1; then
  stamp "test command: passed"
else
  status=1; stamp "test command: FAILED"; tail -40 "$W/test.log"
fi
grep -E "tests passed|tests failed|^fuzz" "$W/test.log"
run_in 'echo "Debian $(cat /etc/debian_version), node $(node --version), chromium $(dpkg-query -W -f="\${Version}" chromium)"' \
  | sed 's/^/test-bare-debian: container: /'
if [ "$status" = 0 ]; then
  stamp "OK: both README commands pass on a bare Debian 12 (HEAD $commit)"
else
  stamp "FAILED on a bare Debian 12 (HEAD $commit): see the logs above"
fi
exit "$status"
