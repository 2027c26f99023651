#!/usr/bin/env python3
"""Compare two `dob model --eval`-format JSON files entry by entry.

    compare.py A.json B.json [--tol 1e-9] [--floor 1e-6] [--atol 1e-9]

B is the reference (e.g. a fixture of tests/data/reference/). For every quantity
(q, qd, qdd, M, C, G, tau) in every state, each entry's relative difference is

    rel_ij = |a_ij − b_ij| / max(|b_ij|, floor · max_kl |b_kl|, atol)

i.e. relative to the entry itself, except that an entry much smaller than the largest
entry of its own matrix (or vector) in that state — in particular a zero entry — is
measured against `floor` times that largest entry: its digits are round-off of the
larger terms it was computed from, and no f64 algorithm owes it more than that.
`atol` (SI units: kg·m², N·m, N) only matters when a whole matrix is about zero.
The default floor 1e-6 was chosen by measurement, not by tuning dob: two correct
Pinocchio algorithms (crba versus columns of rnea with gravity off) disagree by up to
4.6e-10 on the Panda's M with a floor of 1e-9 (too close to the 1e-9 tolerance to be a
sound test), and by at most 7e-13 on every robot with a floor of 1e-6.

Prints the worst relative difference per quantity (and where); exits 1 if any exceeds
`--tol`, 2 if the files do not describe the same joints, gravity or number of states.
"""

import argparse
import json
import sys

import numpy as np

QUANTITIES = ("q", "qd", "qdd", "M", "C", "G", "tau")


def worst_relative(a, b, floor, atol):
    """(worst rel, index of that entry) for arrays a, b of one quantity in one state."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"shape {a.shape} against {b.shape}")
    if a.size == 0:
        return 0.0, ()
    scale = np.abs(b).max()
    rel = np.abs(a - b) / np.maximum(np.abs(b), max(floor * scale, atol))
    idx = np.unravel_index(np.argmax(rel), rel.shape)
    return float(rel[idx]), tuple(int(i) for i in idx)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b", help="the reference")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--floor", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-9)
    args = ap.parse_args()
    with open(args.a) as f:
        A = json.load(f)
    with open(args.b) as f:
        B = json.load(f)

    if A.get("joints") != B.get("joints"):
        print(f"joints differ:\n  {A.get('joints')}\n  {B.get('joints')}")
        return 2
    if not np.allclose(A.get("gravity", []), B.get("gravity", []), rtol=0, atol=1e-15):
        print(f"gravity differs: {A.get('gravity')} against {B.get('gravity')}")
        return 2
    if len(A["states"]) != len(B["states"]):
        print(f"{len(A['states'])} states against {len(B['states'])}")
        return 2

    worst = {}
    for s, (sa, sb) in enumerate(zip(A["states"], B["states"])):
        for k in QUANTITIES:
            if k not in sa or k not in sb:
                continue
            try:
                rel, idx = worst_relative(sa[k], sb[k], args.floor, args.atol)
            except ValueError as e:
                print(f"state {s}, {k}: {e}")
                return 2
            if k not in worst or rel > worst[k][0]:
                worst[k] = (rel, s, idx)

    failed = False
    for k in QUANTITIES:
        if k not in worst:
            continue
        rel, s, idx = worst[k]
        bad = rel > args.tol
        failed |= bad
        where = "[" + ", ".join(map(str, idx)) + "]"
        print(f"{k:>4}: worst relative difference {rel:.2e} (state {s}, entry {where})"
              + ("  > tol" if bad else ""))
    missing = [k for k in ("M", "C", "G") if k not in worst]
    if missing:
        print(f"not compared (absent from one file): {', '.join(missing)}")
        failed = True
    print(f"{'FAIL' if failed else 'ok'} (tol {args.tol:g}, floor {args.floor:g}, atol {args.atol:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
