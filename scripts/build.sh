#!/usr/bin/env bash
# Configures and builds wetgran (Release) into ${BUILD_DIR:-build}.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
# A unity build (16 sources a chunk): the headers' code that every file includes (JSON, GoogleTest, Beast) is
# compiled once a chunk, not once a file (6.3 against 14 minutes on 2 cores); the engine's sources and those
# with flags of their own are compiled alone (common/CMakeLists.txt). -DCMAKE_UNITY_BUILD=OFF builds file by file.
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 \
  "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
