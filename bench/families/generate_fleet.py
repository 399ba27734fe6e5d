#!/usr/bin/env python3
"""The fleet family of issue 15: N carts on a shared floor that cross an intersection in turns.

usage: generate_fleet.py N OUTDIR [--collide]

Writes OUTDIR/fleet.pgcdm (the model) and one program file per process. The carts drive on two sets of
lanes that cross: cart k (k = 1..N) drives east along y = Y_k when k is odd, north along x = X_k when it
is even; lanes are 1 m apart and every lane crosses every lane of the other set, so any eastbound and any
northbound cart can meet. Every odd cart carries an arm (folded, waiting on the cart's bed). The carts
take turns through messages: cart 1 drives, then sends `go` to cart 2, which was waiting for it, and so
on; cart k hands its arm `stop` after its drive. Four pillars stand at the corners of the floor.

Only the cart that holds the turn moves, so the pairs that can actually touch are few: the moving cart
and its own arm. A verifier that reasons per pair still meets every pair in every combination.

--collide: the last cart does not wait for its turn (it drives at once and takes `go` afterwards), so it
crosses the intersection while cart 1 does: a collision (when N >= 2 and the last cart is northbound,
N even; for odd N the last cart is eastbound and meets the first northbound cart, cart 2).
"""
import os
import sys

FOLDED_A = 2.2689280275926285
FOLDED_B = -2.2689280275926285


def fleet(n, collide, robots):
    east = [k for k in range(1, n + 1) if k % 2 == 1]
    north = [k for k in range(1, n + 1) if k % 2 == 0]
    lane = {}
    for i, k in enumerate(east):
        lane[k] = (i - (len(east) - 1) / 2.0)
    for i, k in enumerate(north):
        lane[k] = (i - (len(north) - 1) / 2.0)
    half = max(len(east), len(north)) / 2.0 + 2.0  # the lanes run from -half to +half

    def start(k):
        return (-half, lane[k]) if k % 2 == 1 else (lane[k], -half)

    def end(k):
        return (half, lane[k]) if k % 2 == 1 else (lane[k], half)

    def heading(k):
        return 0.0 if k % 2 == 1 else 1.5707963267948966

    files = {}
    for k in range(1, n + 1):
        (x0, y0), (x1, y1) = start(k), end(k)
        lines = ["# fleet cart C%d: %s lane at %s = %g" % (k, "eastbound" if k % 2 else "northbound",
                                                           "y" if k % 2 else "x", lane[k])]
        waits = k > 1
        late = collide and k == n and n >= 2
        wait = ["W%d: receive(m_Idle) {" % k, "  case go() => skip;", "}"]
        if waits and not late:
            lines += wait
        lines.append("D%d: m_MoveFromTo(Pnt(%g, %g, 0), Pnt(%g, %g, 0));" % (k, x0, y0, x1, y1))
        if waits and late:
            lines += wait
        if k % 2 == 1:
            lines.append("send(A%d, stop, 0);" % k)
        if k < n:
            lines.append("send(C%d, go, 0);" % (k + 1))
        files["cart%d.pgcd" % k] = "\n".join(lines) + "\n"
        if k % 2 == 1:
            files["arm%d.pgcd" % k] = "\n".join([
                "# fleet arm A%d: folded on cart C%d's bed until the cart is through" % (k, k),
                "R%d: receive(m_Idle) {" % k,
                "  case stop() => exit(0);",
                "}",
            ]) + "\n"

    model = ["# The fleet family (bench/families/generate_fleet.py %d%s): %d carts, %d arms." %
             (n, " --collide" if collide else "", n, len(east)),
             'import "%s/cart.pgcdm";' % robots,
             'import "%s/repaired.pgcdm";' % robots, ""]
    for k in range(1, n + 1):
        model.append('process C%d : RepairedCart on world runs "cart%d.pgcd";' % (k, k))
        if k % 2 == 1:
            model.append('process A%d : RepairedArm on C%d.bed runs "arm%d.pgcd";' % (k, k, k))
    model.append("")
    for k in east:
        model.append("touching A%d, C%d;" % (k, k))
    model.append("")
    for k in range(1, n + 1):
        (x0, y0) = start(k)
        model.append("initial C%d { x = %g; y = %g; theta = %r; }" % (k, x0, y0, heading(k)))
        if k % 2 == 1:
            model.append("initial A%d { a = %r; b = %r; c = 0; dummy = 0; }" % (k, FOLDED_A, FOLDED_B))
    model.append("")
    for k in range(1, n + 1):
        (x0, y0), (x1, y1) = start(k), end(k)
        at_start = "x == %g && y == %g" % (x0, y0)
        # Where a cart is at its labels: waiting at the start of its lane, or starting its drive there.
        labels = ["D%d: %s;" % (k, at_start)]
        if k > 1:
            labels.insert(0, "W%d: %s;" % (k, at_start) if not (collide and k == n) else
                          "W%d: x == %g && y == %g;" % (k, x1, y1))
        model.append("annotate C%d { %s }" % (k, " ".join(labels)))
        if k % 2 == 1:
            model.append("annotate A%d { R%d: a == %r && b == %r && c == 0; }" % (k, k, FOLDED_A, FOLDED_B))
    model.append("")
    corner = half + 1.0
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        model.append("obstacle pillar%d = box(world, point(%g, %g, 0.5), vector(0.2, 0.2, 0.5));" %
                     (i + 1, sx * corner, sy * corner))
    files["fleet.pgcdm"] = "\n".join(model) + "\n"
    return files


ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    n = int(args[0])
    if n < 1:
        sys.exit("N must be at least 1")
    out = args[1]
    os.makedirs(out, exist_ok=True)
    # The robot types by a path relative to the model, so that a generated model can be moved with the tree.
    robots = os.path.relpath(os.path.join(ROOT, "models", "robots"), os.path.abspath(out))
    for name, text in fleet(n, "--collide" in sys.argv, robots).items():
        with open(os.path.join(out, name), "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
