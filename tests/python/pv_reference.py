"""Vectorized numpy penetration volume (HALO convention) by ray parity per grid column: the
independent reference for freehoi's penetration_volume_cm3 and the baseline of its bench.

Usage: pv_reference.py HAND_V.f64 HAND_F.i32 OBJ_V.f64 OBJ_F.i32 PITCH_M [REPS]
  prints JSON {"pv_cm3": ..., "median_ms": ...}
"""
import json
import sys
import time

import numpy as np


def inside_grid(V, F, lo, pitch, n):
    """Boolean (nx, ny, nz): grid point centres inside the closed mesh (V, F)."""
    nx, ny, nz = n
    ys = lo[1] + (np.arange(ny) + 0.5) * pitch
    zs = lo[2] + (np.arange(nz) + 0.5) * pitch
    xs = lo[0] + (np.arange(nx) + 0.5) * pitch
    diff = np.zeros((nx + 1, ny, nz), dtype=np.int32)  # crossings, cumulated along x below
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    ymin = np.minimum(np.minimum(A[:, 1], B[:, 1]), C[:, 1])
    ymax = np.maximum(np.maximum(A[:, 1], B[:, 1]), C[:, 1])
    zmin = np.minimum(np.minimum(A[:, 2], B[:, 2]), C[:, 2])
    zmax = np.maximum(np.maximum(A[:, 2], B[:, 2]), C[:, 2])
    j0 = np.clip(np.ceil((ymin - lo[1]) / pitch - 0.5).astype(int), 0, ny)
    j1 = np.clip(np.floor((ymax - lo[1]) / pitch - 0.5).astype(int) + 1, 0, ny)
    k0 = np.clip(np.ceil((zmin - lo[2]) / pitch - 0.5).astype(int), 0, nz)
    k1 = np.clip(np.floor((zmax - lo[2]) / pitch - 0.5).astype(int) + 1, 0, nz)
    for t in np.nonzero((j1 > j0) & (k1 > k0))[0]:
        Y, Z = np.meshgrid(ys[j0[t]:j1[t]], zs[k0[t]:k1[t]], indexing="ij")
        a, b, c = A[t], B[t], C[t]
        w0 = (c[1] - b[1]) * (Z - b[2]) - (c[2] - b[2]) * (Y - b[1])
        w1 = (a[1] - c[1]) * (Z - c[2]) - (a[2] - c[2]) * (Y - c[1])
        w2 = (b[1] - a[1]) * (Z - a[2]) - (b[2] - a[2]) * (Y - a[1])
        area = w0 + w1 + w2
        s = np.sign(area)
        hit = (area != 0) & (w0 * s > 0) & (w1 * s > 0) & (w2 * s > 0)
        if not hit.any():
            continue
        x = (w0 * a[0] + w1 * b[0] + w2 * c[0]) / area
        jj, kk = np.nonzero(hit)
        # every grid point of the column beyond the crossing flips parity
        first = np.searchsorted(xs, x[jj, kk], side="right")
        np.add.at(diff, (first, jj + j0[t], kk + k0[t]), 1)
    return np.cumsum(diff[:-1], axis=0) % 2 == 1


def pv(HV, HF, OV, OF, pitch):
    lo = np.maximum(HV.min(0), OV.min(0))
    hi = np.minimum(HV.max(0), OV.max(0))
    if np.any(hi <= lo):
        return 0.0
    n = np.floor((hi - lo) / pitch + 1e-4).astype(int)
    both = inside_grid(HV, HF, lo, pitch, n) & inside_grid(OV, OF, lo, pitch, n)
    return float(both.sum()) * pitch ** 3 * 1e6


def main(hv, hf, ov, of, pitch, reps=1):
    HV = np.fromfile(hv, dtype="<f8").reshape(-1, 3)
    HF = np.fromfile(hf, dtype="<i4").reshape(-1, 3)
    OV = np.fromfile(ov, dtype="<f8").reshape(-1, 3)
    OF = np.fromfile(of, dtype="<i4").reshape(-1, 3)
    ms, value = [], 0.0
    for _ in range(int(reps)):
        t0 = time.perf_counter()
        value = pv(HV, HF, OV, OF, float(pitch))
        ms.append((time.perf_counter() - t0) * 1e3)
    ms.sort()
    print(json.dumps({"pv_cm3": value, "median_ms": ms[len(ms) // 2]}))


if __name__ == "__main__":
    main(*sys.argv[1:])
