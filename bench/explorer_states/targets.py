#!/usr/bin/env python3
"""The explorer's speed and memory targets of issue 16, measured with pgcd-mc itself.

usage: bench/explorer_states/targets.py PGCD_MC [FAMILY:N ...]
  PGCD_MC  the pgcd-mc binary (build target pgcd-mc)
Runs `pgcd-mc --deadlock --json [--no-por] -j J --max-states 50000000` on each family of
bench/families/generate_family.py and prints a Markdown table on stdout, one row per run: the verdict,
the states, the store the search ended with (`stats.store`: flat, codes or tree), pgcd-mc's own bytes
per state (store and parent links, `stats.bytes_per_state`), the search's
seconds and states per second (`stats`), the CPU seconds of the process (user + system, from the
operating system), and the 1-minute load average before and after the run (/proc/loadavg), because the
machine may be shared. Every number is measured, none is typed in.
Environment: CONFIGS="no POR,POR" (which configurations), JOBS="1,2" (which -j), REPEAT=1 (runs of each).
Without FAMILY:N arguments, a default list of families and sizes.
"""
import json
import os
import resource
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases as cases_lib  # noqa: E402

DEFAULT = ["relay:6", "relay:10", "turntable:10", "turntable:12", "fetch:8", "docking:6", "docking:8",
           "docking-repaired:5", "docking-repaired:6", "patrol:4",
           "patrol-deadlock:4", "collect:4", "collect:5", "collect-deadlock:4", "collect-deadlock:5",
           "pipeline:8", "pipeline-deadlock:8"]
CONFIGS = (("no POR", ["--no-por"]), ("POR", []))
JOBS = [int(x) for x in os.environ.get("JOBS", "1,2").split(",") if x]
REPEAT = int(os.environ.get("REPEAT", "1"))


def load1():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def run(cmd):
    """Runs cmd; returns (stdout, returncode, CPU seconds of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return r.stdout, r.returncode, cpu


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    tool, cases = argv[1], argv[2:] or DEFAULT
    print("| family | N | config | -j | verdict | states | store | bytes/state | search s | states/s | CPU s | "
          "load before / after |")
    print("|" + "---|" * 12)
    for fam, n, args, label, flags in cases_lib.generated(cases, CONFIGS):
        for jobs in JOBS:
            for _ in range(REPEAT):
                l0 = load1()
                out, rc, cpu = run([tool, "--deadlock", "--json", "-j", str(jobs), "--max-states",
                                    "50000000"] + flags + args)
                l1 = load1()
                if rc not in (0, 1):
                    print("| %s | %s | %s | %d | exit %d |" % (fam, n, label, jobs, rc))
                    continue
                o = json.loads(out)
                s = o["stats"]
                print("| %s | %s | %s | %d | %s | %s | %s | %.2f | %.2f | %s | %.2f | %.2f / %.2f |" % (
                    fam, n, label, jobs, o["verdict"], "{:,}".format(s["states"]), s.get("store", "?"),
                    s["bytes_per_state"],
                    s["seconds"], "{:,.0f}".format(s["states_per_second"]), cpu, l0, l1))
                sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
