#!/usr/bin/env bash
# `make test-farm`: the farm recipe on a real Slurm (one node on localhost, cluster.sh), end to end.
#   1. `rigmap farm slurm --submit` of a job of the built-in faces with 4 shards: fit, the render
#      array, encode; the frames and the video are byte-identical to a whole `rigmap run`.
#   2. The same with one array task cancelled mid-render (scancel): encode waits; every frame on
#      disk is complete; requeue.sh reruns the task; the result is again byte-identical.
#   3. A bad job (its source rig is not a rig): the render tasks fail with exit code 2, encode
#      never runs (afterok), and sacct (from the job completion log) shows the exit codes.
# Usage: tests/farm/test_farm.sh BUILD_DIR. Prints the times of a whole `rigmap run`, of the
# 4 shards as `rigmap farm shell`'s script and of the 4-shard Slurm run (also by Slurm's clock). Everything it starts is stopped at the end, even on failure. FARM_KEEP=1 keeps the folder.
set -euo pipefail
build=${1:?usage: test_farm.sh BUILD_DIR}
rigmap=$(realpath "$build/cli/rigmap")
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=cluster.sh
source "$here/cluster.sh"

work=$(mktemp -d /tmp/rigmap-farm.XXXXXX)
chmod 755 "$work"  # munged needs to reach its socket below this folder
failures=0
finish() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ]; then
    local left
    left=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
    [ -z "$left" ] || scancel $left 2>/dev/null || true
  fi
  cluster_stop
  if [ "${FARM_KEEP:-0}" = 1 ] || [ "$rc" != 0 ]; then
    echo "test-farm: files kept in $work"
  else
    rm -rf "$work"
  fi
  exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

say() { echo "test-farm: $*"; }
check() {  # check "what" command...: counts a failure and goes on
  local what=$1
  shift
  if "$@"; then say "ok: $what"; else say "FAILED: $what"; failures=$((failures + 1)); fi
}
now() { date +%s.%N; }
secs() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$2"; }

# Waits (at most $1 seconds) until none of the jobs $2... is pending or running, except jobs
# pending on a dependency that can never be satisfied. Slurm's squeue decides.
wait_jobs() {
  local limit=$1 start
  shift
  start=$(date +%s)
  local ids
  ids=$(IFS=,; echo "$*")
  while squeue -h -j "$ids" -o '%i %t %r' 2>/dev/null | grep -v DependencyNeverSatisfied | grep -q .; do
    if [ $(($(date +%s) - start)) -ge "$limit" ]; then
      say "jobs $ids still queued after $limit s:"
      squeue -j "$ids"
      return 1
    fi
    sleep 0.2
  done
}
# Seconds from the first StartTime to the last EndTime of jobs (all tasks of an array).
span() {
  local id
  for id in "$@"; do scontrol show job -o "$id"; done | python3 -c '
import re, sys, datetime as d
t = lambda k, l: d.datetime.fromisoformat(re.search(k + "=([^ ]+)", l).group(1))
ls = [l for l in sys.stdin if l.strip()]
print(int((max(t("EndTime", l) for l in ls) - min(t("StartTime", l) for l in ls)).total_seconds()))'
}
job_field() { scontrol show job -o "$1" | grep -o "$2=[^ ]*" | head -1 | cut -d= -f2; }

same_files() {  # same_files DIR_A DIR_B: the same file names with the same bytes
  diff -r "$1" "$2" >/dev/null
}
no_temporaries() { ! find "$1" -name '.*tmp*' | grep -q .; }

if ! cluster_start "$work/cluster"; then
  say "FAILED: no Slurm node could be started on this machine (see the line above; the logs are in $work/cluster/log)"
  exit 1
fi

# The job: the built-in actor, performance, artist and character; 64x64 panels, 96 frames.
frames=96
cat >"$work/job.json" <<EOF
{
  "version": 1,
  "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
  "character": "builtin:character",
  "examples": {"suggest": 8, "artist": "builtin:artist"},
  "methods": ["rls-lle-rbf", {"name": "svr-none-rbf", "caption": "SVR"}],
  "render": {"size": [64, 64], "frames": "0-$((frames - 1))", "plot": ["mouth_open"]}
}
EOF

