#!/usr/bin/env bash
# long-run.sh TARGET EXECUTIONS [BUILD_DIR]
# A long fuzzing run outside CI: EXECUTIONS inputs through fuzz_TARGET of the sanitizer build
# (default build-sanitize/, as scripts/run-tests makes it), at nice 10 so that other work keeps
# the machine, continuing from the working corpus of earlier runs. Prints the executions, the
# rate and the crashes (see run-fuzzer.sh); a crashing input is kept under
# BUILD_DIR/tests/fuzz/fuzz-artifacts/TARGET/. GRASPCTL_FUZZ_MAX_SECONDS bounds the run's time
# too (it then ends with the executions done so far). Example:
#   tests/fuzz/long-run.sh campaign 10000000
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 TARGET EXECUTIONS [BUILD_DIR]" >&2; exit 2; }
target="$1" executions="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${3:-$here/../../build-sanitize}"
[[ "$executions" =~ ^[1-9][0-9]*$ ]] || { echo "EXECUTIONS: expected a whole number" >&2; exit 2; }
fuzzer="$build/tests/fuzz/fuzz_$target"
[ -x "$fuzzer" ] || {
  echo "no $fuzzer: build it first (scripts/run-tests, or cmake --build $build --target" \
    "fuzz_$target)" >&2
  exit 2
}
# the sanitizers' run-time options of that build (written by its CMake configuration)
source "$build/sanitizer-environment.sh"
limit=()
if [ -n "${GRASPCTL_FUZZ_MAX_SECONDS:-}" ]; then
  limit=(-max_total_time="$GRASPCTL_FUZZ_MAX_SECONDS")
fi
# at nice 10 on a busy machine an input gets a fraction of a core: 60 s of wall time per input
exec nice -n 10 "$here/run-fuzzer.sh" "$fuzzer" "$target" -runs="$executions" -timeout=60 "${limit[@]}"
