#!/usr/bin/env bash
# screen-mounts.sh GRASPCTL [OUT_DIR]
# The calibration record of docs/results.md: for every finger-mount variant of the shipped hand
# (outward tilt of every finger 35, 40, 45 or 50 deg; the thumb's mount 20, 30 or 40 mm behind
# the palm's centre; the fingers' 30 or 40 mm ahead of it), in a copy of data/ (GRASPCTL_DATA_DIR):
# how many of four grasp plans succeed (2-, 3-finger top glue stick, 5-finger top spray bottle,
# 2-finger side glue stick), where the Fig. 3 experiment settles, and the successes per offset of
# the calibration slice (calibration.toml), adaptive and non-adaptive (1 = success, x from -45 to
# 45 mm). One line per variant.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
rm -rf "$out/data"
cp -r "$here/../../data" "$out/data"
hand="$out/data/hands/dlr_hit2.toml"
cp "$hand" "$out/shipped.toml"
export GRASPCTL_DATA_DIR="$out/data"
for tilt in 35 40 45 50; do
  for thumb in 0.020 0.030 0.040; do
    for fingers in 0.030 0.040; do
      # the thumb is the finger whose position starts with a minus sign
      sed -E "s/^position = \[-[0-9.]+, /position = [-$thumb, /;
              s/^position = \[0\.[0-9]+, /position = [$fingers, /;
              s/^rpy_deg = \[0\.0, -[0-9.]+, /rpy_deg = [0.0, -$tilt.0, /" \
        "$out/shipped.toml" >"$hand"
      plans=0
      for args in "--form 2" "--form 3" "--form 5 --object spray_bottle" "--form 2 --approach side"; do
        # shellcheck disable=SC2086
        if "$g" trial $args >/dev/null 2>&1; then plans=$((plans + 1)); fi
      done
      fig3=$("$g" experiment springs --out "$out/fig3.csv" | sed -n 2p | sed 's/ after.*//; s/^ *//')
      db="$out/t$tilt-$thumb-$fingers.db"
      rm -f "$db"
      "$g" campaign run "$here/calibration.toml" --db "$db" >/dev/null 2>&1 || true
      slice=$(sqlite3 "$db" "SELECT strategy, group_concat(s, '') FROM (SELECT strategy,
        offset_x_mm, sum(outcome = 'success') AS s FROM trial_results GROUP BY 1, 2
        ORDER BY 1, 2) GROUP BY 1" 2>/dev/null | tr '\n' ' ')
      echo "tilt $tilt deg, thumb -$thumb m, fingers +$fingers m: plans $plans/4 | $fig3 | $slice"
    done
  done
done
cp "$out/shipped.toml" "$hand"
