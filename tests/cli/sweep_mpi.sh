# autobal-mpi-sweep gives the same numbers on 1 and 2 MPI processes, and the
# same as `autobal sweep`. Skipped (exit 0) when the MPI runner was not built
# (cmake -DAUTOBAL_MPI=ON) or mpirun is missing.
source "$(dirname "$0")/lib.bash"
MPI_SWEEP=$(dirname "$AUTOBAL")/autobal-mpi-sweep
if [[ ! -x $MPI_SWEEP ]]; then
  echo "skipped: $MPI_SWEEP not built (configure with -DAUTOBAL_MPI=ON)"
  exit 0
fi
if ! command -v mpirun > /dev/null; then
  echo "skipped: mpirun not found"
  exit 0
fi
# OpenMPI's own allocations are never freed: keep LeakSanitizer (in the
# sanitizer build) to the other tests; everything else stays checked.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
run_mpi() { local np=$1; shift; mpirun --allow-run-as-root --oversubscribe -np "$np" "$MPI_SWEEP" "$@"; }
# The numbers only: no timings or process counts, no indentation (the MPI
# output nests one level deeper than `autobal sweep`).
numbers() { grep -vE '"(wall_time_s|processes)"' "$1" | sed 's/^ *//'; }
D=$SRC/designs/lab-centrifuge.yaml
F=$SRC/data/fluids.csv
sed 's/^  accel_rad_s2: 6$/  accel_rad_s2: 8/' "$D" > "$TMP/fast-ramp.yaml"
grep -q 'accel_rad_s2: 8' "$TMP/fast-ramp.yaml" || fail "could not make the second design"

"$MPI_SWEEP" --help | grep -q "usage: autobal-mpi-sweep" || fail "--help"

# The catalogue on two designs and two accelerations.
for np in 1 2; do
  run_mpi $np "$D" "$TMP/fast-ramp.yaml" --fluids "$F" --accel 6,10 --json > "$TMP/cat$np.json" \
    || fail "mpirun -np $np (catalogue) failed"
done
grep -q '"processes": 2' "$TMP/cat2.json" || fail "the run did not use 2 processes"
rows=$(grep -vc '^\(#\|name,\)' "$F")
[[ $(grep -c '"name":' "$TMP/cat1.json") -eq $((rows * 4)) ]] || fail "not every fluid x design x acceleration"
diff <(numbers "$TMP/cat1.json") <(numbers "$TMP/cat2.json") > "$TMP/np.diff" \
  || fail "1 and 2 processes differ: $(head -6 "$TMP/np.diff")"
echo "ok: catalogue sweep, $(grep -c '"name":' "$TMP/cat1.json") evaluations, same on 1 and 2 processes"

# The same numbers as one process of `autobal sweep` (the first design).
"$AUTOBAL" sweep "$D" --fluids "$F" --accel 6,10 --json > "$TMP/serial.json" || fail "autobal sweep failed"
fields='"(name|density_kg_m3|viscosity_mm2_s|beta_fl|peak_amplitude_m|sync_delay_s|residual_amplitude_m|positioning_error_rad|hypervolume_m_s)"'
n=$(numbers "$TMP/serial.json" | grep -cE "$fields")
diff <(numbers "$TMP/serial.json" | grep -E "$fields") <(numbers "$TMP/cat2.json" | grep -E "$fields" | head -"$n") \
  > "$TMP/serial.diff" || fail "MPI and autobal sweep differ: $(head -6 "$TMP/serial.diff")"
echo "ok: the same $n numbers as autobal sweep"

# A grid over the search bounds, odd task count over 2 processes.
for np in 1 2; do
  run_mpi $np "$D" --grid 3,5 --json > "$TMP/grid$np.json" || fail "mpirun -np $np (grid) failed"
done
[[ $(grep -c '"name": "grid' "$TMP/grid1.json") -eq 15 ]] || fail "grid of 15 fluids"
diff <(numbers "$TMP/grid1.json") <(numbers "$TMP/grid2.json") > /dev/null || fail "grid differs on 2 processes"
echo "ok: grid sweep, same on 1 and 2 processes"

# Over a temperature range: fluids x temperatures are the tasks; the same worst cases.
TR=(--set fluid.temperature_min_c=10 --set fluid.temperature_max_c=40 --set search.temperature_points=3)
for np in 1 2; do
  run_mpi $np "$D" --fluids "$F" "${TR[@]}" --json > "$TMP/temp$np.json" || fail "mpirun -np $np (temperature) failed"
done
"$AUTOBAL" sweep "$D" --fluids "$F" "${TR[@]}" --json > "$TMP/temps.json" || fail "autobal sweep (temperature) failed"
grep -q '"over_temperature"' "$TMP/temp2.json" || fail "MPI sweep lacks over_temperature"
diff <(numbers "$TMP/temp1.json") <(numbers "$TMP/temp2.json") > /dev/null || fail "temperature sweep differs on 2 processes"
diff <(numbers "$TMP/temps.json" | grep -E "$fields") <(numbers "$TMP/temp2.json" | grep -E "$fields") \
  > "$TMP/temp.diff" || fail "MPI and autobal sweep differ over temperature: $(head -6 "$TMP/temp.diff")"
echo "ok: temperature sweep, same on 1 and 2 processes and as autobal sweep"

expect_error mpi-bad-design "no-such.yaml" -- run_mpi 2 "$TMP/no-such.yaml" --fluids "$F"
expect_error mpi-usage "--fluids" -- run_mpi 1 "$D"
finish
