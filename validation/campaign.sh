#!/bin/sh
# The campaign of Table 5.1 (docs/SWEEP.md, fixtures/sweep/good/campaign.toml) on this
# machine through GNU parallel, resumable across sessions and machines.
#
#   sh validation/campaign.sh            # all of it: build, plan, settle, run, collect, report
#   sh validation/campaign.sh extend     # every job again: the runs whose bed still drifts (> 1 %) go on
#   sh validation/campaign.sh appendix_e # App. E's maps at 8 LPM of the runs' windows
#   sh validation/campaign.sh collect    # copy the completed runs into validation/results/campaign/
#   sh validation/campaign.sh report     # collect, then the report into validation/results/campaign/
#   sh validation/campaign.sh park       # stop the runs and keep what is to go on (another machine)
#
# Environment: RUNS (the sweep's folder, default runs/campaign, outside git), JOBS (runs at
# once, default 2), NICE (default 19).
#
# What makes it resumable:
# - the binary is built once into RUNS/bin from the commit the kept runs name
#   (validation/results/campaign/COMMIT; HEAD for the first), so every run of the campaign
#   is one binary's, whatever the work tree holds by then;
# - each completed run's case.toml, summary.json and timeseries.csv (gzip) are kept under
#   validation/results/campaign/runs/<job>/ and committed; on a fresh machine they are put
#   back into RUNS before the jobs run, so `magbed sweep job` finds them completed (the runs
#   are deterministic: the same binary and case give the same files);
# - an interrupted job resumes from its checkpoint in RUNS; `park` keeps the newest checkpoint
#   of each run still to go on under validation/results/campaign/parked/ for another machine,
#   and a kept run that still drifts without its checkpoint here runs again from its start
#   when its turn comes (`one`);
# - the settled beds are settled again where missing (deterministic: the same bed);
# - each job is run to a bed that holds still before the next starts (`one`), so a session
#   that ends leaves at most JOBS runs under way.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RUNS=${RUNS:-$ROOT/runs/campaign}
JOBS=${JOBS:-2}
NICE=${NICE:-19}
KEEP=$ROOT/validation/results/campaign
SPEC=$ROOT/fixtures/sweep/good/campaign.toml
BIN=$RUNS/bin/magbed
drift=${DRIFT:-0.01}
step=${STEP:-4}
max=${MAX_TIME:-24}
what=${1:-all}

freeze() {
    # the campaign's binary: built from the commit its kept runs came from
    # (validation/results/campaign/COMMIT), else from HEAD, into RUNS/bin
    commit=$(cat "$KEEP/COMMIT" 2>/dev/null || git -C "$ROOT" rev-parse HEAD)
    if [ -x "$BIN" ]; then
        [ "$(cat "$RUNS/bin/COMMIT")" = "$commit" ] || {
            echo "campaign.sh: $BIN was built from $(cat "$RUNS/bin/COMMIT"), the kept runs from $commit; move $RUNS aside" >&2; exit 1; }
        return
    fi
    src=$RUNS/src
    rm -rf "$src"; mkdir -p "$src"
    git -C "$ROOT" archive "$commit" | tar -x -C "$src"
    (cd "$src" && CARGO_TARGET_DIR="$RUNS/target" cargo build --release --bin magbed)
    mkdir -p "$RUNS/bin"
    cp "$RUNS/target/release/magbed" "$BIN"
    echo "$commit" > "$RUNS/bin/COMMIT"
}

still_drifting() {
    # the runs of report CSV $1 that extend carries on: completed, not partial, their bed
    # height drifting more than DRIFT across the window and STEP s more within MAX_TIME; a
    # line each, the job and the end time to go on to
    awk -F, -v d="$drift" -v s="$step" -v m="$max" '
        NR > 1 && $10 == "completed" && $11 == "false" && $27 != "" &&
        ($27 > d || $27 < -d) && $12 + s <= m + 1e-9 { printf "%s %.6g\n", $1, $12 + s }' "$1"
}