# The baseline: one whole run.
t0=$(now)
"$rigmap" -q run "$work/job.json" -o "$work/whole"
t1=$(now)
whole_s=$(secs "$t0" "$t1")
say "whole rigmap run: $whole_s s ($frames frames)"

# The same 4 shards as the plain one-machine script (`rigmap farm shell`).
"$rigmap" -q farm shell "$work/job.json" -o "$work/shell" --shards 4
t0=$(now)
"$work/shell/farm/run.sh" >/dev/null
t1=$(now)
shell_s=$(secs "$t0" "$t1")
say "4 shards with rigmap farm shell (run.sh): $shell_s s"
check "farm shell: the frames are byte-identical to the whole run's" \
  same_files "$work/whole/frames" "$work/shell/frames"
check "farm shell: the video is byte-identical" cmp -s "$work/whole/comparison.mp4" "$work/shell/comparison.mp4"

# 1. Four shards on Slurm.
t0=$(now)
ids=$("$rigmap" -q farm slurm "$work/job.json" -o "$work/sharded" --shards 4 --cpus-per-task 1 --submit)
eval "$(echo "$ids" | grep -o '[a-z]*=[0-9]*' | tr '\n' ';')"  # fit=... render=... encode=...
say "submitted: $ids"
wait_jobs 300 "$fit" "$render" "$encode"
t1=$(now)
farm_s=$(secs "$t0" "$t1")
say "4-shard Slurm run (submit to encode done): $farm_s s; by Slurm's clock: fit $(span "$fit") s, render array $(span "$render") s, encode $(span "$encode") s, fit start to encode end $(span "$fit" "$render" "$encode") s"
check "encode ran: $(job_field "$encode" JobState) exit $(job_field "$encode" ExitCode)" \
  test "$(job_field "$encode" JobState)" = COMPLETED
check "the frames are byte-identical to the whole run's" same_files "$work/whole/frames" "$work/sharded/frames"
check "the video is byte-identical to the whole run's" cmp -s "$work/whole/comparison.mp4" "$work/sharded/comparison.mp4"
check "every step logged into the output folder" test -s "$work/sharded/logs/fit-$fit.log" -a \
  -s "$work/sharded/logs/render-${render}_3.log" -a -s "$work/sharded/logs/encode-$encode.log"

