#!/usr/bin/env bash
# Load-and-render time of the run page of `dexwrench view` in headless Chromium (docs/viewer.md).
#
#   bash tools/viewer/bench_view.sh [RUN_DIR] [REPEATS]
#
# Without RUN_DIR it synthesizes 100 box grasps first (tasks/box_grasp.json, quick size, batch 100)
# into results/view_bench. Prints, per repeat, the page's own report (performance.now() when the
# script started and after its first frame, from navigation start) and the wall time of the whole
# Chromium process (start, load, render, exit).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cli=${DEXWRENCH:-$root/build/dexwrench}
run=${1:-}
repeats=${2:-5}
chromium=${DEXWRENCH_CHROMIUM:-$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)}
[ -n "$chromium" ] || { echo "no Chromium found (apt-get install chromium)" >&2; exit 1; }
if [ -z "$run" ]; then
  run=$root/results/view_bench
  (cd "$root" && "$cli" run tasks/box_grasp.json --set size=quick --set batch=100 --set output="$run" -q)
fi
"$cli" view "$run" --out "$run/view.html"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
sandbox=""
[ "$(id -u)" -eq 0 ] && sandbox="--no-sandbox"
echo "page: $run/view.html ($(du -h "$run/view.html" | cut -f1)), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "repeat  script_ms  first_frame_ms  chromium_wall_s"
for i in $(seq "$repeats"); do
  start=$(date +%s.%N)
  body=$(timeout 120 "$chromium" --headless=new $sandbox --disable-gpu --enable-unsafe-swiftshader \
           --user-data-dir="$profile" --window-size=1280,900 \
           --dump-dom "file://$run/view.html" 2> /dev/null | grep -o '<body[^>]*>')
  end=$(date +%s.%N)
  attr() { echo "$body" | sed -n "s/.* $1=\"\([^\"]*\)\".*/\1/p"; }
  [ "$(attr data-rendered)" = 1 ] || { echo "the page did not render: $body" >&2; exit 1; }
  printf "%6d  %9s  %14s  %15.2f\n" "$i" "$(attr data-script-ms)" "$(attr data-render-ms)" "$(echo "$end - $start" | bc)"
done
