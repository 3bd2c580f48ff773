#!/usr/bin/env bash
# run-fuzzer.sh FUZZER TARGET [LIBFUZZER_FLAGS...]
# Runs the libFuzzer program FUZZER (the build's fuzz_TARGET) on its seed corpus
# tests/fuzz/corpus/TARGET with its dictionary tests/fuzz/dict/TARGET.dict, for as long as the
# flags say (-max_total_time=S or -runs=N), then prints one line:
#   fuzz TARGET: N executions in S s (E exec/s), C crashes, corpus K inputs
# New inputs go to a working corpus beside FUZZER (fuzz-corpus/TARGET, started from the seeds),
# never into the repository; a crashing input is written to fuzz-artifacts/TARGET/ beside FUZZER
# and the run stops there. Exit status: 0 when nothing crashed, 1 on a crash, a leak, a timeout
# (one input running longer than 10 s) or an input that ran out of memory (2 GiB).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 FUZZER TARGET [LIBFUZZER_FLAGS...]" >&2; exit 2; }
fuzzer="$1" target="$2"
shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
seeds="$here/corpus/$target"
dict="$here/dict/$target.dict"
build="$(cd "$(dirname "$fuzzer")" && pwd)"
work="$build/fuzz-corpus/$target"
artifacts="$build/fuzz-artifacts/$target"
[ -x "$fuzzer" ] || { echo "fuzz $target: no fuzzer program at $fuzzer" >&2; exit 1; }
[ -d "$seeds" ] || { echo "fuzz $target: no seed corpus at $seeds" >&2; exit 1; }
[ -f "$dict" ] || { echo "fuzz $target: no dictionary at $dict" >&2; exit 1; }
mkdir -p "$work" "$artifacts"
# a fuzzer's report belongs in its log (shown below, its input kept), not in the build's report
# files that the test suite's processes write (cmake/GraspctlSanitizers.cmake)
for var in ASAN_OPTIONS UBSAN_OPTIONS; do
  if [ -n "${!var:-}" ]; then export "$var=$(sed -E 's/(^|:)log_path=[^:]*//' <<<"${!var}")"; fi
done
log="$(mktemp)"
trap 'rm -f "$log"' EXIT

start=$(date +%s.%N)
status=0
"$fuzzer" -dict="$dict" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$@" "$work" "$seeds" >"$log" 2>&1 || status=$?
end=$(date +%s.%N)

runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
crashes=0
if [ "$status" -ne 0 ]; then
  crashes=1
  # the report: the sanitizer's or libFuzzer's, and where the input went
  grep -E '^(==[0-9]+==|SUMMARY|.*runtime error|.*Test unit written|.*ERROR: libFuzzer|    #[0-9]+ )' \
    "$log" | head -60 >&2 || tail -40 "$log" >&2
fi
inputs=$(find "$work" -type f | wc -l)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }')
echo "fuzz $target: ${runs:-0} executions in $seconds s (${rate:-0} exec/s), $crashes crashes," \
  "corpus $inputs inputs"
exit $((status == 0 ? 0 : 1))
