#!/usr/bin/env bash
# Quick start, step 2: the whole test suite.
#   1. Release build, every ctest suite (unit, CLI, SPIN differential, 60 s parser fuzzing).
#   2. ASan+UBSan build, every suite but the fuzzing and SPIN ones (those already run sanitized or
#      spend their time in SPIN), the oracle's end-to-end run (pgcd-mc on every model, in Release
#      only) and the end-to-end collision suite (minutes in Release, which the
#      sanitizers would make an hour); of that suite the sanitized run keeps the quick experiments:
#      Handover as published, Fetch as intended, and one mutant.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)

"$root/scripts/build.sh" release
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"

"$root/scripts/build.sh" asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" -LE 'fuzz|spin|collisions' -E '^oracle_short$'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" -L collisions \
        -R 'AsPublished.TheFactSheetViolationsAreRefuted/"handover"|AsIntended.EveryVcIsProved/"fetch"|Mutants.AFalseAnnotationIsRefuted'
