#!/usr/bin/env bash
# reproduce.sh GRASPCTL [OUT_DIR]
# Regenerates the validation figures of docs/results.md from scratch with one graspctl binary:
# the Fig. 5 slices along the closing direction (top-x.toml), the side-grasp slice (side-x.toml),
# the twelve objects (the paper-objects preset), the Fig. 5 grid at 10 mm (fig5-coarse.toml) and
# the Fig. 7 grid at 10 mm (fig7-coarse.toml),
# all into OUT_DIR/results.db; then the summary (text and JSON), the per-offset successes of the
# slices, and the maps. Prints the wall time of each campaign.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
db="$out/results.db"
# shellcheck source=timed.sh
source "$here/timed.sh"
timed top-x "$g" campaign run "$here/top-x.toml" --db "$db"
timed side-x "$g" campaign run "$here/side-x.toml" --db "$db"
timed objects "$g" campaign run --preset paper-objects --db "$db"
timed fig5-coarse "$g" campaign run "$here/fig5-coarse.toml" --db "$db"
timed fig7-coarse "$g" campaign run "$here/fig7-coarse.toml" --db "$db"
"$g" summary --db "$db" >"$out/summary.txt"
"$g" summary --db "$db" --json >"$out/summary.json"
# successes per offset along x (three seeds per cell), one line per setting
sqlite3 "$db" "SELECT campaign, form, approach, strategy, group_concat(s, '')
  FROM (SELECT campaign, form, approach, strategy, offset_x_mm, sum(outcome = 'success') AS s
        FROM trial_results WHERE campaign LIKE 'validate-%-x'
        GROUP BY 1, 2, 3, 4, 5 ORDER BY 1, 2, 3, 4, 5)
  GROUP BY 1, 2, 3, 4" >"$out/slices.txt"
"$g" export panel --db "$db" --campaign validate-fig5-coarse --out "$out/fig5-coarse-panel.png"
for form in 2 3 5; do
  object=glue_stick
  [ "$form" = 5 ] && object=spray_bottle
  "$g" export map --db "$db" --campaign validate-fig5-coarse --object "$object" --form "$form" \
    --approach top --out "$out/fig5-coarse-$form.png"
done
"$g" export map --db "$db" --campaign validate-fig7-coarse --object glue_stick --form 2 \
  --approach side --out "$out/fig7-coarse-2.png"
echo "results: $out"
