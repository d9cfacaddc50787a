"""Vectorized numpy/scipy (cKDTree) implementation of the same contact-map algorithm, timed
per sample: the baseline of bench/contact_bench. Same readings as
systems/contact/contact_map.hpp; ties are broken by cKDTree's own order (no Python loops).
Usage: contact_map_numpy.py OBJECT.f64 HAND.f64 REPS     prints JSON {median_ms}
"""
import json
import sys
import time

import numpy as np
from scipy.spatial import cKDTree


def side(cloud, tree, votes, d2, alpha=0.4, beta=0.2, eps=2e-5, gamma=0.2, k=8, fallback=0.1):
    voted = votes[votes > 0]
    vthr = np.quantile(voted, 1 - alpha) if len(voted) else 1.0
    core = np.nonzero((votes > 0) & (votes >= vthr) & (d2 < min(np.quantile(d2, beta), eps)))[0]
    if len(core) == 0:
        core = np.nonzero(d2 <= np.quantile(d2, fallback))[0]
    dk, _ = tree.query(cloud, k=k + 1)
    r = gamma * dk[:, 1:].mean()
    to_core, _ = cKDTree(cloud[core]).query(cloud)
    mask = to_core <= r
    mask[core] = True
    return mask


def contact_maps(O, H):
    to, th = cKDTree(O), cKDTree(H)
    d_o, nn_o = th.query(O)
    d_h, nn_h = to.query(H)
    vote_o = np.bincount(nn_h, minlength=len(O))
    vote_h = np.bincount(nn_o, minlength=len(H))
    return side(O, to, vote_o, d_o ** 2), side(H, th, vote_h, d_h ** 2)


def main(o, h, reps):
    O = np.fromfile(o, dtype="<f8").reshape(-1, 3)
    H = np.fromfile(h, dtype="<f8").reshape(-1, 3)
    ms = []
    for _ in range(int(reps)):
        t0 = time.perf_counter()
        contact_maps(O, H)
        ms.append((time.perf_counter() - t0) * 1e3)
    ms.sort()
    print(json.dumps({"bench": "contact-numpy", "median_ms": ms[len(ms) // 2]}))


if __name__ == "__main__":
    main(*sys.argv[1:])
