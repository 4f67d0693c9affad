#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a set time each.
#   tests/fuzz/run_fuzz.sh BUILD_DIR [SECONDS] [TARGET...]     (default 60 s, all targets)
#   tests/fuzz/run_fuzz.sh BUILD_DIR --replay [TARGET...]      (each seed once, no fuzzing)
# Seeds: tests/fuzz/corpus/<target>/ (small hand-made files), tests/data, and the real files in
# ../shared/data (large ones cut to their first lines; GLBs whole). They are assembled under
# BUILD_DIR/fuzz/seeds/<target>/ (never in the source tree); what the fuzzer learns accumulates in
# BUILD_DIR/fuzz/corpus/<target>/ across runs, crashes land in BUILD_DIR/fuzz/artifacts/<target>/.
# FUZZ_JOBS=N runs N targets at a time. Exit status: 0 when no target found anything, 1 otherwise.
# --replay runs each target once on every seed: the targets of a RIGMAP_FUZZ_REPLAY build (any
# compiler, tests/fuzz/replay_main.cpp) or of a fuzz build (libFuzzer's -runs=0); a ctest of the
# sanitizer build does this.
set -u
build=${1:?usage: run_fuzz.sh BUILD_DIR [SECONDS] [TARGET...]}
seconds=${2:-60}
shift $(( $# >= 2 ? 2 : 1 ))
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shared=${RIGMAP_SHARED_DATA:-$repo/../shared/data}
targets=("$@")
replay=0
if [ "$seconds" = --replay ]; then replay=1; fi
[ ${#targets[@]} -eq 0 ] && targets=(csv livelinkface anim audio2face openface mediapipe rig_json job model obj gltf)

# seed TARGET FILE [LINES]: copy FILE (or its first LINES lines) into the target's seed folder.
seed() {
  local dir="$build/fuzz/seeds/$1" f=$2 lines=${3:-}
  [ -f "$f" ] || return 0
  [[ " ${targets[*]} " == *" $1 "* ]] || return 0
  mkdir -p "$dir"
  local name
  name=$(echo "$f" | sed 's|.*/||')
  if [ -n "$lines" ]; then head -n "$lines" "$f" > "$dir/$name"; else cp "$f" "$dir/$name"; fi
}
make_seeds() {
  for t in "${targets[@]}"; do
    rm -rf "$build/fuzz/seeds/$t"
    mkdir -p "$build/fuzz/seeds/$t"
    [ -d "$here/corpus/$t" ] && cp "$here/corpus/$t"/* "$build/fuzz/seeds/$t/" 2>/dev/null
  done
  for f in "$repo"/tests/data/sequence/*.csv; do seed csv "$f"; done
  for f in "$repo"/tests/data/sequence/llf_*.csv; do seed livelinkface "$f"; done
  for f in "$shared"/livelinkface/*.csv; do seed livelinkface "$f" 40; seed csv "$f" 20; done
  for f in "$repo"/tests/data/sequence/*.anim; do seed anim "$f"; done
  for f in "$repo"/tests/data/sequence/a2f_*.json; do seed audio2face "$f"; done
  for f in "$repo"/tests/data/sequence/openface_*.csv; do seed openface "$f"; done
  for f in "$repo"/tests/data/sequence/mediapipe_*.json*; do seed mediapipe "$f"; done
  seed anim "$shared/maya-anim/example.anim"
  seed anim "$shared/maya-anim/Front.anim" 400
  seed anim "$shared/maya-anim/not-maya-malformed.anim" 200
  seed rig_json "$repo/rig/data/ict-character.rig.json" 
  for f in "$repo"/tests/data/rig/objset/*.obj "$repo"/tests/data/rig/bad/*.obj; do seed obj "$f"; done
  for f in "$shared"/robotexpressive/*.glb; do seed gltf "$f"; done
  for f in "$repo"/tests/data/regress/*; do
    [ -f "$f" ] || continue
    case "$f" in
      *.gltf|*.glb) seed gltf "$f" ;; *.anim) seed anim "$f" ;; *.obj) seed obj "$f" ;;
      *.rig.json) seed rig_json "$f" ;; *.job.json) seed job "$f" ;; *.model.json) seed model "$f" ;;
      *llf*.csv) seed livelinkface "$f" ;; *openface*.csv) seed openface "$f" ;; *.csv) seed csv "$f" ;;
      *a2f*.json) seed audio2face "$f" ;; *mediapipe*.json*) seed mediapipe "$f" ;;
    esac
  done
}
make_seeds

if [ $replay = 1 ]; then
  status=0
  for t in "${targets[@]}"; do
    exe="$build/tests/fuzz/fuzz_$t"
    if [ ! -x "$exe" ]; then echo "fuzz_$t: not built ($exe)"; status=1; continue; fi
    if ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:allocator_may_return_null=1} \
       UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1} \
         "$exe" -runs=0 \
         "$build/fuzz/seeds/$t" > "$build/fuzz/replay_$t.log" 2>&1; then
      echo "fuzz_$t: $(ls "$build/fuzz/seeds/$t" | wc -l) seeds replayed, clean"
    else
      echo "fuzz_$t: FAILED on a seed; see $build/fuzz/replay_$t.log"
      tail -n 20 "$build/fuzz/replay_$t.log"
      status=1
    fi
  done
  exit $status
fi

# run_one TARGET: fuzzes one target; writes its one-line summary to $build/fuzz/summary_TARGET and
# exits 1 when the fuzzer found something.
run_one() {
  local t=$1
  local exe="$build/tests/fuzz/fuzz_$t"
  local out="$build/fuzz/summary_$t"
  if [ ! -x "$exe" ]; then echo "fuzz_$t: not built ($exe)" > "$out"; return 1; fi
  local corpus="$build/fuzz/corpus/$t" artifacts="$build/fuzz/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  local maxlen=65536
  [ "$t" = gltf ] && maxlen=1048576
  echo "== fuzz_$t: $seconds s"
  local start rc runs took
  start=$(date +%s)
  ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:allocator_may_return_null=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1} \
    "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
      -max_len=$maxlen -print_final_stats=1 -artifact_prefix="$artifacts/" \
      "$corpus" "$build/fuzz/seeds/$t" > "$build/fuzz/fuzz_$t.log" 2>&1
  rc=$?
  runs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz/fuzz_$t.log" | grep -o '[0-9]*$' | tail -1)
  took=$(( $(date +%s) - start ))
  if [ $rc -ne 0 ]; then
    { echo "fuzz_$t: FOUND SOMETHING (exit $rc) after ${took} s, ${runs:-?} runs; see $build/fuzz/fuzz_$t.log and $artifacts/"
      grep -a -m3 -E 'ERROR|runtime error|fuzz: ' "$build/fuzz/fuzz_$t.log"; } > "$out"
    return 1
  fi
  echo "fuzz_$t: clean, ${took} s, ${runs:-?} runs, corpus $(ls "$corpus" | wc -l) inputs" > "$out"
}

# FUZZ_JOBS targets at a time (default 1; CI uses one per core).
jobs=${FUZZ_JOBS:-1}
status=0
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
for t in "${targets[@]}"; do cat "$build/fuzz/summary_$t"; done
exit $status
