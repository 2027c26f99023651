#!/usr/bin/env python3
"""Write the example robots of examples/urdf/ (issue 2 §6) from their published parameters.

The numbers and where they come from are in examples/urdf/README.md; this script only turns
them into URDF (DH tables into joint origins, solid-box masses into inertia tensors), so
that every number in the URDF files can be traced. Run from the repository root:

    python3 tests/reference/make_examples.py

Output is deterministic (floats are written with Python's shortest round-trip repr).
"""

import math
import os

import numpy as np

OUT = os.path.join("examples", "urdf")
PI = math.pi


def num(x):
    """Shortest decimal within 1e-14 relative (drops float noise such as 0.45080000000000003
    from composing DH values); otherwise the exact round-trip repr (e.g. 1/12)."""
    x = float(x) + 0.0
    short = float("%.12g" % x)
    if abs(short - x) <= 1e-14 * abs(x):
        x = short
    return str(int(x)) if x.is_integer() else repr(x)


def vec(v):
    return " ".join(num(x) for x in v)


def angles(v):
    """rpy angles unrounded (exact multiples of π/2 come from `snap`)."""
    return " ".join(str(int(a)) if float(a) == 0 else repr(float(a)) for a in v)


def rpy_of(R):
    """URDF roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r)) of a rotation matrix."""
    p = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(math.cos(p)) > 1e-12:
        r = math.atan2(R[2, 1], R[2, 2])
        y = math.atan2(R[1, 0], R[0, 0])
    else:
        r, y = math.atan2(-R[1, 2], R[1, 1]), 0.0
    return [snap(r), snap(p), snap(y)]


def snap(a):
    """Exact multiples of π/2 written as such (avoid 1.5707963267948963-style noise)."""
    for k in range(-4, 5):
        if abs(a - k * PI / 2) < 1e-12:
            return k * PI / 2
    return a


def cos_sin(a):
    """cos and sin, exact for multiples of π/2."""
    k = a / (PI / 2)
    if abs(k - round(k)) < 1e-12:
        return [(1, 0), (0, 1), (-1, 0), (0, -1)][int(round(k)) % 4]
    return math.cos(a), math.sin(a)


def rot_x(a):
    c, s = cos_sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_z(a):
    c, s = cos_sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


class Urdf:
    def __init__(self, name, comment):
        self.parts = [f'<?xml version="1.0"?>\n<!-- {comment} -->\n<robot name="{name}">']

    def link(self, name, mass=None, com=(0, 0, 0), rpy=(0, 0, 0), inertia=None, note=None):
        body = f'  <link name="{name}">'
        if note:
            body += f"\n    <!-- {note} -->"
        if mass is not None:
            ixx, iyy, izz, ixy, ixz, iyz = inertia
            body += (
                "\n    <inertial>"
                f'\n      <origin xyz="{vec(com)}" rpy="{angles(rpy)}"/>'
                f'\n      <mass value="{num(mass)}"/>'
                f'\n      <inertia ixx="{num(ixx)}" ixy="{num(ixy)}" ixz="{num(ixz)}"'
                f' iyy="{num(iyy)}" iyz="{num(iyz)}" izz="{num(izz)}"/>'
                "\n    </inertial>"
            )
        self.parts.append(body + "\n  </link>")

    def joint(self, name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None,
              limit=None, mimic=None):
        body = (
            f'  <joint name="{name}" type="{kind}">'
            f'\n    <parent link="{parent}"/>\n    <child link="{child}"/>'
            f'\n    <origin xyz="{vec(xyz)}" rpy="{angles(rpy)}"/>'
        )
        if axis is not None:
            body += f'\n    <axis xyz="{vec(axis)}"/>'
        if limit is not None:
            lo, hi, vel, eff = limit
            lims = "" if lo is None else f'lower="{num(lo)}" upper="{num(hi)}" '
            body += f'\n    <limit {lims}velocity="{num(vel)}" effort="{num(eff)}"/>'
        if mimic is not None:
            master, mult, off = mimic
            body += f'\n    <mimic joint="{master}" multiplier="{num(mult)}" offset="{num(off)}"/>'
        self.parts.append(body + "\n  </joint>")

    def write(self, filename):
        with open(os.path.join(OUT, filename), "w") as f:
            f.write("\n".join(self.parts) + "\n</robot>\n")


