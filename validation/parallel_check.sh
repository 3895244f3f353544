#!/bin/sh
# A sweep's jobs run through GNU parallel give what the same cases give run by hand: the
# same time series and the same final state digest, byte for byte.
#
#   sh validation/parallel_check.sh [SPEC]     # default: fixtures/sweep/good/ci.toml
#
# Plans SPEC into a temporary folder, runs its settling jobs and then its jobs.txt through
# `parallel -j 2` (two at a time, as a campaign runs), then runs every job's case.toml by
# hand with `magbed run` into a folder of its own, one after the other, and compares each
# pair's timeseries.csv and final_bed.txt (cmp) and summary.json's state_sha256. Prints one
# line per job and exits 1 on any difference. Needs GNU parallel (apt-get install parallel)
# and takes about 3 minutes of two cores for the CI spec.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SPEC=${1:-$ROOT/fixtures/sweep/good/ci.toml}
command -v parallel > /dev/null || { echo "parallel_check.sh: needs GNU parallel" >&2; exit 2; }
(cd "$ROOT" && cargo build --release --bin magbed)
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/magbed
DIR=$(mktemp -d "${TMPDIR:-/tmp}/magbed_parallel_check.XXXXXX")
"$BIN" sweep plan "$SPEC" --out "$DIR/sweep" > /dev/null
[ -s "$DIR/sweep/settle_jobs.txt" ] && parallel -j 2 < "$DIR/sweep/settle_jobs.txt" > /dev/null
parallel -j 2 --joblog "$DIR/joblog.txt" < "$DIR/sweep/jobs.txt" > /dev/null
digest() { sed -n 's/^ *"state_sha256": *"\([0-9a-f]*\)".*/\1/p' "$1"; }
failed=0
for job in "$DIR"/sweep/*/; do
    job=${job%/}
    [ -f "$job/case.toml" ] || continue
    name=$(basename "$job")
    case $name in settle_*|bin|beds) continue ;; esac
    hand=$DIR/by_hand/$name
    "$BIN" run "$job/case.toml" --out "$hand" > /dev/null
    same=yes
    for f in timeseries.csv final_bed.txt; do cmp -s "$job/$f" "$hand/$f" || same="no ($f differs)"; done
    a=$(digest "$job/summary.json"); b=$(digest "$hand/summary.json")
    [ -n "$a" ] && [ "$a" = "$b" ] || same="no (state_sha256 $a against $b)"
    echo "$name: through parallel and by hand the same: $same; state_sha256 $a"
    [ "$same" = yes ] || failed=1
done
echo "folder: $DIR"
exit $failed
