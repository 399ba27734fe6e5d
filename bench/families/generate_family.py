#!/usr/bin/env python3
"""Scalable families of PGCD programs for the benchmarks against SPIN.

usage: generate_family.py FAMILY N OUTDIR

Writes one .pgcd file per process into OUTDIR and OUTDIR/args.txt, one `NAME=FILE` per line, the
arguments of `pgcd-mc --deadlock` (and `--emit-promela`).  Also OUTDIR/expected.txt: the verdict the
family is built to have ("ok" or "deadlock"), a sanity check only; the benchmark reports what the
tools say.

Families (N >= 1 unless noted):
  relay            N carts in a line (N >= 2).  C1 loads K = N objects one after the other (Load, then
                   MoveCart: two rounds per object) and hands each to C2; every cart receives from its left neighbour (waiting motion Idle), drives
                   (MoveCart) and hands the object to its right neighbour; the last cart delivers it.  Objects travel two carts apart.
                   Then C1 drives back and sends `done` down the line, every cart parks (one motion),
                   forwards it and terminates, and the
                   last cart answers C1 with `ack`.  Several objects are in flight at once, so hand-overs
                   on disjoint pairs of carts interleave.  Deadlock-free, terminates.
  turntable        a turntable T and N arms around it.  T grants the turn to A1, ..., AN in order
                   (send turn, wait for done, rotate by 2*pi/N); an arm waits for its turn, grabs,
                   places the part on its left or right tray (it alternates: a tracked toggle per arm,
                   so 2^N data states) and returns the turn.  Deadlock-free, loops forever.
  fetch            one arm A serving N carriers in round-robin order: the arm calls carrier k, k drives
                   in and reports, the arm grabs the object and tells k, k drives away while the arm
                   folds and calls the next one.  Deadlock-free, loops forever.
  docking          N robots (N >= 2) share M = ceil(N/2) docking stations; robot i docks at station
                   ((i-1) mod M) + 1.  Every robot approaches, requests its station (send arrive),
                   waits for `dock`, docks, sends `leave` and departs, forever.  A station, once it
                   granted a robot, listens only for `leave`: the two robots of a station request it
                   in the same round (crossed requests), the second request cannot be received, the
                   sender is not at a motion point, so time stops while the first robot still has to
                   dock: a DEADLOCK (SEMANTICS section 4: a send whose receiver is busy).
  docking-repaired the same robots; a station accepts `arrive` at all times and queues the request
                   (one tracked flag per robot of the station), granting in turn on `leave`.
                   Deadlock-free.
  patrol           N carts P1..PN and a base B: local nondeterminism between motions.  A cart scans,
                   avoids an obstacle or not (`if (blocked)`, untracked: never assigned), drives while
                   `far` (untracked) holds, counts its laps (tracked, 0..1) and every second lap reports
                   to B and waits for `ok`.  B takes reports from any cart (an any-sender receive) and
                   answers at once, in zero time.  Deadlock-free, loops forever.
  patrol-deadlock  the same carts; B logs (a motion) after each answer, so a cart that reports while B
                   logs blocks at its send: a DEADLOCK (N >= 2: two carts report in one round).
  collect          N workers W1..WN and a collector C.  A worker works while `more` (untracked), then
                   sends `result(i)` or, when `broken` (untracked), `fail(i)` to C, and waits for C's
                   `ack`.  C takes both labels from any worker (an any-sender receive) and answers at
                   once; after every second result (a tracked toggle) it waits in a receive whose
                   waiting motion is Store, so it is never busy when a worker sends.  Deadlock-free,
                   loops forever.
  collect-deadlock the same, but a worker whose job failed asks C to `retry` before it waits for the ack,
                   a label C never takes: a DEADLOCK once a job breaks.
  pipeline         a producer P, N stages S1..SN and a sink K: N items in flight.  P loads and sends an
                   item (its number, tracked) to S1 every round, N of them, then stops; stage i receives
                   from its left neighbour, works on the item in one motion whose argument depends on
                   `heavy` (untracked) and hands it to its right neighbour, forever; K takes items
                   forever.  A stage is back at its receive when the next item comes.  Deadlock-free
                   (idle forever at the end).
  pipeline-deadlock the same, but a heavy item takes an extra motion (Inspect), so the next item finds
                   the stage busy and its sender blocks: a DEADLOCK (N >= 2).

The last six families are built to be hard for partial-order reduction (issue 16): branches on
untracked data between motions, receives that accept several senders, several items in flight.
"""
import math
import os
import sys

