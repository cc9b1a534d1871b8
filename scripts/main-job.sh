#!/usr/bin/env bash
# main-job.sh -- set up, build, and run the main job on the bundled design:
# simulate the reference rig and write its plot, CSV and summary to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
./build/autobal simulate designs/lab-centrifuge.yaml --out out/run.csv --plot out/run.svg --json > out/summary.json
./build/autobal drag-compare designs/lab-centrifuge.yaml --plot out/drag-compare.svg > out/table1.txt
cat out/summary.json out/table1.txt
echo "main job: wrote out/run.csv, out/run.svg, out/summary.json, out/drag-compare.svg, out/table1.txt"
