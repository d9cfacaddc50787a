"""Vectorized numpy batch of the same MANO-style LBS (bench baseline for the hand forward).
Reuses the glb loader of tests/python/hand_lbs_reference.py. Usage: hand_forward_numpy.py
HAND.glb BATCH REPS -> JSON {us_per_hand}"""
import json
import os
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "python"))
from hand_lbs_reference import PARENTS, load  # noqa: E402


def forward(V, W, Jr, pose, glob, transl):
    B = len(pose)
    R = np.empty((B, 16, 3, 3))
    t = np.empty((B, 16, 3))
    R[:, 0] = Rotation.from_rotvec(glob).as_matrix()
    t[:, 0] = Jr[0]
    local = Rotation.from_rotvec(pose.reshape(-1, 3)).as_matrix().reshape(B, 15, 3, 3)
    for j in range(1, 16):
        p = PARENTS[j]
        R[:, j] = R[:, p] @ local[:, j - 1]
        t[:, j] = np.einsum("bij,j->bi", R[:, p], Jr[j] - Jr[p]) + t[:, p]
    At = t - np.einsum("bjik,jk->bji", R, Jr) + transl[:, None, :]
    Rv = np.einsum("vj,bjik->bvik", W, R)          # blended rotations per vertex
    tv = np.einsum("vj,bji->bvi", W, At)
    return np.einsum("bvik,vk->bvi", Rv, V) + tv


def main(glb, batch, reps):
    V, W, Jr, _ = load(glb)
    rng = np.random.default_rng(0)
    B = int(batch)
    pose = rng.uniform(-0.6, 0.6, (B, 45))
    glob = rng.uniform(-1, 1, (B, 3))
    transl = rng.uniform(-0.1, 0.1, (B, 3))
    times = []
    for _ in range(int(reps)):
        t0 = time.perf_counter()
        forward(V, W, Jr, pose, glob, transl)
        times.append((time.perf_counter() - t0) / B * 1e6)
    times.sort()
    print(json.dumps({"bench": "hand-numpy", "us_per_hand": times[len(times) // 2]}))


if __name__ == "__main__":
    main(*sys.argv[1:])
