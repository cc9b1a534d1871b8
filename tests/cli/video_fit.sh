# The whole chain against a known truth: a 25 s run-up of the reference rig
# filmed at 25 fps (320x320, sensor noise 3 grey levels), tracked, and fitted
# from 30 % off: beta_fl within 2 standard errors of the design's 720e-6.
# (About 12 s: render 4 s, track 2 s, fit 5 s.)
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
"$AUTOBAL" render "$D" --size 320x320 --noise 3 --out "$TMP/run.mkv" > /dev/null || fail "render failed"
"$AUTOBAL" track "$TMP/run.mkv" --out "$TMP/run.csv" > /dev/null || fail "track failed"
"$AUTOBAL" fit "$D" "$TMP/run.csv" --set fluid.beta_fl=504e-6 --set friction.mu=1.95e-4 --json \
  > "$TMP/fit.json" || fail "fit failed"
grep -q '"converged": true' "$TMP/fit.json" || fail "fit did not converge"
beta=$(grep -A1 '"name": "fluid.beta_fl"' "$TMP/fit.json" | sed -n 's/.*"value": \([-0-9.eE+]*\).*/\1/p')
se=$(grep -A2 '"name": "fluid.beta_fl"' "$TMP/fit.json" | sed -n 's/.*"stderr": \([-0-9.eE+]*\).*/\1/p')
awk -v b="$beta" -v s="$se" 'BEGIN { z = (b - 720e-6) / s; printf "beta_fl = %.6e +- %.2e: %.2f standard errors from the truth\n", b, s, z; exit !(z > -2 && z < 2 && s > 0) }' \
  || fail "beta_fl = $beta +- $se is not within 2 standard errors of 720e-6"
finish
