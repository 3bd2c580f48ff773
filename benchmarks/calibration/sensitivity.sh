#!/usr/bin/env bash
# sensitivity.sh GRASPCTL [OUT_DIR] [TARGET]
# The sensitivity studies of docs/results.md: each parameter that the paper does not give, one at
# a time, at two values across its documented range (docs/parameters.md), every other parameter at
# its shipped default, three seeds per 5 mm cell, both strategies. One campaign per parameter (a
# [sweep] of that parameter), plus the defaults, all in OUT_DIR/sensitivity-TARGET.db. TARGET:
#   calibration  the calibration target: the 2-finger top grasp of the glue stick along x, -45 to
#                45 mm (114 trials per value; 3306 trials: 2547 s on 2 cores that other work
#                shared)
#   top5-x       the 5-finger top grasp of the spray bottle along x, -45 to 45 mm
#   side2-x      the 2-finger side grasp of the glue stick along x, -45 to 45 mm
#   top2-y       the 2-finger top grasp of the glue stick across the closing direction, y from -30
#                to 30 mm at x = 0
#   objects      the paper-objects preset (twelve objects, 20 placements each, the preset's own
#                seed), without object.friction and object.mass: those are each object's own
#                catalogue values, and one value for all twelve would be another study (12480
#                trials: 3603 s on 2 cores that other work shared)
# Only the first was calibrated on; the others are validation targets, studied to show what the
# parameters inside their ranges can and cannot change there (nothing was tuned on them).
# Writes OUT_DIR/sensitivity-TARGET.txt: per value and strategy, the successes of 3 per cell and
# the limit held, meaning at least 2 of 3 seeds succeed on both sides and at every offset nearer
# zero (-1: not even at zero); and OUT_DIR/CAMPAIGN.png, the maps at each value.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL [OUT_DIR]" >&2; exit 1; }
g="$(realpath "$1")"
out="${2:-$(mktemp -d)}"
target="${3:-calibration}"
# per target: the campaigns' seed, object, form, approach, grid and the axis of the slice
case "$target" in
  calibration) seed=21 object=glue_stick form=2 approach=top x=45 y=0 axis=x ;;
  top5-x) seed=22 object=spray_bottle form=5 approach=top x=45 y=0 axis=x ;;
  side2-x) seed=23 object=glue_stick form=2 approach=side x=45 y=0 axis=x ;;
  top2-y) seed=24 object=glue_stick form=2 approach=top x=0 y=30 axis=y ;;
  objects) axis=none ;;
  *) echo "TARGET: expected calibration, top5-x, side2-x, top2-y or objects, found '$target'" >&2
     exit 1 ;;
esac
mkdir -p "$out"
db="$out/sensitivity-$target.db"
prefix="sens"
[ "$target" = calibration ] || prefix="sens-$target"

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
  # the plan's and the script's constants, registered with the approach-clearance rule
  "controller.across_margin 0 0.02"
  "controller.plan_clearance 0.002 0.01"
  "controller.tip_gap 0 0.005"
  "controller.depth_spread 0.01 0.04"
  "controller.fan_angle 0.8 1.2"
  "controller.least_grasp_fraction 0.3 0.8"
  "trial.approach_time 0.5 2"
  "trial.approach_distance 0.05 0.15"
  "trial.rest_speed 0.005 0.1"
  "trial.rest_duration 0.1 1"
  "trial.lift_height 0.05 0.2"
)

campaign() {  # campaign NAME [SWEEP_LINE]
  if [ "$target" = objects ]; then
    sed -e "s/^name = .*/name = \"$1\"/" \
      -e "s/^label = .*/label = \"sensitivity study (objects): $1\"/" \
      "$(dirname "$0")/../../data/presets/paper-objects.toml"
  else
    grid_campaign "$1"
  fi
  if [ $# -ge 2 ]; then printf '\n[sweep]\n%s\n' "$2"; fi
}

grid_campaign() {  # grid_campaign NAME
  cat <<EOF
name = "$1"
label = "sensitivity study ($target): $1"
backend = "sim"
seed = $seed
repetitions = 3
strategies = ["adaptive", "non_adaptive"]

[[grasps]]
object = "$object"
forms = [$form]
approaches = ["$approach"]

[grid]
x_mm = [-$x, $x]
y_mm = [-$y, $y]
step_mm = 5
EOF
}

run() {  # run NAME [SWEEP_LINE]
  local file="$out/$1.toml" begin=$SECONDS
  campaign "$@" >"$file"
  "$g" campaign run "$file" --db "$db" >"$out/$1.log" 2>&1
  echo "$1: $((SECONDS - begin)) s"
}

run "$prefix-defaults"
for entry in "${studied[@]}"; do
  read -r name low high <<<"$entry"
  if [ "$target" = objects ] && [[ "$name" == object.* ]]; then continue; fi
  run "$prefix-${name//./-}" "\"$name\" = [$low, $high]"
done

if [ "$target" = objects ]; then
  # successes of 240 per campaign, swept value and strategy
  sqlite3 -separator ' ' "$db" "
    SELECT campaign, replace(params, ' ', ''), strategy, sum(outcome = 'success'), count(*)
    FROM trial_results WHERE campaign LIKE '$prefix-%'
    GROUP BY 1, 2, 3 ORDER BY 1, 2, 3" |
    awk '{ printf "%-40s %-44s %-13s %d of %d\n", $1, $2, $3, $4, $5 }' \
      >"$out/sensitivity-$target.txt"
  cat "$out/sensitivity-$target.txt"
  echo "results: $out"
  exit 0
fi

# successes of 3 per cell along the axis, per campaign, swept value and strategy; then the
# limit held: the largest L (5 mm steps) with at least 2 of 3 at every |x| <= L (-1: not at 0)
sqlite3 -separator ' ' "$db" "
  SELECT campaign, replace(params, ' ', ''), strategy, group_concat(n, '')
  FROM (SELECT campaign, params, strategy, offset_${axis}_mm, sum(outcome = 'success') AS n
        FROM trial_results WHERE campaign LIKE '$prefix-%'
        GROUP BY 1, 2, 3, 4 ORDER BY 1, 2, 3, 4)
  GROUP BY 1, 2, 3 ORDER BY 1, 2, 3" |
  awk '{
    cells = $4; mid = (length(cells) + 1) / 2; held = -1
    for (k = 0; k < mid; ++k) {
      if (substr(cells, mid - k, 1) < 2 || substr(cells, mid + k, 1) < 2) break
      held = 5 * k
    }
    printf "%-40s %-44s %-13s %s held %d mm\n", $1, $2, $3, cells, held
  }' >"$out/sensitivity-$target.txt"
cat "$out/sensitivity-$target.txt"
# each parameter's maps at its two values, side by side (the defaults' alone)
for campaign in $(sqlite3 "$db" "SELECT DISTINCT name FROM campaigns ORDER BY name"); do
  "$g" export panel --db "$db" --campaign "$campaign" --out "$out/$campaign.png" >/dev/null
done
echo "results: $out"
