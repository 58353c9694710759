#!/usr/bin/env bash
# The Slurm path of docs/scale-out.md on a real scheduler. Run it inside
# ci/slurm/run.sh (which sets SLURM_CONF):
#
#   ci/slurm/run.sh ci/slurm/test.sh target/debug/hmcvt
#
# 1. The documented job array (docs/slurm/sweep.sbatch, the file the docs
#    show) over designs/sweeps/small.json as --array=0-3, the merge as a
#    job --dependency=afterany on it: report.json, report.md and optimal.svg
#    are the bytes of an unsharded run.
# 2. bench-1k.json as --array=0-3; task 1 is cancelled (scancel) after its
#    first records: the dependent merge fails naming shard 1, `hmcvt merge
#    --list-missing slurm` prints 1, `sbatch --array=1` of the same file
#    resumes the shard, and the merge again gives the unsharded bytes.
# 3. Tasks that fail show as FAILED with exit code 2 and one error line in
#    their log: an output directory that cannot be created, and an array
#    that does not start at 0.
#
# Every wait has a deadline; any failed check exits 1 with the reason.
set -euo pipefail

repo=$(cd "$(dirname "$0")/../.." && pwd)
sbatch_file="$repo/docs/slurm/sweep.sbatch"
t_start=$(date +%s)

