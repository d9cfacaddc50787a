"""Writes a text-feature file as a user with an outside encoder would (h5py only).

Usage: write_text_features.py IDS.txt OUT.h5 D [DROP] [--tokens L]
IDS.txt: one entity id per line. Each id gets random ssc and dsc rows of D float32 values
(numpy, seed 0); with DROP = k (>= 0), the k-th id has no dsc row.
Layout: ssc/ids (N,) uint64, ssc/features (N, D) float32, the same under dsc.
With --tokens L, token features as a BERT user keeps them: features (N, L, D) and lengths (N,)
int64, each id a random 1..L tokens, the padding rows NaN (a reader must not look at them).
Prints JSON: per group, per id, its length and the sum of its token values (float64)."""
import json
import sys

import h5py
import numpy as np

args = sys.argv[1:]
tokens = 0
if "--tokens" in args:
    at = args.index("--tokens")
    tokens = int(args[at + 1])
    del args[at:at + 2]
ids = np.array([int(line) for line in open(args[0]) if line.strip()], dtype=np.uint64)
d = int(args[2])
drop = int(args[3]) if len(args) > 3 else -1
rng = np.random.default_rng(0)
summary = {}
with h5py.File(args[1], "w") as f:
    for group in ("ssc", "dsc"):
        keep = ids if group == "ssc" or drop < 0 else np.delete(ids, drop)
        f[group + "/ids"] = keep
        if tokens:
            lengths = rng.integers(1, tokens + 1, len(keep))
            feats = rng.standard_normal((len(keep), tokens, d)).astype(np.float32)
            for i, n in enumerate(lengths):
                feats[i, n:] = np.nan
            f[group + "/features"] = feats
            f[group + "/lengths"] = lengths.astype(np.int64)
            summary[group] = {str(int(e)): [int(n), float(feats[i, :n].astype(np.float64).sum())]
                              for i, (e, n) in enumerate(zip(keep, lengths))}
        else:
            feats = rng.standard_normal((len(keep), d)).astype(np.float32)
            f[group + "/features"] = feats
            summary[group] = {str(int(e)): [1, float(feats[i].astype(np.float64).sum())]
                              for i, e in enumerate(keep)}
    f.attrs["encoder"] = "numpy-random (test)"
print(json.dumps(summary))
