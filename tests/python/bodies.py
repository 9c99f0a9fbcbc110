"""An independent numpy description of the bodies of any mechanism
(docs/model.md section 2; the general description's "Frames", "Non-rotating
side", "Rotating side" and "Bodies and mass data"), written again from the
spec: rotation matrices and points from the Params alone, no library
Jacobians and no library frames. Velocities are the complex-step derivative
of the positions along the rates (exact to rounding, no difference error).
Only the position-level solution of the closures (pose, blade pitches) and
its rates come from the library, whose kinematics the other tests check.
Used by the dynamics tests for the potential and kinetic energy; the exact
closure only (the paper closure is not a mechanism)."""

from __future__ import annotations

import numpy as np

EY = np.array([0.0, 1.0, 0.0])
STEP = 1e-30  # complex step


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rot(u, a):
    """Rot(u, a): the right-handed rotation by a about the unit vector u (Rodrigues)."""
    u = np.asarray(u, dtype=float)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * (K @ K)


def plate_rotation(P, alpha, beta):
    g = P.plate.guide_azimuth
    return Ry(g) @ Rz(alpha) @ Rx(beta) @ Ry(-g)


def ring_rotation(P, R_nr, azimuth):
    r = P.rotor
    if r.ring_yaw == "relative":
        return R_nr @ Ry(azimuth)
    d = r.driver_azimuth
    m = Ry(-azimuth - d) @ (R_nr @ EY)
    b = np.arcsin(m[2])
    a = np.arctan(-m[0] / m[1])  # atan2(-m_x, m_y) with m_y > 0; complex-safe
    return Ry(azimuth + d) @ Rz(a) @ Rx(b) @ Ry(-d)


def bodies(P, phi, pose, azimuth, theta_b):
    """The bodies at a configuration: ('rigid', mass, com, R, I) with R the
    body's rotation and I its inertia tensor about the CoM in the body frame,
    or ('rod', mass, end1, end2) for a uniform slender bar."""
    n, nb = P.servo_count, P.rotor.blades
    h, alpha, beta = pose
    O = np.array([0.0, P.plate.height + h, 0.0])
    Q = np.array([0.0, P.plate.height + P.rotor.hub_height, 0.0])
    R_nr = plate_rotation(P, alpha, beta)
    out = [("rigid", P.plate.mass, O, R_nr, np.diag(P.plate.inertia))]
    for i in range(n):
        s = P.servos[i]
        Ra = rot(s.axis, phi[i])
        # the arm turns about its fixed axis: only its moment about that axis matters
        out.append(("rigid", s.mass, s.pivot + Ra @ s.com, Ra, s.inertia * np.outer(s.axis, s.axis)))
        out.append(("rod", s.rod_mass, O + R_nr @ s.ball, s.pivot + Ra @ s.arm))
    R_r = ring_rotation(P, R_nr, azimuth)
    out.append(("rigid", P.rotor.ring_mass, O, R_r, np.diag(P.rotor.ring_inertia)))
    b = P.rotor.blade
    for k in range(nb):
        step = 2 * np.pi * k / nb
        R_b = Ry(azimuth + step) @ rot(b.feathering_axis, theta_b[k])
        out.append(("rigid", b.grip_mass, Q + R_b @ b.grip_com, R_b, np.diag(b.grip_inertia)))
        out.append(("rigid", b.blade_mass, Q + R_b @ b.blade_com, R_b, np.diag(b.blade_inertia)))
        out.append(("rod", b.link_mass, O + R_r @ Ry(step) @ b.ring_ball, Q + R_b @ b.horn))
    return out


def energy(P, phi, pose, azimuth, theta_b, phi_dot=None, x_dot=None, azimuth_rate=0.0, theta_b_dot=None):
    """(kinetic, potential) energy in J of one state of a mechanism described by P."""
    n, nb = P.servo_count, P.rotor.blades
    z = lambda v, k: np.zeros(k) if v is None else np.asarray(v, dtype=float)  # noqa: E731
    phi_dot, x_dot, theta_b_dot = z(phi_dot, n), z(x_dot, 3), z(theta_b_dot, nb)
    i = 1j * STEP
    moving = bodies(P, np.asarray(phi) + i * phi_dot, np.asarray(pose) + i * x_dot, azimuth + i * azimuth_rate,
                    np.asarray(theta_b) + i * theta_b_dot)
    T = V = 0.0
    g = P.gravity
    for body in moving:
        if body[0] == "rigid":
            _, m, c, R, I = body
            v = c.imag / STEP
            Rr = R.real
            W = (R.imag / STEP) @ Rr.T  # the skew matrix of omega
            w = np.array([W[2, 1], W[0, 2], W[1, 0]])
            T += 0.5 * m * v @ v + 0.5 * w @ (Rr @ I @ Rr.T) @ w
            V += m * g * c.real[1]
        else:
            _, m, p, q = body
            vp, vq = p.imag / STEP, q.imag / STEP
            T += m / 6.0 * (vp @ vp + vp @ vq + vq @ vq)
            V += m * g * (p.real[1] + q.real[1]) / 2
    return T, V


def potential(P, phi, pose, azimuth, theta_b):
    """Potential energy sum m g y_cm (J) of one configuration."""
    return energy(P, phi, pose, azimuth, theta_b)[1]
