#!/usr/bin/env bash
# The libraries' direction (docs/architecture.md): each library includes only the public headers of the
# libraries before it. One rule per library folder: the header prefixes it may include; anything else
# of ours (#include "pgcd/...") is a back-include and fails the test with file:line.
#
#   tests/architecture/include_direction.sh [SOURCE_ROOT]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$root"

kinematics_headers='pgcd/geometry/(evaluator|model_state|shape_membership|hull_membership|ball_polytope|show|outline)\.h'
status=0

# check FOLDER ALLOWED_REGEX [EXCLUDED_SUBFOLDER...]
check() {
  local folder=$1 allowed=$2
  shift 2
  local prune=()
  for sub in "$@"; do prune+=(-path "$folder/$sub" -prune -o); done
  while IFS= read -r file; do
    while IFS=: read -r line text; do
      local header
      header=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$text")
      if ! grep -Eq "^($allowed)$" <<<"$header"; then
        echo "$file:$line: includes $header, which $folder/ must not use"
        status=1
      fi
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include "pgcd/' "$file" || true)
  done < <(find "$folder" "${prune[@]}" \( -name '*.h' -o -name '*.cpp' \) -print)
}

check frontend           'pgcd/frontend/.*'
check checker            'pgcd/(frontend|checker)/.*'
check geometry/solver    'pgcd/solver/.*'
check geometry/kinematics "pgcd/frontend/.*|$kinematics_headers"
check geometry           'pgcd/(frontend|checker|solver|geometry)/.*' solver kinematics
check runtime            "pgcd/(frontend|checker|runtime)/.*|$kinematics_headers|pgcd/geometry/separation\.h|pgcd/geometry/convex_piece\.h"
check cli                'pgcd/(frontend|checker|geometry|solver|runtime|cli)/.*'
# The semantic oracle judges the VCs: it may share the numeric evaluator, never the VC code.
check tests/oracle       "pgcd/frontend/.*|$kinematics_headers"

if [ "$status" -eq 0 ]; then echo "include direction: every library uses only those before it"; fi
exit "$status"
