"""Exit 0 when two sets of freehoi stores hold the same entities with the same component bytes,
however the entities are spread over stores and shards (a merged store against the store of
one machine). h5py and numpy only, following docs/store-format.md.

usage: compare_entities.py STORE_A[,STORE_A2...] STORE_B[,STORE_B2...] [--skip WHAT,...]
WHAT: a component, or a component's field (Provenance/command).
Prints one JSON line: the entity count of each side and the first differences."""
import glob
import json
import os
import sys

import h5py
import numpy as np


def rows(group, m):
    """Each of the group's m rows as bytes, by the field's layout (fixed, ragged, string, list)."""
    if isinstance(group, h5py.Dataset):
        a = group[()]
        return [a[r].tobytes() for r in range(m)]
    if "item_offsets" in group:
        v, io, o = group["values"][()], group["item_offsets"][()], group["offsets"][()]
        return [b"\0".join(v[io[i]:io[i + 1]].tobytes() for i in range(o[r], o[r + 1])) for r in range(m)]
    v, o = group["values"][()], group["offsets"][()]
    return [v[o[r]:o[r + 1]].tobytes() for r in range(m)]


def entities(stores, skip):
    out = {}
    for store in stores:
        for path in sorted(glob.glob(os.path.join(store, "shard-*.h5"))):
            with h5py.File(path, "r") as f:
                for name, comp in f["components"].items():
                    if name in skip:
                        continue
                    ids = comp["entity_id"][()]
                    for field, obj in comp.items():
                        if field == "entity_id" or name + "/" + field in skip:
                            continue
                        for i, b in zip(ids, rows(obj, len(ids))):
                            out.setdefault(int(i), {})[name + "/" + field] = b
                for i in f["index"]["entity_id"][()]:
                    out.setdefault(int(i), {})
    return out


a_stores, b_stores = sys.argv[1].split(","), sys.argv[2].split(",")
skip = set(sys.argv[4].split(",")) if len(sys.argv) > 4 and sys.argv[3] == "--skip" else set()
a, b = entities(a_stores, skip), entities(b_stores, skip)
diffs = []
for i in sorted(set(a) | set(b)):
    if i not in a or i not in b:
        diffs.append(f"entity {i} only in {'A' if i in a else 'B'}")
        continue
    for k in sorted(set(a[i]) | set(b[i])):
        if a[i].get(k) != b[i].get(k):
            diffs.append(f"entity {i} {k} differs")
print(json.dumps({"a": len(a), "b": len(b), "differences": len(diffs), "first": diffs[:10]}))
sys.exit(1 if diffs else 0)
