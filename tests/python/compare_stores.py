"""Exit 0 when two freehoi stores hold the same shards with identical datasets and attributes.

Reads both with h5py only (no freehoi code), so it also checks that h5py can read every
dataset. Usage: compare_stores.py STORE_A STORE_B
"""
import glob
import os
import sys

import h5py
import numpy as np


def items(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = ("dataset", obj[()], obj.dtype.str if obj.dtype.kind != "O" else "O")
            for k, v in obj.attrs.items():
                out[name + "@" + k] = ("attr", v, None)
        visit("/", f)
        f.visititems(visit)
    return out


def same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and a.dtype == b.dtype and (
            np.array_equal(a, b) if a.dtype.kind != "f" else np.array_equal(a, b, equal_nan=True))
    return a == b


def main(a, b):
    sa = sorted(os.path.basename(p) for p in glob.glob(os.path.join(a, "shard-*.h5")))
    sb = sorted(os.path.basename(p) for p in glob.glob(os.path.join(b, "shard-*.h5")))
    if sa != sb or not sa:
        print("shard lists differ:", sa, sb)
        return 1
    bad = 0
    for name in sa:
        ia, ib = items(os.path.join(a, name)), items(os.path.join(b, name))
        if ia.keys() != ib.keys():
            print(name, "objects differ:", sorted(set(ia) ^ set(ib)))
            bad += 1
            continue
        for k in ia:
            if not same(ia[k][1], ib[k][1]) or ia[k][2] != ib[k][2]:
                print(name, k, "differs")
                bad += 1
    print(f"compared {len(sa)} shards: {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
