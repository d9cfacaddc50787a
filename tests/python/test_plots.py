"""python -m freehoi.plots on the demo's stores, its numbers checked against `freehoi query`
(freehoi's own index) and raw h5py reads, its pictures checked to be real PNGs.

usage: test_plots.py FREEHOI_BIN SOURCE_DIR"""
import atexit
import glob
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

freehoi_bin, source = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="freehoi-plots-")
atexit.register(shutil.rmtree, work, True)
subprocess.run([freehoi_bin, "demo", "--out", os.path.join(work, "d"), "--no-progress"], check=True,
               stdout=subprocess.DEVNULL)
stores = [os.path.join(work, "d-hoi"), os.path.join(work, "d")]  # HOI samples; the objects (2 failed)
out = os.path.join(work, "plots")
env = dict(os.environ, PYTHONPATH=os.path.join(source, "python"))
subprocess.run([sys.executable, "-m", "freehoi.plots", *stores, "--out", out], check=True, env=env)
stats = json.load(open(os.path.join(out, "stats.json")))


def count(where):
    r = subprocess.run([freehoi_bin, "query", *stores, "--where", where], check=True,
                       capture_output=True, text=True)
    return len(r.stdout.split())


assert stats["ok"] == count("status=ok") and stats["failed"] == count("status=failed") > 0, stats
assert sum(stats["failure_categories"].values()) == stats["failed"]
for c, n in stats["object_categories"].items():
    assert n == count(f'status=ok and object="{c}"'), (c, n)
assert sum(stats["object_categories"].values()) == count("status=ok and has:SourceFile")
for g, n in stats["action_groups"].items():
    assert n == count(f'status=ok and group="{g}"'), (g, n)
n_parts = stats["samples_with_part_contacts"]
assert n_parts == count("status=ok and has:PartContacts") > 0
freq = stats["part_contact_frequency"]
for bit, part in enumerate(["thumb pad", "index pad", "middle pad", "ring pad", "pinky pad", "palm"]):
    assert round(freq[part] * n_parts) == count(f"status=ok and label:{bit}"), (part, freq[part])
# s_O from the shards directly (ok entities only).
scales = []
for store in stores:
    for path in sorted(glob.glob(os.path.join(store, "shard-*.h5"))):
        with h5py.File(path, "r") as f:
            ok = dict(zip(f["index/entity_id"][()], f["index/status"][()] == 0))
            g = f["components/ObjectPoints"]
            scales += [s * 100 for i, s in zip(g["entity_id"][()], g["scale"][()]) if ok[i]]
assert np.allclose(sorted(stats["object_scale_cm"]), sorted(scales), atol=1e-3)
assert stats["hand_heatmap"]["samples"] == count("status=ok and has:ContactMaps and has:HandVertices")
page = open(os.path.join(out, "index.html")).read()
for name in ["part_contacts", "hand_heatmap", "object_categories", "action_groups", "object_scale",
             "failures"]:
    data = open(os.path.join(out, name + ".png"), "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", name
    w, h = struct.unpack(">II", data[16:24])
    assert w >= 300 and h >= 200 and len(data) > 5000, (name, w, h, len(data))
    assert name + ".png" in page, name
print(f"plots: {stats['entities']} entities, numbers match freehoi query and h5py")
