#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for TIME seconds, JOBS (default: nproc) at a time:
#   scripts/fuzz.sh TIME [TARGET...]        e.g. scripts/fuzz.sh 60, scripts/fuzz.sh 600 pcd ply
# Builds them with clang, AddressSanitizer and UndefinedBehaviorSanitizer in FUZZ_BUILD_DIR
# (default: build-fuzz), seeds them from a generated scene and keeps each target's corpus there
# between runs. A crash, a leak or an input taking over 10 s fails the script; the reproducer is
# saved in FUZZ_BUILD_DIR/fuzz/crashes (replay: FUZZ_BUILD_DIR/bin/fuzz_TARGET FILE) and printed
# in base64 (base64 -d > FILE).
set -euo pipefail

time=${1:?usage: scripts/fuzz.sh TIME [TARGET...]}
shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${JOBS:-$(nproc)}

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DDOR_SANITIZE=address,undefined -DDOR_BUILD_FUZZERS=ON \
    -DDOR_BUILD_GUI=OFF -DDOR_BUILD_TESTS=OFF -DDOR_BUILD_BENCH=OFF
fi
cmake --build "$build" -j "$jobs" --target dor_fuzzers
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for bin in "$build"/bin/fuzz_*; do targets+=("${bin##*/fuzz_}"); done
fi

fuzz=$build/fuzz
"$build/bin/dor_fuzz_seeds" "$fuzz/seeds" >/dev/null
mkdir -p "$fuzz/crashes" "$fuzz/logs"
touch "$fuzz/logs/started"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}

run_target() {
  local t=$1 dict=() regressions=()
  [ -f "$fuzz/seeds/$t.dict" ] && dict=(-dict="$fuzz/seeds/$t.dict")
  # The reproducers of bugs found earlier start each run too.
  [ -d "$root/tests/fuzz/regressions/$t" ] && regressions=("$root/tests/fuzz/regressions/$t")
  mkdir -p "$fuzz/corpus/$t"
  local rc=0
  "$build/bin/fuzz_$t" -max_total_time="$time" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$fuzz/crashes/$t-" "${dict[@]}" "$fuzz/corpus/$t" "$fuzz/seeds/$t" "${regressions[@]}" \
    >"$fuzz/logs/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$fuzz/logs/$t.rc"
}

for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_target "$t" &
done
wait

failed=0
printf '%-15s %12s %8s %8s %8s  %s\n' target executions cov ft corpus result
for t in "${targets[@]}"; do
  if [ "$(cat "$fuzz/logs/$t.rc")" = 0 ]; then result=ok; else result="FAILED, see $fuzz/logs/$t.log"; failed=1; fi
  log=$fuzz/logs/$t.log
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-15s %12s %8s %8s %8s  %s\n' "$t" "${runs:-?}" "${cov:-?}" "${ft:-?}" \
    "$(find "$fuzz/corpus/$t" -type f | wc -l)" "$result"
done
if [ "$failed" -ne 0 ]; then
  # The log keeps the reproducers too, for a CI whose folders are gone once it fails.
  for t in "${targets[@]}"; do
    [ "$(cat "$fuzz/logs/$t.rc")" = 0 ] || { echo "== fuzz_$t, the end of its log:"; tail -n 60 "$fuzz/logs/$t.log"; } >&2
  done
  echo "fuzz: reproducers in $fuzz/crashes (replay: $build/bin/fuzz_TARGET FILE):" >&2
  find "$fuzz/crashes" -type f -newer "$fuzz/logs/started" | while read -r f; do
    echo "== $f ($(stat -c %s "$f") bytes), base64:" >&2
    head -c 65536 "$f" | base64 >&2
  done
  exit 1
fi
