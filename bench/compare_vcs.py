#!/usr/bin/env python3
"""Compares two pgcd-mc binaries VC by VC on models (a change that should not alter verdicts).

usage: bench/compare_vcs.py OLD_PGCD_MC NEW_PGCD_MC MODEL.pgcdm ...
Runs `pgcd-mc --collisions MODEL --json -j1 -q` with both and prints, per model, the VC counts, the pairs
the new one proves apart by the broad phase, and every VC whose verdict, vacuity or box count differs.
A VC id the new binary no longer has is listed unless the old one proved it by the broad phase (the pairs
apart of the footprint groups are not VCs). Exit 1 when any difference is found.
"""
import json
import subprocess
import sys


def run(binary, model):
    out = subprocess.run([binary, "--collisions", model, "--json", "-j1", "-q"], capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    old, new = sys.argv[1], sys.argv[2]
    bad = False
    for model in sys.argv[3:]:
        o, n = run(old, model), run(new, model)
        ov = {v["id"]: v for v in o["vcs"]}
        nv = {v["id"]: v for v in n["vcs"]}
        diffs = []
        for i, v in nv.items():
            w = ov.get(i)
            if w is None:
                diffs.append("new VC %s" % i)
            elif (v["verdict"], v["vacuous"], v["boxes"]) != (w["verdict"], w["vacuous"], w["boxes"]):
                diffs.append("%s: %s/%s/%s -> %s/%s/%s" % (i, w["verdict"], w["vacuous"], w["boxes"],
                                                           v["verdict"], v["vacuous"], v["boxes"]))
        for i, w in ov.items():
            if i not in nv and not w["how"].startswith("broad phase"):
                diffs.append("gone %s (%s)" % (i, w["how"][:80]))
        print("%s: old %d VCs, new %d VCs and %s pairs apart, verdict %s -> %s, %d differences"
              % (model, len(ov), len(nv), n["summary"].get("pairs_apart", 0), o["verdict"], n["verdict"], len(diffs)))
        for d in diffs[:20]:
            print("    " + d)
        bad = bad or bool(diffs) or o["verdict"] != n["verdict"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
