# A user's own rig: several balls in the run CSV and plot, the capacity in
# the JSON and as a warning, unit slips named, measured drive profiles.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
T=$SRC/designs/two-ball-spindle.yaml

"$AUTOBAL" simulate "$T" --out "$TMP/two.csv" --plot "$TMP/two.svg" --json > "$TMP/two.json" 2> "$TMP/two.err" || fail "two-ball simulate failed"
hdr=$(head -1 "$TMP/two.csv")
for c in ball1_angle_rad ball1_speed_rad_s ball1_psi_rad ball1_re ball1_cd ball1_normal_force_n; do
  [[ ,$hdr, == *,$c,* ]] || fail "two-ball CSV lacks $c: $hdr"
done
[[ $(grep -c 'ball 1' "$TMP/two.svg") -ge 1 ]] || fail "run plot does not show ball 1"
grep -q '"capacity_ratio": 1.32' "$TMP/two.json" || fail "capacity_ratio: $(grep capacity "$TMP/two.json")"
grep -q '"balanced": true' "$TMP/two.json" || fail "two-ball rig not balanced"
[[ -s $TMP/two.err ]] && fail "two-ball rig warned: $(cat "$TMP/two.err")"

# 3000 g mm against ~512 g mm of capacity: synchronised, not balanced, warned.
"$AUTOBAL" simulate "$D" --set rotor.unbalance_g_mm=3000 --json > "$TMP/big.json" 2> "$TMP/big.err" || fail "simulate 3000 g mm failed"
grep -q '"synchronised": true' "$TMP/big.json" || fail "3000 g mm: not synchronised"
grep -q '"balanced": false' "$TMP/big.json" || fail "3000 g mm: balanced"
grep -q 'warning: .*cannot cancel' "$TMP/big.err" || fail "no capacity warning: $(cat "$TMP/big.err")"
grep -q '"warnings": \[' "$TMP/big.json" || fail "JSON lacks warnings"

# A unit slip: named with the key and the probable unit.
"$AUTOBAL" simulate "$D" --set fluid.viscosity_mm2_s=1e-5 --set fluid.beta_fl=1e-6 > /dev/null 2> "$TMP/slip.err"
grep -q "warning: --set fluid.viscosity_mm2_s=1e-05: key 'fluid.viscosity_mm2_s'.*m^2/s?" "$TMP/slip.err" \
  || fail "viscosity slip not named: $(cat "$TMP/slip.err")"
"$AUTOBAL" simulate "$D" > /dev/null 2> "$TMP/ref.err" || fail "reference simulate failed"
[[ -s $TMP/ref.err ]] && fail "reference rig warned: $(cat "$TMP/ref.err")"

# Measured drive: a bundled motor run-up for simulate, record and sweep.
P=../data/drives/lab-motor-runup.csv
"$AUTOBAL" simulate "$D" --set drive.profile=$P --json > "$TMP/motor.json" || fail "simulate with drive.profile failed"
awk '/"t_nominal_s"/ { v = $2 + 0; exit !(v > 15.8 && v < 16.0) }' "$TMP/motor.json" || fail "profile t_nominal: $(grep t_nominal "$TMP/motor.json")"
"$AUTOBAL" record "$D" --set drive.profile=$P --out "$TMP/motor-rec.csv" || fail "record with drive.profile failed"
"$AUTOBAL" sweep "$D" --fluids "$SRC/data/fluids.csv" --set drive.profile=$P > /dev/null || fail "sweep with drive.profile failed"
"$AUTOBAL" optimise "$D" --budget 40 --set drive.profile=$P --json > "$TMP/optp.json" || fail "optimise with drive.profile failed"
grep -q '"measured_drive": true' "$TMP/optp.json" || fail "optimise JSON does not say the drive is measured"
expect_error profile-with-accel "drive.profile" "--accel" -- "$AUTOBAL" sweep "$D" --fluids "$SRC/data/fluids.csv" --set drive.profile=$P --accel 3

# Runs too short for their metrics name the keys (issue 12 item 4).
expect_error end-before-ramp "key 'drive.end_s'" "drive.accel_rad_s2" "11.6667 s" -- "$AUTOBAL" simulate "$D" --set drive.end_s=5
expect_error end-tiny "key 'drive.end_s'" "ends at 1e-09 s" -- "$AUTOBAL" simulate "$D" --set drive.end_s=1e-9
expect_error output-dt "key 'solver.output_dt_s'" "drive.end_s = 25" -- "$AUTOBAL" simulate "$D" --set solver.output_dt_s=100
expect_error record-end "key 'drive.end_s'" -- "$AUTOBAL" record "$D" --set drive.end_s=5 --out "$TMP/short.csv"
[[ -e $TMP/short.csv ]] && fail "a refused record left its output"

