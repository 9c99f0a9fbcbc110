"""Example 01: the servo mixer. Pitch commands (collective, theta_az0,
theta_az90) -> plate pose -> servo angles, with both rotating closures, all
commands in one call. Prints the same JSON lines as main.cpp."""

import json

import numpy as np

import swashplate as sp

# Collective and cyclic commands (rad), and one that no pose can give.
commands = np.array([
    [0.0, 0.0, 0.0], [0.1, 0.1, 0.1], [0.1, 0.15, 0.05], [0.05, -0.1, 0.12],
    [-0.05, 0.0, -0.15], [0.15, 0.25, -0.1], [0.5, -1.5, 0.0],
])

for closure in ("exact", "paper"):
    # errors="mask": unreachable commands come back as ok = False (and zeros)
    # instead of raising swashplate.KinematicsError.
    (phi, pose), ok = sp.mix(commands, closure=closure, return_pose=True, errors="mask")
    for c, good, x, p in zip(commands, ok, pose, phi):
        out = {"closure": closure, "command": c.tolist(), "ok": bool(good)}
        if good:
            out.update(pose=x.tolist(), phi=p.tolist())
        print(json.dumps(out))
