#!/usr/bin/env bash
# Quick start, step 1: installs the dependencies (apt-get, as root), builds pgcd-mc and pgcd-run (Release),
# runs the communication check on the bundled Fetch example, and then runs Fetch in the simulator.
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
echo
echo "\$ build/cli/pgcd-run models/fetch/as-intended.pgcdm --quiet"
run_status=0
build/cli/pgcd-run models/fetch/as-intended.pgcdm --quiet || run_status=$?
echo "(exit code $run_status: 0 = the simulated run ended with no violation)"
[ "$status" -ne 0 ] || status=$run_status
exit "$status"