# 2. Cancel task 2 mid-render, requeue it.
victim=2
first=$((frames * victim / 4)) end=$((frames * (victim + 1) / 4))
shard_frames() { local n=0 f; for f in $(seq "$first" $((end - 1))); do [ -e "$(printf '%s/frame_%05d.png' "$1" "$f")" ] && n=$((n + 1)); done; echo $n; }
ids=$("$rigmap" -q farm slurm "$work/job.json" -o "$work/cancel" --shards 4 --cpus-per-task 1 --submit)
eval "$(echo "$ids" | grep -o '[a-z]*=[0-9]*' | tr '\n' ';')"
task="${render}_$victim"
deadline=$(($(date +%s) + 300))
until [ "$(job_field "$task" JobState 2>/dev/null)" = RUNNING ] && [ "$(shard_frames "$work/cancel/frames")" -gt 0 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || { say "FAILED: task $task never rendered"; exit 1; }
  sleep 0.05
done
scancel "$task"
wait_jobs 60 "$task"
done_frames=$(shard_frames "$work/cancel/frames")
say "cancelled $task after $done_frames of its $((end - first)) frames"
check "the task is CANCELLED mid-render ($(job_field "$task" JobState))" \
  test "$(job_field "$task" JobState)" = CANCELLED -a "$done_frames" -lt $((end - first))
wait_jobs 300 "$render"  # the other tasks finish; encode stays pending
check "encode waits: $(job_field "$encode" JobState) ($(job_field "$encode" Reason))" \
  test "$(job_field "$encode" JobState)" = PENDING -a ! -e "$work/cancel/comparison.mp4"
partial=0
for f in "$work"/cancel/frames/frame_*.png; do
  cmp -s "$f" "$work/whole/frames/$(basename "$f")" || partial=$((partial + 1))
done
check "every frame on disk after the cancel is complete ($partial differ)" test "$partial" = 0
check "the cancelled task left no temporary file (rigmap removes them on SIGTERM)" no_temporaries "$work/cancel/frames"
"$work/cancel/farm/requeue.sh" "$victim"
source "$work/cancel/farm/jobs.env"
wait_jobs 300 "$task" "$encode"
check "encode ran after the requeue: $(job_field "$encode" JobState)" test "$(job_field "$encode" JobState)" = COMPLETED
check "after the requeue the frames are byte-identical" same_files "$work/whole/frames" "$work/cancel/frames"
check "after the requeue the video is byte-identical" cmp -s "$work/whole/comparison.mp4" "$work/cancel/comparison.mp4"
check "no partial or temporary file is left" no_temporaries "$work/cancel"

# 3. A bad job: the source panel's rig is not a rig (the fit stage does not read it, every render
# task fails on it with exit code 2).
mkdir -p "$work/bad"
echo '{"this is": "not a rig"' >"$work/bad/broken.rig.json"
sed 's|"rig": "builtin:actor"|"rig": "broken.rig.json"|' "$work/job.json" >"$work/bad/job.json"
ids=$("$rigmap" -q farm slurm "$work/bad/job.json" --shards 4 --cpus-per-task 1 --submit)
eval "$(echo "$ids" | grep -o '[a-z]*=[0-9]*' | tr '\n' ';')"
wait_jobs 300 "$fit" "$render" "$encode"
check "the fit stage completed" test "$(job_field "$fit" JobState)" = COMPLETED
bad_tasks=$(scontrol show job -o "$render" | grep -c 'JobState=FAILED.*ExitCode=2:0' || true)
check "all 4 render tasks FAILED with exit code 2 (scontrol: $bad_tasks)" test "$bad_tasks" = 4
check "encode never ran: $(job_field "$encode" JobState) ($(job_field "$encode" Reason))" \
  test "$(job_field "$encode" JobState)" = PENDING -a "$(job_field "$encode" Reason)" = DependencyNeverSatisfied \
  -a ! -e "$work/bad/comparison.mp4" -a ! -e "$work/bad/logs/encode-$encode.log"
scancel "$encode"
wait_jobs 30 "$encode"
# sacct without slurmdbd: --completion reads the job completion log (JobCompType=jobcomp/filetxt).
# It names array tasks by their own job ids and does not know the array fields (it says so on
# stderr); the job names tell the steps apart.
sacct_out=$(sacct --completion --format=JobID,JobName%24,State,ExitCode -n 2>/dev/null | grep rigmap-bad || true)
echo "$sacct_out" | sed 's/^/  sacct: /'
check "sacct shows the fit COMPLETED 0:0" grep -q 'rigmap-bad-fit *COMPLETED *0:0' <<<"$sacct_out"
check "sacct shows 4 render tasks FAILED 2:0" test "$(grep -c 'rigmap-bad-render *FAILED *2:0' <<<"$sacct_out")" = 4
check "sacct shows encode CANCELLED, never run" grep -q 'rigmap-bad-encode *CANCELLED' <<<"$sacct_out"
check "the failed tasks' logs say why" grep -q 'broken.rig.json' "$work/bad/logs/render-${render}_0.log"

say "times: whole run $whole_s s, 4 shards with farm shell $shell_s s, 4 shards on Slurm $farm_s s ($frames frames of 64x64, $(nproc) CPUs)"
if [ "$failures" != 0 ]; then
  say "$failures check(s) FAILED"
  exit 1
fi
say "all checks passed"
