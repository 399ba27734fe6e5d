#!/usr/bin/env bash
# The long run of the semantic oracle (issue 12): N random models (default 10000) split over J workers
# (default 2, the test machine's cores), each model checked by `pgcd-mc --collisions` and by random
# executions of the oracle; then the counts added up. Any disagreement (a model pgcd-mc proves and an
# execution violates) is printed by its worker with the model's path and trace, and copied to FOUND.
#
#   bench/oracle/run.sh [N] [J]       env: BUILD (default build), EXECUTIONS (4), TIMEOUT (10 s),
#                                           FIRST_SEED (1000001), OUT (/tmp/pgcd-oracle-long)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
n=${1:-10000}
jobs=${2:-2}
build=${BUILD:-$root/build}
out=${OUT:-/tmp/pgcd-oracle-long}
first=${FIRST_SEED:-1000001}
mkdir -p "$out/found"
per=$(( (n + jobs - 1) / jobs ))
pids=()
for ((j = 0; j < jobs; ++j)); do
  start=$(( first + j * per ))
  count=$(( j == jobs - 1 ? n - j * per : per ))
  "$build/tests/oracle/pgcd-oracle" --cli "$build/cli/pgcd-mc" --random "$count" --first-seed "$start" \
    --executions "${EXECUTIONS:-4}" --timeout "${TIMEOUT:-10}" --out "$out/w$j" --found "$out/found" \
    --known "$root/tests/oracle/known_bugs.txt" > "$out/worker$j.log" 2>&1 &
  pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
grep -h "^DISAGREEMENT" -A3 "$out"/worker*.log || true
# Add up the SUMMARY lines of the workers.
{ grep -h "^SUMMARY" "$out"/worker*.log || true; } | awk '
  { for (i = 2; i <= NF; ++i) { split($i, kv, "="); sum[kv[1]] += kv[2]; if (!(kv[1] in seen)) { seen[kv[1]] = 1; order[++k] = kv[1] } } }
  END { line = "TOTAL"; for (i = 1; i <= k; ++i) line = line " " order[i] "=" sum[order[i]]; print line }'
exit $status
