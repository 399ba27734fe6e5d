#!/usr/bin/env bash
# Builds a libFuzzer target straight from the frontend sources with clang and runs it for a while.
#   usage: run_fuzzer.sh NAME FUZZER_SOURCE DICT MAX_LEN SECONDS BUILD_DIR SEED_DIR SEED_GLOB
# NAME names the scratch folder BUILD_DIR/NAME; the seeds are the files under SEED_DIR matching SEED_GLOB,
# copied there (the source tree is never written). Exits non-zero on any finding (crash, sanitizer
# report, failed round trip, timeout).
set -euo pipefail

if [[ $# -ne 8 ]]; then
  echo "usage: $0 NAME FUZZER_SOURCE DICT MAX_LEN SECONDS BUILD_DIR SEED_DIR SEED_GLOB" >&2
  exit 2
fi
name=$1 source=$2 dict=$3 max_len=$4 seconds=$5 build_dir=$6 seed_dir=$7 seed_glob=$8
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work="$(mkdir -p "$build_dir" && cd "$build_dir" && pwd)/$name"
cxx=${CLANGXX:-clang++}

mkdir -p "$work"
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/frontend/include" -I "$root/frontend/src" \
  "$root"/frontend/src/*.cpp "$source" -o "$work/fuzzer"

rm -rf "$work/corpus" "$work/artifacts"
mkdir -p "$work/corpus" "$work/artifacts"
i=0
while IFS= read -r -d '' seed; do
  cp "$seed" "$work/corpus/seed-$i"
  i=$((i + 1))
done < <(find "$seed_dir" -type f -name "$seed_glob" -print0)

status=0
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
"$work/fuzzer" "$work/corpus" -dict="$dict" \
  -max_total_time="$seconds" -timeout=10 -max_len="$max_len" -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 || status=$?

if [[ $status -ne 0 ]] || compgen -G "$work/artifacts/*" > /dev/null; then
  echo "$name: findings in $work/artifacts (exit status $status)" >&2
  exit 1
fi
echo "$name: no findings in ${seconds}s from $i seeds"
