#!/usr/bin/env bash
# What confirmed advice costs, as ratios measured in one run on one machine
# (docs/method.md §5 "What advice costs"): the unit is one 100-run Monte
# Carlo point of full-length runs (car, 1 mg, 100 deg/h, tactical: no run
# ends early), timed as a whole process like the checks; each check's wall
# time is divided by it. Two binaries are timed alternately, so that a
# machine drifting by tens of percent drifts under both alike.
#
#   benches/advice_cost.sh OLD NEW            # the MPU-9150 cold and warm,
#                                             # --filter all (minutes)
#   SET=1 benches/advice_cost.sh OLD NEW      # also the shipped set at
#                                             # --array 1,4,64 (half an hour)
#
# KEEP=DIR keeps each check's last JSON report of either binary there.
#
# OLD and NEW are imucheck binaries (e.g. one built from an earlier commit
# with `git worktree`); either may be the same file twice. Points and runs
# come from `--verbose --format json` (run.cost) and are exact; seconds
# are this machine's on this day only.
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: benches/advice_cost.sh OLD NEW}
new=${2:?usage: benches/advice_cost.sh OLD NEW}
REPS=${REPS:-3}

echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')"
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); load: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
echo "old: $old; new: $new"

point() {
  "$1" simulate --profile car --runs 100 --accel-bias 1mg --gyro-bias 100deg/h \
    --accel-noise 100ug/rtHz --gyro-noise 0.01deg/rth --accel-ho tactical --gyro-ho tactical
}

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Wall seconds of a command; its stdout kept in $out/last.json.
wall() {
  local s e
  s=$(date +%s.%N)
  "$@" > "$out/last.json" 2> /dev/null || true
  e=$(date +%s.%N)
  echo "$e - $s" | bc
}

# Median of REPS alternated timings: prints "old_median new_median"; the
# last run's JSON of each kept as $out/old.json and $out/new.json.
alternate() {
  local a=() b=()
  for _ in $(seq "$REPS"); do
    a+=("$(wall "$@" "$old")")
    cp "$out/last.json" "$out/old.json"
    b+=("$(wall "$@" "$new")")
    cp "$out/last.json" "$out/new.json"
  done
  local ma mb
  ma=$(printf '%s\n' "${a[@]}" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  mb=$(printf '%s\n' "${b[@]}" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  echo "$ma $mb"
}

# A check's points, runs, reused and cached from its JSON cost (exact).
cost() {
  python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))["run"]["cost"]
print(c["points"], c["runs"], c["reused"], c["cached"])' "$1" 2> /dev/null || echo "? ? ? ?"
}

# The checks timed, each with its cost in the JSON (--verbose changes
# what is printed, not the work).
run_point() { point "$1"; }
mpu_cold() { IMUCHECK_CACHE=off "$1" datasheets/mpu9150.yaml --verbose --format json; }
mpu_all() { IMUCHECK_CACHE=off "$1" datasheets/mpu9150.yaml --filter all --verbose --format json; }
set_cold() { IMUCHECK_CACHE=off "$1" datasheets/*.yaml --array 1,4,64 --verbose --format json; }

read -r p_old p_new < <(alternate run_point)
printf 'one 100-run point (the unit): old %.3f s, new %.3f s\n' "$p_old" "$p_new"

report() {
  local name=$1 fn=$2 goal=$3
  local t_old t_new
  read -r t_old t_new < <(alternate "$fn")
  printf '%s: old %.1f s = %.0f points, new %.1f s = %.0f points (goal %s); ' \
    "$name" "$t_old" "$(echo "$t_old / $p_old" | bc -l)" "$t_new" "$(echo "$t_new / $p_new" | bc -l)" "$goal"
  printf 'simulated points/runs/reused/cached: old %s, new %s\n' \
    "$(cost "$out/old.json" | tr ' ' /)" "$(cost "$out/new.json" | tr ' ' /)"
  [ -n "${KEEP:-}" ] && cp "$out/old.json" "$KEEP/$fn.old.json" && cp "$out/new.json" "$KEEP/$fn.new.json"
  return 0
}

report "MPU-9150 auto, cold" mpu_cold "at most 40"
report "MPU-9150 --filter all, cold" mpu_all "at most 400"

# Warm: the same check again with a cache it filled itself (a fresh
# folder per binary, filled once before the timing).
for which in old new; do
  bin=${!which}
  dir=$(mktemp -d)
  IMUCHECK_CACHE_DIR=$dir "$bin" datasheets/mpu9150.yaml > /dev/null 2>&1 || true
  ts=()
  for _ in $(seq "$REPS"); do ts+=("$(IMUCHECK_CACHE_DIR=$dir wall "$bin" datasheets/mpu9150.yaml)"); done
  t=$(printf '%s\n' "${ts[@]}" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}')
  unit=$([ "$which" = old ] && echo "$p_old" || echo "$p_new")
  printf 'MPU-9150 warm (%s): %.2f s = %.1f points (goal at most 2)\n' "$which" "$t" "$(echo "$t / $unit" | bc -l)"
  rm -rf "$dir"
done

if [ -n "${SET:-}" ]; then
  REPS=1 report "shipped set --array 1,4,64, cold" set_cold "at most 1,500"
fi
