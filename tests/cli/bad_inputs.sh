# bad_inputs.sh -- issue 12: every odd or hostile input and output fault named
# there, with its regression file in tests/data/bad/ (ok-* files must be
# accepted) and the exit status and message it must give. All fast (< 10 s).
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
B=$SRC/tests/data/bad
REC=$SRC/data/recordings/lab-centrifuge.csv

# ---- recordings (read before any fit runs) ----
expect_exit "time gap" 1 "rec-time-gap.csv:14: t_s jumps from 0.4 to 5000 s" -- "$AUTOBAL" fit "$D" "$B/rec-time-gap.csv"
expect_exit "time span 3e8" 1 "rec-time-span.csv:14:" "more than any run-up" -- "$AUTOBAL" fit "$D" "$B/rec-time-span.csv"
expect_exit "time 1e308" 1 "rec-time-huge.csv:14:" "more than any run-up" -- "$AUTOBAL" fit "$D" "$B/rec-time-huge.csv"
expect_exit "all angles nan" 1 "rec-all-nan.csv: no frame has a rotor angle" -- "$AUTOBAL" fit "$D" "$B/rec-all-nan.csv"
expect_exit "ball never seen" 1 "rec-ball-never-seen.csv: no frame has both rotor_angle_rad and ball_angle_rad" -- "$AUTOBAL" diagnose "$D" "$B/rec-ball-never-seen.csv"
expect_exit "density metadata out of range" 1 "rec-bad-density-meta.csv:3: metadata 'fluid_density_kg_m3'" "physical range" -- "$AUTOBAL" fit "$D" "$B/rec-bad-density-meta.csv"
expect_exit "density metadata text" 1 "rec-text-density-meta.csv:3: metadata 'fluid_density_kg_m3': 'oil' is not a positive number" -- "$AUTOBAL" fit "$D" "$B/rec-text-density-meta.csv"
expect_exit "metadata fluid denser than the ball" 1 "rec-denser-than-ball.csv:3: metadata 'fluid_density_kg_m3: 9000' does not fit the design" "not below the ball density" -- "$AUTOBAL" diagnose "$D" "$B/rec-denser-than-ball.csv"
expect_exit "--set wins over the metadata" 1 "solver.max_steps = 10" -- "$AUTOBAL" fit "$D" "$B/rec-denser-than-ball.csv" --set fluid.density_kg_m3=760 --set solver.max_steps=10
expect_exit "hex number" 1 "rec-hex-number.csv:8: column 't_s': '0x1p-2' is not a number" -- "$AUTOBAL" fit "$D" "$B/rec-hex-number.csv"
expect_exit "decimal comma" 1 "rec-decimal-comma.csv:3:" "decimal point, not a comma" -- "$AUTOBAL" fit "$D" "$B/rec-decimal-comma.csv"
expect_exit "ball numbers with a gap" 1 "rec-ball-gap.csv:2: header has ball2_angle_rad but lacks the column 'ball1_angle_rad'" -- "$AUTOBAL" fit "$D" "$B/rec-ball-gap.csv"
expect_exit "ball0 column" 1 "rec-ball0-numbered.csv:2: column 'ball0_angle_rad'" -- "$AUTOBAL" fit "$D" "$B/rec-ball0-numbered.csv"
expect_exit "speed without its ball" 1 "rec-speed-without-ball.csv:2: column 'ball1_speed_rad_s' without 'ball1_angle_rad'" -- "$AUTOBAL" fit "$D" "$B/rec-speed-without-ball.csv"
expect_exit "camera names without a map" 1 "rec-camera-names.csv:2: unknown column 'time'" "column map" -- "$AUTOBAL" fit "$D" "$B/rec-camera-names.csv"
expect_exit "column map to an unknown name" 1 "column map 'time=clock': 'clock' is not a recording column" -- "$AUTOBAL" fit "$D" "$B/rec-camera-names.csv" --columns time=clock
expect_exit "column map from a missing name" 1 "rec-camera-names.csv:2: column map 'stamp=t_s': the header has no column 'stamp'" -- "$AUTOBAL" diagnose "$D" "$B/rec-camera-names.csv" --columns stamp=t_s,time=note_time,disc=rotor_angle_rad,marble=ball_angle_rad
# The map reads the file (it then reaches the solver, whose reason is carried into the message).
expect_exit "column map, then CVODES's reason through Ceres" 1 "fit on t <= 0.76 s failed" "solver.max_steps = 10" -- \
  "$AUTOBAL" fit "$D" "$B/rec-camera-names.csv" --columns time=t_s,disc=rotor_angle_rad,marble=ball_angle_rad --set solver.max_steps=10
for f in ok-rec-cr-only ok-rec-semicolon-crlf ok-rec-tab; do
  expect_exit "$f is read (reaches the solver)" 1 "solver.max_steps = 10" -- "$AUTOBAL" fit "$D" "$B/$f.csv" --set solver.max_steps=10
