"""h5py + numpy baseline for `freehoi query STORE --where "group=G and label:B"`.

Opens every shard, reads the index columns the query needs, evaluates with numpy, collects
the matching ids; the same work freehoi's query does, timed the same way (median of 7).
Usage: query.py STORE GROUP BIT
"""
import glob
import json
import os
import sys
import time

import h5py
import numpy as np


def query(store, group, bit):
    ids = []
    for p in sorted(glob.glob(os.path.join(store, "shard-*.h5"))):
        with h5py.File(p, "r") as f:
            ix = f["index"]
            names = [n.decode() if isinstance(n, bytes) else n for n in ix["action_group_names"][:]]
            code = names.index(group) if group in names else -2
            mask = (ix["action_group"][:] == code) & ((ix["label7"][:] >> bit) & 1).astype(bool)
            ids.append(ix["entity_id"][:][mask])
    return np.concatenate(ids) if ids else np.zeros(0, np.uint64)


def main(store, group, bit):
    ms = []
    for _ in range(7):
        t0 = time.perf_counter()
        n = len(query(store, group, int(bit)))
        ms.append((time.perf_counter() - t0) * 1e3)
    ms.sort()
    print(json.dumps({"bench": "query-h5py", "matches": n, "median_ms": ms[3]}))


if __name__ == "__main__":
    main(*sys.argv[1:4])