FAMILIES = ("relay", "turntable", "fetch", "docking", "docking-repaired", "patrol", "patrol-deadlock",
            "collect", "collect-deadlock", "pipeline", "pipeline-deadlock")


def relay(n):
    assert n >= 2, "relay needs N >= 2"
    k_objects = n
    progs = {}
    first = [
        "# relay, cart C1: loads %d objects one after the other and hands each to C2," % k_objects,
        "# then sends done down the line and waits for the last cart's ack.",
        "n = 0;",
        "while (n < %d) {" % k_objects,
        "  C1L: Load;",
        "  C1M: MoveCart(0, 0, 0, 0.3);",
        "  send(C2, obj, 1);",
        "  n = n + 1;",
        "}",
        "C1E: MoveCart(0.3, 0, 0, -0.3);",
        "send(C2, done, 0);",
        "C1W: receive(C%d, Idle) {" % n,
        "  case ack() => skip;",
        "}",
    ]
    progs["C1"] = first
    for i in range(2, n + 1):
        last = i == n
        x = 0.3 * (i - 1)
        body = [
            "# relay, cart C%d: receives from C%d, drives, hands over to %s." % (
                i, i - 1, "nobody (delivers)" if last else "C%d" % (i + 1)),
            "running = true;",
            "while (running) {",
            "  C%dR: receive(C%d, Idle) {" % (i, i - 1),
            "    case obj(v) => {",
            "      C%dM: MoveCart(%g, 0, 0, 0.3);" % (i, x),
        ]
        if not last:
            body += ["      send(C%d, obj, v);" % (i + 1)]
        body += [
            "    }",
            "    case done() => {",
            "      C%dP: Park;" % i,
        ]
        if last:
            body += ["      send(C1, ack, 0);"]
        else:
            body += ["      send(C%d, done, 0);" % (i + 1)]
        body += [
            "      running = false;",
            "    }",
            "  }",
            "}",
        ]
        progs["C%d" % i] = body
    return progs, "ok"


def turntable(n):
    progs = {}
    t = ["# turntable T: grants the turn to A1..A%d in order, rotating between turns." % n,
         "while (true) {"]
    for i in range(1, n + 1):
        t += [
            "  send(A%d, turn, %d);" % (i, i),
            "  T%dW: receive(A%d, Idle) {" % (i, i),
            "    case done() => skip;",
            "  }",
            "  T%dR: Rotate(%.17g);" % (i, 2 * math.pi / n),
        ]
    t += ["}"]
    progs["T"] = t
    for i in range(1, n + 1):
        progs["A%d" % i] = [
            "# turntable, arm A%d: waits for its turn, grabs, places on the left or right tray" % i,
            "# (alternating), returns the turn.",
            "left = true;",
            "while (true) {",
            "  A%dW: receive(T, Idle) {" % i,
            "    case turn(k) => skip;",
            "  }",
            "  A%dG: Grab(%d);" % (i, i),
            "  if (left) {",
            "    A%dL: Place(-1);" % i,
            "  } else {",
            "    A%dP: Place(1);" % i,
            "  }",
            "  left = !left;",
            "  send(T, done, 0);",
            "}",
        ]
    return progs, "ok"


