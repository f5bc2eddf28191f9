#!/bin/sh
# Rebuilds this compact copy of the reference outputs from the full oracle
# (Groves' MATLAB code run under Octave; see README.md here):
#   sh tests/oracle/make.sh [FULL_ORACLE_DIR]      (default ../shared/oracle)
# Per-epoch trace files keep every 10th epoch (t = 0, 0.1, ..., which
# includes every filter epoch); everything else is copied whole.
set -eu
src=${1:-../shared/oracle}
dst=$(dirname "$0")
for f in "$src"/*_errors.csv "$src"/*_profile.csv; do
    awk 'NR == 1 || (NR - 2) % 10 == 0' "$f" > "$dst/$(basename "$f")"
done
cp "$src"/*_clock.csv "$src"/*_imu_bias_est.csv "$src"/*_kf_sd.csv "$src"/*_first3_kf_epochs.txt "$dst/"
mkdir -p "$dst/units" "$dst/stochastic"
cp "$src"/units/*.csv "$dst/units/"
cp "$src"/stochastic/*.csv "$dst/stochastic/"
