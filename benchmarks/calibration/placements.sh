#!/usr/bin/env bash
# placements.sh GRASPCTL [OUT_DIR]
# The twelve objects' placement families (docs/results.md, The twelve objects), by the rule of
# benchmarks/calibration/rule.md, "The placements": each family's one parameter fitted on the
# non-adaptive count alone (the paper: 188 of 240) with seeds of its own (campaign seed 3501),
# then both strategies at the fitted value on fresh seeds (campaign seed 3502). The grasps are
# the paper-objects preset's. Prints one line per run; everything lands in OUT_DIR/placements.db.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
db="$out/placements.db"
preset="$here/../../data/presets/paper-objects.toml"
target=188
# campaign NAME SEED STRATEGIES RANDOM_TABLE: the preset with its name, seed, strategies and
# [random] table replaced
campaign() {
  sed -E "s/^name = .*/name = \"$1\"/; s/^seed = .*/seed = $2/; s/^strategies = .*/strategies = $3/;
          /^\[random\]/,\$d" "$preset" >"$out/$1.toml"
  printf '[random]\ncount = 20\n%s\n' "$4" >>"$out/$1.toml"
  "$g" campaign run "$out/$1.toml" --db "$db" >/dev/null
}
count() {
  sqlite3 "$db" "SELECT sum(outcome = 'success') FROM trial_results WHERE campaign = '$1' AND strategy = '$2'"
}
# fit FAMILY VALUES...: the value whose non-adaptive count is nearest the target (ties: larger)
fit() {
  local family="$1" best="" best_gap=1000000
  shift
  for v in "$@"; do
    local table
    if [ "$family" = disk ]; then table="radius_mm = $v"; else table="radius_mm = $v
across_mm = 10"; fi
    campaign "fit-$family-$v" 3501 '["non_adaptive"]' "$table"
    local n gap
    n=$(count "fit-$family-$v" non_adaptive)
    gap=$(( n > target ? n - target : target - n ))
    echo "fit $family $v mm: non-adaptive $n/240" >&2
    if [ "$gap" -le "$best_gap" ]; then best="$v"; best_gap="$gap"; fi
  done
  echo "$best"
}
disk=$(fit disk 10 12.5 15 17.5 20 22.5 25 30)
ellipse=$(fit ellipse 20 25 30 35 40 45)
for family in disk ellipse; do
  if [ "$family" = disk ]; then v="$disk"; table="radius_mm = $v"; else v="$ellipse"; table="radius_mm = $v
across_mm = 10"; fi
  campaign "validate-$family" 3502 '["adaptive", "non_adaptive"]' "$table"
  echo "validate $family $v mm: adaptive $(count "validate-$family" adaptive)/240," \
    "non-adaptive $(count "validate-$family" non_adaptive)/240" >&2
done
"$g" summary --db "$db" >"$out/summary.txt"