def fetch(n):
    progs = {}
    a = ["# fetch, arm A: serves carriers C1..C%d in round-robin order." % n, "while (true) {"]
    for k in range(1, n + 1):
        a += [
            "  send(C%d, come, 0);" % k,
            "  A%dW: receive(C%d, Idle) {" % (k, k),
            "    case here(loc) => skip;",
            "  }",
            "  A%dG: Grab(2.2, 0, 0);" % k,
            "  send(C%d, grabbed, 0);" % k,
            "  A%dF: Fold;" % k,
        ]
    a += ["}"]
    progs["A"] = a
    for k in range(1, n + 1):
        progs["C%d" % k] = [
            "# fetch, carrier C%d: waits to be called, drives in, reports, waits for the grab," % k,
            "# drives away.",
            "while (true) {",
            "  C%dW: receive(A, Idle) {" % k,
            "    case come() => skip;",
            "  }",
            "  C%dA: MoveCart(0, 0, 0, 2);" % k,
            "  send(A, here, %d);" % k,
            "  C%dG: receive(A, Idle) {" % k,
            "    case grabbed() => skip;",
            "  }",
            "  C%dL: MoveCart(2, 0, 0, -2);" % k,
            "}",
        ]
    return progs, "ok"


def docking(n, repaired):
    assert n >= 2, "docking needs N >= 2"
    m = (n + 1) // 2
    users = {j: [i for i in range(1, n + 1) if (i - 1) % m + 1 == j] for j in range(1, m + 1)}
    progs = {}
    for i in range(1, n + 1):
        j = (i - 1) % m + 1
        progs["R%d" % i] = [
            "# docking, robot R%d: docks at station S%d, forever." % (i, j),
            "while (true) {",
            "  R%dA: MoveCart(0, %d, 0, 1);" % (i, i),
            "  send(S%d, arrive, %d);" % (j, i),
            "  R%dW: receive(S%d, Idle) {" % (i, j),
            "    case dock() => skip;",
            "  }",
            "  R%dD: Dock(%d);" % (i, j),
            "  send(S%d, leave, %d);" % (j, i),
            "  R%dL: MoveCart(1, %d, 0, -1);" % (i, i),
            "}",
        ]
    for j in range(1, m + 1):
        us = users[j]
        if not repaired:
            s = ["# docking, station S%d (robots %s): grants the first request, then listens only" % (
                j, ", ".join("R%d" % u for u in us)),
                 "# for leave (a second request blocks its sender: deadlock).",
                 "while (true) {",
                 "  S%dF: receive(Idle) {" % j,
                 "    case arrive(k) => {"]
            s += grant_chain(us, "k", "      ")
            s += ["    }",
                  "  }",
                  "  S%dB: receive(Idle) {" % j,
                  "    case leave(k) => skip;",
                  "  }",
                  "}"]
        else:
            s = ["# docking-repaired, station S%d (robots %s): accepts requests at all times," % (
                j, ", ".join("R%d" % u for u in us)),
                 "# queues them (one flag per robot) and grants in turn.",
                 "h = 0;"]
            s += ["w%d = false;" % u for u in us]
            s += ["while (true) {",
                  "  S%dF: receive(Idle) {" % j,
                  "    case arrive(k) => {",
                  "      if (h == 0) {",
                  "        h = k;"]
            s += grant_chain(us, "k", "        ")
            s += ["      } else {"]
            s += flag_chain(us, "k", "        ")
            s += ["      }",
                  "    }",
                  "    case leave(k) => {",
                  "      h = 0;"]
            s += release_chain(us, "      ")
            s += ["    }",
                  "  }",
                  "}"]
        progs["S%d" % j] = s
    return progs, ("ok" if repaired else "deadlock")


