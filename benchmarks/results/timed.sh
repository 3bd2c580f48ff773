# Sourced by the result scripts of this folder.
# timed NAME COMMAND...: runs COMMAND with its output in $out/NAME.log and prints its wall time.
timed() {
  local begin end
  begin=$(date +%s.%N)
  "${@:2}" >"$out/$1.log" 2>&1
  end=$(date +%s.%N)
  echo "$1: $(awk -v b="$begin" -v e="$end" 'BEGIN { printf "%.0f", e - b }') s"
}
