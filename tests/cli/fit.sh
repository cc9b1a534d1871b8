# fit recovers beta_fl from a synthetic recording started 30 % off, prints
# every documented JSON key, writes a self-contained report, and names file
# and line for every bad recording and the key for a bad --params.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
REC=$TMP/rec.csv
"$AUTOBAL" record "$D" --out "$REC" --truth "$TMP/truth.json" --seed 5 || fail "record failed"

"$AUTOBAL" fit "$D" "$REC" --set fluid.beta_fl=504e-6 --set friction.mu=1.95e-4 --json \
  --report "$TMP/report" > "$TMP/fit.json" || fail "fit failed"
for k in params correlation cost_initial cost_final rms_speed_rad_s rms_angle_rad n_frames \
  n_residuals balls rms_psi_rad iterations converged wall_time_s sigma_psi_rad n_simulations cvodes_time_s stages; do
  grep -q "\"$k\":" "$TMP/fit.json" || fail "JSON lacks $k"
done
for k in name value stderr initial; do
  [[ $(grep -c "\"$k\":" "$TMP/fit.json") -eq 2 ]] || fail "JSON params lack $k for both parameters"
done
grep -q '"converged": true' "$TMP/fit.json" || fail "fit did not converge"
# value of the entry named fluid.beta_fl: the line after its name
beta=$(grep -A1 '"name": "fluid.beta_fl"' "$TMP/fit.json" | sed -n 's/.*"value": \([-0-9.eE+]*\).*/\1/p')
initial=$(grep -A3 '"name": "fluid.beta_fl"' "$TMP/fit.json" | sed -n 's/.*"initial": \([-0-9.eE+]*\).*/\1/p')
awk -v b="$beta" 'BEGIN { exit !(b > 0.95 * 720e-6 && b < 1.05 * 720e-6) }' \
  || fail "fitted beta_fl = '$beta', expected 720e-6 within 5 %"
awk -v b="$initial" 'BEGIN { exit !(b == 504e-6) }' || fail "initial beta_fl = '$initial', expected 504e-6"
frames=$(sed -n 's/.*"n_frames": \([0-9]*\).*/\1/p' "$TMP/fit.json" | head -1) # the first: the whole fit's (then each ball's)
[[ $frames -eq 626 ]] || fail "n_frames = $frames, expected 626 (25 s at 25 fps, no dropout)"

H=$TMP/report/index.html
[[ -s $H ]] || fail "no report $H"
grep -q '<svg' "$H" || fail "report has no inline SVG"
[[ $(grep -c '<svg' "$H") -ge 3 ]] || fail "report has fewer than 3 figures"
if grep -Eq 'https?://' "$H"; then fail "report refers to a URL: $(grep -Eo '.{30}https?://.{30}' "$H" | head -1)"; fi
if grep -Eiq '(src|href)=' "$H"; then fail "report loads something: $(grep -Eio '(src|href)=.{40}' "$H" | head -1)"; fi
grep -q 'fluid.beta_fl' "$H" || fail "report does not name fluid.beta_fl"
ls "$TMP/report" | grep -q '\.tmp\.' && fail "report left a temporary file"

# Text output: a table with the parameters and their start values.
"$AUTOBAL" fit "$D" "$REC" --params fluid.beta_fl --starts 1 --threads 1 > "$TMP/fit.txt" || fail "text fit failed"
grep -q 'fluid.beta_fl' "$TMP/fit.txt" || fail "text output lacks the parameter: $(cat "$TMP/fit.txt")"
grep -q 'cost' "$TMP/fit.txt" || fail "text output lacks the costs"
grep -q 'friction.mu' "$TMP/fit.txt" && fail "--params fluid.beta_fl also fitted friction.mu"

# --end: the first 12 s only, said in the JSON; beta_fl still within 5 % (the
# JSON's params say resolved and not at a bound).
"$AUTOBAL" fit "$D" "$REC" --end 12 --starts 1 --threads 1 --json > "$TMP/end.json" || fail "fit --end failed"
grep -q '"end_s": 12,' "$TMP/end.json" || fail "fit --end JSON lacks end_s 12"
grep -q '"resolved": true' "$TMP/end.json" || fail "fit JSON lacks resolved"
grep -q '"at_bound": false' "$TMP/end.json" || fail "fit JSON lacks at_bound"
beta=$(grep -A1 '"name": "fluid.beta_fl"' "$TMP/end.json" | sed -n 's/.*"value": \([-0-9.eE+]*\).*/\1/p')
awk -v b="$beta" 'BEGIN { exit !(b > 0.95 * 720e-6 && b < 1.05 * 720e-6) }' \
  || fail "beta_fl on t <= 12 s = '$beta', expected 720e-6 within 5 %"
expect_error end-negative "--end must be positive" -- "$AUTOBAL" fit "$D" "$REC" --end -3
expect_error end-too-short "leaves less than 1 s" -- "$AUTOBAL" fit "$D" "$REC" --end 0.5

# Every bad recording: non-zero exit, message names the file and a line.
for f in "$SRC"/tests/data/bad-recordings/*.csv; do
  name=$(basename "$f")
  err=$("$AUTOBAL" fit "$D" "$f" 2>&1 >/dev/null); rc=$?
  if [[ $rc -eq 0 ]]; then fail "$name: exit 0"; continue; fi
  [[ $err =~ $name:[0-9]+: ]] || fail "$name: message lacks '$name:<line>:': $err"
  echo "ok: $name (exit $rc): $err"
done

# A missing recording is bad input (1); a bad --params names the key.
"$AUTOBAL" fit "$D" "$TMP/no-such-recording.csv" 2>"$TMP/err"; rc=$?
[[ $rc -eq 1 ]] || fail "missing recording: exit $rc, expected 1"
grep -q 'no-such-recording.csv' "$TMP/err" || fail "missing recording: $(cat "$TMP/err")"
expect_error unknown-param "friction.muu" -- "$AUTOBAL" fit "$D" "$REC" --params fluid.beta_fl,friction.muu
expect_error text-param "drag.law" -- "$AUTOBAL" fit "$D" "$REC" --params drag.law
expect_error bad-loss "--loss" -- "$AUTOBAL" fit "$D" "$REC" --loss square
expect_error speed-without-column "ball_speed_rad_s" -- "$AUTOBAL" fit "$D" "$REC" --speed
expect_error one-argument "DESIGN and REC.csv" -- "$AUTOBAL" fit "$D"

"$AUTOBAL" fit --help > "$TMP/help" || fail "fit --help"
grep -q 'usage: autobal fit' "$TMP/help" || fail "fit --help lacks usage"
for w in --params --set --speed --loss --starts --end --threads --json --report psi; do
  grep -q -- "$w" "$TMP/help" || fail "fit --help does not mention $w"
done
finish
