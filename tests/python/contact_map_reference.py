"""Independent numpy/scipy implementation of the WildO2 contact-map algorithm, with the
readings freehoi documents in systems/contact/contact_map.hpp (vote quantile over voted
points, eps as a squared distance, 10 % fallback, ties to the lowest index).

Usage: contact_map_reference.py OBJECT.f64 HAND.f64 OUT.u8 [alpha beta eps gamma k fallback]
  inputs: raw little-endian float64 (N, 3); output: object mask then hand mask, uint8.
"""
import sys

import numpy as np
from scipy.spatial import cKDTree


def nearest(tree, cloud, query):
    k = min(4, len(cloud))
    _, idx = tree.query(query, k=k)
    idx = idx.reshape(len(query), k)
    d2 = ((query[:, None, :] - cloud[idx]) ** 2)
    d2 = (d2[..., 0] * 1.0 + d2[..., 1]) + d2[..., 2]  # same summation order as C++
    best = np.empty(len(query), dtype=np.int64)
    best_d2 = np.empty(len(query))
    for q in range(len(query)):
        m = d2[q].min()
        best[q] = idx[q][d2[q] == m].min()
        best_d2[q] = m
    return best, best_d2


def mean_knn(tree, cloud, k):
    kk = min(k + 1, len(cloud))
    _, idx = tree.query(cloud, k=kk)
    total, n = 0.0, 0
    for q in range(len(cloud)):
        row = list(idx[q])
        if q in row:
            row.remove(q)
        else:
            row = row[:-1]
        d = np.sqrt(((cloud[row] - cloud[q]) ** 2).sum(axis=1))
        total += d.sum()
        n += len(row)
    return total / n


def one_side(cloud, tree, votes, d2, alpha, beta, eps, gamma, k, fallback):
    voted = votes[votes > 0].astype(float)
    vthr = np.quantile(voted, 1 - alpha) if len(voted) else 1.0
    dthr = min(np.quantile(d2, beta), eps)
    core = np.nonzero((votes > 0) & (votes >= vthr) & (d2 < dthr))[0]
    if len(core) == 0:
        core = np.nonzero(d2 <= np.quantile(d2, fallback))[0]
    core_pts = cloud[core]
    _, to_core = nearest(cKDTree(core_pts), core_pts, cloud)
    r = gamma * mean_knn(tree, cloud, k)
    mask = (np.sqrt(to_core) <= r).astype(np.uint8)
    mask[core] = 1
    return mask


def main(obj_path, hand_path, out_path, alpha=0.4, beta=0.2, eps=2e-5, gamma=0.2, k=8, fallback=0.1):
    O = np.fromfile(obj_path, dtype="<f8").reshape(-1, 3)
    H = np.fromfile(hand_path, dtype="<f8").reshape(-1, 3)
    to, th = cKDTree(O), cKDTree(H)
    nn_o, d2_o = nearest(th, H, O)   # object point -> nearest hand point
    nn_h, d2_h = nearest(to, O, H)   # hand point -> nearest object point
    vote_o = np.bincount(nn_h, minlength=len(O))
    vote_h = np.bincount(nn_o, minlength=len(H))
    args = (float(alpha), float(beta), float(eps), float(gamma), int(k), float(fallback))
    mo = one_side(O, to, vote_o, d2_o, *args)
    mh = one_side(H, th, vote_h, d2_h, *args)
    np.concatenate([mo, mh]).astype(np.uint8).tofile(out_path)
    print(f"object contacts {int(mo.sum())}/{len(O)}, hand contacts {int(mh.sum())}/{len(H)}")


if __name__ == "__main__":
    main(*sys.argv[1:])