def box(m, x, y, z):
    """(Ixx, Iyy, Izz, 0, 0, 0) of a solid box of mass m and sides x, y, z about its centre."""
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12, 0, 0, 0)


def planar_2link():
    u = Urdf("planar_2link", "Planar 2-link arm in the vertical x-z plane; see examples/README.md")
    m, l = 1.0, 1.0
    rod = (0.0, m * l * l / 12, m * l * l / 12, 0, 0, 0)  # thin uniform rod along x
    u.link("base_link")
    u.joint("joint1", "revolute", "base_link", "link1", rpy=(PI / 2, 0, 0), axis=(0, 0, 1),
            limit=(-PI, PI, 3.0, 50.0))
    u.link("link1", m, (l / 2, 0, 0), inertia=rod)
    u.joint("joint2", "revolute", "link1", "link2", xyz=(l, 0, 0), axis=(0, 0, 1),
            limit=(-PI, PI, 3.0, 25.0))
    u.link("link2", m, (l / 2, 0, 0), inertia=rod)
    u.write("planar_2link.urdf")


SCARA = dict(m=(15.0, 12.0, 3.0, 3.0), a1=0.5, a2=0.4, x1=0.25, x2=0.2)
SCARA["I"] = (0.02087 * 15.0, 0.08 * 12.0, 0.05, 0.02 * 3.0)


def scara():
    u = Urdf("scara", "4-DOF SCARA (R R P R) of controller.md section 9; see examples/README.md")
    m, I = SCARA["m"], SCARA["I"]
    arm = lambda k: (0.1 * I[k], I[k], I[k], 0, 0, 0)  # bar along x; only Izz enters M
    quill = lambda k: (I[k], I[k], I[k], 0, 0, 0)
    u.link("base_link")
    u.joint("joint1", "revolute", "base_link", "link1", xyz=(0, 0, 0.4), axis=(0, 0, 1),
            limit=(-2.6, 2.6, 3.0, 150.0))
    u.link("link1", m[0], (SCARA["x1"], 0, 0), inertia=arm(0))
    u.joint("joint2", "revolute", "link1", "link2", xyz=(SCARA["a1"], 0, 0), axis=(0, 0, 1),
            limit=(-2.5, 2.5, 3.0, 60.0))
    u.link("link2", m[1], (SCARA["x2"], 0, 0), inertia=arm(1))
    u.joint("joint3", "prismatic", "link2", "link3", xyz=(SCARA["a2"], 0, 0), axis=(0, 0, -1),
            limit=(0.0, 0.2, 0.5, 200.0))
    u.link("link3", m[2], (0, 0, 0), inertia=quill(2))
    u.joint("joint4", "revolute", "link3", "link4", axis=(0, 0, -1),
            limit=(-PI, PI, 5.0, 10.0))
    u.link("link4", m[3], (0, 0, 0), inertia=quill(3))
    u.write("scara.urdf")


