"""An independent numpy description of the mechanism's bodies (MODEL.md
"Bodies and mass data", "Frames and rotations"), written again from the
spec: rotation matrices and points, no library Jacobians. Used by the
dynamics tests for the potential and kinetic energy. Only the position-level
constraint solution (pose, blade pitch) and its rates come from the library,
whose kinematics the other tests check."""

from __future__ import annotations

import numpy as np

EY = np.array([0.0, 1.0, 0.0])
EZ = np.array([0.0, 0.0, 1.0])


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def plate_balls(g):
    c30 = np.sqrt(3.0) / 2
    return np.array([[g.r, 0, 0], [-g.r / 2, 0, g.r * c30], [-g.r / 2, 0, -g.r * c30]])


def _inertia(I):
    return np.array([I.xx, I.yy, I.zz])


def _rigid_T(m, v, I, R, w):
    wb = R.T @ w
    return 0.5 * m * v @ v + 0.5 * wb @ (I * wb)


def _rod_T(m, vp, vs):
    return m / 6.0 * (vp @ vp + vp @ vs + vs @ vs)


def energy(P, q, qd, pose, x_dot, theta_b, theta_b_dot):
    """(kinetic, potential) energy in J of one state. q, qd: (4,) =
    (phi_1..3, theta_t) and rates; pose, x_dot: (3,); theta_b, theta_b_dot: (2,)."""
    g, md = P.geometry, P.mass
    grav = P.gravity
    h, al, be = pose
    hd, ald, bed = x_dot
    tt, ttd = q[3], qd[3]
    O = np.array([0.0, g.H + h, 0.0])
    Q = np.array([0.0, g.H + g.H_R, 0.0])
    RNR = Rz(al) @ Rx(be)
    RR = RNR @ Ry(tt)
    n = RNR @ EY
    w_nr = ald * EZ + bed * (Rz(al) @ np.array([1.0, 0, 0]))
    w_r = w_nr + ttd * n
    Bp = plate_balls(g)
    T = V = 0.0
    for i in range(3):
        phi, phid = q[i], qd[i]
        A = Bp[i] + np.array([g.L, 0, 0])
        rk = md.rocker[i]
        u = np.array([-np.cos(phi), np.sin(phi), 0.0])
        du = np.array([np.sin(phi), np.cos(phi), 0.0]) * phid
        # rocker: a rotation about a fixed axis through A_i
        T += 0.5 * rk.mass * (rk.com * phid) ** 2 + 0.5 * rk.inertia_z * phid**2
        V += rk.mass * grav * (A + rk.com * u)[1]
        # lower rod between B_i (plate) and C_i (rocker tip)
        if md.lower_rod_mass:
            p = RNR @ Bp[i]
            B, vB = O + p, hd * EY + np.cross(w_nr, p)
            C, vC = A + g.L * u, g.L * du
            T += _rod_T(md.lower_rod_mass, vB, vC)
            V += md.lower_rod_mass * grav * (B[1] + C[1]) / 2
    T += _rigid_T(md.plate_mass, hd * EY, _inertia(md.plate_inertia), RNR, w_nr)
    T += _rigid_T(md.ring_mass, hd * EY, _inertia(md.ring_inertia), RR, w_r)
    V += (md.plate_mass + md.ring_mass) * grav * O[1]
    for i in range(2):
        psi = tt + i * np.pi
        Rb = Ry(psi) @ Rz(theta_b[i])
        u = Ry(psi) @ EZ
        w = ttd * EY + theta_b_dot[i] * u
        for mass, com, I in ((md.grip_mass, [md.grip_com_x, 0, md.grip_com_z], md.grip_inertia),
                             (md.blade_mass, [0, 0, md.blade_com_z], md.blade_inertia)):
            rho = Rb @ np.array(com, dtype=float)
            T += _rigid_T(mass, np.cross(w, rho), _inertia(I), Rb, w)
            V += mass * grav * (Q + rho)[1]
        if md.upper_rod_mass:
            d = RR @ np.array([g.r_R if i == 0 else -g.r_R, 0, 0])
            D, vD = O + d, hd * EY + np.cross(w_r, d)
            e = Rb @ np.array([g.L_R, 0, 0])
            E, vE = Q + e, np.cross(w, e)
            T += _rod_T(md.upper_rod_mass, vD, vE)
            V += md.upper_rod_mass * grav * (D[1] + E[1]) / 2
    return T, V


def potential(P, q, pose, theta_b):
    """Potential energy sum m g y_cm (J) of one configuration."""
    z = np.zeros(4)
    return energy(P, q, z, pose, np.zeros(3), theta_b, np.zeros(2))[1]
