#!/usr/bin/env bash
# Builds the model fuzzer straight from the frontend sources with clang's libFuzzer and runs it on the
# models of models/ as seeds.
#   usage: run_model_fuzzer.sh SECONDS BUILD_DIR
# Works in BUILD_DIR/model-fuzz (the source tree is never written). Exits non-zero on any finding.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 SECONDS BUILD_DIR" >&2
  exit 2
fi
seconds=$1
build_dir=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
work="$(mkdir -p "$build_dir" && cd "$build_dir" && pwd)/model-fuzz"
cxx=${CLANGXX:-clang++}

mkdir -p "$work"
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/frontend/include" -I "$root/frontend/src" \
  "$root"/frontend/src/*.cpp "$root/tests/model/fuzz/model_fuzzer.cpp" \
  -o "$work/model_fuzzer"

rm -rf "$work/corpus" "$work/artifacts"
mkdir -p "$work/corpus" "$work/artifacts"
i=0
for f in $(find "$root/models" -name '*.pgcdm'); do cp "$f" "$work/corpus/seed-$i.pgcdm"; i=$((i + 1)); done

status=0
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
"$work/model_fuzzer" "$work/corpus" \
  -dict="$root/tests/model/fuzz/model.dict" \
  -max_total_time="$seconds" -timeout=10 -max_len=16384 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 || status=$?

if [[ $status -ne 0 ]] || compgen -G "$work/artifacts/*" > /dev/null; then
  echo "model fuzzer: findings in $work/artifacts (exit status $status)" >&2
  exit 1
fi
echo "model fuzzer: no findings in ${seconds}s"
