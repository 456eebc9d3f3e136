#!/usr/bin/env bash
# The test command of the README (and of CI): installs what is needed, builds with -Werror and
# runs every test.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-deps.sh"
ARMAP_BUILD_DIR=${ARMAP_BUILD_DIR:-$here/build} "$here/scripts/build.sh" -DARMAP_WERROR=ON
ctest --test-dir "${ARMAP_BUILD_DIR:-$here/build}" --output-on-failure -j "$(nproc)" "$@"
