"""Compares what jsfive read from an HDF5 file (the JSON of tests/js/read_shard.cjs) with what
h5py reads: the same datasets, shapes and values. Floats must be equal exactly; integers too,
except that jsfive returns 64-bit integers as JavaScript numbers, so beyond 2**53 the value
must be the nearest double of h5py's. Strings must be equal.

Usage: compare_jsfive.py FILE.h5 JSFIVE.json   (exit 0 when they agree; prints a summary)
"""
import json
import math
import sys

import h5py
import numpy as np


def same(want, got, dtype):
    if dtype.kind in "SOU":
        w = want.decode("utf-8") if isinstance(want, bytes) else str(want)
        return w == got
    if dtype.kind in "iu":
        w = int(want)
        if abs(w) < 2 ** 53:
            return str(w) == got
        return float(w) == float(got)
    w = float(want)
    g = float(got)
    return (math.isnan(w) and math.isnan(g)) or w == g


def main(path, js_path):
    js = json.load(open(js_path))
    seen, bad, values = set(), 0, 0
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            nonlocal bad, values
            if not isinstance(obj, h5py.Dataset):
                return
            seen.add(name)
            if name not in js:
                print("jsfive did not read", name)
                bad += 1
                return
            want = obj[()].reshape(-1)
            got = js[name]
            if list(obj.shape) != got["shape"] or len(want) != len(got["values"]):
                print(name, "shape", obj.shape, "jsfive", got["shape"])
                bad += 1
                return
            for i, (w, g) in enumerate(zip(want, got["values"])):
                values += 1
                if not same(w, g, obj.dtype):
                    print(name, "row", i, "h5py", w, "jsfive", g)
                    bad += 1
                    return
        f.visititems(visit)
    extra = set(js) - seen
    if extra:
        print("jsfive saw datasets h5py does not:", sorted(extra))
        bad += 1
    print(f"compared {len(seen)} datasets, {values} values: {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
