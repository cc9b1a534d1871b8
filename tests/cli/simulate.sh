# simulate writes a CSV with the documented columns, an SVG, and a JSON
# summary with the keys other tools read.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
"$AUTOBAL" simulate "$D" --out "$TMP/run.csv" --plot "$TMP/run.svg" --json > "$TMP/run.json" || fail "simulate failed"
head -1 "$TMP/run.csv" | grep -q '^t_s,rotor_angle_rad,rotor_speed_rad_s,ball_angle_rad,ball_speed_rad_s,fluid_speed_rad_s,psi_rad,x_m,y_m,amplitude_m,re,cd,normal_force_n$' \
  || fail "CSV header: $(head -1 "$TMP/run.csv")"
rows=$(($(wc -l < "$TMP/run.csv") - 1))
[[ $rows -eq 2501 ]] || fail "CSV has $rows rows, expected 2501 (25 s at 0.01 s)"
grep -q '^<svg' "$TMP/run.svg" || fail "plot is not SVG"
for k in sync_delay_s peak_amplitude_m residual_amplitude_m positioning_error_rad steps rhs_evals wall_time_s; do
  grep -q "\"$k\":" "$TMP/run.json" || fail "JSON lacks $k"
done
# The reference rig synchronises (Delta t between 5 and 8 s with the wall law).
dt=$(sed -n 's/.*"sync_delay_s": \([0-9.]*\).*/\1/p' "$TMP/run.json")
awk -v d="$dt" 'BEGIN { exit !(d > 5 && d < 8) }' || fail "sync_delay_s = $dt"
"$AUTOBAL" simulate --help | grep -q "usage: autobal simulate" || fail "simulate --help"
"$AUTOBAL" record "$D" --out "$TMP/rec.csv" --truth "$TMP/truth.json" --seed 3 --dropout 0.05 || fail "record failed"
head -1 "$TMP/rec.csv" | grep -q '^# abb-recording v1' || fail "recording header"
grep -q '"fluid.beta_fl": 0.00072' "$TMP/truth.json" || fail "truth lacks beta_fl"
frames=$(grep -vc '^#' "$TMP/rec.csv")
[[ $frames -gt 560 && $frames -lt 640 ]] || fail "5 % dropout of 626 frames left $frames lines"
# "-" writes the CSV to standard output; a device is never replaced by a file.
"$AUTOBAL" simulate "$D" --out - | head -1 | grep -q '^t_s,rotor_angle_rad' || fail "--out - did not print the CSV"
"$AUTOBAL" simulate "$D" --plot /dev/null 2>/dev/null && fail "--plot /dev/null replaced a device"
[[ -c /dev/null ]] || fail "/dev/null is no longer a device"
# --set drag.table=FILE is read by the design store as the key is set: the
# table law then runs (the stand-in table of the wall law gives the wall
# law's delay to 1 %), and a missing table file is named with the --set.
"$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$(cd "$SRC" && pwd)/data/drag/wall-standin.csv" --json \
  > "$TMP/table.json" || fail "simulate with --set drag.table failed"
dt_table=$(sed -n 's/.*"sync_delay_s": \([0-9.]*\).*/\1/p' "$TMP/table.json")
awk -v a="$dt" -v b="$dt_table" 'BEGIN { r = b / a - 1; exit !(r < 0.01 && r > -0.01) }' \
  || fail "table law delay $dt_table s against the wall law's $dt s"
expect_error missing-drag-table "--set drag.table=" "no-such-table.csv" -- \
  "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$TMP/no-such-table.csv" --json
finish
