#!/usr/bin/env python3
"""Check the example robots of examples/urdf/ against closed forms, with Pinocchio.

* scara.urdf: crba equals the p1…p5 matrix of controller.md §9 and G = (0, 0, ±(m3+m4)g, 0);
* planar_2link.urdf: M, C, G equal the textbook closed form (Spong, Hutchinson,
  Vidyasagar, "Robot Modeling and Control", §7.4.2, C from Christoffel symbols);
* puma560.urdf, stanford_arm.urdf: every link's centre of mass and rotational
  inertia, placed in the base frame by Pinocchio from the URDF, equal those placed by the
  standard-DH product T1…Ti of the published table (this checks the DH → URDF conversion
  of make_examples.py, which the fixtures alone cannot).

Prints the worst relative error of each check; exits 1 if one exceeds 1e-12.
Run from the repository root: python3 tests/reference/check_examples.py
"""

import math
import sys

import numpy as np
import pinocchio as pin

import make_examples as ex

TOL = 1e-12
G0 = 9.81
failed = False


def report(what, err):
    global failed
    bad = err > TOL
    failed |= bad
    print(f"{what}: worst relative error {err:.1e}" + ("  FAIL" if bad else ""))


def rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / max(np.abs(np.asarray(b)).max(), 1e-300)


def load(name):
    model = pin.buildModelFromUrdf(f"examples/urdf/{name}.urdf")
    return model, model.createData()


def mass_matrix(model, data, q):
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


def check_scara(rng):
    model, data = load("scara")
    m1, m2, m3, m4 = ex.SCARA["m"]
    a1, a2, x1, x2 = ex.SCARA["a1"], ex.SCARA["a2"], ex.SCARA["x1"], ex.SCARA["x2"]
    I = ex.SCARA["I"]
    p1 = sum(I) + m1 * x1**2 + m2 * (x2**2 + a1**2) + (m3 + m4) * (a1**2 + a2**2)
    p2 = 2 * a1 * (x2 * m2 + a2 * (m3 + m4))
    p3 = m2 * x2**2 + a2**2 * (m3 + m4) + I[1] + I[2] + I[3]
    p4, p5 = m3 + m4, I[3]
    print(f"SCARA p1..p5 = {p1:.6g}, {p2:.6g}, {p3:.6g}, {p4:.6g}, {p5:.6g}")
    em = eg = 0.0
    for _ in range(5):
        q = np.array([rng.uniform(-2.6, 2.6), rng.uniform(-2.5, 2.5), rng.uniform(0, 0.2),
                      rng.uniform(-3, 3)])
        c2 = math.cos(q[1])
        P = np.array([[p1 + p2 * c2, p3 + 0.5 * p2 * c2, 0, -p5],
                      [p3 + 0.5 * p2 * c2, p3, 0, -p5],
                      [0, 0, p4, 0],
                      [-p5, -p5, 0, p5]])
        em = max(em, rel(mass_matrix(model, data, q), P))
        # joint 3 slides along −z (down): V = −(m3+m4) g q3, so G3 = −(m3+m4) g
        eg = max(eg, rel(pin.computeGeneralizedGravity(model, data, q), [0, 0, -p4 * G0, 0]))
    report("scara crba against the p1..p5 matrix (5 states)", em)
    report("scara G against (0, 0, -(m3+m4)g, 0)", eg)


def check_planar(rng):
    model, data = load("planar_2link")
    m1 = m2 = l1 = 1.0
    lc1 = lc2 = 0.5
    I1 = I2 = 1.0 / 12
    worst = {"M": 0.0, "C": 0.0, "G": 0.0}
    for _ in range(5):
        q, qd = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2)
        c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q.sum())
        M = np.array([
            [m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I1 + I2,
             m2 * (lc2**2 + l1 * lc2 * c2) + I2],
            [m2 * (lc2**2 + l1 * lc2 * c2) + I2, m2 * lc2**2 + I2]])
        h = -m2 * l1 * lc2 * s2
        C = np.array([[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]])
        G = np.array([(m1 * lc1 + m2 * l1) * G0 * c1 + m2 * lc2 * G0 * c12, m2 * lc2 * G0 * c12])
        worst["M"] = max(worst["M"], rel(mass_matrix(model, data, q), M))
        worst["C"] = max(worst["C"], rel(pin.computeCoriolisMatrix(model, data, q, qd), C))
        worst["G"] = max(worst["G"], rel(pin.computeGeneralizedGravity(model, data, q), G))
    for k, v in worst.items():
        report(f"planar_2link {k} against the textbook closed form (5 states)", v)


def dh(theta, d, a, alpha):
    ct, st = ex.cos_sin(theta)
    ca, sa = ex.cos_sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0, sa, ca, d], [0, 0, 0, 1]])


def check_dh(name, links, kinds, coms, inertias, rng):
    model, data = load(name)
    err_c = err_i = 0.0
    for _ in range(5):
        q = rng.uniform(0.3, 1.0, len(links))
        pin.forwardKinematics(model, data, q)
        T = np.eye(4)
        for i, (theta, d, a, alpha) in enumerate(links):
            if kinds[i] == "prismatic":
                T = T @ dh(theta, q[i], a, alpha)
            else:
                T = T @ dh(theta + q[i], d, a, alpha)
            c_dh = T[:3, :3] @ np.array(coms[i]) + T[:3, 3]
            I_dh = T[:3, :3] @ np.diag(inertias[i]) @ T[:3, :3].T
            oMi, Y = data.oMi[i + 1], model.inertias[i + 1]
            err_c = max(err_c, rel(oMi.act(Y.lever), c_dh))
            err_i = max(err_i, rel(oMi.rotation @ Y.inertia @ oMi.rotation.T, I_dh) if np.abs(I_dh).max() else 0.0)
    report(f"{name}: link centres of mass against the DH product (5 states)", err_c)
    report(f"{name}: link inertias in the base frame against the DH product", err_i)


def main():
    rng = np.random.default_rng(2)
    check_scara(rng)
    check_planar(rng)
    d = math.pi / 180
    check_dh("puma560",
             [(0, 0, 0, math.pi / 2), (0, 0, 0.4318, 0), (0, 0.15005, 0.0203, -math.pi / 2),
              (0, 0.4318, 0, math.pi / 2), (0, 0, 0, -math.pi / 2), (0, 0, 0, 0)],
             ["revolute"] * 6,
             [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070), (0, 0.019, 0),
              (0, 0, 0), (0, 0, 0.032)],
             [(0, 0.35, 0), (0.13, 0.524, 0.539), (0.066, 0.086, 0.0125), (1.8e-3, 1.3e-3, 1.8e-3),
              (0.3e-3, 0.4e-3, 0.3e-3), (0.15e-3, 0.15e-3, 0.04e-3)], rng)
    check_dh("stanford_arm",
             [(0, 0.412, 0, -math.pi / 2), (0, 0.154, 0, math.pi / 2), (-math.pi / 2, 0, 0, 0),
              (0, 0, 0, -math.pi / 2), (0, 0, 0, math.pi / 2), (0, 0.263, 0, 0)],
             ["revolute", "revolute", "prismatic", "revolute", "revolute", "revolute"],
             [(0, 0.0175, -0.1105), (0, -1.054, 0), (0, 0, -6.447), (0, 0.092, -0.054),
              (0, 0, 0.566), (0, 0, 1.554)],
             [(0.276, 0.255, 0.071), (0.108, 0.018, 0.100), (2.51, 2.51, 0.006),
              (0.002, 0.001, 0.001), (0.003, 0.003, 0.0004), (0.013, 0.013, 0.0003)], rng)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
