#!/usr/bin/env bash
# Configures the tree the way docker/Dockerfile's build stage does, without building it: the paths the
# build stage COPYs (read from the Dockerfile) into an empty source folder, then its `cmake -S . -B build`
# options (also read from the Dockerfile), with the test tooling the image does not install made
# unfindable (GoogleTest, Python, Google Benchmark). A configure that reaches for anything outside the
# copied paths or for test tooling fails here, as it would in the image build (docs/container.md).
# Usage: configure-like-image.sh REPO_ROOT SCRATCH_DIR
set -euo pipefail
root=$1
work=$2
dockerfile=$root/docker/Dockerfile
rm -rf "$work" && mkdir -p "$work/src"

# The build stage: from its FROM line to the next FROM, continuation lines joined.
stage=$(awk '/^FROM .* AS build/{on=1; next} /^FROM /{on=0} on' "$dockerfile" | sed -e ':a' -e '/\\$/N; s/\\\n//; ta')
[ -n "$stage" ] || { echo "configure-like-image: no 'FROM ... AS build' stage in $dockerfile" >&2; exit 1; }

copied=0
while read -r _ src dest; do
  [ -e "$root/$src" ] || { echo "configure-like-image: the Dockerfile copies '$src', which is not in the tree" >&2; exit 1; }
  dest=${dest%/}; [ "$dest" = . ] && dest=$(basename "$src")
  mkdir -p "$work/src/$(dirname "$dest")"
  cp -r "$root/$src" "$work/src/$dest"
  copied=$((copied + 1))
done < <(printf '%s\n' "$stage" | grep -E '^COPY ' | grep -v -- '--from=')
[ "$copied" -gt 0 ] || { echo "configure-like-image: the build stage copies nothing" >&2; exit 1; }

# The stage's configure command: `RUN cmake -S . -B build <options> && ...`.
opts=$(printf '%s\n' "$stage" | grep -E 'cmake -S \. -B build' | head -1 | sed -E 's/.*cmake -S \. -B build//; s/&&.*//' | tr -s ' ')
echo "configure-like-image: copied $copied paths; cmake options from the Dockerfile:$opts"
case "$opts" in
  *-DBUILD_TESTING=OFF*) ;;
  *) echo "configure-like-image: the Dockerfile does not configure with -DBUILD_TESTING=OFF" >&2; exit 1 ;;
esac
# shellcheck disable=SC2086  # the options are words of the Dockerfile's command line
(cd "$work/src" && cmake -S . -B "$work/build" $opts \
   -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_Python3=ON \
   -DCMAKE_DISABLE_FIND_PACKAGE_Python=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON) > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log" >&2; echo "configure-like-image: configure failed (log above)" >&2; exit 1; }
# The programs the image installs must be targets of that tree.
targets=$(cmake --build "$work/build" --target help)
for t in wgserverd wgsim wgclient; do
  printf '%s\n' "$targets" | grep -qE "^\.\.\. $t\$" \
    || { echo "configure-like-image: no target $t in the tests-off tree" >&2; exit 1; }
done
echo "configure-like-image: configured with tests off; targets wgserverd, wgsim, wgclient present"
