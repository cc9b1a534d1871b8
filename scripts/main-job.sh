#!/usr/bin/env bash
# main-job.sh -- set up, build, and run the main job on the bundled design and
# recording: diagnose data/recordings/lab-centrifuge.csv against
# designs/lab-centrifuge.yaml (fit, locate the mismatch, try every missing
# effect) and write the report to out/diagnosis/index.html, with the fit's
# own report, the reference run-up and the Table 1 comparison beside it.
# Second path (scripts/video-job.sh): render a video of the reference rig,
# track it, fit the tracked angles, compare with the truth: out/video/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
D=designs/lab-centrifuge.yaml
R=data/recordings/lab-centrifuge.csv
./build/autobal diagnose "$D" "$R" --report out/diagnosis --json > out/diagnosis.json
./build/autobal fit "$D" "$R" --report out/fit --json > out/fit.json
./build/autobal simulate "$D" --out out/run.csv --plot out/run.svg --json > out/summary.json
./build/autobal drag-compare "$D" --plot out/drag-compare.svg > out/table1.txt
sed -n 's/.*"verdict": "\(.*\)",*/\1/p' out/diagnosis.json
bash scripts/video-job.sh
echo "main job: wrote out/diagnosis/index.html (diagnosis), out/fit/index.html (fit), out/run.svg, out/table1.txt,"
echo "  out/video/summary.txt (video -> tracked angles -> fit, against the truth)"
