"""h5py baseline for reading one random entity's components from a freehoi store.

Does what freehoi's StoreReader does, the fastest plain way in h5py: files and datasets opened
once, id -> (shard, row) and per-component row maps built up front (not timed), then for each
entity every field of every present component read with slicing. Prints JSON like the C++ bench.
Usage: read_random.py STORE IDS_FILE
"""
import glob
import json
import os
import sys
import time

import h5py
import numpy as np


def main(store, ids_path):
    ids = [int(x) for x in open(ids_path)]
    shards = []
    where = {}
    for p in sorted(glob.glob(os.path.join(store, "shard-*.h5"))):
        f = h5py.File(p, "r", rdcc_nbytes=4 << 20, rdcc_nslots=521)
        names = [n.decode() for n in f["index"].attrs["component_names"]]
        comps = {}
        for cname in f["components"]:
            g = f["components"][cname]
            schema = json.loads(g.attrs["schema"])
            fields = []
            for fld in schema["fields"]:
                if fld["kind"] == "fixed":
                    fields.append((fld["kind"], g[fld["name"]], None, None))
                else:
                    sub = g[fld["name"]]
                    fields.append((fld["kind"], sub["values"], sub["offsets"][:],
                                   sub["item_offsets"][:] if fld["kind"] == "string_list" else None))
            rows = {int(e): r for r, e in enumerate(g["entity_id"][:])}
            comps[cname] = (fields, rows)
        presence = f["index/presence"][:]
        for r, e in enumerate(f["index/entity_id"][:]):
            where[int(e)] = (len(shards), r)
        shards.append((f, names, comps, presence))

    def read(eid):
        s, r = where[eid]
        f, names, comps, presence = shards[s]
        bits = int(presence[r])
        out = {}
        for bit, cname in enumerate(names):
            if not bits >> bit & 1:
                continue
            fields, rows = comps[cname]
            row = rows[eid]
            vals = []
            for kind, values, offsets, items in fields:
                if kind == "fixed":
                    vals.append(values[row])
                elif kind == "string_list":
                    a, b = offsets[row], offsets[row + 1]
                    vals.append(values[items[a]:items[b]])
                else:
                    vals.append(values[offsets[row]:offsets[row + 1]])
            out[cname] = vals
        return out

    read(ids[0])
    us = []
    for eid in ids:
        t0 = time.perf_counter()
        read(eid)
        us.append((time.perf_counter() - t0) * 1e6)
    us.sort()
    print(json.dumps({"bench": "read-h5py", "reads": len(ids), "median_us": us[len(us) // 2],
                      "p90_us": us[len(us) * 9 // 10]}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
