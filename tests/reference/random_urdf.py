#!/usr/bin/env python3
"""Seeded generator of random valid URDF files of fixed-base robots, written the way people
write them, to test `dob model --eval` against Pinocchio on robots nobody has looked at.

    random_urdf.py SEED [-o FILE.urdf]

The same seed always gives the same text (Python's `random.Random(seed)` only). A robot has:

* a kinematic tree, not only a chain, with 1–9 movable joints (revolute, continuous, prismatic)
  under a root link (sometimes "world" with a fixed joint to a massive "base_link"), fixed joints
  between movable ones and fixed leaves (tool frames, sensors, with or without mass);
* joint origins with random xyz and rpy, each angle 0, an exact multiple of π/2 written in full
  precision, or a general angle; origins, rpy and axes sometimes left out (URDF defaults);
* axes along ± coordinate axes, unnormalised ("0 2 0", "1 1 0", "0 0 -3") or general;
* links with and without `<inertial>`; an inertial origin with general rpy; a full inertia
  tensor (a box's principal moments, so positive definite and within the triangle inequality,
  turned by a random rotation) written in that inertial frame; some point masses;
* `<mimic>` joints (multiplier ≠ 1 or left out, offset or none, mimic of a mimic, a master
  before or after its follower in the file), position/velocity/effort limits (some empty,
  continuous joints with velocity and effort only), `<dynamics>`;
* `<visual>`/`<collision>` with `package://` meshes and primitives, `<material>`s and a
  `<transmission>` block, which dob ignores;
* links and joints sometimes in shuffled document order (the joint order is depth-first with
  children in document order, architecture.md).

Every movable joint moves mass (dob rejects one that does not, issue 2 §3): the subtree of each
movable joint holds a link with mass and a positive definite inertia, and a follower that is a
descendant of its master never has multiplier −1 (which could cancel a coaxial master's motion).
"""

import argparse
import math
import random
import sys

MOVABLE = ("revolute", "continuous", "prismatic")
ROTATIONAL = ("revolute", "continuous")


def num(x):
    """Shortest round-trip text of a float; integers without a decimal point."""
    if x == 0:
        return "0"
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def vec(v):
    return " ".join(num(x) for x in v)


