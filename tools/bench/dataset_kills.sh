#!/usr/bin/env bash
# Crash safety of `dexwrench dataset` (issue 15's target: 0 lost and 0 duplicated objects over
# 20 random kills): kill -9 at random moments, resume with the same command, and compare the
# finished dataset object by object with one uninterrupted run.
#
#   bash tools/bench/dataset_kills.sh [KILLS=20] [OBJECTS=12] [SEED=1]
# Prints one JSON line: kills, lost, duplicated_or_damaged (incl. half-written files seen
# right after a kill), differing (arrays unlike the uninterrupted run's).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
kills=${1:-20}
objects=${2:-12}
seed=${3:-1}
export DEXWRENCH_CLI=${DEXWRENCH_CLI:-$root/build/dexwrench}
nice -n 19 /usr/bin/python3 "$root/plugins/dataset/dataset_check.py" kills --kills "$kills" --objects "$objects" \
  --seed "$seed"
