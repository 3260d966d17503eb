#!/usr/bin/env bash
# bench/sweep_whole_process.sh: whole-process time of `jointdyn sweep` (start, parse, 1 000 or
# 10 000 margins evaluations, CSV out, exit) beside Octave's margin() loop on the same plant (the
# paper's joint I at each B), in one run, and the ratio. Not run by ctest (a benchmark: timing).
#   bench/sweep_whole_process.sh [JOINTDYN] [RUNS]     # default build/src/jointdyn, 11 runs
# Prints, per row count: the median wall and CPU (user+sys) time of RUNS whole-process runs, us per
# row, Octave's seconds for the same loop (timed inside Octave: tic/toc around the margin() calls
# only, so its start-up is not counted against it) and the ratio Octave / jointdyn. The machine's
# load average is printed too: on a shared machine wall time follows the load, CPU time much less.
# Octave is optional (Debian octave + octave-control); without it the ratio is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/src/jointdyn}"
runs="${2:-11}"
[ -x "$bin" ] || { echo "no $bin: build first (scripts/build)" >&2; exit 2; }
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
have_octave=0
if command -v octave-cli >/dev/null && octave-cli -q --eval 'pkg load control' >/dev/null 2>&1; then have_octave=1; fi
# Octave: margin() is far slower than jointdyn, so its loop runs 3 times at 1 000 rows (median) and
# 10 000 rows are scaled from it (one tf + margin call per row: linear).
octave_ms_per_row=""
if [ "$have_octave" = 1 ]; then
  o=()
  for ((i = 0; i < 3; i++)); do o+=("$(octave-cli -q bench/sweep_octave.m 1000 2>/dev/null | awk '{print $2}')"); done
  octave_ms_per_row=$(printf '%s\n' "${o[@]}" | sort -g | awk '{v[NR]=$1} END {printf "%.6f", v[2]}')
  echo "octave margin(): $octave_ms_per_row ms per call (1 000 calls, median of 3)"
else
  echo "octave with the control package not found: no ratio (apt-get install octave octave-control)"
fi
printf '%-6s %12s %12s %10s %12s %8s\n' rows wall_ms cpu_ms us_per_row octave_ms ratio
for n in 1000 10000; do
  # Each run: wall and CPU seconds of one whole process, from bash's time with TIMEFORMAT.
  times=()
  for ((i = 0; i < runs; i++)); do
    t=$( { TIMEFORMAT='%R %U %S'; time "$bin" sweep configs/paper_joint1.yaml --param B \
           --values "log:1e-5:10:$n" --format csv >/dev/null; } 2>&1 )
    times+=("$t")
  done
  median() { sort -g | awk '{v[NR]=$1} END {printf "%.1f", v[int((NR+1)/2)]*1000}'; }
  wall=$(printf '%s\n' "${times[@]}" | awk '{print $1}' | median)
  cpu=$(printf '%s\n' "${times[@]}" | awk '{print $2+$3}' | median)
  octave_ms="-" ratio="-"
  if [ -n "$octave_ms_per_row" ]; then
    octave_ms=$(awk -v p="$octave_ms_per_row" -v n="$n" 'BEGIN {printf "%.0f", p * n}')
    ratio=$(awk -v o="$octave_ms" -v w="$wall" 'BEGIN {printf "%.0fx", o / w}')
  fi
  printf '%-6s %12s %12s %10s %12s %8s\n' "$n" "$wall" "$cpu" \
    "$(awk -v w="$wall" -v n="$n" 'BEGIN {printf "%.2f", w * 1000 / n}')" "$octave_ms" "$ratio"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (after)"
