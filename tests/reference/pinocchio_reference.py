#!/usr/bin/env python3
"""Independent reference dynamics for `dob model --eval`, computed with Pinocchio.

Given a URDF, a number of states and a seed, build the fixed-base Pinocchio model,
draw reproducible random states and write, in exactly the `--eval` output format of
architecture.md (plus "qdd"/"tau", issue 2 §5),

    {"joints": [..], "gravity": [0, 0, -9.81],
     "states": [{"q", "qd", "qdd", "M", "C", "G", "tau"}, ..]}

* M from crba (symmetrised), C from computeCoriolisMatrix, G from
  computeGeneralizedGravity, tau from rnea (controller.md §1, eq. (1) with tau_d = 0).
* Joint order: movable joints depth-first from the root link, children in URDF document
  order (architecture.md). This is computed here from the XML, independently of
  Pinocchio, whose own order is permuted into it (they differ on some trees).
* Continuous joints are one angle here; Pinocchio stores them as (cos, sin).
* Mimic joints (issue 2 §2): the model is built with every mimic joint as an independent
  joint (Pinocchio's `mimic=False`) and reduced explicitly with the constant map
  q_full = S q + c read from the URDF's own `<mimic>` tags (mimic of mimic resolved):
  M_r = SᵀMS, C_r = SᵀCS, G_r = SᵀG, tau_r = Sᵀ rnea(S q + c, S qd, S qdd).
  Dependent joints do not appear in "joints".

Every state is also checked, and the worst values printed to stderr:
* Ṁ − 2C skew-symmetric (Ṁ by central finite differences along qd);
* C·qd + G = rnea(q, qd, 0);
* C equal, entry by entry, to the Christoffel-symbol C of controller.md §1 built from a
  central-finite-difference ∂M/∂q (so C is the Christoffel factorisation, not merely
  one with the right C·qd).
The script exits with status 1 if any check exceeds its tolerance.
"""

import argparse
import json
import math
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

MOVABLE = ("revolute", "continuous", "prismatic")
UNSUPPORTED = ("floating", "planar")
GRAVITY = [0.0, 0.0, -9.81]


class UrdfJoint:
    """What this script needs of one top-level URDF `<joint>`."""

    def __init__(self, elem):
        self.name = elem.get("name")
        self.type = elem.get("type")
        self.parent = elem.find("parent").get("link")
        self.child = elem.find("child").get("link")
        limit = elem.find("limit")
        get = (lambda k: float(limit.get(k, "0"))) if limit is not None else (lambda k: 0.0)
        self.lower, self.upper = get("lower"), get("upper")
        self.velocity = get("velocity")
        mimic = elem.find("mimic")
        self.mimic = None
        if mimic is not None:
            self.mimic = (
                mimic.get("joint"),
                float(mimic.get("multiplier", "1")),
                float(mimic.get("offset", "0")),
            )


def read_urdf(path):
    """Top-level joints of the URDF (joints nested in <gazebo>, <transmission>, … ignored)."""
    root = ET.parse(path).getroot()
    links = [l.get("name") for l in root.findall("link")]
    joints = [UrdfJoint(j) for j in root.findall("joint")]
    for j in joints:
        if j.type in UNSUPPORTED:
            sys.exit(f"{path}: joint {j.name!r} is {j.type}; fixed-base manipulators only")
    return links, joints


def depth_first_movable(links, joints):
    """Movable joints depth-first from the root link, children in document order."""
    children = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j)
    child_links = {j.child for j in joints}
    roots = [l for l in links if l not in child_links]
    if len(roots) != 1:
        sys.exit(f"expected one root link, found {roots}")
    order = []

    def visit(link):
        for j in children.get(link, []):
            if j.type in MOVABLE:
                order.append(j)
            visit(j.child)

    visit(roots[0])
    return order


def resolve_mimic(joints_by_name, name):
    """(master, multiplier, offset) with q_name = multiplier·q_master + offset, master independent."""
    mult, off, seen = 1.0, 0.0, {name}
    j = joints_by_name[name]
    while j.mimic is not None:
        master, m, o = j.mimic
        off = off + mult * o
        mult = mult * m
        if master in seen:
            sys.exit(f"mimic cycle through {master!r}")
        seen.add(master)
        j = joints_by_name[master]
    return j.name, mult, off


