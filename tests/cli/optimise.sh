# optimise and sweep: JSON members other tools read, the same numbers with 1
# and 2 threads, a self-contained report, and bad bounds and bad catalogues
# as errors naming file, line and key.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
F=$SRC/data/fluids.csv
no_time() { grep -v '"wall_time_s"' "$1"; }

"$AUTOBAL" optimise --help | grep -q "usage: autobal optimise" || fail "optimise --help"
"$AUTOBAL" sweep --help | grep -q "usage: autobal sweep" || fail "sweep --help"

# A small search at one acceleration, with 1 and with 2 threads.
for t in 1 2; do
  "$AUTOBAL" optimise "$D" --accel 10 --budget 60 --threads $t --json > "$TMP/opt$t.json" \
    || fail "optimise --threads $t failed"
done
for k in fronts hypervolume knee evaluations wall_time_s accel_rad_s2 points reference_point why; do
  grep -q "\"$k\":" "$TMP/opt1.json" || fail "optimise JSON lacks $k"
done
for k in density_kg_m3 viscosity_mm2_s peak_amplitude_m sync_delay_s; do
  grep -q "\"$k\":" "$TMP/opt1.json" || fail "front points lack $k"
done
diff <(no_time "$TMP/opt1.json") <(no_time "$TMP/opt2.json") > "$TMP/threads.diff" \
  || fail "1 and 2 threads differ: $(head -5 "$TMP/threads.diff")"
n=$(sed -n 's/^  "evaluations": \([0-9]*\),*$/\1/p' "$TMP/opt1.json")
[[ -n $n && $n -ge 60 && $n -le 200 ]] || fail "evaluations = '$n' for --budget 60"
echo "ok: optimise JSON, $n evaluations, same with 1 and 2 threads"

# Two accelerations with the catalogue and a report.
"$AUTOBAL" optimise "$D" --accel 6,10 --budget 60 --fluids "$F" --report "$TMP/rep" --json \
  > "$TMP/opt-cat.json" || fail "optimise --fluids --report failed"
[[ $(grep -c '"accel_rad_s2": ' "$TMP/opt-cat.json") -ge 6 ]] || fail "not two fronts"
grep -q '"catalogue_value_m_s":' "$TMP/opt-cat.json" || fail "no catalogue hypervolume"
H=$TMP/rep/index.html
[[ -s $H ]] || fail "no report"
[[ $(grep -c '<svg' "$H") -ge 8 ]] || fail "report has $(grep -c '<svg' "$H") plots"
grep -q "default-src 'none'" "$H" || fail "report lacks the no-fetch policy"
! grep -qiE '<script|src="https?:|href="https?:' "$H" || fail "report fetches from the network"
for text in "Trade-off fronts" "Design space" "Run-ups along the fronts" "The fronts in numbers" knee; do
  grep -q "$text" "$H" || fail "report lacks '$text'"
done
echo "ok: report $(wc -c < "$H") bytes"

# The sweep: every catalogue fluid, in JSON.
"$AUTOBAL" sweep "$D" --fluids "$F" --json > "$TMP/sweep.json" || fail "sweep failed"
rows=$(grep -vc '^\(#\|name,\)' "$F")
[[ $(grep -c '"name":' "$TMP/sweep.json") -eq $rows ]] || fail "sweep lists $(grep -c '"name":' "$TMP/sweep.json") of $rows fluids"
for k in sweeps non_dominated hypervolume_m_s in_search_bounds infeasible_because; do
  grep -q "\"$k\":" "$TMP/sweep.json" || fail "sweep JSON lacks $k"
done
"$AUTOBAL" sweep "$D" --fluids "$F" --report "$TMP/srep" > /dev/null || fail "sweep --report failed"
[[ $(grep -c '<svg' "$TMP/srep/index.html") -ge 4 ]] || fail "sweep report plots"
echo "ok: sweep of $rows fluids"

# Bad bounds: lower above upper, density not below the ball's; from --set and from a file.
expect_error rho-min-above-max "search.density_min_kg_m3" "above the upper bound" -- \
  "$AUTOBAL" optimise "$D" --set search.density_min_kg_m3=1400
expect_error nu-min-above-max "search.viscosity_min_mm2_s" -- \
  "$AUTOBAL" optimise "$D" --set search.viscosity_min_mm2_s=2000
expect_error rho-max-ball "search.density_max_kg_m3" "ball density" -- \
  "$AUTOBAL" optimise "$D" --set search.density_max_kg_m3=7850
{ cat "$D"; printf 'search:\n  density_min_kg_m3: 900\n  density_max_kg_m3: 800\n'; } > "$TMP/bad-bounds.yaml"
line=$(grep -n 'density_min_kg_m3' "$TMP/bad-bounds.yaml" | cut -d: -f1)
expect_error bounds-in-file "bad-bounds.yaml:$line" "search.density_min_kg_m3" -- \
  "$AUTOBAL" optimise "$TMP/bad-bounds.yaml"
expect_error sweep-bounds-in-file "bad-bounds.yaml:$line" -- \
  "$AUTOBAL" sweep "$TMP/bad-bounds.yaml" --fluids "$F"
expect_error bad-accel "--accel" -- "$AUTOBAL" optimise "$D" --accel 6,-1
expect_error bad-budget "--budget" -- "$AUTOBAL" optimise "$D" --budget 5

# Bad catalogues name file and line.
printf 'name,density_kg_m3,viscosity_mm2_s,source\nwater,997,0.89,x\noil,heavy,30,y\n' > "$TMP/bad.csv"
expect_error catalogue-number "bad.csv:3" "density_kg_m3" "not a number" -- \
  "$AUTOBAL" sweep "$D" --fluids "$TMP/bad.csv"
printf 'name,rho,viscosity_mm2_s,source\n' > "$TMP/bad-header.csv"
expect_error catalogue-header "bad-header.csv:1" "rho" -- "$AUTOBAL" optimise "$D" --fluids "$TMP/bad-header.csv"
expect_error catalogue-missing "no-such.csv" "No such file" -- "$AUTOBAL" sweep "$D" --fluids "$TMP/no-such.csv"
expect_error sweep-no-fluids "--fluids" -- "$AUTOBAL" sweep "$D"
# A failed run leaves an existing report untouched.
echo precious > "$TMP/rep/index.html"
"$AUTOBAL" optimise "$D" --budget 60 --fluids "$TMP/bad.csv" --report "$TMP/rep" 2>/dev/null
[[ $(cat "$TMP/rep/index.html") == precious ]] || fail "failed run overwrote the report"
finish
