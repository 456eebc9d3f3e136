#!/usr/bin/env bash
# The test command of the README (and of CI): installs what is needed, builds with -Werror and
# runs every test; then the suite under ASan+UBSan (its long walks shortened) and the daemon under
# TSan (scripts/sanitizers.sh; ARMAP_SKIP_SANITIZERS=1 leaves them out of a local run).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${ARMAP_BUILD_DIR:-$here/build}
"$here/scripts/install-deps.sh"
ARMAP_BUILD_DIR=$build_dir "$here/scripts/build.sh" -DARMAP_WERROR=ON
# Two passes: the suite at one test per core, then the HIL cases at two per core: they wait on
# real-time replays (a 12 s walk plays in 12 s) and use under half a core each, so two per core
# keep their timing and halve their wall time. Both passes run; either failing fails the command.
status=0
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE hil "$@" || status=$?
ctest --test-dir "$build_dir" --output-on-failure -j "$((2 * $(nproc)))" -L hil "$@" || status=$?
((status == 0)) || exit "$status"
if [[ -z ${ARMAP_SKIP_SANITIZERS:-} ]]; then
  "$here/scripts/sanitizers.sh" all
fi
