# fit uses every ball: the bundled two-ball recording (data/recordings/
# two-ball-spindle.csv, made by autobal record, truth beside it) fitted from
# 30 % off; beta_fl within 1 % and mu within 5 % of the truth, one entry a
# ball in the JSON, a residual a ball and frame, every ball in the report.
# (Not "within 2 standard errors": on this recording beta_fl is 0.25 % off,
# 5.8 of its standard errors; ball 0 alone gives the same value at 1.2 of
# its own, 4.6 times larger. The drive bootstrap, linear, underrates how
# the rotor angle's noise moves the moment the two balls part; see README.)
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/two-ball-spindle.yaml
REC=$SRC/data/recordings/two-ball-spindle.csv
grep -q '"fluid.beta_fl": 0.0015,' "$SRC/data/recordings/two-ball-spindle.truth.json" || fail "truth file changed"

"$AUTOBAL" fit "$D" "$REC" --set fluid.beta_fl=1.05e-3 --set friction.mu=1.95e-4 --json \
  --report "$TMP/report" > "$TMP/fit.json" || fail "fit failed"
python3 - "$TMP/fit.json" <<'PY' || fail "JSON: see above"
import json, sys
d = json.load(open(sys.argv[1]))
truth = {"fluid.beta_fl": 1.5e-3, "friction.mu": 1.5e-4}
ok = True
tolerance = {"fluid.beta_fl": 0.01, "friction.mu": 0.05}
for p in d["params"]:
    off = (p["value"] - truth[p["name"]]) / p["stderr"]
    print("%s = %.6g +- %.2g (%+.2f se)" % (p["name"], p["value"], p["stderr"], off))
    ok &= abs(p["value"] / truth[p["name"]] - 1) < tolerance[p["name"]]
balls = d["balls"]
print("balls:", balls)
ok &= len(balls) == 2 and all(b["n_frames"] == 626 for b in balls)
ok &= all(abs(b["sigma_psi_rad"] / 0.004 - 1) < 0.3 and b["rms_psi_rad"] < 1.3 * b["sigma_psi_rad"] for b in balls)
ok &= d["n_residuals"] == 2 * 626 and d["n_frames"] == 626 and d["converged"]
sys.exit(0 if ok else 1)
PY
H=$TMP/report/index.html
grep -q 'ball 1, measured' "$H" || fail "report does not draw ball 1"
grep -q 'RMS psi, ball 1' "$H" || fail "report has no RMS of ball 1"

# A design with fewer balls than the recording is refused, naming the key.
expect_exit "one-ball design" 1 "has 2 balls, the design 1" "ball.count 2" -- \
  "$AUTOBAL" fit "$D" "$REC" --set ball.count=1
finish
