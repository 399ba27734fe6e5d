#!/usr/bin/env bash
# The long run of the semantic oracle (issue 12): N random models (default 10000) split over J workers
# (default 2, the test machine's cores), each model checked by `pgcd-mc --collisions` and by random
# executions of the oracle; then the counts added up. Any disagreement (a model pgcd-mc proves and an
# execution violates) is printed by its worker with the model's path and trace, and copied to FOUND.
#
# With RUN set (issue 14, tests/oracle/run_oracle.h), every model that pgcd-mc proves is also run RUN_SEEDS
# times in pgcd-run's embedded simulator; an eligible run (every motion within its inv and post) with a
# collision, an obstacle hit, a violated pre, annotation or containment, or a deadlock is a RUN
# DISAGREEMENT, printed with the pgcd-run command that reproduces it and copied to FOUND.
#
#   bench/oracle/run.sh [N] [J]       env: BUILD (default build), EXECUTIONS (4), TIMEOUT (10 s),
#                                           FIRST_SEED (1000001), OUT (/tmp/pgcd-oracle-long),
#                                           PROFILE (default; provable: models made to be proved),
#                                           CLI_JOBS (pgcd-mc -j; default: pgcd-mc's own),
#                                           RUN (path of pgcd-run; default: no runs, or $BUILD/cli/pgcd-run
#                                                with RUN=1), RUN_SEEDS (3), RUN_UNTIL (30),
#                                           RUN_DT (pgcd-run's --dt; default its own 0.01),
#                                           RUN_TIMEOUT (60 s per run), RUN_REFUTED (1: also run the
#                                                refuted models as a control, counted as control_*)
#   The binaries are taken from BUILD (tests/oracle/pgcd-oracle, cli/pgcd-mc, cli/pgcd-run): for a long run
#   copy them to a folder of their own with that layout so that a rebuild does not change them mid-run.
#   Example (bench/results/runtime-oracle.md):
#     RUN=1 PROFILE=provable EXECUTIONS=1 TIMEOUT=3 CLI_JOBS=1 RUN_DT=0.02 BUILD=/tmp/run-oracle-bin \
#       nice -n 10 bench/oracle/run.sh 2400 2
#   The whole script is one function, read before it runs: editing this file during a long run (bash reads
#   a script as it goes) cannot break the run's last steps.
set -euo pipefail
main() {
root=$(cd "$(dirname "$0")/../.." && pwd)
n=${1:-10000}
jobs=${2:-2}
build=${BUILD:-$root/build}
out=${OUT:-/tmp/pgcd-oracle-long}
first=${FIRST_SEED:-1000001}
extra=(--profile "${PROFILE:-default}")
[[ -n "${CLI_JOBS:-}" ]] && extra+=(--cli-jobs "$CLI_JOBS")
run=${RUN:-}
[[ "$run" == 1 ]] && run=$build/cli/pgcd-run
if [[ -n "$run" ]]; then
  extra+=(--run "$run" --run-seeds "${RUN_SEEDS:-3}" --run-until "${RUN_UNTIL:-30}" --run-timeout "${RUN_TIMEOUT:-60}")
  [[ -n "${RUN_DT:-}" ]] && extra+=(--run-dt "$RUN_DT")
  [[ "${RUN_REFUTED:-}" == 1 ]] && extra+=(--run-refuted)
fi
mkdir -p "$out/found"
per=$(( (n + jobs - 1) / jobs ))
pids=()
for ((j = 0; j < jobs; ++j)); do
  start=$(( first + j * per ))
  count=$(( j == jobs - 1 ? n - j * per : per ))
  "$build/tests/oracle/pgcd-oracle" --cli "$build/cli/pgcd-mc" --random "$count" --first-seed "$start" \
    --executions "${EXECUTIONS:-4}" --timeout "${TIMEOUT:-10}" --out "$out/w$j" --found "$out/found" \
    --known "$root/tests/oracle/known_bugs.txt" "${extra[@]}" > "$out/worker$j.log" 2>&1 &
  pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
grep -h "^DISAGREEMENT" -A3 "$out"/worker*.log || true
grep -h "^RUN DISAGREEMENT" -A6 "$out"/worker*.log || true
# Add up the SUMMARY lines of the workers.
{ grep -h "^SUMMARY" "$out"/worker*.log || true; } | awk '
  { for (i = 2; i <= NF; ++i) { split($i, kv, "="); sum[kv[1]] += kv[2]; if (!(kv[1] in seen)) { seen[kv[1]] = 1; order[++k] = kv[1] } } }
  END { line = "TOTAL"; for (i = 1; i <= k; ++i) line = line " " order[i] "=" sum[order[i]]; print line }'
exit $status
}
main "$@"
