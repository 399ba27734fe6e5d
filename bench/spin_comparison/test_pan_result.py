#!/usr/bin/env python3
"""pan_result.py on pan outputs of the kinds run.sh meets (ctest spin_comparison_pan_result).

The first case is the bug it fixes: pan stopped at -DMEMLIM prints "errors: 0" and was read as ok
(collect-deadlock N=5, a deadlocking family, came out 'ok' in the SPIN comparison).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pan_result import pan_result  # noqa: E402

STATS = """
State-vector 0 byte, depth reached 0, errors: %d
     %d states, stored
        0 states, matched
     %d transitions (= stored+matched)
"""
MEMLIM = ("pan: reached -DMEMLIM bound\n\t0 bytes used\n(Spin Version 6.5.2 -- 6 December 2019)\n"
          "Warning: Search not completed\n\t+ Partial Order Reduction\n" + STATS % (0, 0, 0))
DONE_OK = "(Spin Version 6.5.2 -- 6 December 2019)\n\t+ Partial Order Reduction\n" + STATS % (0, 4812, 8098)
DEADLOCK = "pan:1: invalid end state (at depth 9)\n" + STATS % (18, 13463, 21985)
TIMEOUT = "(Spin Version 6.5.2)\n"

failures = 0
for name, text, rc, want in (("MEMLIM", MEMLIM, "0", "unknown"), ("complete", DONE_OK, "0", "ok"),
                             ("deadlock", DEADLOCK, "0", "deadlock"), ("timeout", TIMEOUT, "124", "unknown"),
                             ("deadlock but killed", DEADLOCK, "124", "unknown")):
    got = pan_result(text, rc).split(",")[0]
    if got != want:
        failures += 1
        print("FAIL %s: %s, expected %s" % (name, got, want))
print("pan_result: %d failures" % failures)
sys.exit(1 if failures else 0)
