#!/usr/bin/env bash
# sensitivity.sh GRASPCTL [OUT_DIR]
# The sensitivity study of docs/results.md: each parameter that the paper does not give, one at a
# time, at two values across its documented range (docs/parameters.md), on the calibration target
# only (the 2-finger top grasp of the glue stick along x, -45 to 45 mm, three seeds per cell, both
# strategies: 114 trials per value), every other parameter at its shipped default. One campaign
# per parameter (a [sweep] of that parameter), plus the defaults, all in OUT_DIR/sensitivity.db.
# Writes OUT_DIR/sensitivity.txt: per value and strategy, the successes of 3 per cell and the limit
# held, meaning at least 2 of 3 seeds succeed at -x and +x and at every offset nearer zero (-1:
# not even at zero); and OUT_DIR/CAMPAIGN.png, the maps at each value. 3306 trials: 2547 s on 2
# cores that other work shared.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
db="$out/sensitivity.db"

# name, then the two values (SI); the defaults are those of `graspctl parameters`
studied=(
  "controller.closing_speed 0.025 0.1"
  "controller.drawing_speed 0 0.3"
  "controller.contact_threshold 0.005 0.02"
  "controller.contact_preload 0.005 0.02"
  "controller.squeeze_depth 0.005 0.02"
  "controller.grasp_stiffness 110 440"
  "physics.table_friction 0.3 0.8"
  "physics.finger_contact_stiffness 10000 100000"
  "physics.finger_patch_radius 0 0.006"
  "object.friction 0.5 1.1"
  "object.mass 0.02 0.08"
  "trial.torque_noise 0 0.01"
  "trial.lift_time 0.5 2"
  "trial.hold_time 0.5 2"
)

campaign() {  # campaign NAME [SWEEP_LINE]
  cat <<EOF
name = "$1"
label = "sensitivity study: $1"
backend = "sim"
seed = 21
repetitions = 3
strategies = ["adaptive", "non_adaptive"]

[[grasps]]
object = "glue_stick"
forms = [2]
approaches = ["top"]

[grid]
x_mm = [-45, 45]
y_mm = [0, 0]
step_mm = 5
EOF
  if [ $# -ge 2 ]; then printf '\n[sweep]\n%s\n' "$2"; fi
}

run() {  # run NAME [SWEEP_LINE]
  local file="$out/$1.toml" begin=$SECONDS
  campaign "$@" >"$file"
  "$g" campaign run "$file" --db "$db" >"$out/$1.log" 2>&1
  echo "$1: $((SECONDS - begin)) s"
}

run sens-defaults
for entry in "${studied[@]}"; do
  read -r name low high <<<"$entry"
  run "sens-${name//./-}" "\"$name\" = [$low, $high]"
done

# successes of 3 per cell, x = -45 ... +45 mm, per campaign, swept value and strategy; then the
# limit held: the largest L (5 mm steps) with at least 2 of 3 at every |x| <= L (-1: not at 0)
sqlite3 -separator ' ' "$db" "
  SELECT campaign, replace(params, ' ', ''), strategy, group_concat(n, '')
  FROM (SELECT campaign, params, strategy, offset_x_mm, sum(outcome = 'success') AS n
        FROM trial_results WHERE campaign LIKE 'sens-%'
        GROUP BY 1, 2, 3, 4 ORDER BY 1, 2, 3, 4)
  GROUP BY 1, 2, 3 ORDER BY 1, 2, 3" |
  awk '{
    cells = $4; mid = (length(cells) + 1) / 2; held = -1
    for (k = 0; k < mid; ++k) {
      if (substr(cells, mid - k, 1) < 2 || substr(cells, mid + k, 1) < 2) break
      held = 5 * k
    }
    printf "%-40s %-44s %-13s %s held %d mm\n", $1, $2, $3, cells, held
  }' >"$out/sensitivity.txt"
cat "$out/sensitivity.txt"
# each parameter's maps at its two values, side by side (the defaults' alone)
for campaign in $(sqlite3 "$db" "SELECT DISTINCT name FROM campaigns ORDER BY name"); do
  "$g" export panel --db "$db" --campaign "$campaign" --out "$out/$campaign.png" >/dev/null
done
echo "results: $out"
