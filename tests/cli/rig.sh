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
finish
