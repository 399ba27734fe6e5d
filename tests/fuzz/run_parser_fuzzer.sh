#!/usr/bin/env bash
# Builds the parser fuzzer straight from the frontend sources with clang's libFuzzer and runs it.
#   usage: run_parser_fuzzer.sh SECONDS BUILD_DIR
# Works in BUILD_DIR/parser-fuzz (a scratch copy of the seed corpus; the source tree is never
# written). Exits non-zero on any finding (crash, sanitizer report, round-trip failure, timeout).
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 SECONDS BUILD_DIR" >&2
  exit 2
fi
seconds=$1
build_dir=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work="$(mkdir -p "$build_dir" && cd "$build_dir" && pwd)/parser-fuzz"
cxx=${CLANGXX:-clang++}

mkdir -p "$work"
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/frontend/include" -I "$root/frontend/src" \
  "$root"/frontend/src/*.cpp "$root/tests/fuzz/parser_fuzzer.cpp" \
  -o "$work/parser_fuzzer"

rm -rf "$work/corpus" "$work/artifacts"
cp -R "$root/tests/fuzz/corpus" "$work/corpus"
mkdir -p "$work/artifacts"

status=0
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
"$work/parser_fuzzer" "$work/corpus" \
  -dict="$root/tests/fuzz/pgcd.dict" \
  -max_total_time="$seconds" -timeout=10 -max_len=8192 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 || status=$?

if [[ $status -ne 0 ]] || compgen -G "$work/artifacts/*" > /dev/null; then
  echo "parser fuzzer: findings in $work/artifacts (exit status $status)" >&2
  exit 1
fi
echo "parser fuzzer: no findings in ${seconds}s"