# Bad profiles: file, line, column.
B=../tests/data/bad-profiles
bad() { local name=$1; shift; expect_error "profile-$name" "bad-profiles/$name.csv:" "$@" -- "$AUTOBAL" simulate "$D" --set drive.profile=$B/$name.csv; }
bad time-not-increasing ":4:" "column 1 't_s'" "does not increase"
bad negative-speed ":4:" "column 2 'rotor_speed_rad_s'" "negative"
bad unknown-column ":1:" "unknown column 2 'rotor_rpm'"
bad no-value-column ":1:" "lacks rotor_speed_rad_s or rotor_angle_rad"
bad not-from-zero ":2:" "must start at t_s = 0"
bad text-in-number ":3:" "column 2" "'3O' is not a finite number"
"$AUTOBAL" simulate "$D" --set drive.profile=$B/ok-semicolons.csv > /dev/null || fail "a ';'-separated profile was refused"
bad wrong-field-count ":3:" "3 fields, the header (line 1) has 2"
bad angle-backwards ":5:" "column 2 'rotor_angle_rad'" "unwrapped"
expect_error profile-never-nominal "key 'drive.profile'" "does not reach drive.nominal_rad_s = 70" -- "$AUTOBAL" simulate "$D" --set drive.profile=$B/never-nominal.csv
expect_error profile-missing "drive.profile" "no-such.csv" -- "$AUTOBAL" simulate "$D" --set drive.profile=no-such.csv

# Fluids over temperature: worst case, over_temperature in JSON, failures say why.
"$AUTOBAL" sweep "$D" --fluids "$SRC/data/fluids.csv" --set fluid.temperature_min_c=5 --set fluid.temperature_max_c=70 \
  --json --report "$TMP/swt" > "$TMP/swt.json" || fail "sweep over temperature failed"
grep -q '"over_temperature"' "$TMP/swt.json" || fail "sweep JSON lacks over_temperature"
grep -q '"temperature_range"' "$TMP/swt.json" || fail "sweep JSON lacks temperature_range"
grep -q 'not a valid fluid for this design at 70 degC: no viscosity there' "$TMP/swt.json" || fail "no reason for a fluid outside its table"
grep -q 'Over the design' "$TMP/swt/index.html" || fail "sweep report lacks the temperature table"
"$AUTOBAL" optimise "$D" --budget 40 --accel 2 --fluids "$SRC/data/fluids.csv" --set fluid.temperature_min_c=15 \
  --set fluid.temperature_max_c=45 --set search.temperature_points=3 --json --report "$TMP/opt" > "$TMP/opt.json" || fail "optimise over temperature failed"
grep -q '"at_bound": \[' "$TMP/opt.json" || fail "optimise JSON lacks at_bound"
grep -q 'knee (as a silicone oil' "$TMP/opt/index.html" || fail "optimise report lacks the knee over temperature"
grep -q '"worst_case_over_temperature": true' "$TMP/opt.json" || fail "optimise JSON does not say the search is worst-case"
grep -q '"viscosity_vtc": 0.59' "$TMP/opt.json" || fail "optimise JSON lacks the searched fluids' law"
grep -q 'the search is worst-case over' "$TMP/opt/index.html" || fail "optimise report does not say the search is worst-case"
expect_error temperature-half "fluid.temperature_min_c" "needs both" -- "$AUTOBAL" simulate "$D" --set fluid.temperature_min_c=10
expect_error temperature-order "temperature lower bound" -- "$AUTOBAL" simulate "$D" --set fluid.temperature_min_c=50 --set fluid.temperature_max_c=10

# A catalogue with a density in g/cm^3: warned with file, line and column.
printf 'name,density_kg_m3,viscosity_mm2_s,source\nsilicone 10,0.935,10,x\n' > "$TMP/slip.csv"
"$AUTOBAL" sweep "$D" --fluids "$TMP/slip.csv" > /dev/null 2> "$TMP/slipc.err"
grep -q "warning: .*slip.csv:2: column 'density_kg_m3': 0.935 kg/m^3 .*g/cm^3" "$TMP/slipc.err" || fail "catalogue slip not warned: $(cat "$TMP/slipc.err")"

# drag-compare on another rig: no paper columns, no nan.
"$AUTOBAL" drag-compare "$T" > "$TMP/dc.txt" || fail "drag-compare on the two-ball rig failed"
grep -qi nan "$TMP/dc.txt" && fail "drag-compare printed nan: $(cat "$TMP/dc.txt")"
grep -q "paper dt" "$TMP/dc.txt" && fail "drag-compare shows the paper's numbers for another rig"
"$AUTOBAL" drag-compare "$D" | grep -q "paper dt" || fail "drag-compare lost the paper's numbers on the paper's rig"
finish
