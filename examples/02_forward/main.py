"""Example 02: forward kinematics. Servo angles -> plate pose (the working
assembly mode), its tilt angles, then the blade pitches over one rotor
revolution in both rotating closures (a whole revolution per call). Prints
the same JSON lines as main.cpp."""

import json

import numpy as np

import swashplate as sp

servo_sets = np.array([[0.0, 0.0, 0.0], [0.2, 0.2, 0.2], [0.3, -0.1, 0.05], [-0.2, 0.25, -0.3]])
poses = sp.direct_kinematics(servo_sets)  # (4, 3): h (m), alpha, beta (rad)
tilts = sp.tilt_angles(poses)  # (4, 2): sigma_Z, sigma_X (rad)
azimuth = np.arange(12) * np.pi / 6  # every 30 degrees

for phi, pose, tilt in zip(servo_sets, poses, tilts):
    print(json.dumps({"phi": phi.tolist(), "pose": pose.tolist(), "tilt": tilt.tolist()}))
    exact = sp.blade_pitch(pose, azimuth)  # one pose, 12 azimuths -> (12, 2)
    paper = sp.blade_pitch(pose, azimuth, closure="paper")
    for a, e, p in zip(azimuth, exact, paper):
        print(json.dumps({"azimuth": float(a), "exact": e.tolist(), "paper": p.tolist()}))
