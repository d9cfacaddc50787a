"""Independent numpy implementation of MANO's forward equations (as smplx/manotorch write
them), on an HDF5 hand-model file or an .npz of the same arrays.

Usage:
  mano_reference.py MODEL PARAMS.f64 OUT.f64
      PARAMS: rows of 61 float64 (beta 10, hand pose 45, global rotation 3, translation 3)
      OUT: per row, vertices (V, 3) then 21 keypoints (21, 3), float64
  mano_reference.py --bench MODEL BATCH REPS   -> JSON {us_per_hand} (vectorized batch)
"""
import json
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

PARENTS = [-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14]
ORDER = [0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20]


def load(path):
    if path.endswith(".npz"):
        f = dict(np.load(path))
    else:
        import h5py
        with h5py.File(path, "r") as h:
            f = {k: h[k][()] for k in h.keys()}
    m = {k: np.asarray(f[k], dtype=np.float64) for k in
         ("v_template", "weights", "shapedirs")}
    m["posedirs"] = np.asarray(f["posedirs"], np.float64) if "posedirs" in f else None
    m["J_regressor"] = np.asarray(f["J_regressor"], np.float64) if "J_regressor" in f else None
    if m["J_regressor"] is None:
        m["joint_template"] = np.asarray(f["joint_template"], np.float64)
        m["joint_shapedirs"] = np.asarray(f["joint_shapedirs"], np.float64)
    m["tips"] = np.asarray(f["tip_vertices"], np.int64)
    return m


def forward(m, params):
    B = len(params)
    beta, pose, glob, transl = params[:, :10], params[:, 10:55], params[:, 55:58], params[:, 58:61]
    v_shaped = m["v_template"][None] + np.einsum("vck,bk->bvc", m["shapedirs"], beta)
    if m["J_regressor"] is not None:
        J = np.einsum("jv,bvc->bjc", m["J_regressor"], v_shaped)
    else:
        J = m["joint_template"][None] + np.einsum("jck,bk->bjc", m["joint_shapedirs"], beta)
    rotvecs = np.concatenate([glob[:, None, :], pose.reshape(B, 15, 3)], axis=1)
    R = Rotation.from_rotvec(rotvecs.reshape(-1, 3)).as_matrix().reshape(B, 16, 3, 3)
    v_posed = v_shaped
    if m["posedirs"] is not None:
        feat = (R[:, 1:] - np.eye(3)).reshape(B, 135)
        v_posed = v_shaped + np.einsum("vck,bk->bvc", m["posedirs"], feat)
    G = np.zeros((B, 16, 4, 4))
    G[:, :, 3, 3] = 1
    local = np.zeros((B, 16, 4, 4))
    local[:, :, :3, :3] = R
    local[:, :, 3, 3] = 1
    local[:, 0, :3, 3] = J[:, 0]
    for j in range(1, 16):
        local[:, j, :3, 3] = J[:, j] - J[:, PARENTS[j]]
    G[:, 0] = local[:, 0]
    for j in range(1, 16):
        G[:, j] = G[:, PARENTS[j]] @ local[:, j]
    A = G.copy()
    A[:, :, :3, 3] -= np.einsum("bjik,bjk->bji", G[:, :, :3, :3], J)
    T = np.einsum("vj,bjik->bvik", m["weights"], A)
    verts = np.einsum("bvik,bvk->bvi", T[:, :, :3, :3], v_posed) + T[:, :, :3, 3] + transl[:, None]
    joints = G[:, :, :3, 3] + transl[:, None]
    tips = verts[:, m["tips"]]
    kp = np.concatenate([joints, tips], axis=1)[:, ORDER]
    return verts, kp


def main(argv):
    if argv[0] == "--bench":
        m = load(argv[1])
        B, reps = int(argv[2]), int(argv[3])
        rng = np.random.default_rng(0)
        params = np.concatenate([rng.normal(0, 1, (B, 10)), rng.uniform(-0.6, 0.6, (B, 45)),
                                 rng.uniform(-1, 1, (B, 3)), rng.uniform(-0.1, 0.1, (B, 3))], axis=1)
        times = []
        for _ in range(reps):
            t0 = time.perf_counter()
            forward(m, params)
            times.append((time.perf_counter() - t0) / B * 1e6)
        times.sort()
        print(json.dumps({"bench": "hand-numpy", "us_per_hand": times[len(times) // 2]}))
        return
    m = load(argv[0])
    params = np.fromfile(argv[1], dtype="<f8").reshape(-1, 61)
    verts, kp = forward(m, params)
    np.concatenate([verts, kp], axis=1).astype("<f8").tofile(argv[2])


if __name__ == "__main__":
    main(sys.argv[1:])
