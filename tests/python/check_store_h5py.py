"""Reads a freehoi store with h5py alone, following docs/store-format.md, and checks every
component field of every entity against the values the C++ test wrote to EXPECTED.json.

Usage: check_store_h5py.py STORE EXPECTED.json     (exit 0 when everything matches)
"""
import glob
import json
import os
import sys

import h5py
import numpy as np

DTYPES = {"uint8": np.uint8, "int32": np.int32, "uint32": np.uint32, "int64": np.int64,
          "uint64": np.uint64, "float32": np.float32, "float64": np.float64}


def read_field(group, field, row):
    """One field of one row, decoded as docs/store-format.md says."""
    name, kind = field["name"], field["kind"]
    if kind == "fixed":
        return group[name][row]
    o = group[name]["offsets"]
    start, end = int(o[row]), int(o[row + 1])
    if kind == "ragged":
        return group[name]["values"][start:end]
    if kind == "string":
        return bytes(group[name]["values"][start:end]).decode("utf-8")
    items = group[name]["item_offsets"]
    values = group[name]["values"]
    return [bytes(values[int(items[i]):int(items[i + 1])]).decode("utf-8") for i in range(start, end)]


def main(store, expected_path):
    expected = json.load(open(expected_path))
    rows = {}
    files = [h5py.File(p, "r") for p in sorted(glob.glob(os.path.join(store, "shard-*.h5")))]
    for f in files:
        # Strings are fixed-length (store format 2): h5py gives them as bytes.
        assert f.attrs["freehoi_format"] == b"freehoi-store-shard", "format attribute"
        for r, eid in enumerate(f["index/entity_id"][:]):
            rows[int(eid)] = (f, r)
    problems = 0
    for ent in expected:
        f, r = rows[int(ent["id"])]
        names = [n.decode() for n in f["index"].attrs["component_names"]]
        presence = int(f["index/presence"][r])
        for cname, want in ent["components"].items():
            if not presence >> names.index(cname) & 1:
                print(ent["id"], cname, "not marked present"); problems += 1; continue
            g = f["components"][cname]
            schema = json.loads(g.attrs["schema"])
            assert int(g.attrs["schema_version"]) == schema["version"]
            crow = int(np.nonzero(g["entity_id"][:] == np.uint64(ent["id"]))[0][0])
            for field in schema["fields"]:
                got = read_field(g, field, crow)
                exp = want[field["name"]]
                if field["kind"] in ("fixed", "ragged"):
                    exp = np.asarray(exp, dtype=DTYPES[field["dtype"]])
                    if field["kind"] == "ragged" and exp.size == 0:
                        exp = exp.reshape((0,) + tuple(d for d in field["shape"][1:]))
                    ok = got.dtype == exp.dtype and got.shape == exp.shape and np.array_equal(got, exp)
                    unit = (g[field["name"]] if field["kind"] == "fixed" else g[field["name"]]["values"]).attrs.get("units")
                    unit = unit.decode() if isinstance(unit, bytes) else unit
                    if field["unit"] and unit != field["unit"]:
                        print(ent["id"], cname, field["name"], "units attr", unit); problems += 1
                else:
                    ok = got == exp
                if not ok:
                    print(ent["id"], cname, field["name"], "got", got, "expected", exp)
                    problems += 1
    # The index's derived columns, as h5py users query them.
    for f in files:
        ag = [s.decode() if isinstance(s, bytes) else s for s in f["index/action_group_names"][:]]
        codes = f["index/action_group"][:]
        assert all(c == -1 or 0 <= c < len(ag) for c in codes)
    print(f"checked {len(expected)} entities: {problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
