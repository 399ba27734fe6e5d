#!/bin/sh
# A stand-in for pgcd-run in the ctests oracle_run_detects / oracle_run_ineligible (CMakeLists.txt): it
# ignores its arguments (MODEL --json --keep-going --seed S --until T), prints the fabricated run JSON in
# $PGCD_FAKE_RUN_JSON and exits with that run's "exit" field, as pgcd-run would.
set -eu
cat "$PGCD_FAKE_RUN_JSON"
code=$(sed -n 's/^ *"exit": *\([0-9]*\).*/\1/p' "$PGCD_FAKE_RUN_JSON" | head -n 1)
exit "${code:-1}"