say() { echo "slurm-test: $*" >&2; }
fail() {
  echo "slurm-test: FAILED: $*" >&2
  local f
  for f in "${work:-/nonexistent}"/logs/*.out "${work:-/nonexistent}"/slurm-*.out; do
    [ -f "$f" ] || continue
    echo "--- last lines of the job log $(basename "$f")" >&2
    tail -n 5 "$f" >&2
  done
  exit 1
}

[ $# = 1 ] || fail "usage: $0 HMCVT (the hmcvt binary to test)"
[ -x "$1" ] || fail "$1: not an executable"
[ -n "${SLURM_CONF:-}" ] || fail "SLURM_CONF is not set: run this inside ci/slurm/run.sh"
hmcvt=$(realpath "$1")

work=$(mktemp -d /tmp/hmcvt-slurm-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
# The jobs find `hmcvt` on PATH (--export=ALL), as the docs assume, and
# write logs/ relative to the directory they are submitted from.
mkdir -p "$work/bin" "$work/logs"
ln -s "$hmcvt" "$work/bin/hmcvt"
export PATH="$work/bin:$PATH"
cd "$work"

# field JOB NAME: a field of `scontrol show job` (JobState, ExitCode, ...).
field() {
  scontrol show job -o "$1" | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}

# wait_gone JOB SECONDS: until no task of JOB is pending or running.
wait_gone() {
  local deadline=$(($(date +%s) + $2))
  while [ -n "$(squeue -h -j "$1" -o %i 2> /dev/null)" ]; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      squeue >&2
      fail "job $1 still queued or running after $2 s"
    fi
    sleep 0.2
  done
}

# expect JOB STATE [EXIT]: the job's final state (and exit code).
expect() {
  local s e
  s=$(field "$1" JobState)
  [ "$s" = "$2" ] || fail "job $1 is $s, expected $2 ($(scontrol show job -o "$1"))"
  if [ $# = 3 ]; then
    e=$(field "$1" ExitCode)
    [ "$e" = "$3" ] || fail "job $1 exited with $e, expected $3"
  fi
}

# same_reports A B: the report files of two directories are the same bytes.
same_reports() {
  local f
  for f in report.json report.md optimal.svg; do
    cmp "$1/$f" "$2/$f" || fail "$2/$f differs from the unsharded $1/$f"
  done
}

# one_error LOG TEXT: exactly one `error:` line in LOG, containing TEXT.
one_error() {
  local errors
  errors=$(grep '^error:' "$1" || true)
  [ "$(printf '%s\n' "$errors" | grep -c .)" = 1 ] ||
    fail "$1: expected one error line, got: $(cat "$1")"
  case "$errors" in
    *"$2"*) ;;
    *) fail "$1: the error line does not say \"$2\": $errors" ;;
  esac
  say "  $(basename "$1"): $errors"
}

records() { # records FILE: complete record lines in a shard file (0 if absent)
  if [ -f "$1" ]; then echo $(($(wc -l < "$1") - 1)); else echo 0; fi
}

sweep_tasks=(--array=0-3 --cpus-per-task=1)

# --- 1. The documented array and its dependent merge -------------------------
t0=$(date +%s)
export SWEEP="$repo/designs/sweeps/small.json"
"$hmcvt" sweep "$SWEEP" --out "$work/small-unsharded" --jobs 2 > /dev/null 2>&1 ||
  fail "the unsharded run of $SWEEP failed"
export SWEEP_OUT="$work/small"
jid=$(sbatch --parsable --export=ALL "${sweep_tasks[@]}" "$sbatch_file")
mjid=$(sbatch --parsable --dependency=afterany:"$jid" --export=ALL --wrap 'hmcvt merge "$SWEEP_OUT"')
wait_gone "$mjid" 120
for i in 0 1 2 3; do expect "${jid}_$i" COMPLETED 0:0; done
expect "$mjid" COMPLETED 0:0
same_reports "$work/small-unsharded" "$SWEEP_OUT"
[ "$(ls "$SWEEP_OUT"/shard-*-of-4.jsonl | wc -l)" = 4 ] || fail "expected 4 shard files of 4 in $SWEEP_OUT"
grep -q 'runs merged' "slurm-$mjid.out" || fail "slurm-$mjid.out: no merge summary: $(cat "slurm-$mjid.out")"
t1=$(date +%s)
say "1. documented array: small.json ($("$hmcvt" plan "$SWEEP" | head -n 1 | sed 's/.*= //; s/,.*//')), 4 tasks + dependent merge in $((t1 - t0)) s; report.json ($(wc -c < "$SWEEP_OUT/report.json") bytes), report.md, optimal.svg identical to the unsharded run"

# --- 2. A cancelled task, named by merge, rerun alone ---------------------------
export SWEEP="$repo/designs/sweeps/bench-1k.json"
export SWEEP_OUT="$work/bench"
jid=$(sbatch --parsable --export=ALL "${sweep_tasks[@]}" "$sbatch_file")
mjid=$(sbatch --parsable --dependency=afterany:"$jid" --export=ALL --wrap 'hmcvt merge "$SWEEP_OUT"')
# The unsharded reference meanwhile (the array waits for CPUs it takes).
"$hmcvt" sweep "$SWEEP" --out "$work/bench-unsharded" --jobs 1 > /dev/null 2>&1 &
ref_pid=$!
victim="$SWEEP_OUT/shard-1-of-4.jsonl"
deadline=$(($(date +%s) + 120))
until [ "$(records "$victim")" -ge 1 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "task ${jid}_1 wrote no record in 120 s"
  sleep 0.05
done
scancel "${jid}_1"
at_cancel=$(records "$victim")
wait_gone "$mjid" 180
wait "$ref_pid" || fail "the unsharded run of $SWEEP failed"
expect "${jid}_1" CANCELLED
for i in 0 2 3; do expect "${jid}_$i" COMPLETED 0:0; done
expect "$mjid" FAILED 2:0
one_error "slurm-$mjid.out" "run again shards --array=1 of 4"
kept=$(records "$victim")
[ "$kept" -lt 250 ] || fail "$victim: all 250 records written: the cancel came too late"
missing=$(hmcvt merge "$SWEEP_OUT" --list-missing slurm)
[ "$missing" = 1 ] || fail "hmcvt merge --list-missing slurm printed \"$missing\", expected 1"
rjid=$(sbatch --parsable --export=ALL --array="$(hmcvt merge "$SWEEP_OUT" --list-missing slurm)" \
  --cpus-per-task=1 "$sbatch_file")
mjid=$(sbatch --parsable --dependency=afterany:"$rjid" --export=ALL --wrap 'hmcvt merge "$SWEEP_OUT"')
wait_gone "$mjid" 120
expect "${rjid}_1" COMPLETED 0:0
expect "$mjid" COMPLETED 0:0
rlog="logs/hmcvt-sweep-${rjid}_1.out"
grep -q -- '--shard slurm: task 1 of a rerun: 4 shards' "$rlog" || fail "$rlog: not a rerun of shard 1 of 4: $(cat "$rlog")"
grep -q "shard 1/4: 250 runs ($kept done before, $((250 - kept)) now, 0 failed)" "$rlog" ||
  fail "$rlog: did not resume after the $kept records kept: $(cat "$rlog")"
[ "$(hmcvt merge "$SWEEP_OUT" --list-missing slurm)" = "" ] || fail "runs still missing after the rerun"
same_reports "$work/bench-unsharded" "$SWEEP_OUT"
t2=$(date +%s)
say "2. cancel and rerun: bench-1k.json (1000 runs), 4 tasks, task 1 cancelled with $at_cancel of 250 records written ($kept kept), merge FAILED naming it, --list-missing slurm = $missing, sbatch --array=$missing resumed it ($kept done before), merge COMPLETED; report.json ($(wc -c < "$SWEEP_OUT/report.json") bytes), report.md, optimal.svg identical to the unsharded run; $((t2 - t1)) s"

# --- 3. Tasks that fail --------------------------------------------------------
export SWEEP="$repo/designs/sweeps/small.json"
touch "$work/a-file"
export SWEEP_OUT="$work/a-file/out"
fjid=$(sbatch --parsable --export=ALL --array=0 --cpus-per-task=1 "$sbatch_file")
export SWEEP_OUT="$work/fresh"
ajid=$(sbatch --parsable --export=ALL --array=1-2 --cpus-per-task=1 "$sbatch_file")
wait_gone "$fjid" 60
wait_gone "$ajid" 60
expect "${fjid}_0" FAILED 2:0
one_error "logs/hmcvt-sweep-${fjid}_0.out" "a-file/out: cannot read: Not a directory"
for i in 1 2; do
  expect "${ajid}_$i" FAILED 2:0
  one_error "logs/hmcvt-sweep-${ajid}_$i.out" "the array starts at SLURM_ARRAY_TASK_MIN=1"
done
[ ! -e "$work/fresh/manifest.json" ] || fail "a refused task wrote $work/fresh/manifest.json"
t3=$(date +%s)
say "3. failing tasks FAILED with exit code 2 and one error line: $((t3 - t2)) s"

say "all checks passed in $((t3 - t_start)) s"
