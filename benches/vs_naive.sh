#!/usr/bin/env bash
# The Monte Carlo engine side by side with a straightforward loop of the
# same work (../shared/bench-naive), on this machine, in the same minute:
# these machines drift by tens of percent, so only ratios measured in one
# run of this script mean anything.
#
#   benches/vs_naive.sh            # 5 alternating repetitions
#   REPS=9 benches/vs_naive.sh     # more
#   NAIVE=/path/to/bench-naive benches/vs_naive.sh
#
# Per repetition, in this order: bench-naive's own `ms_per_run` (best of
# three batches of ten runs, one thread); the whole process time of
# `imucheck simulate --profile car --runs 100` on one thread, divided by
# 100; the same on two threads; `imucheck datasheets/mpu9150.yaml` (both
# profiles, advice, plan). Medians at the end, with the engine's speed
# targets (benches/README.md): per-run cost <= 1/5 of bench-naive's (goal
# 1/10), the 100-run point on two threads <= 60 ms, the MPU-9150 check
# <= 4 s.
set -euo pipefail
cd "$(dirname "$0")/.."
REPS=${REPS:-5}
NAIVE=${NAIVE:-../shared/bench-naive}
[ -f "$NAIVE/Cargo.toml" ] || { echo "bench-naive not found at $NAIVE (set NAIVE=...)" >&2; exit 2; }

cargo build --release --locked -q
cargo build --release -q --manifest-path "$NAIVE/Cargo.toml" --target-dir target/naive 2>/dev/null ||
  cargo build --release --manifest-path "$NAIVE/Cargo.toml" --target-dir target/naive
naive_bin=$(find target/naive/release -maxdepth 1 -type f -perm -u+x | head -n 1)
imucheck=target/release/imucheck
point=(simulate --profile car --runs 100 --accel-bias "1 mg" --gyro-bias "10 deg/h"
  --accel-noise "100 ug/rtHz" --gyro-noise "0.01 deg/rth" --accel-ho tactical --gyro-ho tactical)

# Wall-clock seconds of a command (output discarded).
seconds() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null 2>&1 || true
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
echo "avx512f: $(grep -qw avx512f /proc/cpuinfo && echo yes || echo no), avx2: $(grep -qw avx2 /proc/cpuinfo && echo yes || echo no)"
printf '%-4s %14s %16s %14s %10s %12s\n' rep naive_ms/run imucheck_ms/run ratio 2thr_ms mpu9150_s
: > /tmp/vs_naive.$$
for rep in $(seq "$REPS"); do
  naive=$("$naive_bin" | awk '/ms_per_run/ { print $2 }')
  one=$(RAYON_NUM_THREADS=1 seconds "$imucheck" "${point[@]}")
  two=$(RAYON_NUM_THREADS=2 seconds "$imucheck" "${point[@]}")
  mpu=$(seconds "$imucheck" datasheets/mpu9150.yaml)
  per_run=$(echo "$one * 1000 / 100" | bc -l)
  ratio=$(echo "$naive / $per_run" | bc -l)
  printf '%-4s %14.3f %16.3f %14.2f %10.1f %12.2f\n' "$rep" "$naive" "$per_run" "$ratio" "$(echo "$two * 1000" | bc -l)" "$mpu"
  echo "$naive $per_run $ratio $(echo "$two * 1000" | bc -l) $mpu" >> /tmp/vs_naive.$$
done
col() { awk -v c="$1" '{ print $c }' /tmp/vs_naive.$$ | median; }
m_naive=$(col 1); m_run=$(col 2); m_ratio=$(col 3); m_two=$(col 4); m_mpu=$(col 5)
rm -f /tmp/vs_naive.$$
verdict() { if [ "$(echo "$1" | bc -l)" = 1 ]; then echo met; else echo "NOT met"; fi; }
echo
printf 'median: bench-naive %.3f ms/run, imucheck %.3f ms/run (whole process / 100, one thread): %.2fx faster (target 5x: %s; goal 10x: %s)\n' \
  "$m_naive" "$m_run" "$m_ratio" "$(verdict "$m_ratio >= 5")" "$(verdict "$m_ratio >= 10")"
printf 'median: 100-run car point on two threads %.1f ms (target 60 ms: %s)\n' "$m_two" "$(verdict "$m_two <= 60")"
printf 'median: imucheck datasheets/mpu9150.yaml %.2f s (target 4 s: %s)\n' "$m_mpu" "$(verdict "$m_mpu <= 4")"
