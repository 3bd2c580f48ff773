#!/usr/bin/env bash
# compare.sh OLD NEW [OUT_DIR]
# OLD and NEW: a graspctl binary, or the database of an earlier run of the set (kept as is).
# The regression check of the simulation: runs the regression set (grid.toml, 432 trials, and
# objects.toml, 72 trials) with two graspctl binaries, each into a database of its own, and
# compares the trials pair by pair (same setting, offset, repetition and seed):
#   - how many outcomes, and outcomes with failure reasons, agree;
#   - per setting, the successes of each and the exact McNemar test on the discordant pairs;
#   - every disagreement, and whether the old binary's own two seeds disagree in that cell.
# Prints the wall time of each run. Needs sqlite3 and awk. Exit status 0 when it ran.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 OLD_GRASPCTL NEW_GRASPCTL [OUT_DIR]" >&2; exit 1; }
old="$(realpath "$1")"
new="$(realpath "$2")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${3:-$(mktemp -d)}"
mkdir -p "$out"
jobs="${JOBS:-$(nproc)}"

run() {  # run NAME BINARY|DATABASE
  local begin end
  if [[ "$2" == *.db ]]; then
    [ "$2" = "$out/$1.db" ] || cp "$2" "$out/$1.db"
    echo "$1: the database $2"
    return
  fi
  rm -f "$out/$1.db"
  begin=$(date +%s.%N)
  for campaign in grid objects; do
    "$2" campaign run "$here/$campaign.toml" --db "$out/$1.db" --jobs "$jobs" >/dev/null 2>"$out/$1-$campaign.log"
  done
  end=$(date +%s.%N)
  awk -v a="$begin" -v b="$end" -v n="$1" 'BEGIN { printf "%s: 504 trials in %.1f s (%.2f trials/s)\n", n, b - a, 504 / (b - a) }'
}
run old "$old"
run new "$new"

q() { sqlite3 -batch -noheader -separator '|' "$out/new.db" "ATTACH '$out/old.db' AS o; $1"; }
pairs="
  SELECT n.campaign, n.object, n.form, n.approach, n.strategy, n.offset_x_mm, n.offset_y_mm,
         n.repetition, o.outcome AS old_outcome, n.outcome AS new_outcome,
         coalesce(o.failure_reason, '') AS old_reason, coalesce(n.failure_reason, '') AS new_reason
  FROM main.trial_results n JOIN o.trial_results o
    ON o.campaign = n.campaign AND o.object = n.object AND o.form = n.form
   AND o.approach = n.approach AND o.strategy = n.strategy AND o.offset_x_mm = n.offset_x_mm
   AND o.offset_y_mm = n.offset_y_mm AND o.repetition = n.repetition AND o.seed = n.seed"

echo
q "SELECT 'pairs: ' || count(*) || ', outcomes agree: ' || sum(old_outcome = new_outcome)
          || printf(' (%.1f %%)', 100.0 * sum(old_outcome = new_outcome) / count(*))
          || ', outcome and reason agree: ' || sum(old_outcome = new_outcome AND old_reason = new_reason)
   FROM ($pairs)"

echo
echo "per setting: old successes, new successes, old only, new only, exact McNemar p"
q "SELECT replace(campaign, 'regression-', '') || ':' || object || '/' || form || '/' || approach || '/' || strategy,
          sum(old_outcome = 'success'), sum(new_outcome = 'success'),
          sum(old_outcome = 'success' AND new_outcome != 'success'),
          sum(old_outcome != 'success' AND new_outcome = 'success')
   FROM ($pairs) GROUP BY 1 ORDER BY 1" |
  awk -F'|' '
    function lchoose(n, k) { return lgamma(n + 1) - lgamma(k + 1) - lgamma(n - k + 1) }
    function lgamma(x,   s) { s = 0; for (i = 2; i < x; i++) s += log(i); return s }
    {
      b = $4; c = $5; n = b + c; m = b < c ? b : c; p = 0
      for (k = 0; k <= m; k++) p += exp(lchoose(n, k) - n * log(2))
      p = n == 0 ? 1 : (2 * p > 1 ? 1 : 2 * p)
      printf "  %-40s %3d %3d %3d %3d  p = %.3f%s\n", $1, $2, $3, b, c, p, p <= 0.05 ? "  SIGNIFICANT" : ""
    }'

echo
echo "disagreements (old's own seeds in the cell: mixed = a boundary cell):"
q "WITH p AS ($pairs),
        cells AS (SELECT campaign, object, form, approach, strategy, offset_x_mm, offset_y_mm,
                         count(DISTINCT old_outcome) AS kinds FROM p GROUP BY 1, 2, 3, 4, 5, 6, 7)
   SELECT p.object || '/' || p.form || '/' || p.approach || '/' || p.strategy,
          printf('(%g, %g) mm rep %d', p.offset_x_mm, p.offset_y_mm, p.repetition),
          p.old_outcome || ' ' || p.old_reason, p.new_outcome || ' ' || p.new_reason,
          CASE WHEN p.campaign = 'regression-objects' THEN 'one seed per placement'
               WHEN c.kinds > 1 THEN 'mixed' ELSE 'UNANIMOUS' END
   FROM p JOIN cells c USING (campaign, object, form, approach, strategy, offset_x_mm, offset_y_mm)
   WHERE p.old_outcome != p.new_outcome OR p.old_reason != p.new_reason ORDER BY 1, 2" |
  awk -F'|' '{ printf "  %-36s %-24s %-22s -> %-22s %s\n", $1, $2, $3, $4, $5 }'
echo
echo "databases: $out/old.db, $out/new.db"
