#!/usr/bin/env bash
# The engine of two builds side by side: `imucheck simulate` at fixed runs
# (car with the basic filter, the quadcopter with the full 42-state one,
# the car with sf), each binary timed as a whole process, alternately, so
# that a machine drifting by tens of percent drifts under both alike. The
# ratio NEW / OLD of the medians is the figure to state (below 1: NEW is
# faster); the pairwise ratios show the spread.
#
#   benches/engine_ab.sh OLD NEW     # OLD and NEW imucheck binaries, e.g.
#                                    # one built from an earlier commit with
#                                    # `git worktree`; REPS=7 by default
set -euo pipefail
old=${1:?usage: benches/engine_ab.sh OLD NEW}
new=${2:?usage: benches/engine_ab.sh OLD NEW}
REPS=${REPS:-7}
sensor=(--accel-bias 1mg --gyro-bias 100deg/h --accel-ho tactical --gyro-ho tactical
    --accel-noise 100ug/rtHz --gyro-noise 0.01deg/rth)
cases=("basic car 3000" "full quadcopter 600" "sf car 1200")
echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//')"
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); old: $old; new: $new"
times=$(mktemp)
trap 'rm -f "$times"' EXIT
for _ in $(seq "$REPS"); do
    for which in old new; do
        bin=$old
        [ "$which" = new ] && bin=$new
        for c in "${cases[@]}"; do
            read -r filter profile runs <<<"$c"
            t0=$(date +%s.%N)
            IMUCHECK_CACHE=off "$bin" simulate --filter "$filter" --profile "$profile" --runs "$runs" \
                "${sensor[@]}" >/dev/null 2>&1 || true
            t1=$(date +%s.%N)
            echo "$which $filter-$profile-$runs $(echo "$t1 - $t0" | bc)" >>"$times"
        done
    done
done
awk '
    { t[$1 " " $2] = t[$1 " " $2] " " $3; cases[$2] = 1 }
    function median(s,   a, n, i, j, x) {
        n = split(s, a, " ")
        for (i = 2; i <= n; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
        return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    END {
        for (c in cases) {
            o = median(t["old " c]); n = median(t["new " c])
            printf "%-22s old %.3f s  new %.3f s  new/old %.3f\n", c, o, n, n / o
        }
    }' "$times"
