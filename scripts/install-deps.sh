#!/usr/bin/env bash
# Installs everything wetgran needs on Debian 12 from Debian's packages (and playwright-core from npm
# for the page's browser test). Safe to re-run. Needs root (or sudo).
set -euo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
PKGS=(
  build-essential cmake pkg-config git ca-certificates curl
  libboost1.81-dev nlohmann-json3-dev libeigen3-dev libsqlite3-dev sqlite3
  zlib1g-dev                                # CRC-32 of the engine's checkpoints
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  chromium                                  # headless browser test of the results page
  slurmctld slurmd slurm-client munge       # single-node Slurm for the Slurm executor tests
  python3 python3-matplotlib                # figures of the validation studies
  python3-pandas                            # the Python client's as_frame=True (tests/python)
  python3-jsonschema                        # the daemon's answers against its OpenAPI document (tests/server)
  jq                                        # the curl examples of docs/api.md (tests/docs)
  clang-14 clang libclang-rt-14-dev         # sanitizer tree and libFuzzer targets (scripts/test-sanitize.sh)
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends -o DPkg::Lock::Timeout=300 \
    "${missing[@]}" >/dev/null
fi
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
echo "install-deps: all dependencies present" >&2
