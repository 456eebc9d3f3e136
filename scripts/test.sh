#!/usr/bin/env bash
# The test command of the README (and of CI): installs what is needed, builds with -Werror and
# runs every test; then the parsers', drivers' and daemon's tests under ASan+UBSan and the daemon's
# threads under TSan (scripts/sanitizers.sh; ARMAP_SKIP_SANITIZERS=1 leaves them out of a local run).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-deps.sh"
ARMAP_BUILD_DIR=${ARMAP_BUILD_DIR:-$here/build} "$here/scripts/build.sh" -DARMAP_WERROR=ON
ctest --test-dir "${ARMAP_BUILD_DIR:-$here/build}" --output-on-failure -j "$(nproc)" "$@"
if [[ -z ${ARMAP_SKIP_SANITIZERS:-} ]]; then
  "$here/scripts/sanitizers.sh" all
fi
