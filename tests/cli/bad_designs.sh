# Each bad design gives a non-zero exit and names file, line and key.
source "$(dirname "$0")/lib.bash"
B=$SRC/tests/data/bad-designs
line_of() { grep -n "$2" "$1" | head -1 | cut -d: -f1; }
expect_error unknown-key "unknown-key.yaml:$(line_of $B/unknown-key.yaml 'viscosity:')" "fluid.viscosity" -- \
  "$AUTOBAL" simulate "$B/unknown-key.yaml"
expect_error bad-type "bad-type.yaml:" "rotor.mass_kg" -- "$AUTOBAL" simulate "$B/bad-type.yaml"
expect_error fluid-denser-than-ball "fluid-denser-than-ball.yaml:" "fluid.density_kg_m3" -- \
  "$AUTOBAL" simulate "$B/fluid-denser-than-ball.yaml"
expect_error negative-mass "negative-mass.yaml:" "mass" -- "$AUTOBAL" simulate "$B/negative-mass.yaml"
expect_error missing-key "missing-key.yaml:" "missing" -- "$AUTOBAL" simulate "$B/missing-key.yaml"
expect_error missing-file "no-such-design.yaml" "No such file" -- "$AUTOBAL" simulate "$TMP/no-such-design.yaml"
expect_error bad-set "--set fluid.density_kg_m3=8000" "fluid.density_kg_m3" -- \
  "$AUTOBAL" simulate "$SRC/designs/lab-centrifuge.yaml" --set fluid.density_kg_m3=8000
expect_error unknown-set-key "drag.lw" -- "$AUTOBAL" simulate "$SRC/designs/lab-centrifuge.yaml" --set drag.lw=wall
# A failed run leaves an existing output untouched.
echo "precious" > "$TMP/out.csv"
"$AUTOBAL" simulate "$B/bad-type.yaml" --out "$TMP/out.csv" 2>/dev/null
[[ $(cat "$TMP/out.csv") == precious ]] || fail "failed run overwrote its output"
finish