done
# Every ball is fitted: a design with fewer balls than the recording is refused.
expect_exit "ok-rec-two-balls is read (reaches the solver)" 1 "solver.max_steps = 10" -- \
  "$AUTOBAL" fit "$D" "$B/ok-rec-two-balls.csv" --set ball.count=2 --set solver.max_steps=10
expect_exit "two balls against a one-ball design" 1 "ok-rec-two-balls.csv has 2 balls, the design 1: ball 1 has no model" -- \
  "$AUTOBAL" fit "$D" "$B/ok-rec-two-balls.csv"

# ---- drag tables ----
expect_exit "drag header junk" 1 "drag-header-junk.csv:1: drag table: expected the header 're,cd', found 're,cdXYZ junk'" -- \
  "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/drag-header-junk.csv"
expect_exit "drag NUL byte" 1 "drag-nul.csv:2: NUL byte" -- "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/drag-nul.csv"
expect_exit "drag one row" 1 "drag-one-row.csv: drag table: needs at least two rows" -- "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/drag-one-row.csv"
expect_exit "drag hex" 1 "drag-hex.csv:16: drag table: re: '0x1p10' is not a number" -- "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/drag-hex.csv"
expect_ok "drag table with a 700-character comment" -- "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/ok-drag-long-comment.csv"
expect_ok "drag table with BOM and CRLF" -- "$AUTOBAL" simulate "$D" --set drag.law=table --set "drag.table=$B/ok-drag-bom-crlf.csv"

# ---- fluid catalogues ----
expect_exit "catalogue Latin-1" 1 "fluids-latin1.csv:3: byte 0xE9 is not UTF-8" -- "$AUTOBAL" sweep "$D" --fluids "$B/fluids-latin1.csv"
expect_exit "catalogue nan" 1 "fluids-nan.csv:2: column 'density_kg_m3': 'nan' is not a number" -- "$AUTOBAL" sweep "$D" --fluids "$B/fluids-nan.csv"
expect_exit "catalogue hex" 1 "fluids-hex.csv:2: column 'density_kg_m3': '0x1p10' is not a number" -- "$AUTOBAL" sweep "$D" --fluids "$B/fluids-hex.csv"
out=$("$AUTOBAL" sweep "$D" --fluids "$B/ok-fluids-bom-underflow.csv" --json --threads 1 2>&1)
[[ $? -eq 0 && $out == *'"vapour"'* ]] && echo "ok: catalogue with BOM, CRLF, density 1e-308 read" || fail "catalogue BOM/underflow: $out"

# ---- designs ----
expect_exit "design Latin-1 byte on line 14" 1 "design-latin1.yaml:14: YAML syntax error" "UTF-8" -- "$AUTOBAL" simulate "$B/design-latin1.yaml"
expect_exit "design !!str number" 1 "design-str-tag.yaml:14: key 'rotor.mass_kg': tagged !!str" -- "$AUTOBAL" simulate "$B/design-str-tag.yaml"
expect_exit "design hex number" 1 "design-hex.yaml:14: key 'rotor.mass_kg': '0x1.7p1' is not a number" -- "$AUTOBAL" simulate "$B/design-hex.yaml"
expect_exit "--set hex number" 1 "'0x10' is not a number" -- "$AUTOBAL" simulate "$D" --set rotor.mass_kg=0x10
expect_ok "design with a quoted number" -- "$AUTOBAL" simulate "$B/ok-design-quoted.yaml"

# ---- standard output: write errors, one stream ----
if [[ -w /dev/full ]]; then
  expect_exit "simulate --out - > /dev/full" 1 "standard output: No space left on device" -- sh -c '"$0" simulate "$1" --out - > /dev/full' "$AUTOBAL" "$D"
  expect_exit "simulate --json > /dev/full" 1 "standard output: No space left on device" -- sh -c '"$0" simulate "$1" --json > /dev/full' "$AUTOBAL" "$D"
  expect_exit "simulate summary > /dev/full" 1 "standard output" -- sh -c '"$0" simulate "$1" > /dev/full' "$AUTOBAL" "$D"
  expect_exit "keys > /dev/full" 1 "standard output" -- sh -c '"$0" keys > /dev/full' "$AUTOBAL"
  head -n 210 "$REC" > "$TMP/short.csv" # the first 8 s: one stage, a fraction of a second
  expect_exit "fit --json > /dev/full" 1 "standard output: No space left on device" -- sh -c '"$0" fit "$1" "$2" --starts 1 --json > /dev/full' "$AUTOBAL" "$D" "$TMP/short.csv"