def dh_chain(u, links, kinds, masses, coms, inertias, limits, base="base_link"):
    """Standard-DH chain (Corke's convention, T_i = Rz(θ) Tz(d) Tx(a) Rx(α)).

    URDF link i is DH frame i−1 after the joint motion (Rz(θ_i) or Tz(d_i)); the rest of
    T_i goes into the next joint's origin, and into link i's inertial origin, whose rpy is
    (α_i, 0, 0) so that the tensor stays in DH frame i as published."""
    prev, pre = base, np.eye(4)
    for i, (theta, d, a, alpha) in enumerate(links):
        name = f"link{i + 1}"
        T = pre.copy()
        if kinds[i] == "prismatic":
            T[:3, :3] = T[:3, :3] @ rot_z(theta)  # fixed θ offset before the slide
        xyz, rpy = T[:3, 3], rpy_of(T[:3, :3])
        u.joint(f"joint{i + 1}", kinds[i], prev, name, xyz=xyz, rpy=rpy, axis=(0, 0, 1),
                limit=limits[i])
        # rest of T_i after the joint variable: Tz(d) Tx(a) Rx(α) (revolute) or Tx(a) Rx(α)
        p = np.array([a, 0.0, d if kinds[i] == "revolute" else 0.0])
        R = rot_x(alpha)
        com = p + R @ np.array(coms[i])
        ixx, iyy, izz = inertias[i]
        u.link(name, masses[i], com, rpy=(snap(alpha), 0, 0), inertia=(ixx, iyy, izz, 0, 0, 0))
        pre = np.eye(4)
        pre[:3, :3], pre[:3, 3] = R, p
        prev = name
    u.joint("flange_joint", "fixed", prev, "flange", xyz=pre[:3, 3], rpy=rpy_of(pre[:3, :3]))
    u.link("flange")


def puma560():
    u = Urdf("puma560", "Unimation PUMA 560, parameters of Corke's mdl_puma560; see examples/README.md")
    d = PI / 180
    links = [(0, 0, 0, PI / 2), (0, 0, 0.4318, 0), (0, 0.15005, 0.0203, -PI / 2),
             (0, 0.4318, 0, PI / 2), (0, 0, 0, -PI / 2), (0, 0, 0, 0)]
    masses = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09]
    coms = [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070),
            (0, 0.019, 0), (0, 0, 0), (0, 0, 0.032)]
    inertias = [(0, 0.35, 0), (0.13, 0.524, 0.539), (0.066, 0.086, 0.0125),
                (1.8e-3, 1.3e-3, 1.8e-3), (0.3e-3, 0.4e-3, 0.3e-3), (0.15e-3, 0.15e-3, 0.04e-3)]
    qlim = [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]
    gear = [62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686]
    motor_speed = [120, 163, 129, 406, 366, 440]
    effort = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
    limits = [(lo * d, hi * d, round(w / g, 4), e)
              for (lo, hi), w, g, e in zip(qlim, motor_speed, gear, effort)]
    u.link("base_link")
    dh_chain(u, links, ["revolute"] * 6, masses, coms, inertias, limits)
    u.write("puma560.urdf")


def stanford_arm():
    u = Urdf("stanford_arm", "Stanford (Scheinman) arm R R P R R R, Corke's mdl_stanford; see examples/README.md")
    d = PI / 180
    links = [(0, 0.412, 0, -PI / 2), (0, 0.154, 0, PI / 2), (-PI / 2, 0, 0, 0),
             (0, 0, 0, -PI / 2), (0, 0, 0, PI / 2), (0, 0.263, 0, 0)]
    kinds = ["revolute", "revolute", "prismatic", "revolute", "revolute", "revolute"]
    masses = [9.29, 5.01, 4.25, 1.08, 0.630, 0.51]
    coms = [(0, 0.0175, -0.1105), (0, -1.054, 0), (0, 0, -6.447), (0, 0.092, -0.054),
            (0, 0, 0.566), (0, 0, 1.554)]
    inertias = [(0.276, 0.255, 0.071), (0.108, 0.018, 0.100), (2.51, 2.51, 0.006),
                (0.002, 0.001, 0.001), (0.003, 0.003, 0.0004), (0.013, 0.013, 0.0003)]
    limits = [(-170 * d, 170 * d, 1.0, 100.0), (-170 * d, 170 * d, 1.0, 100.0),
              (12 * 0.0254, 50 * 0.0254, 0.5, 200.0), (-170 * d, 170 * d, 2.0, 20.0),
              (-90 * d, 90 * d, 2.0, 20.0), (-170 * d, 170 * d, 2.0, 20.0)]
    u.link("base_link")
    dh_chain(u, links, kinds, masses, coms, inertias, limits)
    u.write("stanford_arm.urdf")


