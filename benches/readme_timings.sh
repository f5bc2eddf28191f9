#!/usr/bin/env bash
# The timings README.md and docs/ quote, measured on this machine in one run: whole-process wall times of the commands a user types.
# These machines drift by tens of percent and share their cores: quote
# the machine (printed first) and the date with every figure, and compare
# only figures from one run of this script.
#
#   benches/readme_timings.sh           # the checks (a few minutes)
#   FULL=1 benches/readme_timings.sh    # also the shipped set at
#                                       # --array 1,4,64 in both modes and
#                                       # `cargo test --locked` (half an
#                                       # hour)
#   BUILD=1 benches/readme_timings.sh   # also a first release build in a
#                                       # fresh clone, then its test build
#                                       # (minutes)
#   SPEED=1 benches/readme_timings.sh   # also benches/README.md:
#                                       # benches/vs_naive.sh (needs
#                                       # ../shared/bench-naive) and
#                                       # `cargo bench` (divan)
#
# Everything README.md and docs/ quote as a time comes from one run of
# this script, recorded in benches/results/ (the text names the file).
set -euo pipefail
cd "$(dirname "$0")/.."
REPS=${REPS:-3}

echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')"
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); load: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo '?')"

if [ -n "${BUILD:-}" ]; then
  dir=$(mktemp -d)
  git clone -q . "$dir/imucheck"
  s=$(date +%s.%N)
  (cd "$dir/imucheck" && cargo build --release --locked -q)
  e=$(date +%s.%N)
  printf 'first release build of a fresh clone: %.0f s\n' "$(echo "$e - $s" | bc)"
  # The test build of the same fresh clone (its dependencies at the
  # test profile, then the crate and its tests).
  s=$(date +%s.%N)
  (cd "$dir/imucheck" && cargo test --locked --no-run -q 2> /dev/null)
  e=$(date +%s.%N)
  printf 'first test build of a fresh clone (cargo test --no-run): %.0f s\n' "$(echo "$e - $s" | bc)"
  rm -rf "$dir"
fi

cargo build --release --locked -q
bin=target/release/imucheck

# Median of REPS runs of a command's wall time, in seconds.
median() {
  local times=()
  for _ in $(seq "$REPS"); do
    local s e
    s=$(date +%s.%N)
    "$@" > /dev/null 2>&1 || true
    e=$(date +%s.%N)
    times+=("$(echo "$e - $s" | bc)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}

printf 'imucheck datasheets/mpu9150.yaml (auto): %.2f s (median of %d)\n' "$(median $bin datasheets/mpu9150.yaml)" "$REPS"
printf 'imucheck datasheets/mpu9150.yaml --mode fresh: %.2f s\n' "$(median $bin datasheets/mpu9150.yaml --mode fresh)"
printf 'imucheck datasheets/mpu9150.yaml --mode table: %.3f s\n' "$(median $bin datasheets/mpu9150.yaml --mode table)"

if [ -n "${FULL:-}" ]; then
  REPS=1
  printf 'imucheck datasheets/*.yaml --array 1,4,64 (auto): %.0f s\n' "$(median $bin datasheets/*.yaml --array 1,4,64)"
  printf 'imucheck datasheets/*.yaml --array 1,4,64 --mode fresh: %.0f s\n' "$(median $bin datasheets/*.yaml --array 1,4,64 --mode fresh)"
  cargo test --locked --no-run -q 2> /dev/null
  printf 'cargo test --locked, the tests alone (built before): %.0f s\n' "$(median cargo test --locked)"
fi

if [ -n "${SPEED:-}" ]; then
  echo
  echo "== benches/vs_naive.sh (REPS=${REPS_NAIVE:-7})"
  REPS=${REPS_NAIVE:-7} benches/vs_naive.sh
  echo
  echo "== cargo bench (divan)"
  cargo bench --locked --bench simulation 2>/dev/null
fi
