#!/bin/bash
# A boundary table built on a Slurm cluster: one shard of the grid per
# array task, then the merge and the refinement as one job that starts
# once every shard is done (boundary/README.md, "On a cluster").
#
#   boundary/slurm/table.sh submit PROFILE OUT SHARDS [--grid FILE] [--filter NAME]
#
# PROFILE: a built-in motion or a motion file (the same file on every
# node: the shards' headers carry its fingerprint and the merge refuses
# another's). OUT: the table to write. SHARDS: how many array tasks.
# --grid and --filter go to every build and merge alike.
#
# `submit`, on the login node, runs sbatch twice: the array (this
# script's `shard` step, one task per shard: K = $SLURM_ARRAY_TASK_ID of
# $SLURM_ARRAY_TASK_COUNT), then the merge (its `merge` step) with
# --dependency=afterok on the whole array. Each task runs on the CPUs
# Slurm gives it (RAYON_NUM_THREADS=$SLURM_CPUS_PER_TASK). A task requeued
# or run again resumes its own shard (a half-written last line is
# dropped, and said); a merge job run again after the merge goes straight
# on to the refinement.
#
# Time: a shard holds every SHARDS-th point (round robin: each gets its
# share of the slow corners); the refinement runs after the merge in one
# process and is not sharded: on the shipped grid about a quarter of the
# points' work (27,583 rungs against 118,800 points for the car, 34,662
# for the quadcopter), on a coarse grid of one's own more than the points
# (a user's build on a 729-point grid refined 1,164 rungs, 63 % of its
# wall time). Its --time is set apart: MERGE_TIME
# (default 04:00:00). IMUCHECK names the binary (default: imucheck on
# the PATH).
#SBATCH --job-name=imucheck-table
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=imucheck-table-%A_%a.out
set -euo pipefail

usage="usage: $0 submit|shard|merge PROFILE OUT SHARDS [--grid FILE] [--filter NAME]"
mode=${1:?$usage}
profile=${2:?$usage}
out=${3:?$usage}
shards=${4:?$usage}
shift 4
case $shards in
'' | *[!0-9]* | 0) echo "$0: SHARDS is \`$shards\`; give a whole number of at least 1" >&2; exit 2 ;;
esac
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}
imucheck=${IMUCHECK:-imucheck}

case $mode in
submit)
    array=$(sbatch --parsable --array="1-$shards" "$0" shard "$profile" "$out" "$shards" "$@")
    array=${array%%;*} # "JOBID;CLUSTER" on a federation
    merge=$(sbatch --parsable --dependency="afterok:$array" --time="${MERGE_TIME:-04:00:00}" \
        --job-name=imucheck-table-merge --output=imucheck-table-merge-%j.out \
        "$0" merge "$profile" "$out" "$shards" "$@")
    echo "shards: job array $array ($shards tasks); merge and refinement: job ${merge%%;*}, after it"
    ;;
shard)
    k=${SLURM_ARRAY_TASK_ID:?the shard step runs as a task of a job array}
    n=${SLURM_ARRAY_TASK_COUNT:-$shards}
    "$imucheck" boundary build --profile "$profile" --shard "$k/$n" --out "$out.shard-$k.tsv" --resume "$@"
    ;;
merge)
    if [ ! -e "$out" ]; then
        parts=()
        for k in $(seq 1 "$shards"); do
            parts+=("$out.shard-$k.tsv")
        done
        "$imucheck" boundary merge --profile "$profile" --out "$out" "$@" "${parts[@]}"
    fi
    "$imucheck" boundary build --profile "$profile" --out "$out" --resume "$@"
    ;;
*)
    echo "$0: the step is \`$mode\`; allowed: submit, shard, merge" >&2
    exit 2
    ;;
esac
