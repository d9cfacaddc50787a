"""Writes a text-feature file as a user with an outside encoder would (h5py only).

Usage: write_text_features.py IDS.txt OUT.h5 D [DROP]
IDS.txt: one entity id per line. Each id gets random ssc and dsc rows of D float32 values
(numpy, seed 0); with DROP = k, the k-th id has no dsc row.
Layout: ssc/ids (N,) uint64, ssc/features (N, D) float32, the same under dsc.
"""
import sys

import h5py
import numpy as np

ids = np.array([int(line) for line in open(sys.argv[1]) if line.strip()], dtype=np.uint64)
d = int(sys.argv[3])
drop = int(sys.argv[4]) if len(sys.argv) > 4 else -1
rng = np.random.default_rng(0)
with h5py.File(sys.argv[2], "w") as f:
    for group in ("ssc", "dsc"):
        keep = ids if group == "ssc" or drop < 0 else np.delete(ids, drop)
        f[group + "/ids"] = keep
        f[group + "/features"] = rng.standard_normal((len(keep), d)).astype(np.float32)
    f.attrs["encoder"] = "numpy-random (test)"