fi
"$AUTOBAL" simulate "$D" --out - >"$TMP/stdout.csv" 2>"$TMP/stderr.txt"
if head -1 "$TMP/stdout.csv" | grep -q '^t_s,' && ! grep -q synchronised "$TMP/stdout.csv" && grep -q synchronised "$TMP/stderr.txt"; then
  echo "ok: --out - keeps stdout pure CSV, the summary on stderr"
else fail "--out - mixes streams"; fi
expect_exit "--json with --out -" 2 "would mix two streams" -- "$AUTOBAL" simulate "$D" --out - --json
expect_exit "drag-compare --json with --plot -" 2 "would mix two streams" -- "$AUTOBAL" drag-compare "$D" --plot - --json

# ---- out of memory, said plainly ----
expect_exit "huge output grid" 1 "error: out of memory: output grid of" -- env ASAN_OPTIONS=allocator_may_return_null=1 "$AUTOBAL" simulate "$D" --set solver.output_dt_s=1e-6 --set drive.end_s=1e5

# ---- temporaries of killed writes; paired files; report folders ----
sleep 0 & dead=$!; wait $dead
touch "$TMP/.run.csv.$dead.AbCdEf" "$TMP/.run.csv.$$.GhIjKl"
mkdir -p "$TMP/.rep.$dead.XyZ123" && touch "$TMP/.rep.$dead.XyZ123/index.html"
"$AUTOBAL" simulate "$D" --out "$TMP/run.csv" >/dev/null 2>&1
if [[ -f $TMP/run.csv && ! -e $TMP/.run.csv.$dead.AbCdEf && -e $TMP/.run.csv.$$.GhIjKl ]]; then
  echo "ok: a dead owner's temporary is removed, a live one's kept"
else fail "stale temporaries: $(ls -a "$TMP")"; fi
rm -f "$TMP/.run.csv.$$.GhIjKl"
printf 'name,density_kg_m3,viscosity_mm2_s,source\nsilicone 1 cSt,818,1,datasheet\n' > "$TMP/one.csv"
expect_ok "sweep --report" -- "$AUTOBAL" sweep "$D" --fluids "$TMP/one.csv" --threads 1 --report "$TMP/rep"
if [[ -f $TMP/rep/index.html && ! -e $TMP/.rep.$dead.XyZ123 ]] && ! ls -a "$TMP" | grep -q '^\.rep\.'; then
  echo "ok: the report folder appears complete, stale and own temporaries gone"
else fail "report folder: $(ls -a "$TMP" "$TMP/rep")"; fi
expect_ok "sweep --report into the existing folder" -- "$AUTOBAL" sweep "$D" --fluids "$TMP/one.csv" --threads 1 --report "$TMP/rep"
touch "$TMP/plainfile"
start=$(date +%s%N)
expect_exit "report folder that cannot be made, found before the fit" 1 "plainfile" -- "$AUTOBAL" fit "$D" "$REC" --report "$TMP/plainfile/rep"
expect_exit "report folder that is a file" 1 "plainfile: exists and is not a directory" -- "$AUTOBAL" diagnose "$D" "$REC" --report "$TMP/plainfile"
(( ($(date +%s%N) - start) / 1000000 < 1500 )) && echo "ok: refused within 1.5 s" || fail "report folder checked only after the fit"
# A read-only folder (as root, checked as user nobody when setpriv can make one).
mkdir "$TMP/ro" && chmod 555 "$TMP/ro"
as=()
if [[ $(id -u) -eq 0 ]] && command -v setpriv >/dev/null; then
  chmod 755 "$TMP" && as=(setpriv --reuid=65534 --regid=65534 --clear-groups)
fi
if [[ $(id -u) -ne 0 || ${#as[@]} -gt 0 ]]; then
  start=$(date +%s%N)
  expect_exit "read-only report folder" 1 "/ro: Permission denied" -- "${as[@]}" "$AUTOBAL" fit "$D" "$REC" --report "$TMP/ro"
  (( ($(date +%s%N) - start) / 1000000 < 1500 )) && echo "ok: read-only folder refused within 1.5 s" || fail "read-only folder found only after the fit"
  [[ -z $(ls -A "$TMP/ro") ]] && ! ls -a "$TMP" | grep -q '^\.ro\.' && echo "ok: nothing left behind" || fail "read-only folder: leftovers"
fi
expect_exit "record --truth that cannot be written" 1 "nodir/truth.json" -- "$AUTOBAL" record "$D" --out "$TMP/rec.csv" --truth "$TMP/nodir/truth.json"
[[ ! -e $TMP/rec.csv ]] && echo "ok: no recording without its truth" || fail "the recording appeared without its truth"
expect_ok "record --out --truth" -- "$AUTOBAL" record "$D" --out "$TMP/rec.csv" --truth "$TMP/truth.json"
[[ -s $TMP/rec.csv && -s $TMP/truth.json ]] && echo "ok: both files" || fail "record: a file is missing"
finish