PANDA = [  # Gaz et al. 2019: mass, com, (Ixx, Iyy, Izz, Ixy, Ixz, Iyz)
    (4.970684, (3.875e-03, 2.081e-03, -4.762e-02),
     (7.0337e-01, 7.0661e-01, 9.1170e-03, -1.3900e-04, 6.7720e-03, 1.9169e-02)),
    (0.646926, (-3.141e-03, -2.872e-02, 3.495e-03),
     (7.9620e-03, 2.8110e-02, 2.5995e-02, -3.9250e-03, 1.0254e-02, 7.0400e-04)),
    (3.228604, (2.7518e-02, 3.9252e-02, -6.6502e-02),
     (3.7242e-02, 3.6155e-02, 1.0830e-02, -4.7610e-03, -1.1396e-02, -1.2805e-02)),
    (3.587895, (-5.317e-02, 1.04419e-01, 2.7454e-02),
     (2.5853e-02, 1.9552e-02, 2.8323e-02, 7.7960e-03, -1.3320e-03, 8.6410e-03)),
    (1.225946, (-1.1953e-02, 4.1065e-02, -3.8437e-02),
     (3.5549e-02, 2.9474e-02, 8.6270e-03, -2.1170e-03, -4.0370e-03, 2.2900e-04)),
    (1.666555, (6.0149e-02, -1.4117e-02, -1.0517e-02),
     (1.9640e-03, 4.3540e-03, 5.4330e-03, 1.0900e-04, -1.1580e-03, 3.4100e-04)),
    (7.35522e-01, (1.0517e-02, -4.252e-03, 6.1597e-02),
     (1.2516e-02, 1.0027e-02, 4.8150e-03, -4.2800e-04, -1.1960e-03, -7.4100e-04)),
]
PANDA_JOINTS = [  # franka_description: origin xyz, rpy; limits lower, upper, velocity, effort
    ((0, 0, 0.333), (0, 0, 0), (-2.8973, 2.8973, 2.175, 87.0)),
    ((0, 0, 0), (-PI / 2, 0, 0), (-1.7628, 1.7628, 2.175, 87.0)),
    ((0, -0.316, 0), (PI / 2, 0, 0), (-2.8973, 2.8973, 2.175, 87.0)),
    ((0.0825, 0, 0), (PI / 2, 0, 0), (-3.0718, -0.0698, 2.175, 87.0)),
    ((-0.0825, 0.384, 0), (-PI / 2, 0, 0), (-2.8973, 2.8973, 2.61, 12.0)),
    ((0, 0, 0), (PI / 2, 0, 0), (-0.0175, 3.7525, 2.61, 12.0)),
    ((0.088, 0, 0), (PI / 2, 0, 0), (-2.8973, 2.8973, 2.61, 12.0)),
]


def panda_arm():
    u = Urdf("panda_arm", "Franka Emika Panda with the identified inertias of Gaz et al. 2019; see examples/README.md")
    u.link("link0", 0.629769, (-0.041018, -0.00014, 0.049974),
           inertia=(0.00315, 0.00388, 0.004285, 8.2904e-07, 0.00015, 8.2299e-06))
    for i, ((xyz, rpy, lim), (m, com, inertia)) in enumerate(zip(PANDA_JOINTS, PANDA)):
        u.joint(f"joint{i + 1}", "revolute", f"link{i}", f"link{i + 1}", xyz=xyz, rpy=rpy,
                axis=(0, 0, 1), limit=lim)
        u.link(f"link{i + 1}", m, com, inertia=inertia)
    u.joint("joint8", "fixed", "link7", "link8", xyz=(0, 0, 0.107))
    u.link("link8", note="flange: no inertial element, massless")
    u.joint("hand_joint", "fixed", "link8", "hand", rpy=(0, 0, -PI / 4))
    u.link("hand", 0.73, (-0.01, 0, 0.03), inertia=(0.001, 0.0025, 0.0017, 0, 0, 0))
    u.joint("hand_tcp_joint", "fixed", "hand", "hand_tcp", xyz=(0, 0, 0.1034))
    u.link("hand_tcp")
    u.write("panda_arm.urdf")


