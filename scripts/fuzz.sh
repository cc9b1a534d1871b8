#!/usr/bin/env bash
# fuzz.sh -- libFuzzer on the readers (tests/fuzz/): design YAML,
# recording, fluid catalogue, drag table, drive profile. Builds build-fuzz/ with clang
# (-DAUTOBAL_FUZZ=ON: ASan + UBSan + libFuzzer coverage), seeds each harness
# from the bundled files and the regression files of tests/data/bad*, and
# runs each for SECONDS (default 30). The corpus grows in
# build-fuzz/fuzz-corpus/NAME and is kept between runs; a crash is saved in
# build-fuzz/fuzz-artifacts/ and makes the script exit 1.
#
#   scripts/fuzz.sh [SECONDS] [NAME...]          NAME: recording design catalogue drag_table drive_profile
#   scripts/fuzz.sh --run-only BUILD SECONDS NAME  (CTest, label fuzz: no build)
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD

seeds_of() { # the seed files of harness $1
  case $1 in
    recording) ls data/recordings/*.csv tests/data/bad-recordings/* tests/data/bad/*rec*.csv ;;
    design) ls designs/*.yaml tests/data/bad-designs/* tests/data/bad/*.yaml ;;
    catalogue) ls data/fluids.csv tests/data/bad/*fluids* ;;
    drag_table) ls data/drag/*.csv tests/data/bad/*drag* ;;
    drive_profile) ls data/drives/*.csv tests/data/bad-profiles/* ;;
    *) echo "fuzz.sh: unknown harness '$1'" >&2; exit 2 ;;
  esac
}

run_one() { # BUILD SECONDS NAME
  local build=$1 secs=$2 name=$3
  local corpus=$build/fuzz-corpus/$name seeds=$build/fuzz-seeds/$name art=$build/fuzz-artifacts
  mkdir -p "$corpus" "$seeds" "$art"
  for f in $(seeds_of "$name"); do cp -f "$SRC/$f" "$seeds/"; done
  if [[ $name == recording ]]; then # a column map, NUL, then the file (see fuzz_recording.c)
    { printf 'time=t_s,disc=rotor_angle_rad,marble=ball_angle_rad\0'; cat tests/data/bad/rec-camera-names.csv; } >"$seeds/mapped.bin"
  fi
  echo "fuzz.sh: $name for ${secs} s (corpus $corpus)"
  "$build/tests/fuzz/fuzz_$name" "$corpus" "$seeds" -max_total_time="$secs" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$art/$name-" -print_final_stats=1 2>"$build/fuzz-$name.log" || {
    echo "fuzz.sh: $name FAILED (see $build/fuzz-$name.log and $art/)" >&2
    tail -40 "$build/fuzz-$name.log" >&2
    return 1
  }
  grep -E 'stat::number_of_executed_units|Done [0-9]+ runs' "$build/fuzz-$name.log" | tail -1
}

if [[ ${1:-} == --run-only ]]; then
  run_one "$2" "$3" "$4"
  exit
fi

secs=${1:-30}
shift || true
names=("$@")
((${#names[@]})) || names=(recording design catalogue drag_table drive_profile)
build=$SRC/build-fuzz
if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUTOBAL_FUZZ=ON >/dev/null
fi
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}" >/dev/null
status=0
for n in "${names[@]}"; do run_one "$build" "$secs" "$n" || status=1; done
exit $status
