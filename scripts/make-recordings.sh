#!/usr/bin/env bash
# make-recordings.sh -- regenerate the bundled synthetic recordings in
# data/recordings/ (each with its ground truth) from the reference design.
set -euo pipefail
cd "$(dirname "$0")/.."
A=./build/autobal
D=designs/lab-centrifuge.yaml
R=data/recordings
mkdir -p $R
# The reference rig as docs/model.md tabulates it: what the main job diagnoses.
$A record $D --out $R/lab-centrifuge.csv --truth $R/lab-centrifuge.truth.json --seed 1
# The same rig, a noisier camera that loses 5 % of its frames.
$A record $D --out $R/lab-centrifuge-noisy.csv --truth $R/lab-centrifuge-noisy.truth.json \
  --seed 2 --noise-rad 0.008 --dropout 0.05
# A race mounted 50 um off centre: for diagnose to find.
$A record $D --out $R/lab-centrifuge-eccentric.csv --truth $R/lab-centrifuge-eccentric.truth.json --seed 3 \
  --set race_eccentricity.enabled=true --set race_eccentricity.eps_um=50 --set race_eccentricity.theta_rad=1.0
# A ball that rolls (rolling resistance) instead of sliding.
$A record $D --out $R/lab-centrifuge-rolling.csv --truth $R/lab-centrifuge-rolling.truth.json --seed 4 \
  --set friction.model=rolling --set friction.mu_r=2e-3
