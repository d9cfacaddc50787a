"""Independent reference for freehoi's PCD files and point normals (numpy + scipy, no PCL).

usage: point_cloud_reference.py FILE.pcd K VX VY VZ
Parses the PCD header and binary body itself, recomputes every point's normal as the
least-variance direction of its K nearest neighbours (itself included, as PCL does), turned
to face the viewpoint, and prints JSON: the point count, the sum of the coordinates, and the
largest angle (degrees) between the file's normals and the recomputed ones."""
import json
import sys

import numpy as np
from scipy.spatial import cKDTree

path, k = sys.argv[1], int(sys.argv[2])
view = np.array([float(v) for v in sys.argv[3:6]])
with open(path, "rb") as f:
    header = {}
    while True:
        line = f.readline().decode("ascii").strip()
        if not line or line.startswith("#"):
            continue
        key, *vals = line.split()
        header[key] = vals
        if key == "DATA":
            break
    assert header["DATA"] == ["binary"], header["DATA"]
    types = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "1"): "u1", ("U", "4"): "<u4", ("I", "4"): "<i4"}
    dtype = []
    for i, (name, size, typ, count) in enumerate(
        zip(header["FIELDS"], header["SIZE"], header["TYPE"], header["COUNT"])
    ):
        dtype.append((name if name != "_" else f"_pad{i}", types[(typ, size)], (int(count),)))
    n = int(header["POINTS"][0])
    body = np.frombuffer(f.read(), dtype=np.dtype(dtype), count=n)
p = np.stack([body["x"][:, 0], body["y"][:, 0], body["z"][:, 0]], 1).astype(np.float64)
nf = np.stack([body["normal_x"][:, 0], body["normal_y"][:, 0], body["normal_z"][:, 0]], 1)
_, idx = cKDTree(p).query(p, k=k)
worst = 0.0
for i in range(n):
    q = p[idx[i]]
    c = np.cov((q - q.mean(0)).T, bias=True)
    w, v = np.linalg.eigh(c)
    nr = v[:, 0]
    if np.dot(nr, view - p[i]) < 0:
        nr = -nr
    cosang = np.clip(np.dot(nr, nf[i]) / np.linalg.norm(nf[i]), -1, 1)
    worst = max(worst, float(np.degrees(np.arccos(cosang))))
print(json.dumps({"points": n, "sum": float(p.sum()), "max_angle_deg": worst}))