def grant_chain(us, var, ind):
    out = []
    for idx, u in enumerate(us):
        if len(us) == 1:
            out.append(ind + "send(R%d, dock, 0);" % u)
        elif idx == 0:
            out.append(ind + "if (%s == %d) send(R%d, dock, 0);" % (var, u, u))
        elif idx == len(us) - 1:
            out.append(ind + "else send(R%d, dock, 0);" % u)
        else:
            out.append(ind + "else if (%s == %d) send(R%d, dock, 0);" % (var, u, u))
    return out


def flag_chain(us, var, ind):
    out = []
    for idx, u in enumerate(us):
        if len(us) == 1:
            out.append(ind + "w%d = true;" % u)
        elif idx == 0:
            out.append(ind + "if (%s == %d) w%d = true;" % (var, u, u))
        elif idx == len(us) - 1:
            out.append(ind + "else w%d = true;" % u)
        else:
            out.append(ind + "else if (%s == %d) w%d = true;" % (var, u, u))
    return out


def release_chain(us, ind):
    out = []
    for idx, u in enumerate(us):
        kw = "if" if idx == 0 else "} else if"
        out.append(ind + "%s (w%d) {" % (kw, u))
        out.append(ind + "  w%d = false;" % u)
        out.append(ind + "  h = %d;" % u)
        out.append(ind + "  send(R%d, dock, 0);" % u)
    out.append(ind + "}")
    return out


def answer_chain(us, var, label, ind, prefix):
    """if (var == u) send(<prefix>u, label, 0); else if ... for every u of us."""
    out = []
    for idx, u in enumerate(us):
        if len(us) == 1:
            out.append(ind + "send(%s%d, %s, 0);" % (prefix, u, label))
        elif idx == 0:
            out.append(ind + "if (%s == %d) send(%s%d, %s, 0);" % (var, u, prefix, u, label))
        elif idx == len(us) - 1:
            out.append(ind + "else send(%s%d, %s, 0);" % (prefix, u, label))
        else:
            out.append(ind + "else if (%s == %d) send(%s%d, %s, 0);" % (var, u, prefix, u, label))
    return out


def patrol(n, deadlock):
    progs = {}
    carts = list(range(1, n + 1))
    b = ["# patrol, base B: answers every report at once%s." % (
        " and then logs it (a motion: a cart reporting meanwhile blocks)" if deadlock else ""),
         "while (true) {",
         "  BW: receive(Idle) {",
         "    case report(k) => {"]
    b += answer_chain(carts, "k", "ok", "      ", "P")
    if deadlock:
        b += ["      BL: Log;"]
    b += ["    }", "  }", "}"]
    progs["B"] = b
    for i in carts:
        progs["P%d" % i] = [
            "# patrol, cart P%d: scans, avoids when blocked, drives while far (both untracked)," % i,
            "# reports every second lap.",
            "laps = 0;",
            "while (true) {",
            "  P%dS: Scan(%d);" % (i, i),
            "  if (blocked) {",
            "    P%dA: Avoid;" % i,
            "  } else {",
            "    skip;",
            "  }",
            "  while (far) {",
            "    P%dD: Drive(1);" % i,
            "  }",
            "  laps = laps + 1;",
            "  if (laps == 2) {",
            "    laps = 0;",
            "    send(B, report, %d);" % i,
            "    P%dW: receive(B, Idle) {" % i,
            "      case ok() => skip;",
            "    }",
            "  }",
            "}",
        ]
    return progs, ("deadlock" if deadlock and n >= 2 else "ok")


