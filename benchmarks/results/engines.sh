#!/usr/bin/env bash
# engines.sh GRASPCTL [OUT_DIR]
# The two engines' cross-check (docs/simulation.md, "MuJoCo"): the Fig. 5 slices along the
# closing direction (top-x.toml) and the twelve objects (the paper-objects preset), each run on
# ODE and on MuJoCo with the same seeds (the files as they are, with engines = ["ode", "mujoco"]
# and a name of their own), into OUT_DIR/engines.db; then the summary (text and JSON) and the
# disagreement maps of the slices. Prints the wall time of each campaign.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
db="$out/engines.db"
# a campaign file on both engines: the engines after its backend, the name prefixed
both() {  # both SOURCE TARGET
  sed -e 's/^name = "\(.*\)"/name = "engines-\1"/' \
    -e 's/^backend = "sim"/backend = "sim"\nengines = ["ode", "mujoco"]/' "$1" >"$2"
  grep -q '^engines = ' "$2" || { echo "$1: no backend line to put the engines after" >&2; exit 1; }
}
both "$here/top-x.toml" "$out/top-x.toml"
both "$here/../../data/presets/paper-objects.toml" "$out/objects.toml"
# shellcheck source=timed.sh
source "$here/timed.sh"
timed top-x "$g" campaign run "$out/top-x.toml" --db "$db"
timed objects "$g" campaign run "$out/objects.toml" --db "$db"
"$g" summary --db "$db" >"$out/summary.txt"
"$g" summary --db "$db" --json >"$out/summary.json"
for grasp in "glue_stick 2" "glue_stick 3" "spray_bottle 5"; do
  set -- $grasp
  for strategy in adaptive non_adaptive; do
    "$g" export engines --db "$db" --campaign engines-validate-top-x --object "$1" --form "$2" \
      --approach top --strategy "$strategy" --out "$out/engines-$1-$2-$strategy.png"
  done
done
echo "results in $out"
