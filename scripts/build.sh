#!/usr/bin/env bash
# Configures and builds armap into build/ (or $ARMAP_BUILD_DIR). Extra arguments go to cmake.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${ARMAP_BUILD_DIR:-$here/build}
jobs=${ARMAP_JOBS:-$(nproc)}
cmake -S "$here" -B "$build_dir" -G Ninja "$@"
cmake --build "$build_dir" -j "$jobs"
