#!/usr/bin/env bash
# test-container.sh - build the wetgran image with podman and check that a container serves
# /v1/health, passes its HEALTHCHECK, runs as a non-root user and completes a tiny run.
# Not part of CI (several minutes on 2 cores); see docs/container.md.
#
# Needs: apt-get install -y podman runc debootstrap
# No container registry is needed: the base image debian:bookworm is made from Debian's packages with
# debootstrap (cached in $CTR_DIR) and tagged docker.io/library/debian:bookworm; builds use --pull=never.
# Env: CTR_DIR (default /tmp/wetgran-ctr), PORT (default 18080), IMAGE (default localhost/wetgran:test),
#      JOBS (build parallelism, default 2), KEEP=1 keeps the container and volume afterwards.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
W=${CTR_DIR:-/tmp/wetgran-ctr}
PORT=${PORT:-18080}
IMAGE=${IMAGE:-localhost/wetgran:test}
NAME=wetgran-test-$$
VOL=wetgran-test-data-$$
export CONTAINERS_CONF=$here/docker/containers.conf
mkdir -p "$W"
t_start=$(date +%s)
stamp() { echo "test-container: [$(( $(date +%s) - t_start )) s] $*"; }

for b in podman debootstrap curl; do
  command -v "$b" >/dev/null || { echo "test-container: $b not found (apt-get install -y podman runc debootstrap curl)" >&2; exit 1; }
done

# 1. base image from debootstrap (no registry)
if ! podman image exists docker.io/library/debian:bookworm; then
  source "$here/scripts/deb12-minbase.sh"
  deb12_minbase "$W"
  podman tag localhost/deb12-minbase:latest docker.io/library/debian:bookworm
  stamp "base image docker.io/library/debian:bookworm ready"
fi

# 2. the image (--format docker keeps the HEALTHCHECK)
stamp "building $IMAGE"
podman build --pull=never --network=host --format docker --build-arg JOBS="${JOBS:-2}" \
  -f "$here/docker/Dockerfile" --ignorefile "$here/docker/Dockerfile.dockerignore" -t "$IMAGE" "$here" > "$W/build.log" 2>&1 \
  || { tail -40 "$W/build.log" >&2; echo "test-container: build failed, see $W/build.log" >&2; exit 1; }
# podman has been seen to exit 0 from an interrupted build without tagging anything: check the image.
podman image exists "$IMAGE" \
  || { tail -40 "$W/build.log" >&2; echo "test-container: podman build left no image $IMAGE, see $W/build.log" >&2; exit 1; }
stamp "built; image size $(podman image inspect "$IMAGE" --format '{{.Size}}' | awk '{printf "%.0f MB", $1/1e6}')"

cleanup() {
  if [ "${KEEP:-0}" != 1 ]; then
    podman rm -f "$NAME" > /dev/null 2>&1 || true
    podman volume rm -f "$VOL" > /dev/null 2>&1 || true
  fi
}
trap cleanup EXIT

# 3. run it on the host network, loopback only
podman volume create "$VOL" > /dev/null
podman run -d --network=host --name "$NAME" -v "$VOL":/var/lib/wetgran -e WETGRAN_PORT="$PORT" "$IMAGE" \
  --listen 127.0.0.1:"$PORT" --workers 1 > /dev/null
URL=http://127.0.0.1:$PORT
for _ in $(seq 100); do curl -fsS "$URL/v1/health" > "$W/health.json" 2>/dev/null && break; sleep 0.2; done
curl -fsS "$URL/v1/health" > "$W/health.json" || { podman logs "$NAME" >&2; echo "test-container: no /v1/health" >&2; exit 1; }
stamp "health: $(cat "$W/health.json")"

uid=$(podman exec "$NAME" id -u)
[ "$uid" != 0 ] || { echo "test-container: runs as root" >&2; exit 1; }
stamp "runs as uid $uid"

# 4. a tiny run to completion, its result served
body='{"phi":0.7,"eps":0.05,"shear_rate":0.1,"L":8,"seed":1,"strain":1,"strain_skip":0.5,"snapshots":5}'
id=$(curl -fsS -H 'Content-Type: application/json' -d "$body" "$URL/v1/runs" | sed -n 's/.*"id":"\([0-9a-f]*\)".*/\1/p')
[ -n "$id" ] || { echo "test-container: submit failed" >&2; exit 1; }
state=""
for _ in $(seq 300); do
  state=$(curl -fsS "$URL/v1/runs/$id" | sed -n 's/.*"state":"\([a-z]*\)".*/\1/p')
  case "$state" in done|failed|cancelled) break ;; esac
  sleep 0.2
done
[ "$state" = done ] || { podman logs "$NAME" >&2; echo "test-container: run $id is '$state'" >&2; exit 1; }
curl -fsS "$URL/v1/runs/$id/result" | grep -q '"status":"ok"' || { echo "test-container: no result" >&2; exit 1; }
stamp "run $id done, result served"
podman healthcheck run "$NAME" || { echo "test-container: HEALTHCHECK failed" >&2; exit 1; }
stamp "HEALTHCHECK (wgclient health inside the container) passes"

# 5. the store is on the volume and survives the container
podman stop -t 20 "$NAME" > /dev/null
podman run --rm --network=host -v "$VOL":/var/lib/wetgran --entrypoint ls "$IMAGE" /var/lib/wetgran | grep -q wetgran.db \
  || { echo "test-container: no wetgran.db on the volume" >&2; exit 1; }
stamp "store kept on volume $VOL"
echo "test-container: OK in $(( $(date +%s) - t_start )) s"