newest_checkpoint() {
    # the newest checkpoint of run folder $1 (empty without one)
    ls "$1"/checkpoints/*.mbck 2>/dev/null | tail -n 1
}

unpark() {
    # parked run $1 back into RUNS: its newest checkpoint, its series up to there and, for a
    # completed run that still drifts, its summary (newer than both: completed, not running)
    parked=$KEEP/parked/$1
    dest=$RUNS/$1
    cmp -s "$parked/case.toml" "$dest/case.toml" || { echo "campaign.sh: parked run $1 has another case.toml than the plan's" >&2; exit 1; }
    mkdir -p "$dest/checkpoints"
    for ck in "$parked"/*.mbck.gz; do
        gzip -dc "$ck" > "$dest/checkpoints/$(basename "$ck" .gz)"
    done
    gzip -dc "$parked/timeseries.csv.gz" > "$dest/timeseries.csv"
    if [ -f "$parked/summary.json" ]; then
        cp "$parked/summary.json" "$dest/summary.json"
        touch "$dest/summary.json"
    fi
    echo "campaign.sh: $1 goes on from its parked checkpoint" >&2
}

restore() {
    # the kept runs and the parked ones back into a freshly planned RUNS
    if [ -d "$KEEP/runs" ]; then
        for kept in "$KEEP"/runs/*/; do
            job=$(basename "$kept")
            dest=$RUNS/$job
            [ -f "$dest/case.toml" ] || { echo "campaign.sh: kept run $job is not in the plan" >&2; exit 1; }
            cmp -s "$kept/case.toml" "$dest/case.toml" || { echo "campaign.sh: kept run $job has another case.toml than the plan's" >&2; exit 1; }
            [ -f "$dest/summary.json" ] && continue
            [ -d "$KEEP/parked/$job" ] && continue
            # one that still drifts runs again from its start when its turn comes (one)
            gzip -dc "$kept/timeseries.csv.gz" > "$dest/timeseries.csv"
            cp "$kept/summary.json" "$dest/summary.json"
            touch "$dest/summary.json"   # newer than the series: completed, not running
        done
    fi
    [ -d "$KEEP/parked" ] || return 0
    for parked in "$KEEP"/parked/*/; do
        job=$(basename "$parked")
        [ -f "$RUNS/$job/case.toml" ] || { echo "campaign.sh: parked run $job is not in the plan" >&2; exit 1; }
        [ -d "$RUNS/$job/checkpoints" ] && continue
        unpark "$job"
    done
}

park() {
    # Before a session ends: stop the runs (a signal makes each write a checkpoint), then keep
    # the newest checkpoint, the series and the summary of every run that is to go on
    # (interrupted, or completed and still drifting) under validation/results/campaign/parked/,
    # so that a later session on another machine carries them on (restore puts them back).
    # Parked copies of runs that no longer need them go.
    for pid in $(pgrep -f "validation/campaign.sh" || true); do
        [ "$pid" = "$$" ] || kill -TERM "$pid" 2>/dev/null || true
    done
    pkill -TERM -f "parallel .*--joblog $RUNS/" 2>/dev/null || true
    pkill -TERM -f "^$BIN " 2>/dev/null || true
    while pgrep -f "^$BIN " > /dev/null; do sleep 1; done
    "$BIN" sweep report "$RUNS" > /dev/null
    {
        awk -F, 'NR > 1 && ($10 == "interrupted" || $10 == "running") { print $1 }' "$RUNS/report/report.csv"
        still_drifting "$RUNS/report/report.csv" | cut -d' ' -f1
    } > "$RUNS/park.txt"
    mkdir -p "$KEEP/parked"
    for parked in "$KEEP"/parked/*/; do
        [ -d "$parked" ] || continue
        grep -qx "$(basename "$parked")" "$RUNS/park.txt" || { rm -rf "$parked"; echo "unparked $(basename "$parked")"; }
    done
    while read -r job; do
        dir=$RUNS/$job
        ck=$(newest_checkpoint "$dir")
        [ -n "$ck" ] || continue
        dest=$KEEP/parked/$job
        [ -f "$dest/$(basename "$ck").gz" ] && continue
        rm -rf "$dest"; mkdir -p "$dest"
        cp "$dir/case.toml" "$dest/"
        gzip -9n < "$ck" > "$dest/$(basename "$ck").gz"
        gzip -9n < "$dir/timeseries.csv" > "$dest/timeseries.csv.gz"
        if grep -q '"status": *"completed"' "$dir/summary.json" 2>/dev/null; then
            cp "$dir/summary.json" "$dest/"
        fi
        echo "parked $job at $(basename "$ck")"
    done < "$RUNS/park.txt"
}