class Reduced:
    """The Pinocchio model and the constant map from dob's reduced coordinates to it."""

    def __init__(self, path):
        links, joints = read_urdf(path)
        self.model = pin.buildModelFromUrdf(path, mimic=False)
        self.data = self.model.createData()
        self.model.gravity.linear = np.array(GRAVITY)
        by_name = {j.name: j for j in joints}
        order = depth_first_movable(links, joints)
        self.joints = [j for j in order if j.mimic is None]
        self.pin_order = list(self.model.names[1:])
        col = {j.name: k for k, j in enumerate(self.joints)}
        n, nv = len(self.joints), self.model.nv
        if sorted(self.pin_order) != sorted(j.name for j in order):
            sys.exit(f"pinocchio joints {self.pin_order} differ from the URDF's movable joints")
        self.S = np.zeros((nv, n))
        self.c = np.zeros(nv)
        self.q_index = {}  # idx_v -> (idx_q, stored as (cos, sin))
        for jid in range(1, self.model.njoints):
            name = self.model.names[jid]
            jm = self.model.joints[jid]
            if jm.nv != 1:
                sys.exit(f"joint {name!r} has nv = {jm.nv}")
            master, mult, off = resolve_mimic(by_name, name)
            self.S[jm.idx_v, col[master]] = mult
            self.c[jm.idx_v] = off
            self.q_index[jm.idx_v] = (jm.idx_q, jm.nq == 2)

    def names(self):
        return [j.name for j in self.joints]

    def config(self, q_r):
        """Pinocchio configuration vector for reduced angles/positions q_r."""
        angles = self.S @ q_r + self.c
        q = np.zeros(self.model.nq)
        for iv, (iq, is_cs) in self.q_index.items():
            if is_cs:
                q[iq], q[iq + 1] = math.cos(angles[iv]), math.sin(angles[iv])
            else:
                q[iq] = angles[iv]
        return q

    def full_m(self, q):
        M = pin.crba(self.model, self.data, q)
        return np.triu(M) + np.triu(M, 1).T

    def evaluate(self, q_r, qd_r, qdd_r):
        q, v, a = self.config(q_r), self.S @ qd_r, self.S @ qdd_r
        S = self.S
        M = self.full_m(q)
        C = pin.computeCoriolisMatrix(self.model, self.data, q, v).copy()
        G = pin.computeGeneralizedGravity(self.model, self.data, q).copy()
        tau = pin.rnea(self.model, self.data, q, v, a).copy()
        h = pin.rnea(self.model, self.data, q, v, np.zeros(self.model.nv)).copy()
        checks = self.check(q, v, M, C, G, h)
        Mr = S.T @ M @ S
        return {
            "M": 0.5 * (Mr + Mr.T),
            "C": S.T @ C @ S,
            "G": S.T @ G,
            "tau": S.T @ tau,
        }, checks

    def check(self, q, v, M, C, G, h, step=1e-5):
        """Relative worst errors of the three properties in the module doc (full coordinates)."""
        model = self.model
        nv = model.nv
        dM = []
        for i in range(nv):
            e = np.zeros(nv)
            e[i] = step
            dM.append(
                (self.full_m(pin.integrate(model, q, e)) - self.full_m(pin.integrate(model, q, -e)))
                / (2 * step)
            )
        dM = np.array(dM)  # dM[i] = ∂M/∂q_i
        Mdot = np.einsum("ikj,i->kj", dM, v)
        N = Mdot - 2 * C
        scale_c = max(np.abs(C).max(), np.abs(Mdot).max(), 1e-12)
        skew = np.abs(N + N.T).max() / scale_c
        # Christoffel: C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) qd_i
        d = np.transpose(dM, (1, 2, 0))  # d[k, j, i] = ∂M_kj/∂q_i
        chris = 0.5 * (
            np.einsum("kji,i->kj", d, v)
            + np.einsum("kij,i->kj", d, v)
            - np.einsum("ijk,i->kj", d, v)
        )
        christoffel = np.abs(chris - C).max() / scale_c
        scale_h = max(np.abs(h).max(), 1e-12)
        rnea = np.abs(C @ v + G - h).max() / scale_h
        return {"skew": skew, "christoffel": christoffel, "rnea": rnea}


def draw_states(joints, count, seed):
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(count):
        q, qd = [], []
        for j in joints:
            if j.type == "continuous" or j.lower >= j.upper:
                lo, hi = -math.pi, math.pi
            else:
                lo, hi = j.lower, j.upper
            q.append(rng.uniform(lo, hi))
            vmax = j.velocity if j.velocity > 0 else 2.0
            qd.append(rng.uniform(-vmax, vmax))
        qdd = rng.uniform(-2.0, 2.0, len(joints))
        states.append((np.array(q), np.array(qd), qdd))
    return states


def as_list(x):
    return [float(v) for v in x] if x.ndim == 1 else [as_list(r) for r in x]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("urdf")
    ap.add_argument("--states", type=int, default=8)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("-o", "--output", help="JSON file (default: stdout)")
    ap.add_argument("--tol-skew", type=float, default=1e-6, help="finite-difference checks")
    ap.add_argument("--tol-rnea", type=float, default=1e-11)
    args = ap.parse_args()

    red = Reduced(args.urdf)
    worst = {"skew": 0.0, "christoffel": 0.0, "rnea": 0.0}
    lines = []
    for q, qd, qdd in draw_states(red.joints, args.states, args.seed):
        out, checks = red.evaluate(q, qd, qdd)
        for k in worst:
            worst[k] = max(worst[k], checks[k])
        state = {"q": as_list(q), "qd": as_list(qd), "qdd": as_list(qdd)}
        state.update({k: as_list(v) for k, v in out.items()})
        lines.append(json.dumps(state))
    text = (
        '{"joints": ' + json.dumps(red.names())
        + ', "gravity": ' + json.dumps(GRAVITY)
        + ', "states": [\n' + ",\n".join(lines) + "\n]}\n"
    )
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)

    permuted = [n for n in red.pin_order if n in set(red.names())] != red.names()
    print(
        f"{args.urdf}: n = {len(red.joints)} (pinocchio nv = {red.model.nv}), "
        f"worst |Ṁ−2C + (Ṁ−2C)ᵀ| {worst['skew']:.1e}, "
        f"|C − Christoffel(∂M/∂q by FD)| {worst['christoffel']:.1e}, "
        f"|C·qd + G − rnea(q, qd, 0)| {worst['rnea']:.1e} (relative)"
        + ("; pinocchio's joint order differs from the URDF depth-first order" if permuted else ""),
        file=sys.stderr,
    )
    bad = worst["skew"] > args.tol_skew or worst["christoffel"] > args.tol_skew or worst["rnea"] > args.tol_rnea
    if bad:
        print("CHECK FAILED: pinocchio's C is not the Christoffel C, or RNEA disagrees", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
