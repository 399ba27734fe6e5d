#!/usr/bin/env python3
"""Where the explorer's stored states come from, per family and size (issue 16).

usage: bench/explorer_states/run.py EXPLORER_STATES [FAMILY:N ...]
  EXPLORER_STATES  the explorer_states binary (bench/explorer_states.cpp; build target explorer_states)
Prints a Markdown table (one row per family, size and configuration) on stdout; every number is the
binary's output.  Configurations: POR (with merged chains of local steps, what pgcd-mc does), POR without
merging, POR + BFS proviso (without merging), no POR; CONFIGS="POR,no POR" (labels, comma-separated)
selects some.  Without FAMILY:N arguments, a default list of the families of generate_family.py.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases as cases_lib  # noqa: E402

DEFAULT = ["relay:10", "turntable:10", "fetch:8", "docking:8", "docking-repaired:5", "patrol:3", "patrol:4",
           "patrol-deadlock:4", "collect:4", "collect:5", "collect-deadlock:4", "pipeline:8", "pipeline:12",
           "pipeline-deadlock:8"]


CONFIGS = (("POR", []), ("POR without merging", ["--no-merge"]), ("POR + BFS proviso", ["--proviso"]),
           ("no POR", ["--no-por"]))


def pct(a, b):
    return "%.0f%%" % (100.0 * a / b) if b else "–"


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    tool, cases = argv[1], argv[2:] or DEFAULT
    print("| family | N | config | states | round | rendezvous | local | if (tracked / untracked) | "
          "loop head (tracked / untracked) | exit/end | terminal | full (mixed) | stable | "
          "local with others at local steps | proviso full | merged transitions (their steps) | s |")
    print("|" + "---|" * 17)
    for fam, n, args, label, flags in cases_lib.generated(cases, CONFIGS):
        r = subprocess.run([tool] + flags + args, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            print("| %s | %s | %s | failed: %s |" % (fam, n, label, r.stderr.strip()[:80]))
            continue
        o = json.loads(r.stdout)
        st = o["expanded"]
        print("| %s | %s | %s | %s%s | %d | %d | %d (%s) | %d / %d | %d / %d | %d | %d | %d (%d steps) | "
              "%d (%s) | %d (%s) | %d | %d (%d) | %.2f |" % (
                  fam, n, label, "{:,}".format(o["states"]), "" if o["complete"] else " (limit)",
                  o["round"], o["rendezvous"], o["local"], pct(o["local"], st),
                  o["branch_if"], o["branch_if_nondet"], o["branch_loop"], o["branch_loop_nondet"],
                  o["exit_end"], o["terminal"], o["full_mixed"], o["full_mixed_steps"],
                  o["stable"], pct(o["stable"], st), o["local_while_others"],
                  pct(o["local_while_others"], st), o["proviso_full"], o.get("merged_edges", 0),
                  o.get("merged_steps", 0), o["seconds"]))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
