"""Example 03: servo loads along a trajectory, the paper's example sampled
every 50 ms: the complete model, the simplified model (blade loads only),
inertia and gravity alone, and a summary of each body's RMS share. One call
runs the whole trajectory in C++. Prints the same JSON lines as main.cpp."""

import json

import numpy as np

import swashplate as sp

sc = sp.Scenario.paper()
sc.dt = 0.05  # 41 samples over [0, 2] s
r = sp.simulate(sc, "exact")

for k, t in enumerate(r["t"]):
    print(json.dumps({
        "t": float(t),
        "tau": r["tau"][k].tolist(),
        "tau_t": float(r["tau_t"][k]),
        "simplified": r["simplified"]["tau"][k].tolist(),
        "without_loads": r["without_loads"]["tau"][k].tolist(),
    }))

rms = {part: np.sqrt(np.mean(r["parts"][part]["tau"] ** 2, axis=0)).tolist() for part in sp.PARTS}
print(json.dumps({"samples": len(r["t"]), "peak_tau": np.abs(r["tau"]).max(axis=0).tolist(), "rms_share": rms}))
