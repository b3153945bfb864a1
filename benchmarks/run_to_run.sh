#!/bin/bash
# The timed targets again and again: this machine's speed changes
# from minute to minute, so one run says little about a figure near its target. Prints one
# line per round (UTC time, then the median of 3 repetitions of each) and, at the end, how
# many rounds met each target. The first column is a control: BM_HCqG_closed_form, whose code
# has not changed in a long time, shows how fast the machine is in that round (about 145 ns in
# its usual state). Build the bench preset first.
#   benchmarks/run_to_run.sh [ROUNDS [PAUSE_SECONDS]]      (default 10 rounds, 30 s apart)
set -euo pipefail
rounds=${1:-10}
pause=${2:-30}
bench=${BENCH:-build/bench/benchmarks/bench}
# The median of 3 repetitions of one benchmark, as CSV: real time, then (if it has one) the
# x_real_time counter, the CSV's last column.
median() {
  "$bench" --benchmark_filter="$1" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_format=csv 2>/dev/null | grep -E '_median"' | awk -F, '{ print $3 "," $NF }'
}
printf '%-8s %14s %20s %26s %30s %30s\n' "UTC" "control [ns]" "motion sample [ns]" "walk, 100 steps [ms] (x)" \
  "simulate, 10 steps [ms] (x)" "contact plant, 10 steps [ms] (x)"
met=(0 0 0 0)
for ((i = 1; i <= rounds; ++i)); do
  IFS=, read -r c _ <<<"$(median 'BM_HCqG_closed_form$')"
  IFS=, read -r m _ <<<"$(median 'BM_MotionSample$')"
  IFS=, read -r w wx <<<"$(median 'BM_WalkWithCsv/100/')"
  IFS=, read -r s sx <<<"$(median 'BM_Simulate10Steps/0/')"
  IFS=, read -r p px <<<"$(median 'BM_Simulate10StepsPlant/1/')"
  printf '%-8s %14.0f %20.0f %19.1f (%4.0f) %23.1f (%4.0f) %23.1f (%4.0f)\n' "$(date -u +%H:%M:%S)" "$c" "$m" "$w" "$wx" \
    "$s" "$sx" "$p" "$px"
  # The targets: at most 300 ns; at least 1000, 200 and 100 times faster than real time.
  awk -v v="$m" 'BEGIN { exit !(v <= 300) }' && met[0]=$((met[0] + 1))
  awk -v v="$wx" 'BEGIN { exit !(v >= 1000) }' && met[1]=$((met[1] + 1))
  awk -v v="$sx" 'BEGIN { exit !(v >= 200) }' && met[2]=$((met[2] + 1))
  awk -v v="$px" 'BEGIN { exit !(v >= 100) }' && met[3]=$((met[3] + 1))
  ((i < rounds)) && sleep "$pause"
done
echo "targets met in $rounds rounds: motion sample ${met[0]}, walk ${met[1]}, simulate ${met[2]}, contact plant ${met[3]}"
