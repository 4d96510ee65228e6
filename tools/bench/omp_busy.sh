#!/usr/bin/env bash
# One synthesis run on an idle machine and beside one competing CPU-bound process, paired
# run by run (idle, busy, idle, busy, ...), with the OpenMP wait policy dexwrench sets
# (passive) and with libgomp's default (spinning), /usr/bin/time's wall seconds each.
#
#   bash tools/bench/omp_busy.sh [REPEATS] [DEXWRENCH_RUN_ARGS ...]
#   default: 5 repeats of `run tasks/knob_turn.json --set batch=8`
# Prints one line per run and the median busy/idle ratio of each policy.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cli=${DEXWRENCH:-$root/build/dexwrench}
repeats=${1:-5}
shift || true
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(run "$root/tasks/knob_turn.json" --set batch=8)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# wall seconds of one run; $1: policy (passive: dexwrench's default; spin: libgomp's), $2: idle|busy
one() {
  local env=() burner=
  [ "$1" = spin ] && env=(DEXWRENCH_WAIT_POLICY_SET=1)  # skip dexwrench's policy: libgomp's default
  if [ "$2" = busy ]; then
    (while :; do :; done) & burner=$!
  fi
  env "${env[@]}" /usr/bin/time -f %e -o "$out/t" "$cli" "${args[@]}" --set output="$out/run" -q > /dev/null 2>&1
  [ -n "$burner" ] && kill "$burner"
  cat "$out/t"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

one passive idle > /dev/null  # warm-up (page cache)
for policy in passive spin; do
  : > "$out/ratios"
  for i in $(seq "$repeats"); do
    idle=$(one "$policy" idle)
    busy=$(one "$policy" busy)
    echo "$policy run $i: idle $idle s, busy $busy s, busy/idle $(awk -v a="$busy" -v b="$idle" 'BEGIN {printf "%.2f", a/b}')"
    awk -v a="$busy" -v b="$idle" 'BEGIN {print a/b}' >> "$out/ratios"
  done
  echo "$policy: median busy/idle $(median < "$out/ratios")"
done