def collect(n, deadlock):
    progs = {}
    ws = list(range(1, n + 1))
    def receive(label, motion, got):
        # One receive of C: a result sets `got`, a failure does not; both are answered to their sender.
        r = ["    %s: receive(%s) {" % (label, motion), "      case result(k) => {", "        got = %d;" % got]
        r += answer_chain(ws, "k", "ack", "        ", "W")
        r += ["      }", "      case fail(k) => {"]
        r += answer_chain(ws, "k", "ack", "        ", "W")
        return r + ["      }", "    }"]

    c = ["# collect, collector C: takes results and failures from any worker and answers the sender;",
         "# after every second result it stores while it waits (the waiting motion of its receive).",
         "got = 0;",
         "while (true) {",
         "  if (got == 0) {"]
    c += receive("CW", "Idle", 1)
    c += ["  } else {"]
    c += receive("CS", "Store", 0)
    c += ["  }", "}"]
    progs["C"] = c
    for i in ws:
        w = ["# collect, worker W%d: works while more (untracked), reports a result or a failure," % i,
             "# waits for the ack.",
             "while (true) {",
             "  W%dJ: Work(%d);" % (i, i),
             "  while (more) {",
             "    W%dM: Work(%d);" % (i, i),
             "  }",
             "  if (broken) {",
             "    send(C, fail, %d);" % i]
        if deadlock:
            w += ["    send(C, retry, %d);" % i]
        w += ["  } else {",
              "    send(C, result, %d);" % i,
              "  }",
              "  W%dA: receive(C, Idle) {" % i,
              "    case ack() => skip;",
              "  }",
              "}"]
        progs["W%d" % i] = w
    return progs, ("deadlock" if deadlock else "ok")


def pipeline(n, deadlock):
    progs = {}
    progs["P"] = [
        "# pipeline, producer P: loads %d items, one a round, and sends each to S1, then stops." % n,
        "i = 0;",
        "while (i < %d) {" % n,
        "  PL: Load;",
        "  send(S1, item, i);",
        "  i = i + 1;",
        "}",
    ]
    for i in range(1, n + 1):
        left = "P" if i == 1 else "S%d" % (i - 1)
        right = "K" if i == n else "S%d" % (i + 1)
        body = [
            "# pipeline%s, stage S%d: receives from %s, works on the item (harder when heavy," % (
                "-deadlock" if deadlock else "", i, left),
            "# untracked), hands it on to %s." % right,
            "while (true) {",
            "  S%dR: receive(%s, Idle) {" % (i, left),
            "    case item(v) => skip;",
            "  }",
            "  if (heavy) {"]
        if deadlock:
            body += ["    S%dI: Inspect(%d);" % (i, i)]
        body += [
            "    S%dH: Work(2);" % i,
            "  } else {",
            "    S%dL: Work(1);" % i,
            "  }",
            "  send(%s, item, v);" % right,
            "}",
        ]
        progs["S%d" % i] = body
    progs["K"] = [
        "# pipeline, sink K: takes items forever.",
        "while (true) {",
        "  KR: receive(S%d, Idle) {" % n,
        "    case item(v) => skip;",
        "  }",
        "}",
    ]
    return progs, ("deadlock" if deadlock and n >= 2 else "ok")

def main(argv):
    if len(argv) != 4 or argv[1] not in FAMILIES:
        sys.stderr.write("usage: generate_family.py {%s} N OUTDIR\n" % "|".join(FAMILIES))
        return 2
    family, n, outdir = argv[1], int(argv[2]), argv[3]
    if family == "relay":
        progs, expected = relay(n)
    elif family == "turntable":
        progs, expected = turntable(n)
    elif family == "fetch":
        progs, expected = fetch(n)
    elif family.startswith("patrol"):
        progs, expected = patrol(n, family.endswith("-deadlock"))
    elif family.startswith("collect"):
        progs, expected = collect(n, family.endswith("-deadlock"))
    elif family.startswith("pipeline"):
        progs, expected = pipeline(n, family.endswith("-deadlock"))
    else:
        progs, expected = docking(n, family == "docking-repaired")
    os.makedirs(outdir, exist_ok=True)
    args = []
    for name, lines in progs.items():
        path = os.path.join(outdir, name + ".pgcd")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        args.append("%s=%s" % (name, path))
    with open(os.path.join(outdir, "args.txt"), "w") as f:
        f.write("\n".join(args) + "\n")
    with open(os.path.join(outdir, "expected.txt"), "w") as f:
        f.write(expected + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
