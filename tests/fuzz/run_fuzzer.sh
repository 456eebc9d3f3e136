#!/usr/bin/env bash
# Runs one libFuzzer target for a while, then merges what it found into its committed corpus.
#   tests/fuzz/run_fuzzer.sh TARGET SECONDS [extra libFuzzer flags...]
# TARGET is the corpus folder name (pcap_reader, candump, ...); the binary is
# $ARMAP_FUZZ_BUILD/tests/fuzz/fuzz_TARGET (default build-fuzz, see README.md). The run's log and
# any crash-* artifacts go to $ARMAP_FUZZ_WORK/TARGET (default /tmp/armap-fuzz/TARGET); inputs it
# grew stay there (grown/) and are picked up again by the next run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
target=$1
seconds=$2
shift 2
build=${ARMAP_FUZZ_BUILD:-$here/../../build-fuzz}
work=${ARMAP_FUZZ_WORK:-/tmp/armap-fuzz}/$target
corpus=$here/corpus/$target
bin=$build/tests/fuzz/fuzz_$target
[[ -x $bin ]] || { echo "run_fuzzer: $bin not built (see tests/fuzz/README.md)" >&2; exit 2; }
mkdir -p "$work/grown"
cd "$work"
# One process (the machine's cores are shared); rss limit as the project's fuzz policy says.
set +e
"$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -print_final_stats=1 "$@" \
  "$work/grown" "$corpus" 2>&1 | tee "$work/run.log" | grep -E "^#[0-9]+.*(pulse|DONE)|ERROR|SUMMARY|stat::" || true
status=${PIPESTATUS[0]}
set -e
# Minimise: start from the committed corpus (its named seeds and reproducers stay) and add only the
# grown inputs that bring new coverage; copy the result over the corpus after looking at it.
rm -rf "$work/merged"
cp -r "$corpus" "$work/merged"
# ARMAP_FUZZ_MERGE_MAX_LEN cuts the added inputs to that many bytes (keeps the corpus small; compare
# the "coverage edges" of merge.log with and without it before choosing).
merge_len=()
[[ -n ${ARMAP_FUZZ_MERGE_MAX_LEN:-} ]] && merge_len=(-max_len="$ARMAP_FUZZ_MERGE_MAX_LEN")
"$bin" -merge=1 -rss_limit_mb=2048 "${merge_len[@]}" "$work/merged" "$work/grown" > "$work/merge.log" 2>&1
tail -1 "$work/merge.log"
echo "run_fuzzer: $target exit status $status; merged corpus in $work/merged ($(ls "$work/merged" | wc -l) files, $(du -sk "$work/merged" | cut -f1) KiB)"
exit "$status"