settle() {
    # the beds missing of section $1
    grep -E "/beds/$1_seed[0-9]+\.toml " "$RUNS/settle_jobs.txt" | while read -r line; do
        bed=$(echo "$line" | sed 's/.* --out \([^ ]*\) .*/\1/')
        [ -f "$bed" ] || echo "$line"
    done > "$RUNS/settle_todo_$1.txt"
    nice -n "$NICE" parallel -j "$JOBS" --joblog "$RUNS/settle_joblog_$1.txt" < "$RUNS/settle_todo_$1.txt"
}

run() {
    # the runs of section $1; the order only: 60 A and 0 A at every flow, then the rest of 8 LPM (App. E), then the
    # other reduced runs, then the extra seeds, the reduced runs by another drag exchange
    # and the full section, so that a campaign cut short already shows the trends
    jobs=$RUNS/jobs.txt
    {
        grep -E '/reduced_[0-9]+LPM_(60|0)A_o(n|ff) ' "$jobs" || true
        grep -E '/reduced_8LPM_[0-9]+A_o(n|ff) ' "$jobs" | grep -vE '_(60|0)A_' || true
        grep -E '/reduced_[0-9]+LPM_[0-9]+A_o(n|ff) ' "$jobs" | grep -vE '_(60|0)A_|_8LPM_' || true
        grep -E '_seed[0-9]+ ' "$jobs" || true
        grep -E '/reduced_[^ ]*_(explicit|implicit_fluid|implicit) ' "$jobs" || true
        grep -E '/full_' "$jobs" || true
    } > "$RUNS/jobs_ordered.txt"
    [ "$(wc -l < "$RUNS/jobs_ordered.txt")" -eq "$(wc -l < "$jobs")" ] || {
        echo "campaign.sh: jobs_ordered.txt does not hold every line of jobs.txt once" >&2; exit 1; }
    grep -E "/$1_" "$RUNS/jobs_ordered.txt" | sed 's/.* job \([^ ]*\).*/\1/' | while read -r dir; do
        echo "RUNS='$RUNS' DRIFT=$drift STEP=$step MAX_TIME=$max sh '$ROOT/validation/campaign.sh' one '$dir'"
    done > "$RUNS/jobs_$1.txt"
    nice -n "$NICE" parallel -j "$JOBS" --joblog "$RUNS/joblog_$1.txt" < "$RUNS/jobs_$1.txt"
}

one() {
    # Job $1 (its folder) to its end: its jobs.txt line, then, while its bed height still
    # drifts more than DRIFT (default 0.01) across the window, on from its last checkpoint
    # by STEP s (default 4) up to MAX_TIME s (default 24): VALIDATION's "long enough that
    # the bed height drifts ≤ 1 %". One run is done with before the next starts, so a
    # session that ends leaves at most JOBS runs under way (`park`). The drift is the
    # report's, of this job alone (a folder holding a link to it).
    dir=$1
    line=$(grep -E " job $dir( |\$)" "$RUNS/jobs.txt")
    every=$(echo "$line" | sed -n 's/.*--checkpoint-every \([^ ]*\).*/\1/p')
    # an extension stopped on its way (its series past the case's end time) goes on to the
    # end it was extending to, the next 4 s mark past it; `sweep job` would restart it to
    # the case's end time, which lies behind its checkpoint
    end=$(sed -n 's/^end_time = *\([0-9.eE+-]*\).*/\1/p' "$dir/case.toml")
    ck=$(newest_checkpoint "$dir")
    t=$(awk -F, 'NR > 1 { t = $1 } END { print t }' "$dir/timeseries.csv" 2>/dev/null || true)   # none before its first run
    if [ -n "$ck" ] && [ -n "$t" ] && ! grep -q '"status": *"\(completed\|failed\)"' "$dir/summary.json" 2>/dev/null &&
        awk -v t="$t" -v e="$end" 'BEGIN { exit !(t + 1e-9 >= e) }'; then
        to=$(awk -v t="$t" -v e="$end" -v s="$step" 'BEGIN { print e + (int((t - e) / s) + 1) * s }')
        "$BIN" run --restart "$ck" ${every:+--checkpoint-every "$every"} --end-time "$to" || return 0
    else
        sh -c "$line" || return 0   # a failed run is reported by status and report
    fi
    alone=$RUNS/alone/$(basename "$dir")
    mkdir -p "$alone"
    ln -sfn "$dir" "$alone/$(basename "$dir")"
    while :; do
        "$BIN" sweep report "$alone" > /dev/null
        to=$(still_drifting "$alone/report/report.csv" | cut -d' ' -f2)
        [ -n "$to" ] || return 0   # steady, at MAX_TIME, failed or stopped by a signal
        ck=$(newest_checkpoint "$dir")
        if [ -z "$ck" ]; then
            # put back from its kept copy, its checkpoints on another machine: again from its
            # start (deterministic: the same run), then on
            [ -z "${again:-}" ] || return 0
            again=1
            echo "campaign.sh: $(basename "$dir") still drifts and has no checkpoint here: it runs again" >&2
            rm -f "$dir/summary.json" "$dir/timeseries.csv"
            sh -c "$line" || return 0
            continue
        fi
        "$BIN" run --restart "$ck" ${every:+--checkpoint-every "$every"} --end-time "$to" || return 0
    done
}

