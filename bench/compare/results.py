#!/usr/bin/env python3
"""Same results before and after a refactoring: a snapshot of every verdict, then a diff.

usage: results.py snapshot OUTDIR [--cli PGCD_MC] [--families-up-to N]
       results.py diff BEFORE AFTER [--ignore KEY ...]

`snapshot` runs `pgcd-mc --deadlock --json` and `--collisions --json` on every model in models/ and
`--deadlock --json` and `--emit-promela` on every family of bench/families for N = 2 .. N (default 4),
and writes one file per run into OUTDIR with what varies between runs taken out (seconds, memory,
states per second). `diff` compares two snapshots file by file and exits 1 on any difference, printing
it; --ignore KEY leaves a key out of the JSON results on both sides (one that the change adds on
purpose, say). Take a snapshot with the old binary, one with the new, then diff them.
"""
import argparse
import difflib
import glob
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Keys whose values are measurements of the run, not results.
VARYING = {"seconds", "peak_memory_bytes", "bytes_per_state", "states_per_second"}
FAMILIES = ["relay", "turntable", "fetch", "docking", "docking-repaired"]


def without_keys(value, keys):
    if isinstance(value, dict):
        return {k: without_keys(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [without_keys(v, keys) for v in value]
    return value


def run(cli, args, timeout=600):
    p = subprocess.run([cli] + args, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout


def write_json(path, status, out):
    try:
        body = without_keys(json.loads(out), VARYING)
    except json.JSONDecodeError:
        body = {"unparsable_output": out}
    with open(path, "w") as f:
        json.dump({"exit": status, "result": body}, f, indent=1, sort_keys=True)
        f.write("\n")


def snapshot(outdir, cli, families_up_to):
    os.makedirs(outdir, exist_ok=True)
    models = sorted(m for m in glob.glob(os.path.join(ROOT, "models", "*", "*.pgcdm"))
                    if os.sep + "robots" + os.sep not in m)
    for model in models:
        name = os.path.relpath(model, os.path.join(ROOT, "models")).replace(os.sep, "__")
        for command in ("--deadlock", "--collisions"):
            status, out = run(cli, [command, model, "--json", "--quiet"])
            write_json(os.path.join(outdir, name + command + ".json"), status, out)
            print(f"{name} {command}: exit {status}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for family in FAMILIES:
            for n in range(2, families_up_to + 1):
                where = os.path.join(tmp, f"{family}-{n}")
                subprocess.run([sys.executable, os.path.join(ROOT, "bench", "families", "generate_family.py"),
                                family, str(n), where], check=True)
                with open(os.path.join(where, "args.txt")) as f:
                    programs = f.read().split()
                status, out = run(cli, ["--deadlock"] + programs + ["--json", "--quiet"])
                out = out.replace(where, "FAMILY")  # the generated files' directory is temporary
                write_json(os.path.join(outdir, f"family-{family}-{n}--deadlock.json"), status, out)
                status, out = run(cli, ["--emit-promela"] + programs)
                with open(os.path.join(outdir, f"family-{family}-{n}.pml"), "w") as f:
                    f.write(f"exit {status}\n" + out.replace(where, "FAMILY"))
                print(f"family {family} {n}: exit {status}", flush=True)


def readable(path, ignore):
    with open(path) as f:
        text = f.read()
    if path.endswith(".json") and ignore:
        text = json.dumps(without_keys(json.loads(text), ignore), indent=1, sort_keys=True) + "\n"
    return text.splitlines(keepends=True)


def diff(before, after, ignore):
    names = sorted(set(os.listdir(before)) | set(os.listdir(after)))
    different = 0
    for name in names:
        a, b = os.path.join(before, name), os.path.join(after, name)
        if not os.path.exists(a) or not os.path.exists(b):
            print(f"only in {'after' if not os.path.exists(a) else 'before'}: {name}")
            different += 1
            continue
        lines_a, lines_b = readable(a, ignore), readable(b, ignore)
        if lines_a != lines_b:
            different += 1
            sys.stdout.writelines(difflib.unified_diff(lines_a, lines_b, a, b, n=2))
    print(f"{len(names)} results compared, {different} differ")
    return 1 if different else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("snapshot")
    s.add_argument("outdir")
    s.add_argument("--cli", default=os.path.join(ROOT, "build", "cli", "pgcd-mc"))
    s.add_argument("--families-up-to", type=int, default=4)
    d = sub.add_parser("diff")
    d.add_argument("before")
    d.add_argument("after")
    d.add_argument("--ignore", nargs="*", default=[])
    args = parser.parse_args()
    if args.command == "snapshot":
        snapshot(args.outdir, args.cli, args.families_up_to)
        return 0
    return diff(args.before, args.after, set(args.ignore))


if __name__ == "__main__":
    sys.exit(main())
