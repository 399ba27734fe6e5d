#!/usr/bin/env bash
# Configures and builds pgcd-mc. Usage: scripts/build.sh [release|asan]   (default: release)
#   release -> build/        (CMAKE_BUILD_TYPE=Release)
#   asan    -> build-asan/   (RelWithDebInfo with AddressSanitizer + UndefinedBehaviorSanitizer)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
flavour=${1:-release}
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)

case "$flavour" in
  release) dir="$root/build"; flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)    dir="$root/build-asan"; flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DPGCD_SANITIZE=ON -DPGCD_BUILD_BENCH=OFF) ;;
  *) echo "usage: scripts/build.sh [release|asan]" >&2; exit 2 ;;
esac

if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$dir" "${generator[@]}" "${flags[@]}" -DPGCD_WERROR=ON
fi
cmake --build "$dir" -j "$(nproc)"
