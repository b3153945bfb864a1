#!/bin/bash
# Runs the libFuzzer targets of the sanitize preset (tests/fuzz) for SECONDS each, one after the
# other, each from its seed corpus tests/fuzz/corpus/<target> with its dictionary, into a scratch
# corpus that is removed afterwards (the seed corpus is never written). A crash, hang (10 s for
# one input), leak, memory beyond 2 GB or sanitizer report stops the run with status 1 and leaves
# the input as <scratch>/<target>-crash-* (or -timeout-, -oom-, -leak-): add it to the seed
# corpus as found-<what>, the regression input. Prints the executions and their rate per target.
#   tools/fuzz.sh SECONDS [TARGET...]     (default: every target; build with the sanitize preset)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: tools/fuzz.sh SECONDS [TARGET...]}
shift
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(fuzz_urdf fuzz_gait_yaml fuzz_gait_csv fuzz_cli_options)
bin=build/sanitize/tests/fuzz
scratch=$(mktemp -d "${TMPDIR:-/tmp}/biped7-fuzz.XXXXXX")
keep=0
trap '[[ $keep == 1 ]] || rm -rf "$scratch"' EXIT
# Leaks are checked after each input; a failure stops at once (abort_on_error), and its input
# reruns alone as `build/sanitize/tests/fuzz/<target> <input>`.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for target in "${targets[@]}"; do
  [[ -x $bin/$target ]] || { echo "fuzz: $bin/$target is not built (cmake --preset sanitize && cmake --build --preset sanitize)" >&2; exit 2; }
  name=${target#fuzz_}
  mkdir -p "$scratch/$target"
  log=$scratch/$target.log
  status=0
  "$bin/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -close_fd_mask=3 -dict="tests/fuzz/$name.dict" -artifact_prefix="$scratch/$target-" \
    -print_final_stats=1 "$scratch/$target" "tests/fuzz/corpus/$target" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  if [[ $status != 0 ]]; then
    keep=1
    tail -n 40 "$log" >&2
    echo "fuzz: $target FAILED after ${runs:-?} executions; log and input in $scratch" >&2
    exit 1
  fi
  echo "fuzz: $target: ${runs} executions in ${seconds} s (${rate}/s), no crash, hang, leak or sanitizer report"
done
