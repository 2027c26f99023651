#!/usr/bin/env python3
"""M, C, G and tau of a URDF in 50-digit arithmetic (mpmath), at the states of a fixture, to
decide who is right when dob and Pinocchio disagree on an entry (both carry f64 round-off).

    exact_dynamics.py ROBOT.urdf FIXTURE.json [-o OUT.json]

Independent of Pinocchio and of dob, and by a different method than either:
* M = Σ_links m Jvᵀ Jv + Jωᵀ I Jω with the geometric Jacobians of each centre of mass, and
  G = −Σ m Jvᵀ g, in the full coordinates, then reduced with the mimic map q = S q_r + c;
* C is the Christoffel C of controller.md §1 for the reduced M, C_kj = Σ_i ½ (∂M_kj/∂q_i +
  ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, with ∂M/∂q by central differences at step 1e-20 (error ~1e-40);
* tau = M q̈ + C q̇ + G.
The URDF's numbers are taken as the exact decimals written (so "3.141592653589793" is not π).
The output has the format of the fixtures, rounded to f64 at the end; compare with compare.py.
The joint order is pinocchio_reference.py's (imported); mimic chains are resolved here with the
decimals as written.
"""

import argparse
import json
import sys
import xml.etree.ElementTree as ET

import mpmath as mp

sys.dont_write_bytecode = True  # no __pycache__ in the source tree from the import below
from pinocchio_reference import MOVABLE, depth_first_movable, read_urdf  # noqa: E402

mp.mp.dps = 50
STEP = mp.mpf("1e-20")


def numbers(text, default="0 0 0"):
    return mp.matrix([mp.mpf(x) for x in (text or default).split()])


def rot_x(a):
    return mp.matrix([[1, 0, 0], [0, mp.cos(a), -mp.sin(a)], [0, mp.sin(a), mp.cos(a)]])


def rot_y(a):
    return mp.matrix([[mp.cos(a), 0, mp.sin(a)], [0, 1, 0], [-mp.sin(a), 0, mp.cos(a)]])


def rot_z(a):
    return mp.matrix([[mp.cos(a), -mp.sin(a), 0], [mp.sin(a), mp.cos(a), 0], [0, 0, 1]])


def origin(elem):
    """(R, p) of the element's `<origin>` (identity when absent), URDF rpy = Rz Ry Rx."""
    o = elem.find("origin")
    if o is None:
        return mp.eye(3), mp.matrix(3, 1)
    r, p, y = numbers(o.get("rpy"))
    return rot_z(y) * rot_y(p) * rot_x(r), numbers(o.get("xyz"))


def about_axis(a, t):
    """Rotation by t about the unit vector a (Rodrigues)."""
    x, y, z = a
    c, s = mp.cos(t), mp.sin(t)
    v = 1 - c
    return mp.matrix([
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ])


def cross(a, b):
    return mp.matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                      a[0] * b[1] - a[1] * b[0]])


