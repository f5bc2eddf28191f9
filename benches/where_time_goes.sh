#!/usr/bin/env bash
# Where a Monte Carlo run's time goes: `perf record` of the profiling
# harness (examples/profile_mc.rs: one 400-run tactical car point through
# the engine's own path, lanes of up to 16, one thread), its symbols by
# share of the samples. The
# benches/README.md's "Where the time goes" quotes one run of this script.
#
#   benches/where_time_goes.sh          # needs perf (linux-tools)
#   RUNS=800 benches/where_time_goes.sh
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-400}
command -v perf > /dev/null || { echo "where_time_goes.sh needs perf (linux-tools)" >&2; exit 2; }
cargo build --locked --profile profiling --example profile_mc -q
bin=target/profiling/examples/profile_mc
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores; date: $(date -u '+%Y-%m-%d %H:%M UTC')"
RAYON_NUM_THREADS=1 perf record -q -F 2000 -o target/perf.data -- "$bin" "$RUNS" point > /dev/null
perf report -i target/perf.data --no-children --sort symbol --stdio 2> /dev/null |
  grep -v '^#' | grep -v '^$' | head -n 25
