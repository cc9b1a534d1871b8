# render and track from the command line: a video of the reference rig is
# tracked to within 0.005 rad RMS of its truth (0.01 with blur and noise),
# the JSON summaries carry their keys, debug PNGs are PNGs, a ball under an
# occluder is nan and never wrong, every bad video gives a clear error naming
# the file (and frame), a failed run leaves an existing output untouched.
source "$(dirname "$0")/lib.bash"
D=$SRC/designs/lab-centrifuge.yaml
BAD=$SRC/tests/data/bad-videos
FAST=(--set drive.accel_rad_s2=20 --set drive.end_s=6) # 70 rad/s at 3.5 s

# rms_error TRUTH REC COLUMN [MAXNAN]: RMS of the wrapped difference, over the
# frames the tracker found; fails when more than MAXNAN (default 0) are nan.
rms_error() {
  paste -d, <(grep -v '^#' "$1" | tail -n +2) <(grep -v '^#' "$2" | tail -n +2) |
    awk -F, -v c="$3" -v maxnan="${4:-0}" -v n_cols="$(grep -v '^#' "$1" | head -1 | awk -F, '{print NF}')" '
      { truth = $c; got = $(c + n_cols)
        if (got == "nan") { nan++; next }
        d = got - truth; d -= 2 * 3.141592653589793 * int(d / (2 * 3.141592653589793) + (d > 0 ? 0.5 : -0.5))
        ss += d * d; n++ }
      END { if (nan > maxnan || n == 0) { print "nan:" nan; exit 1 } printf "%.6f\n", sqrt(ss / n) }'
}

"$AUTOBAL" render --help | grep -q -- '--occluder' || fail "render --help lacks --occluder"
"$AUTOBAL" track --help | grep -q -- '--debug-frames' || fail "track --help lacks --debug-frames"
"$AUTOBAL" --help | grep -q 'render' || fail "autobal --help lacks render"

# Sharp video: keys, accuracy, debug frames.
V=$TMP/ref.mkv
"$AUTOBAL" render "$D" "${FAST[@]}" --size 320x320 --out "$V" --json > "$TMP/render.json" || fail "render failed"
for k in frames fps width height balls exposure_s subframes video truth wall_time_s; do
  grep -q "\"$k\":" "$TMP/render.json" || fail "render JSON lacks $k"
done
[[ -s $TMP/ref.truth.csv ]] || fail "render wrote no truth beside the video"
grep -q '"frames": 151' "$TMP/render.json" || fail "expected 151 frames (6 s at 25 fps)"
"$AUTOBAL" track "$V" --out "$TMP/ref.csv" --json --debug-frames "$TMP/dbg" > "$TMP/track.json" || fail "track failed"
for k in frames fps center_px rim_radius_px race_radius_px marker_radius_px ball_diameter_px \
  rotor_not_found ball_not_found wall_time_s realtime_factor debug_frames_written; do
  grep -q "\"$k\":" "$TMP/track.json" || fail "track JSON lacks $k"
done
for k in fps source center_px race_radius_px marker_radius_px made_by; do
  grep -q "^# $k: " "$TMP/ref.csv" || fail "recording metadata lacks $k"
done
for col in 2 3; do
  e=$(rms_error "$TMP/ref.truth.csv" "$TMP/ref.csv" $col) || fail "column $col: frames lost ($e)"
  awk -v e="$e" 'BEGIN { exit !(e < 0.005) }' || fail "sharp video, column $col: RMS $e rad >= 0.005"
  echo "ok: sharp, column $col: RMS $e rad"