class Robot:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.links = {l.get("name"): l for l in root.findall("link")}
        self.children = {}
        for j in root.findall("joint"):
            self.children.setdefault(j.find("parent").get("link"), []).append(j)
        mimic = {j.get("name"): j.find("mimic") for j in root.findall("joint")}
        names, joints = read_urdf(path)
        order = depth_first_movable(names, joints)
        self.full = [j.name for j in order]
        self.names = [j.name for j in order if j.mimic is None]
        self.S = mp.matrix(len(self.full), len(self.names))
        self.c = mp.matrix(len(self.full), 1)
        for i, name in enumerate(self.full):
            mult, off = mp.mpf(1), mp.mpf(0)
            while mimic[name] is not None:  # q_name = mult·q_master + off, down the chain
                off += mult * mp.mpf(mimic[name].get("offset", "0"))
                mult *= mp.mpf(mimic[name].get("multiplier", "1"))
                name = mimic[name].get("joint")
            self.S[i, self.names.index(name)] = mult
            self.c[i] = off
        child_links = {j.child for j in joints}
        self.root = next(l for l in names if l not in child_links)

    def full_m_and_g(self, q, gravity):
        """M and G in the full coordinates, by a walk from the root carrying the joint axes."""
        n = len(self.full)
        M, G = mp.matrix(n, n), mp.matrix(n, 1)
        stack = [(self.root, mp.eye(3), mp.matrix(3, 1), [])]
        while stack:
            link, R, p, chain = stack.pop()
            inertial = self.links[link].find("inertial")
            if inertial is not None:
                Ri, pi = origin(inertial)
                m = mp.mpf(inertial.find("mass").get("value"))
                e = inertial.find("inertia")
                k = lambda a: mp.mpf(e.get(a, "0"))
                I = mp.matrix([[k("ixx"), k("ixy"), k("ixz")], [k("ixy"), k("iyy"), k("iyz")],
                               [k("ixz"), k("iyz"), k("izz")]])
                com, Rw = p + R * pi, R * Ri
                Iw = Rw * I * Rw.T
                Jv, Jw = mp.matrix(3, n), mp.matrix(3, n)
                for axis, at, prismatic, col in chain:
                    v = axis if prismatic else cross(axis, com - at)
                    for r in range(3):
                        Jv[r, col] = v[r]
                        Jw[r, col] = 0 if prismatic else axis[r]
                M += m * Jv.T * Jv + Jw.T * Iw * Jw
                G -= m * (Jv.T * gravity)
            for j in self.children.get(link, []):
                Ro, po = origin(j)
                Rj, pj = R * Ro, p + R * po
                sub = chain
                if j.get("type") in MOVABLE:
                    ax = j.find("axis")
                    a = numbers(ax.get("xyz") if ax is not None else None, "1 0 0")
                    a = a / mp.norm(a)
                    col = self.full.index(j.get("name"))
                    axis = Rj * a
                    prismatic = j.get("type") == "prismatic"
                    sub = chain + [(axis, pj, prismatic, col)]
                    if prismatic:
                        pj = pj + axis * q[col]
                    else:
                        Rj = Rj * about_axis(a, q[col])
                stack.append((j.find("child").get("link"), Rj, pj, sub))
        return M, G

    def reduced(self, q, gravity):
        M, G = self.full_m_and_g(self.S * q + self.c, gravity)
        return self.S.T * M * self.S, self.S.T * G

    def evaluate(self, q, qd, qdd, gravity):
        n = len(self.names)
        M, G = self.reduced(q, gravity)
        dM = []  # dM[i] = ∂M/∂q_i
        for i in range(n):
            e = mp.matrix(n, 1)
            e[i] = STEP
            dM.append((self.reduced(q + e, gravity)[0] - self.reduced(q - e, gravity)[0])
                      / (2 * STEP))
        C = mp.matrix(n, n)
        for k in range(n):
            for j in range(n):
                C[k, j] = sum((dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * qd[i]
                              for i in range(n)) / 2
        return {"M": M, "C": C, "G": G, "tau": M * qdd + C * qd + G}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("urdf")
    ap.add_argument("fixture", help="a fixture (or states file with joints and gravity)")
    ap.add_argument("-o", "--output", help="JSON file (default: stdout)")
    args = ap.parse_args()
    robot = Robot(args.urdf)
    with open(args.fixture) as f:
        fixture = json.load(f)
    if fixture["joints"] != robot.names:
        sys.exit(f"joints differ: {fixture['joints']} against {robot.names}")
    gravity = mp.matrix([mp.mpf(repr(x)) for x in fixture["gravity"]])
    lines = []
    for s in fixture["states"]:
        vec = lambda k: mp.matrix([mp.mpf(repr(x)) for x in s[k]])
        out = robot.evaluate(vec("q"), vec("qd"), vec("qdd"), gravity)
        state = {k: s[k] for k in ("q", "qd", "qdd")}
        for k, v in out.items():
            rows = [[float(v[i, j]) for j in range(v.cols)] for i in range(v.rows)]
            state[k] = rows if k in ("M", "C") else [r[0] for r in rows]
        lines.append(json.dumps(state))
    text = ('{"joints": ' + json.dumps(robot.names) + ', "gravity": '
            + json.dumps(fixture["gravity"]) + ', "states": [\n' + ",\n".join(lines) + "\n]}\n")
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
