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
  batched:    the same dataset's ds.loader(32, num_workers=2): whole batches read in the workers
              straight into the loader's reused shared slots (BatchSlots), handed out as
              tensors that view them
The three run in turn twice (raw, DataLoader, batched, raw, ...); a rate is the mean of its two
runs. Prints one JSON line with the rates (samples/s) and the ratios to raw."""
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
    src = os.path.abspath(os.path.join(source, "data/open/meshes/box.glb"))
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


def batched():
    ds = freehoi.torch.HOIDataset(store, ["ObjectPoints.points", "ObjectPoints.normals", "ObjectPoints.scale"])
    count = 0
    for batch in ds.loader(32, num_workers=2):
        count += len(batch["id"])
    return count


torch.set_num_threads(1)
runs = {"raw_h5py": [], "dataloader_2_workers": [], "batched_loader_2_workers": []}
for _ in range(2):
    for name, fn in [("raw_h5py", raw), ("dataloader_2_workers", loader), ("batched_loader_2_workers", batched)]:
        t0 = time.perf_counter()
        count = fn()
        runs[name].append(count / (time.perf_counter() - t0))
        assert count == n, (name, count)
rate = {name: sum(r) / len(r) for name, r in runs.items()}


def fresh_page_us():
    """What touching a never-used page costs here (µs per 4 KiB page): worker batches cross to the
    main process in new shared memory, so every batch pays this for each of its pages; a reused
    heap buffer of the same size, as the raw loop's arrays are, does not."""
    import mmap
    size, reps = 1 << 21, 20
    data = b"\1" * size
    t0 = time.perf_counter()
    for _ in range(reps):
        m = mmap.mmap(-1, size)
        m.write(data)
        m.close()
    return (time.perf_counter() - t0) / reps / (size / 4096) * 1e6

base = rate["raw_h5py"]
print(json.dumps({"samples": n, "raw_h5py_per_s": round(base, 1),
                  "dataloader_per_s": round(rate["dataloader_2_workers"], 1),
                  "ratio": round(rate["dataloader_2_workers"] / base, 3),
                  "batched_loader_per_s": round(rate["batched_loader_2_workers"], 1),
                  "batched_ratio": round(rate["batched_loader_2_workers"] / base, 3), "target": ">= 0.8",
                  "fresh_page_us": round(fresh_page_us(), 2)}))
