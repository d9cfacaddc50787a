"""Figure of the scale-out issue, section 2: iterating a store through freehoi.torch.HOIDataset
and a DataLoader (2 workers) against raw h5py reads of the same datasets, in one run.

usage: dataloader.py FREEHOI_BIN SOURCE_DIR WORK_DIR [N=10000]
Makes an N-sample store with `freehoi import-meshes` (N symlinks to one small open mesh, so
every sample has ObjectPoints with 3000 points), then times:
  raw:        one process, the shard files open, offsets read once per shard, then for every
              row values[offsets[r]:offsets[r+1]] of ObjectPoints/points and /normals and scale[r]
  DataLoader: HOIDataset(["ObjectPoints.points", "ObjectPoints.normals", "ObjectPoints.scale"]),
              DataLoader(batch_size=32, num_workers=2): every sample, collated into batches as
              training reads them
Prints one JSON line with both rates (samples/s) and their ratio."""
import glob
import json
import os
import subprocess
import sys
import time

import h5py

freehoi_bin, source, work = sys.argv[1:4]
n = int(sys.argv[4]) if len(sys.argv) > 4 else 10000
sys.path.insert(0, os.path.join(source, "python"))
import freehoi  # noqa: E402
import freehoi.torch  # noqa: E402
import torch  # noqa: E402

store = os.path.join(work, f"store{n}")
if not os.path.isdir(store):
    meshes = os.path.join(work, f"meshes{n}")
    os.makedirs(meshes, exist_ok=True)
    src = os.path.join(source, "data/open/meshes/box.glb")
    for i in range(n):
        link = os.path.join(meshes, f"m{i:06d}.glb")
        if not os.path.lexists(link):
            os.symlink(src, link)
    subprocess.run([freehoi_bin, "import-meshes", meshes, "--out", store, "--no-progress"], check=True,
                   stdout=subprocess.DEVNULL)


def raw():
    count = 0
    for path in sorted(glob.glob(os.path.join(store, "shard-*.h5"))):
        with h5py.File(path, "r") as f:
            g = f["components/ObjectPoints"]
            pv, po = g["points/values"], g["points/offsets"][()]
            nv, no = g["normals/values"], g["normals/offsets"][()]
            sc = g["scale"]
            for r in range(len(po) - 1):
                pv[int(po[r]):int(po[r + 1])]
                nv[int(no[r]):int(no[r + 1])]
                sc[r]
                count += 1
    return count


def loader():
    ds = freehoi.torch.HOIDataset(store, ["ObjectPoints.points", "ObjectPoints.normals", "ObjectPoints.scale"])
    count = 0
    for batch in torch.utils.data.DataLoader(ds, batch_size=32, num_workers=2):
        count += len(batch["id"])
    return count


torch.set_num_threads(1)
results = {}
for name, fn in [("raw_h5py", raw), ("dataloader_2_workers", loader), ("raw_h5py_again", raw)]:
    t0 = time.perf_counter()
    count = fn()
    results[name] = count / (time.perf_counter() - t0)
    assert count == n, (name, count)
base = (results["raw_h5py"] + results["raw_h5py_again"]) / 2
print(json.dumps({"samples": n, "raw_h5py_per_s": round(base, 1),
                  "dataloader_per_s": round(results["dataloader_2_workers"], 1),
                  "ratio": round(results["dataloader_2_workers"] / base, 3), "target": ">= 0.8"}))
