"""Writes a synthetic pickle with the structure of MANO_{RIGHT,LEFT}.pkl (chumpy Ch and
Select objects, sparse J_regressor, Fortran-ordered kintree_table with root 4294967295, a
left-hand shapedirs with the sign quirk) from random arrays, and the true arrays as an .npz
(what the converted file must reproduce). Usage: make_synthetic_mano_pkl.py OUT.pkl TRUE.npz side
"""
import pickle
import sys
import types

import numpy as np
import scipy.sparse

# Fake chumpy modules, so the pickle names chumpy classes as the real file does.
for name in ("chumpy", "chumpy.ch", "chumpy.reordering"):
    sys.modules[name] = types.ModuleType(name)


class Ch:
    pass


class Select:
    pass


Ch.__module__, Ch.__qualname__ = "chumpy.ch", "Ch"
Select.__module__, Select.__qualname__ = "chumpy.reordering", "Select"
sys.modules["chumpy.ch"].Ch = Ch
sys.modules["chumpy.reordering"].Select = Select


def ch(x):
    o = Ch()
    o.x = x
    return o


def main(out_pkl, out_npz, side):
    rng = np.random.default_rng(7 if side == "right" else 8)
    V, F = 778, 1538
    v = rng.normal(0, 0.03, (V, 3))
    faces = rng.integers(0, V, (F, 3)).astype(np.uint32)
    w = rng.random((V, 16)) ** 4
    w /= w.sum(1, keepdims=True)
    dirs20 = rng.normal(0, 0.002, (V, 3, 20))
    true_shapedirs = dirs20[:, :, :10].copy()
    stored = dirs20.copy()
    if side == "left":
        stored[:, 0, :] *= -1  # the file's quirk: the converter must undo it
    sel = Select()
    sel.a = ch(stored)
    idx = np.arange(V * 3 * 20).reshape(V, 3, 20)[:, :, :10]
    sel.idxs = idx.ravel()
    sel.preferred_shape = (V, 3, 10)
    posedirs = rng.normal(0, 0.001, (V, 3, 135))
    jreg = np.zeros((16, V))
    for j in range(16):
        cols = rng.choice(V, 12, replace=False)
        jreg[j, cols] = rng.random(12)
        jreg[j] /= jreg[j].sum()
    parents = np.array([4294967295, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14], dtype=np.int64)
    kintree = np.asfortranarray(np.stack([parents, np.arange(16)]))
    comps = np.linalg.qr(rng.normal(size=(45, 45)))[0]
    mean = rng.normal(0, 0.1, 45)
    d = {"v_template": ch(v), "f": faces, "weights": ch(w), "posedirs": ch(posedirs),
         "shapedirs": sel, "J_regressor": scipy.sparse.csc_matrix(jreg), "kintree_table": kintree,
         "hands_components": comps, "hands_mean": mean, "bs_style": "lbs", "bs_type": "lrotmin"}
    with open(out_pkl, "wb") as f:
        pickle.dump(d, f, protocol=2)
    tips = [745, 317, 444 if side == "right" else 445, 556, 673]
    np.savez(out_npz, v_template=v, weights=w, shapedirs=true_shapedirs, posedirs=posedirs,
             J_regressor=jreg, tip_vertices=np.array(tips), hands_components=comps, hands_mean=mean)


if __name__ == "__main__":
    main(*sys.argv[1:])
