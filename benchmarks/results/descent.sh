#!/usr/bin/env bash
# descent.sh GRASPCTL
# The approach-clearance rule measured in trials (docs/results.md): the 5-finger top grasp of the
# spray bottle at y = 0, x from -30 to 30 mm in 5 mm steps, seeds 1 to 3, both strategies; for
# each trial whether a part of the hand but a fingertip pad touched the bottle before the closing
# began (`graspctl trial`, its approach line), and the outcome. One line per trial,
# then the count.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 GRASPCTL" >&2; exit 1; }
g="$(realpath "$1")"
total=0
struck=0
for strategy in adaptive non-adaptive; do
  for x in $(seq -30 5 30); do
    for seed in 1 2 3; do
      text=$("$g" trial --object spray_bottle --form 5 --strategy "$strategy" --offset="$x,0" \
        --seed "$seed")
      outcome=$(head -n 1 <<<"$text" | sed 's/.*: //')
      if grep -q "approach: only the fingertip pads touched it" <<<"$text"; then
        line="- $outcome"
      else
        line="struck $outcome"
      fi
      echo "$strategy x=$x seed=$seed: $line"
      total=$((total + 1))
      case "$line" in -*) ;; *) struck=$((struck + 1)) ;; esac
    done
  done
done
echo "struck by a part but a pad: $struck of $total trials"