extend() {
    # every job through `one` again: those whose bed still drifts go on, the others are done
    run reduced || true
    run full || true
}

appendix_e() {
    # App. E at 8 LPM, every current, with the correction: the radial map of each run's
    # averaging window (its last WINDOW s, the report's; the checkpoints every 0.5 s in it)
    # out to 4 r_p (8 r_p does not fit between the reduced section's z-walls), its polar
    # picture and the chain signature against B0. A run whose checkpoints of its window are
    # not on this machine (kept from another, or carried on past them) runs again from its
    # start to its kept end into RUNS/appendix_e/<job>, and its final state must be the kept
    # one's (state_sha256) before it is mapped. A map of the run's window stays.
    (cd "$ROOT" && cargo build --release --bin magbed)
    now=${CARGO_TARGET_DIR:-$ROOT/target}/release/magbed
    out=$KEEP/appendix_e
    window=${WINDOW:-2}
    apart=0.5   # s between the checkpoints mapped
    mkdir -p "$out" "$RUNS/appendix_e"
    for dir in "$RUNS"/reduced_8LPM_*A_on; do
        job=$(basename "$dir")
        kept=$KEEP/runs/$job
        [ -f "$kept/summary.json" ] || continue
        end=$(simulated "$kept")
        from=$(awk -v e="$end" -v w="$window" 'BEGIN { print e - w }')
        if [ -f "$out/$job/radial_summary.json" ] &&
            [ "$(map_times "$out/$job/radial_summary.json")" = "$(awk -v f="$from" -v e="$end" -v s="$apart" 'BEGIN { for (t = f; t <= e + 1e-9; t += s) printf "%s ", t + 0 }')" ]; then
            continue
        fi
        again=$RUNS/appendix_e/$job
        keep=$(awk -v w="$window" -v s="$apart" 'BEGIN { print int(w / s + 1e-9) + 1 }')
        if [ ! -f "$again/summary.json" ] || ! grep -q '"status": *"completed"' "$again/summary.json"; then
            echo "campaign.sh: $job runs again from its start to $end s for its window's checkpoints" >&2
            nice -n "$NICE" "$BIN" run "$dir/case.toml" --out "$again" --overwrite --end-time "$end" \
                --checkpoint-every "$apart" --keep-checkpoints "$keep" > "$again.log" 2>&1 || {
                echo "campaign.sh: $job failed to run again (see $again.log)" >&2; continue; }
        fi
        [ "$(grep '"state_sha256"' "$again/summary.json")" = "$(grep '"state_sha256"' "$kept/summary.json")" ] || {
            echo "campaign.sh: $job run again ends in another state than its kept run: not mapped" >&2; continue; }
        set -- $(ls "$again"/checkpoints/*.mbck | tail -n "$keep")
        rm -rf "$out/$job"
        "$now" radial "$@" --out "$out/$job" --extent 4
    done
    {
        echo "job,current_a,b0_t,from_s,to_s,frames,signature,signature_se,along,across"
        for f in "$out"/reduced_8LPM_*A_on/radial_summary.json; do
            [ -f "$f" ] || continue
            job=$(basename "$(dirname "$f")")
            amps=$(echo "$job" | sed 's/reduced_8LPM_\([0-9]*\)A_on/\1/')
            b0=$(sed -n 's/^b0 = \[[^,]*, *\([^,]*\),.*/\1/p' "$KEEP/runs/$job/case.toml" 2>/dev/null || true)
            set -- $(map_times "$f")
            first=$1; eval "last=\${$#}"
            awk -v job="$job" -v a="$amps" -v b="$b0" -v t0="$first" -v t1="$last" '
                /"frames"/ { gsub(/[ ,]/, "", $2); fr = $2 }
                /"along"/ { gsub(/[ ,]/, "", $2); al = $2 }
                /"across"/ { gsub(/[ ,]/, "", $2); ac = $2 }
                /"ratio"/ { gsub(/[ ,]/, "", $2); r = $2 }
                /"standard_error"/ { gsub(/[ ,]/, "", $2); se = $2 }
                END { printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", job, a, b, t0, t1, fr, r, se, al, ac }
            ' FS=: "$f"
        done | sort -t, -k2 -n
    } > "$out/signature.csv"
    "$now" plot "$out/signature.csv" --x b0_t --y signature --err signature_se \
        --title "App. E at 8 LPM: chain signature against B0 (T)" --out "$out/signature.png"
}

map_times() {
    # the checkpoint times (s) a radial_summary.json $1 maps, on one line
    awk '/"times_s"/ { on = 1; next } on && /\]/ { exit } on { gsub(/[ ,]/, ""); printf "%s ", $0 + 0 }' "$1"
}

simulated() {
    # the simulated time in run folder $1's summary.json, s
    sed -n 's/^  "time": *\([0-9.eE+-]*\),*$/\1/p' "$1/summary.json"
}

collect() {
    mkdir -p "$KEEP/runs"
    for dir in "$RUNS"/*/; do
        job=$(basename "$dir")
        [ -f "$dir/summary.json" ] || continue
        grep -q '"status": *"completed"' "$dir/summary.json" || continue
        dest=$KEEP/runs/$job
        [ -f "$dest/summary.json" ] && cmp -s "$dir/summary.json" "$dest/summary.json" && continue
        # the same final state (a run again from its start, deterministic): the kept one stays
        [ -f "$dest/summary.json" ] && [ "$(grep '"state_sha256"' "$dir/summary.json")" = "$(grep '"state_sha256"' "$dest/summary.json")" ] && continue
        # a run again from its start does not replace its kept longer self until it is past it
        if [ -f "$dest/summary.json" ] && [ "$(awk -v a="$(simulated "$dir")" -v b="$(simulated "$dest")" 'BEGIN { print (a < b) }')" = 1 ]; then
            continue
        fi
        mkdir -p "$dest"
        cp "$dir/case.toml" "$dir/summary.json" "$dest/"
        gzip -9n < "$dir/timeseries.csv" > "$dest/timeseries.csv.gz"
        [ -f "$dir/radial_map.csv" ] && cp "$dir/radial_map.csv" "$dest/"
        echo "kept $job"
    done
    cp "$RUNS/bin/COMMIT" "$KEEP/COMMIT"
}

report() {
    # status and report read what the runs wrote: the work tree's magbed (the runs' own
    # binary is RUNS/bin's)
    (cd "$ROOT" && cargo build --release --bin magbed)
    now=${CARGO_TARGET_DIR:-$ROOT/target}/release/magbed
    "$now" sweep status "$RUNS" > "$KEEP/status.txt" || true
    "$now" sweep report "$RUNS"
    cp "$RUNS"/report/* "$KEEP/"
    cp "$KEEP/report.csv" "$ROOT/validation/results/campaign.csv"
}

case $what in all|extend)
    command -v parallel > /dev/null || {
        echo "campaign.sh: GNU parallel runs the campaign's jobs and is not installed (Debian: apt-get install parallel)" >&2; exit 1; } ;;
esac

case $what in
    all)
        freeze
        # planned by the work tree's magbed (it knows the spec's keys), run by the campaign's
        (cd "$ROOT" && cargo build --release --bin magbed)
        "${CARGO_TARGET_DIR:-$ROOT/target}/release/magbed" sweep plan "$SPEC" --out "$RUNS" --magbed "$BIN"
        restore
        settle reduced
        run reduced || true   # each run to a bed that holds still (one); a failed run is reported by status and report
        collect
        appendix_e
        settle full           # the full section last: its bed alone settles for about 30 min
        run full || true
        collect
        report
        ;;
    collect) collect ;;
    extend) extend; collect ;;
    one) one "$2" ;;
    appendix_e) appendix_e ;;
    report) collect; report ;;
    park) park; collect ;;
    *) echo "campaign.sh: expected no argument, extend, appendix_e, collect, report or park, not $what" >&2; exit 2 ;;
esac
