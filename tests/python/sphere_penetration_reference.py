"""Penetration depth of hands against a sphere, in closed form, against freehoi's values.

Usage: sphere_penetration_reference.py SAMPLES.json
SAMPLES.json: {"centre": [x, y, z], "radius_m": r, "tolerance_cm": t,
               "samples": [{"vertices": [[x, y, z], ...], "pd_cm": d}, ...]}
For a sphere, PD = max(0, max_v (r - |v - c|)), in cm. freehoi measures against the
tessellated sphere (inscribed), so the two agree within the tessellation's sagitta
(tolerance_cm). Exit 0 when every sample agrees.
"""
import json
import sys

import numpy as np

spec = json.load(open(sys.argv[1]))
c = np.asarray(spec["centre"], dtype=np.float64)
r = float(spec["radius_m"])
bad = 0
for i, s in enumerate(spec["samples"]):
    v = np.asarray(s["vertices"], dtype=np.float64)
    depth = r - np.linalg.norm(v - c, axis=1)
    pd = max(0.0, float(depth.max())) * 100.0
    ok = abs(pd - s["pd_cm"]) <= spec["tolerance_cm"]
    print(f"sample {i}: closed form {pd:.4f} cm, freehoi {s['pd_cm']:.4f} cm {'ok' if ok else 'DIFFERS'}")
    bad += not ok
sys.exit(1 if bad else 0)