ALU = 2700.0  # kg/m³


def solid(name, size, com, u, note):
    m = ALU * size[0] * size[1] * size[2]
    u.link(name, m, com, inertia=box(m, *size), note=note)


def gripper_mimic():
    u = Urdf("gripper_arm", "3-DOF arm with a mimic-driven gripper; see examples/README.md")
    u.link("base_link")
    u.joint("base_yaw", "revolute", "base_link", "turret", xyz=(0, 0, 0.05), axis=(0, 0, 1),
            limit=(-PI, PI, 2.0, 20.0))
    solid("turret", (0.08, 0.08, 0.1), (0, 0, 0.05), u, "aluminium block 80 x 80 x 100 mm")
    u.joint("shoulder", "revolute", "turret", "upper_arm", xyz=(0, 0, 0.1), axis=(0, 1, 0),
            limit=(-2.0, 2.0, 2.0, 40.0))
    solid("upper_arm", (0.3, 0.05, 0.05), (0.15, 0, 0), u, "aluminium bar 300 x 50 x 50 mm")
    u.joint("elbow", "revolute", "upper_arm", "forearm", xyz=(0.3, 0, 0), axis=(0, 1, 0),
            limit=(-2.5, 2.5, 2.5, 20.0))
    solid("forearm", (0.25, 0.04, 0.04), (0.125, 0, 0), u, "aluminium bar 250 x 40 x 40 mm")
    u.joint("palm_joint", "fixed", "forearm", "palm", xyz=(0.25, 0, 0), rpy=(0, PI / 2, 0))
    solid("palm", (0.08, 0.06, 0.03), (0, 0, 0.015), u, "aluminium block 80 x 60 x 30 mm")
    u.joint("finger_left_joint", "prismatic", "palm", "finger_left", xyz=(0, 0.005, 0.03),
            axis=(0, 1, 0), limit=(0.0, 0.03, 0.1, 20.0))
    solid("finger_left", (0.01, 0.02, 0.05), (0, 0.01, 0.025), u, "aluminium plate 10 x 20 x 50 mm")
    u.joint("finger_right_joint", "prismatic", "palm", "finger_right", xyz=(0, -0.005, 0.03),
            axis=(0, -1, 0), limit=(0.0, 0.03, 0.1, 20.0), mimic=("finger_left_joint", 1.0, 0.0))
    solid("finger_right", (0.01, 0.02, 0.05), (0, -0.01, 0.025), u, "aluminium plate 10 x 20 x 50 mm")
    u.joint("thumb_proximal_joint", "revolute", "palm", "thumb_proximal", xyz=(0.035, 0, 0.03),
            axis=(0, 1, 0), limit=(0.1, 0.4, 1.0, 2.0), mimic=("finger_left_joint", 10.0, 0.1))
    solid("thumb_proximal", (0.01, 0.01, 0.03), (0, 0, 0.015), u, "aluminium rod 10 x 10 x 30 mm")
    u.joint("thumb_distal_joint", "revolute", "thumb_proximal", "thumb_distal", xyz=(0, 0, 0.03),
            axis=(0, 1, 0), limit=(0.0, 0.2, 1.0, 1.0), mimic=("thumb_proximal_joint", 0.5, -0.02))
    solid("thumb_distal", (0.01, 0.01, 0.02), (0, 0, 0.01), u, "aluminium rod 10 x 10 x 20 mm")
    u.write("gripper_mimic.urdf")


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    for make in (planar_2link, scara, puma560, panda_arm, stanford_arm, gripper_mimic):
        make()
