#!/usr/bin/env bash
# video-job.sh -- the main job's second path: film the reference rig
# (autobal render: 25 s run-up, 25 fps, 320x320, 4 ms motion blur, sensor
# noise 3 grey levels), track the video (autobal track), fit beta_fl and mu
# from the tracked angles (autobal fit), and compare everything with the
# truth the renderer wrote. Output in out/video/: run.mkv, run.truth.csv,
# tracked.csv, frames/*.png (annotated), fit/index.html, summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
A=./build/autobal
D=designs/lab-centrifuge.yaml
O=out/video
mkdir -p "$O"
rm -rf "$O/frames"
$A render "$D" --out "$O/run.mkv" --size 320x320 --blur --noise 3 --json > "$O/render.json"
$A track "$O/run.mkv" --out "$O/tracked.csv" --debug-frames "$O/frames" --json > "$O/track.json"
$A fit "$D" "$O/tracked.csv" --set fluid.beta_fl=504e-6 --set friction.mu=1.95e-4 \
  --report "$O/fit" --json > "$O/fit.json"

# RMS of tracked minus true angle (wrapped), column 2 = rotor, 3 = ball.
rms() {
  paste -d, <(grep -v '^#' "$O/run.truth.csv" | tail -n +2) <(grep -v '^#' "$O/tracked.csv" | tail -n +2) |
    awk -F, -v c="$1" '{ g = $(c + 3); if (g == "nan") { lost++; next }
      d = g - $c; d -= 6.283185307179586 * int(d / 6.283185307179586 + (d > 0 ? 0.5 : -0.5)); ss += d * d; n++ }
      END { printf "%.5f rad RMS over %d frames, %d not found", sqrt(ss / n), n, lost + 0 }'
}
value() { grep -A"$2" "\"name\": \"$1\"" "$O/fit.json" | sed -n "s/.*\"$3\": \([-0-9.eE+]*\).*/\1/p"; }
speed=$(sed -n 's/.*"realtime_factor": \([0-9.]*\).*/\1/p' "$O/track.json")
{
  echo "render -> track -> fit on $D (truth: $O/run.truth.csv)"
  echo "  rotor marker: $(rms 2)"
  echo "  ball:         $(rms 3)"
  echo "  tracking: ${speed}x real time by the wall clock (320x320 FFV1, decoder threads: FFmpeg's choice)"
  for p in fluid.beta_fl:720e-6 friction.mu:1.5e-4; do
    k=${p%%:*} t=${p#*:} v=$(value "${p%%:*}" 1 value) s=$(value "${p%%:*}" 2 stderr)
    awk -v k="$k" -v v="$v" -v s="$s" -v t="$t" \
      'BEGIN { printf "  %-14s fitted %.6g +- %.3g, truth %g: %+.2f standard errors\n", k, v, s, t, (v - t) / s }'
  done
} | tee "$O/summary.txt"