def rpy_matrix(r, p, y):
    """URDF rotation Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


class Generator:
    def __init__(self, seed):
        self.rng = random.Random(seed)
        self.name = f"random_{seed}"

    # --- numbers -------------------------------------------------------------------------
    def angle(self):
        """0, an exact multiple of π/2, or a general angle."""
        u = self.rng.random()
        if u < 0.45:
            return 0.0
        if u < 0.75:
            return self.rng.choice((-1, 1, 2, -2)) * math.pi / 2
        return self.rng.uniform(-math.pi, math.pi)

    def length(self, scale):
        u = self.rng.random()
        if u < 0.3:
            return 0.0
        if u < 0.5:
            return round(self.rng.uniform(-scale, scale), 3)
        return self.rng.uniform(-scale, scale)

    def origin(self, scale=0.4, omit=0.1):
        """`<origin .../>` text (or "" for the URDF default)."""
        if self.rng.random() < omit:
            return ""
        xyz = [self.length(scale) for _ in range(3)]
        rpy = [self.angle() for _ in range(3)]
        parts = []
        if any(xyz) or self.rng.random() < 0.5:
            parts.append(f'xyz="{vec(xyz)}"')
        if any(rpy) or self.rng.random() < 0.5:
            parts.append(f'rpy="{vec(rpy)}"')
        return f"<origin {' '.join(parts)}/>"

    def axis(self):
        """`<axis .../>` text (or "" for the default 1 0 0): never the zero vector."""
        u = self.rng.random()
        if u < 0.1:
            return ""
        if u < 0.55:
            v = [0, 0, 0]
            v[self.rng.randrange(3)] = self.rng.choice((1, -1))
        elif u < 0.8:
            v = self.rng.choice(([0, 2, 0], [1, 1, 0], [0, 0, -3], [0, -1, 1], [1, 0, 1],
                                 [0.5, 0, 0], [-1, -1, -1]))
        else:
            v = [self.rng.uniform(-1, 1) for _ in range(3)]
            if max(abs(x) for x in v) < 0.1:
                v[0] = 1.0
        return f'<axis xyz="{vec(v)}"/>'

    # --- inertia -------------------------------------------------------------------------
    def inertial(self):
        """`<inertial>` of a solid box: positive definite tensor in a rotated inertial frame."""
        rng = self.rng
        m = rng.uniform(0.05, 8.0)
        a, b, c = (rng.uniform(0.02, 0.5) for _ in range(3))
        d = [m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)]
        r = rpy_matrix(*(rng.uniform(-math.pi, math.pi) for _ in range(3)))
        if rng.random() < 0.3:
            r = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
        inertia = [[sum(r[i][k] * d[k] * r[j][k] for k in range(3)) for j in range(3)]
                   for i in range(3)]
        xyz = [self.length(0.2) for _ in range(3)]
        rpy = [rng.uniform(-math.pi, math.pi) if rng.random() < 0.5 else self.angle()
               for _ in range(3)]
        origin = "" if rng.random() < 0.1 else f'<origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'
        return self.inertial_text(m, inertia, origin)

    def point_mass(self):
        m = self.rng.uniform(0.01, 1.0)
        xyz = [self.length(0.1) for _ in range(3)]
        zero = [[0.0] * 3 for _ in range(3)]
        return self.inertial_text(m, zero, f'<origin xyz="{vec(xyz)}"/>')

    @staticmethod
    def inertial_text(m, i, origin):
        lines = ["<inertial>"]
        if origin:
            lines.append("  " + origin)
        lines.append(f'  <mass value="{num(m)}"/>')
        lines.append(
            f'  <inertia ixx="{num(i[0][0])}" ixy="{num(i[0][1])}" ixz="{num(i[0][2])}" '
            f'iyy="{num(i[1][1])}" iyz="{num(i[1][2])}" izz="{num(i[2][2])}"/>'
        )
        lines.append("</inertial>")
        return lines

    # --- geometry ------------------------------------------------------------------------
    def geometry(self, link):
        rng = self.rng
        u = rng.random()
        if u < 0.5:
            ext = rng.choice(("stl", "dae", "STL"))
            scale = ' scale="0.001 0.001 0.001"' if rng.random() < 0.3 else ""
            return f'<mesh filename="package://{self.name}_description/meshes/{link}.{ext}"{scale}/>'
        if u < 0.7:
            return f'<box size="{vec([round(rng.uniform(0.02, 0.3), 3) for _ in range(3)])}"/>'
        if u < 0.9:
            return f'<cylinder radius="{num(round(rng.uniform(0.01, 0.1), 3))}" length="0.2"/>'
        return '<sphere radius="0.05"/>'

    def shapes(self, link):
        lines = []
        if self.rng.random() < 0.5:
            lines += ["<visual>", "  " + (self.origin(0.1, 0.3) or '<origin xyz="0 0 0"/>'),
                      f"  <geometry>{self.geometry(link)}</geometry>"]
            if self.rng.random() < 0.5:
                lines.append('  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>')
            lines.append("</visual>")
        if self.rng.random() < 0.4:
            lines += ["<collision>", f"  <geometry>{self.geometry(link)}</geometry>",
                      "</collision>"]
        return lines

    # --- the robot -----------------------------------------------------------------------
    def build(self):
        rng = self.rng
        links = {}  # name -> {"inertial": lines or None, "box": has a box inertia, "shapes": lines}
        joints = []  # dicts: name, type, parent, child, mimic
        parent_of = {}

        def add_link(name, massive):
            if massive is None:
                u = rng.random()
                box = u < 0.65
                inertial = self.inertial() if box else self.point_mass() if u < 0.72 else None
            else:
                box = massive
                inertial = self.inertial() if massive else None
            links[name] = {"inertial": inertial, "box": box, "shapes": self.shapes(name)}

        def add_joint(kind, parent, child):
            count = sum(j["type"] in MOVABLE for j in joints)
            name = f"{child}_joint" if kind == "fixed" else f"joint{count + 1}"
            joints.append({"name": name, "type": kind, "parent": parent, "child": child,
                           "mimic": None})
            parent_of[child] = parent
            return joints[-1]

        if rng.random() < 0.4:
            add_link("world", False)
            add_link("base_link", True)
            add_joint("fixed", "world", "base_link")
        else:
            add_link("base_link", rng.random() < 0.6)
        attach = ["base_link"]  # links a movable joint may hang from
        n = rng.randint(1, 9)
        for k in range(1, n + 1):
            parent = attach[-1] if rng.random() < 0.6 else rng.choice(attach)
            if rng.random() < 0.25:
                mid = f"link{k}_mount"
                add_link(mid, None)
                add_joint("fixed", parent, mid)
                parent = mid
            child = f"link{k}"
            add_link(child, None)
            kind = rng.choices(MOVABLE, weights=(5, 2, 3))[0]
            add_joint(kind, parent, child)
            attach.append(child)
        for k in range(rng.randint(0, 3)):
            leaf = rng.choice(("tool", "sensor", "camera", "flange")) + str(k)
            add_link(leaf, rng.random() < 0.4)
            add_joint("fixed", rng.choice(attach), leaf)

        movable = [j for j in joints if j["type"] in MOVABLE]
        self.make_every_joint_move_mass(movable, links, joints)
        self.add_mimics(movable, parent_of)
        return links, joints

    @staticmethod
    def descendants(link, joints):
        out, stack = [], [link]
        while stack:
            here = stack.pop()
            out.append(here)
            stack += [j["child"] for j in joints if j["parent"] == here]
        return out

    def make_every_joint_move_mass(self, movable, links, joints):
        """Deepest joints first: a subtree without a box-inertia link gets one at its top."""
        for j in reversed(movable):
            below = self.descendants(j["child"], joints)
            if not any(links[l]["box"] for l in below):
                links[j["child"]].update(inertial=self.inertial(), box=True)

    def add_mimics(self, movable, parent_of):
        """Some joints follow another of their kind (revolute/continuous or prismatic)."""
        rng = self.rng
        if len(movable) < 2:
            return
        for j in movable:
            if rng.random() > 0.25:
                continue
            rot = j["type"] in ROTATIONAL
            candidates = [m for m in movable if m is not j and (m["type"] in ROTATIONAL) == rot
                          and not self.mimic_reaches(m, j)]
            if not candidates:
                continue
            master = rng.choice(candidates)
            if rng.random() < 0.15:
                mult = None
            elif rng.random() < 0.3 and not self.is_ancestor(master["child"], j["child"],
                                                               parent_of):
                mult = -1.0
            else:
                mult = rng.choice((-1, 1)) * rng.uniform(0.3, 2.5)
                if abs(abs(mult) - 1) < 0.1:
                    mult *= 1.5
            offset = None if rng.random() < 0.4 else rng.uniform(-0.5, 0.5)
            j["mimic"] = (master["name"], mult, offset)
            j["mimic_of"] = master

    @staticmethod
    def mimic_reaches(m, j):
        """Does m's mimic chain lead to j (so j mimicking m would close a cycle)?"""
        while m is not None:
            if m is j:
                return True
            m = m.get("mimic_of")
        return False

    @staticmethod
    def is_ancestor(a, b, parent_of):
        while b in parent_of:
            b = parent_of[b]
            if b == a:
                return True
        return False

    def limit(self, kind):
        rng = self.rng
        vel, eff = num(round(rng.uniform(0.5, 5), 2)), num(round(rng.uniform(1, 300), 1))
        if kind == "continuous":
            return "" if rng.random() < 0.4 else f'<limit effort="{eff}" velocity="{vel}"/>'
        if kind == "revolute":
            lo, hi = rng.uniform(-3.1, -0.2), rng.uniform(0.2, 3.1)
            if rng.random() < 0.2:
                lo, hi = -math.pi, math.pi
        else:
            lo, hi = rng.uniform(-0.3, 0.0), rng.uniform(0.05, 0.6)
        if rng.random() < 0.1:
            return f'<limit effort="{eff}" velocity="{vel}"/>'
        return f'<limit lower="{num(lo)}" upper="{num(hi)}" effort="{eff}" velocity="{vel}"/>'

    def joint_text(self, j):
        lines = [f'<joint name="{j["name"]}" type="{j["type"]}">',
                 f'  <parent link="{j["parent"]}"/>', f'  <child link="{j["child"]}"/>']
        origin = self.origin()
        if origin:
            lines.append("  " + origin)
        if j["type"] in MOVABLE:
            axis = self.axis()
            if axis:
                lines.append("  " + axis)
            limit = self.limit(j["type"])
            if limit:
                lines.append("  " + limit)
            if self.rng.random() < 0.3:
                lines.append(f'  <dynamics damping="{num(round(self.rng.uniform(0, 1), 2))}" '
                             'friction="0"/>')
            if j["mimic"]:
                master, mult, offset = j["mimic"]
                attrs = f'joint="{master}"'
                if mult is not None:
                    attrs += f' multiplier="{num(mult)}"'
                if offset is not None:
                    attrs += f' offset="{num(offset)}"'
                lines.append(f"  <mimic {attrs}/>")
        lines.append("</joint>")
        return lines

    def text(self):
        links, joints = self.build()
        blocks = []
        for name, link in links.items():
            body = (link["inertial"] or []) + link["shapes"]
            if body:
                blocks.append([f'<link name="{name}">'] + ["  " + l for l in body] + ["</link>"])
            else:
                blocks.append([f'<link name="{name}"/>'])
        joint_blocks = [self.joint_text(j) for j in joints]
        if self.rng.random() < 0.3:
            self.rng.shuffle(joint_blocks)
        if self.rng.random() < 0.3:
            self.rng.shuffle(blocks)
        if self.rng.random() < 0.5:
            elements = blocks + joint_blocks
        else:  # interleaved: each joint after a link, as most exporters write them
            elements = []
            for k in range(max(len(blocks), len(joint_blocks))):
                elements += blocks[k:k + 1] + joint_blocks[k:k + 1]
        movable = [j for j in joints if j["type"] in MOVABLE and not j["mimic"]]
        out = ['<?xml version="1.0"?>',
               "<!-- generated by tests/reference/random_urdf.py; do not edit -->",
               f'<robot name="{self.name}">',
               '  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>']
        for e in elements:
            out += ["  " + l for l in e]
        for j in movable[: self.rng.randint(0, 2)]:
            out += [f'  <transmission name="{j["name"]}_trans">',
                    "    <type>transmission_interface/SimpleTransmission</type>",
                    f'    <joint name="{j["name"]}">',
                    "      <hardwareInterface>hardware_interface/EffortJointInterface"
                    "</hardwareInterface>",
                    "    </joint>",
                    f'    <actuator name="{j["name"]}_motor">',
                    "      <mechanicalReduction>100</mechanicalReduction>",
                    "    </actuator>",
                    "  </transmission>"]
        out.append("</robot>")
        return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seed", type=int)
    ap.add_argument("-o", "--output", help="URDF file (default: stdout)")
    args = ap.parse_args()
    text = Generator(args.seed).text()
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
