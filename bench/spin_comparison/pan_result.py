#!/usr/bin/env python3
"""What one pan run found, from its output: verdict,states,transitions,note (one CSV fragment on stdout).

usage: pan_result.py PAN_OUT EXIT_CODE   (EXIT_CODE 124: the run was stopped by `timeout`)
verdict is ok, deadlock (invalid end states), error (another violation) or unknown: no verdict when the
search did not finish (a timeout, -DMEMLIM reached, "Search not completed"), whatever its error count.
run.sh calls it for every SPIN run; test_pan_result.py checks it.
"""
import re
import sys


def pan_result(t, rc):
    m = re.search(r"errors:\s*(\d+)", t)
    st = re.search(r"(\d+(?:\.\d+)?(?:e\+\d+)?) states, stored", t)
    tr = re.search(r"(\d+(?:\.\d+)?(?:e\+\d+)?) transitions \(= stored\+matched\)", t)
    notes = []
    if "max search depth too small" in t:
        notes.append("max search depth too small")
    # pan stops early at -DMEMLIM ("reached -DMEMLIM bound ... Search not completed") and still prints
    # "errors: 0" and its statistics: that is no verdict.
    if "out of memory" in t or "memory limit" in t.lower() or "-DMEMLIM bound" in t:
        notes.append("out of memory")
    if "Search not completed" in t:
        notes.append("search not completed")
    if rc == "124":
        notes.append("timeout")
    if m is None or any(n in notes for n in ("out of memory", "timeout", "search not completed")):
        verdict = "unknown"
    elif int(m.group(1)) == 0:
        verdict = "ok"
    elif "invalid end state" in t:
        verdict = "deadlock"
    else:
        verdict = "error"
        notes.append(" ".join(l for l in t.splitlines() if l.startswith("pan:"))[:80].replace(",", ";"))
    fmt = lambda x: str(int(float(x.group(1)))) if x else ""
    errs = m.group(1) if m else ""
    return "%s,%s,%s,errors=%s %s" % (verdict, fmt(st), fmt(tr), errs, "; ".join(notes))


if __name__ == "__main__":
    print(pan_result(open(sys.argv[1], errors="replace").read(), sys.argv[2]))
