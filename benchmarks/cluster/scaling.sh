#!/usr/bin/env bash
# Trials per second of one campaign on 1, 2 and 3 ranks of one trial thread each (graspctl-mpi
# under mpirun --oversubscribe), and of the local runner on 1 and 2 threads, each into a fresh
# database, with the CPU time per trial of all its processes (user + system, mpirun included) and
# the machine's load beside each figure (docs/cluster.md, "Scaling and overhead").
#   benchmarks/cluster/scaling.sh BUILD_DIR CAMPAIGN.toml [RANKS...]
set -euo pipefail
build="$1"
plan="$2"
shift 2
ranks=("${@:-1 2 3}")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# the figure of a run's "ran N trials ... (R trials/s)" line
rate() { sed -n 's/^ran .* (\([0-9.]*\) trials\/s).*/\1/p' "$1"; }
load() { cut -d ' ' -f 1 /proc/loadavg; }
# CPU seconds per trial from /usr/bin/time's "user sys" line in a file
cpu() { awk -v n="$2" 'END { printf "%.2f", ($1 + $2) / n }' "$1"; }
trials() { sed -n 's/^ran \([0-9]*\) trials.*/\1/p' "$1"; }
for n in ${ranks[*]}; do
  l="$(load)"
  /usr/bin/time -f "%U %S" -o "$work/mpi-$n.time" mpirun --allow-run-as-root --oversubscribe \
    -n "$n" "$build/cluster/graspctl-mpi" "$plan" --db "$work/mpi-$n.db" --jobs 1 \
    > /dev/null 2> "$work/mpi-$n.err"
  echo "graspctl-mpi, $n rank(s) x 1 thread: $(rate "$work/mpi-$n.err") trials/s," \
    "$(cpu "$work/mpi-$n.time" "$(trials "$work/mpi-$n.err")") s CPU per trial (load $l)"
done
for j in 1 2; do
  l="$(load)"
  /usr/bin/time -f "%U %S" -o "$work/local-$j.time" "$build/console/graspctl" campaign run \
    "$plan" --db "$work/local-$j.db" --jobs "$j" > /dev/null 2> "$work/local-$j.err"
  echo "graspctl campaign run, $j thread(s): $(rate "$work/local-$j.err") trials/s," \
    "$(cpu "$work/local-$j.time" "$(trials "$work/local-$j.err")") s CPU per trial (load $l)"
done