done
n_png=$(ls "$TMP/dbg"/*.png 2>/dev/null | wc -l)
[[ $n_png -ge 4 ]] || fail "expected >= 4 debug PNGs, got $n_png"
head -c 8 "$(ls "$TMP"/dbg/*.png | head -1)" | od -An -c | grep -q 'P   N   G' || fail "debug frame is not a PNG"
# A region of interest and a given centre: the same angles, whole-frame coordinates.
"$AUTOBAL" track "$V" --out "$TMP/roi.csv" --roi 10,10,300,300 --center 160,160 --json > "$TMP/roi.json" \
  || fail "track with --roi failed"
grep -A1 '"center_px"' "$TMP/roi.json" | grep -q ' 16[01]\.' || fail "--roi: centre not in whole-frame pixels"
e=$(rms_error "$TMP/ref.truth.csv" "$TMP/roi.csv" 3) && awk -v e="$e" 'BEGIN { exit !(e < 0.005) }' \
  || fail "--roi: ball RMS $e"
# The recording is one that fit reads.
"$AUTOBAL" fit "$D" "$TMP/ref.csv" "${FAST[@]}" --params fluid.beta_fl --starts 1 --threads 1 > /dev/null \
  || fail "fit cannot read the tracked recording"

# Blur and noise.
"$AUTOBAL" render "$D" "${FAST[@]}" --size 320x320 --blur --noise 4 --out "$TMP/blur.mkv" > /dev/null || fail "blurred render failed"
"$AUTOBAL" track "$TMP/blur.mkv" --out "$TMP/blur.csv" > /dev/null || fail "track of the blurred video failed"
for col in 2 3; do
  e=$(rms_error "$TMP/blur.truth.csv" "$TMP/blur.csv" $col) || fail "blur, column $col: frames lost ($e)"
  awk -v e="$e" 'BEGIN { exit !(e < 0.01) }' || fail "blurred video, column $col: RMS $e rad >= 0.01"
  echo "ok: blur + noise, column $col: RMS $e rad"
done

# H.264 where asked (Debian's libavcodec has libx264).
"$AUTOBAL" render "$D" "${FAST[@]}" --size 320x320 --codec h264 --out "$TMP/h264.mp4" > /dev/null || fail "h264 render failed"
"$AUTOBAL" track "$TMP/h264.mp4" --out "$TMP/h264.csv" --json | grep -q '"codec": "h264"' || fail "mp4 not tracked as h264"
e=$(rms_error "$TMP/h264.truth.csv" "$TMP/h264.csv" 3) && awk -v e="$e" 'BEGIN { exit !(e < 0.005) }' \
  || fail "h264 ball RMS $e"

# Occluder: nan where the ball is under the bar, right where it is found.
"$AUTOBAL" render "$D" "${FAST[@]}" --size 320x320 --occluder 100 --out "$TMP/occ.mkv" > /dev/null || fail "occluder render failed"
"$AUTOBAL" track "$TMP/occ.mkv" --out "$TMP/occ.csv" > /dev/null || fail "track with occluder failed"
n_nan=$(grep -v '^#' "$TMP/occ.csv" | awk -F, '$3 == "nan"' | wc -l)
[[ $n_nan -ge 5 ]] || fail "occluder: only $n_nan nan frames"
e=$(rms_error "$TMP/occ.truth.csv" "$TMP/occ.csv" 3 1000) && awk -v e="$e" 'BEGIN { exit !(e < 0.005) }' \
  || fail "occluder: found frames RMS $e"
echo "ok: occluder: $n_nan frames nan, the others RMS $e rad"

# Bad input: clear errors naming the file (and frame), exit 1.
expect_error empty "empty.mkv" "empty" -- "$AUTOBAL" track "$BAD/empty.mkv" --out "$TMP/x.csv"
expect_error not-a-video "not-a-video.mkv" "not a video" -- "$AUTOBAL" track "$BAD/not-a-video.mkv" --out "$TMP/x.csv"
expect_error no-circle "square-no-circle.mkv" "frame 0" "no rotor disc" -- \
  "$AUTOBAL" track "$BAD/square-no-circle.mkv" --out "$TMP/x.csv"
head -c $(($(stat -c %s "$V") / 2)) "$V" > "$TMP/cut.mkv"
expect_error truncated "cut.mkv" "truncated" "frame" -- "$AUTOBAL" track "$TMP/cut.mkv" --out "$TMP/x.csv"
expect_error wrong-balls "ref.mkv" "frame 0: 1 ball" "--balls 2" -- "$AUTOBAL" track "$V" --out "$TMP/x.csv" --balls 2
expect_error missing "no-such.mkv" -- "$AUTOBAL" track "$TMP/no-such.mkv" --out "$TMP/x.csv"
[[ -e $TMP/x.csv ]] && fail "a failed track wrote its output"
expect_error bad-codec "--codec" -- "$AUTOBAL" render "$D" --out "$TMP/x.mkv" --codec vp9
expect_error odd-size "--size" -- "$AUTOBAL" render "$D" --out "$TMP/x.mkv" --size 161x160
expect_error long-exposure "--exposure" -- "$AUTOBAL" render "$D" --out "$TMP/x.mkv" --exposure 0.05
expect_error ffv1-in-mp4 "x.mp4" "mp4 container cannot hold ffv1" -- "$AUTOBAL" render "$D" --out "$TMP/x.mp4" --size 160x160
expect_error bad-set "drive.end_ss" -- "$AUTOBAL" render "$D" --out "$TMP/x.mkv" --set drive.end_ss=3
# A failed render leaves an existing video as it was.
cp "$V" "$TMP/keep.mkv"
"$AUTOBAL" render "$D" --out "$TMP/keep.mkv" --set ball.races=2 --set ball.count=2 2> /dev/null && fail "two races rendered"
cmp -s "$V" "$TMP/keep.mkv" || fail "a failed render changed the existing video"
ls -a "$TMP" | grep -q '^\.keep\.mkv\.' && fail "a failed render left a temporary"
finish
