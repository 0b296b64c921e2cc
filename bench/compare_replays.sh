#!/bin/bash
# Alternates the g2o replays of two builds of incremental_bench and prints, per graph, the
# fastest of N runs of each (wall time on a shared machine varies by tens of per cent between
# runs; alternating and taking the minimum compares like with like).
#   bench/compare_replays.sh N OLD_BENCH NEW_BENCH [DATA_DIR] [-- incremental_bench options]
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 N OLD_BENCH NEW_BENCH [DATA_DIR] [-- options, e.g. --skip 10]" >&2
  exit 2
fi
runs=$1 old=$2 new=$3
shift 3
data=../shared/data
if [ $# -gt 0 ] && [ "$1" != "--" ]; then data=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
for _ in $(seq "$runs"); do
  for bench in "$old" "$new"; do
    # Replay rows: | name | vertices / edges | total (s) | percentiles | final error |; a short
    # chain, not none, so that builds from before --chain 0 worked can be compared too.
    "$bench" --data "$data" --chain 20 "$@" | awk -F'|' -v b="$bench" \
      '$3 ~ /[0-9] \/ [0-9]/ { gsub(/ /, "", $2); gsub(/ /, "", $4); gsub(/ /, "", $6); print b, $2, $4, $6 }'
  done
done | awk '{ k = $2 " " $1; if (!(k in best) || $3 < best[k]) best[k] = $3; err[k] = $4 }
  END { for (k in best) print k, best[k] " s", "error " err[k] }' | sort
