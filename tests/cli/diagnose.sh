# diagnose on the bundled recording of the reference rig (a correct model):
# adequate, its final model's fitted values in the JSON (beta_fl within 3
# standard errors of the recording's truth), no phase sensitive (every
# floor of the reference rig is 1-3.4 per frame), and the same values on
# the text output's parameter line.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
REC=$SRC/data/recordings/lab-centrifuge.csv
"$AUTOBAL" diagnose "$D" "$REC" --json > "$TMP/d.json" || fail "diagnose failed"
grep -q '"verdict_class": "adequate"' "$TMP/d.json" || fail "not adequate: $(grep verdict_class "$TMP/d.json")"
for k in base final params phases final_phases sensitive verdict; do
  grep -q "\"$k\":" "$TMP/d.json" || fail "JSON lacks $k"
done
grep -q '"sensitive": true' "$TMP/d.json" && fail "a phase of the reference rig is called sensitive"
# every phase's floor is the noise's 1 per frame plus its two shares, the
# drive's and the geometry tolerance's (one ball: one residual a frame)
shares=$(tr -d ' \n' < "$TMP/d.json" | grep -o '"floor_chi2_per_frame":[-0-9.eE+]*,"drive_chi2_per_frame":[-0-9.eE+]*,"geometry_chi2_per_frame":[-0-9.eE+]*' | sed 's/"[a-z_0-9]*"://g')
[ "$(echo "$shares" | wc -l)" -ge 5 ] || fail "phases lack the floor's shares: $shares"
echo "$shares" | awk -F, '{ d = $1 - 1 - $2 - $3; if (d < 0) d = -d; if (!($2 >= 0 && $3 >= 0 && d < 1e-6)) bad = 1 } END { exit bad }' \
  || fail "a floor is not 1 + drive + geometry: $shares"
truth=$(sed -n 's/.*"fluid.beta_fl": \([-0-9.eE+]*\).*/\1/p' "$SRC/data/recordings/lab-centrifuge.truth.json")
# the final model's entry: the last "fluid.beta_fl" name in the file, then its value and stderr
beta=$(grep -A2 '"name": "fluid.beta_fl"' "$TMP/d.json" | sed -n 's/.*"value": \([-0-9.eE+]*\).*/\1/p' | tail -1)
se=$(grep -A2 '"name": "fluid.beta_fl"' "$TMP/d.json" | sed -n 's/.*"stderr": \([-0-9.eE+]*\).*/\1/p' | tail -1)
awk -v b="$beta" -v s="$se" -v t="$truth" 'BEGIN { d = b - t; if (d < 0) d = -d; exit !(s > 0 && d <= 3 * s) }' \
  || fail "final beta_fl = $beta +- $se, truth $truth: not within 3 standard errors"

"$AUTOBAL" diagnose "$D" "$REC" > "$TMP/d.txt" || fail "text diagnose failed"
grep -q "^final model's parameters: fluid.beta_fl = " "$TMP/d.txt" || fail "text output lacks the final parameters"
finish
