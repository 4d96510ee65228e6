#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer)
# and fuzzes each in turn, one process at a time, starting from and adding to its corpus
# in tests/fuzz/corpus/TARGET (the test suite replays that corpus with g++).
#
#   bash tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]   # default 600 s, all targets
#   FUZZ_BUILD=build-fuzz  MERGE=1 (minimize the corpus in place afterwards, the default)
#   FUZZ_SKIP_BUILD=1 (fuzz with the targets built last time)
#   Leak checking is on; tools/lsan.supp holds the suppressions for libraries outside dexwrench.
#
# Targets: mesh (OBJ/STL/PLY readers), contacts (the gws contacts file), pipeline
# (pipeline files with extends and --set), hand_urdf (sidecar JSON + URDF).
# Debian 12: clang-14 and libclang-rt-14-dev give clang++ with libFuzzer.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(mesh contacts pipeline hand_urdf)
out=${FUZZ_BUILD:-$root/build-fuzz}
cxx=${FUZZ_CXX:-clang++-14}

if ! command -v "$cxx" > /dev/null || ! dpkg-query -W libclang-rt-14-dev > /dev/null 2>&1; then
  echo "== installing clang-14 libclang-rt-14-dev"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev
fi

core=$root/core/src
declare -A sources=(
  [mesh]="$root/tests/fuzz/fuzz_mesh.cc $core/mesh_io.cc $core/mesh_clean.cc $core/progress.cc $core/mesh.cc $core/error.cc"
  [contacts]="$root/tests/fuzz/fuzz_contacts.cc $core/contacts_file.cc $core/pipeline.cc $core/gws.cc $core/error.cc"
  [pipeline]="$root/tests/fuzz/fuzz_pipeline.cc $core/pipeline.cc $core/config.cc $core/error.cc"
  [hand_urdf]="$root/plugins/hand_urdf/fuzz_hand_urdf.cc $root/plugins/hand_urdf/hand_urdf.cc $core/hand.cc $core/config.cc $core/pipeline.cc $core/error.cc"
)
declare -A libs=([hand_urdf]="-lurdfdom_model -lconsole_bridge -ltinyxml")
declare -A max_len=([mesh]=8192 [contacts]=4096 [pipeline]=4096 [hand_urdf]=32768)

mkdir -p "$out/obj"
flags=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root/core/include" -I/usr/include/eigen3)
launcher=()
command -v ccache > /dev/null && launcher=(ccache)
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$root")}
# Each source is compiled once (the targets share pipeline.cc, config.cc, error.cc), then
# each target is linked from its objects. Builds take the niceness of the caller.
objects_built=()
for t in "${targets[@]}"; do
  [ -n "${sources[$t]:-}" ] || { echo "unknown target $t (mesh, contacts, pipeline, hand_urdf)" >&2; exit 2; }
  [ "${FUZZ_SKIP_BUILD:-0}" = 1 ] && [ -x "$out/fuzz_$t" ] && continue  # reuse the last build
  echo "== building fuzz_$t"
  objects=()
  for src in ${sources[$t]}; do
    obj=$out/obj/$(echo "${src#"$root"/}" | tr / _).o
    # compiled once per run of this script (ccache makes a repeat cheap)
    [[ " ${objects_built[*]:-} " == *" $obj "* ]] || "${launcher[@]}" "$cxx" "${flags[@]}" -c "$src" -o "$obj"
    objects_built+=("$obj")
    objects+=("$obj")
  done
  # shellcheck disable=SC2086
  "$cxx" "${flags[@]}" "${objects[@]}" ${libs[$t]:-} -o "$out/fuzz_$t"
done

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Leaks inside libraries outside dexwrench (urdfdom) are suppressed, each for its reason.
export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=1"
for t in "${targets[@]}"; do
  corpus=$root/tests/fuzz/corpus/$t
  work=$out/corpus/$t
  mkdir -p "$work" "$corpus"
  echo "== fuzzing $t for $seconds s (corpus $corpus)"
  (cd "$out" && nice -n 19 "./fuzz_$t" -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=10 \
     -rss_limit_mb=2048 -print_final_stats=1 "$work" "$corpus" 2>&1 | tee "$out/fuzz_$t.log" | grep -E "^#[0-9]+ +(pulse|DONE)|stat::|ERROR|SUMMARY" || true)
  if [ "${MERGE:-1}" = 1 ]; then
    # The repo keeps a minimized corpus: a small set of inputs with the same edge coverage
    # (-use_counters=0: hit counts do not make an input worth keeping, so it stays small).
    merged=$out/merged/$t
    rm -rf "$merged" && mkdir -p "$merged"
    (cd "$out" && nice -n 19 "./fuzz_$t" -merge=1 -use_counters=0 -max_len="${max_len[$t]}" "$merged" "$corpus" "$work" \
       > "$out/merge_$t.log" 2>&1)
    rm -rf "$corpus" && mv "$merged" "$corpus"
    echo "   corpus: $(ls "$corpus" | wc -l) files, $(du -sk "$corpus" | cut -f1) kB"
  fi
done
