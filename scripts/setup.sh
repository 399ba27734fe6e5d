#!/usr/bin/env bash
# Quick start, step 1: installs the dependencies (apt-get, as root), builds pgcd-mc (Release) and runs
# the communication check on the bundled Fetch example.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" release
echo
echo "\$ build/cli/pgcd-mc --deadlock A=models/fetch/arm.pgcd C=models/fetch/cart.pgcd"
cd "$root"
status=0
build/cli/pgcd-mc --deadlock A=models/fetch/arm.pgcd C=models/fetch/cart.pgcd || status=$?
echo "(exit code $status: 0 = no deadlock)"
exit "$status"
