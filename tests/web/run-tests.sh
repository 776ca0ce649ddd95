#!/usr/bin/env bash
# Runs the page's browser tests: installs playwright-core (pinned by package-lock.json) into the build
# tree once, then `node --test`. Environment: WGSERVERD (daemon binary), WEB_ROOT (the web/ directory),
# WEB_TEST_WORK (scratch dir, default ./build-web-tests), SCREENSHOT_DIR, CHROMIUM (default /usr/bin/chromium).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${WEB_TEST_WORK:-$HERE/../../build-web-tests}
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
: "${WGSERVERD:?set WGSERVERD to the wgserverd binary}"
export WEB_ROOT=${WEB_ROOT:-$HERE/../../web}
export SCREENSHOT_DIR=${SCREENSHOT_DIR:-$WORK/screenshots}
export CHROMIUM WGSERVERD
if [ ! -x "$CHROMIUM" ]; then
  echo "web.page: no browser at $CHROMIUM (apt-get install -y chromium, or scripts/install-deps.sh)" >&2
  exit 1
fi
NODE_DIR="$WORK/node"
mkdir -p "$NODE_DIR" "$SCREENSHOT_DIR"
cp "$HERE/package.json" "$HERE/package-lock.json" "$NODE_DIR/"
cp "$HERE"/*.mjs "$NODE_DIR/"
if ! cmp -s "$HERE/package-lock.json" "$NODE_DIR/node_modules/.wetgran-lock" 2>/dev/null; then
  (cd "$NODE_DIR" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$HERE/package-lock.json" "$NODE_DIR/node_modules/.wetgran-lock"
fi
cd "$NODE_DIR"
exec node --test --test-concurrency=1 --test-reporter=spec page.test.mjs
