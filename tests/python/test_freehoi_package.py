"""The Python package (python/freehoi) against freehoi's own reader, on stores freehoi writes.

usage: test_freehoi_package.py FREEHOI_BIN SOURCE_DIR
Installs the package with pip (--target, no network), then checks: Store.read equals
`freehoi show --full` for every entity and component; Store.query equals `freehoi query` for a
set of expressions; several stores (parts) read as one; HOIDataset through a DataLoader with 2
workers yields the stored values, and so do its batched loader (shuffled, 2 workers) and
Store.read_many; bad input is a clear error. Exits non-zero on the first
mismatch."""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

freehoi_bin, source = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="freehoi-py-")
atexit.register(shutil.rmtree, work, True)
meshes = os.path.join(source, "data/open/meshes")


def run(*args):
    return subprocess.run([freehoi_bin, *args], check=True, capture_output=True, text=True).stdout


whole = os.path.join(work, "whole")
run("import-meshes", meshes, "--out", whole, "--no-progress")
parts = [os.path.join(work, f"part{i}") for i in range(2)]
for i, p in enumerate(parts):
    run("import-meshes", meshes, "--out", p, "--part", f"{i}/2", "--no-progress")

# pip install ./python works (into a folder: no network, Debian's setuptools).
target = os.path.join(work, "site")
build_copy = os.path.join(work, "src")
subprocess.run(["cp", "-r", os.path.join(source, "python"), build_copy], check=True)
subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-build-isolation", "--no-deps",
                "--target", target, build_copy], check=True, capture_output=True)
sys.path.insert(0, target)
import freehoi  # noqa: E402
import freehoi.torch  # noqa: E402
import torch  # noqa: E402

assert freehoi.__file__.startswith(target), freehoi.__file__


def same(py, js, where):
    if isinstance(py, np.ndarray):
        ref = np.array(js, dtype=py.dtype).reshape(py.shape) if np.size(js) else np.zeros(py.shape, py.dtype)
        assert py.shape == ref.shape and np.array_equal(py, ref), where
    elif isinstance(py, np.generic):
        assert py == np.array(js, dtype=py.dtype), (where, py, js)
    elif isinstance(py, str) and not isinstance(js, str):
        assert json.loads(py) == js, where  # a JSON field: show prints it as JSON
    else:
        assert py == js, (where, py, js)


s = freehoi.Store(whole)
ids = [int(i) for i in s.ids]
assert len(s) == len(ids) >= 5
for eid in ids:
    ref = json.loads(run("show", whole, "--id", str(eid), "--full"))
    rec = s.read(eid)
    assert sorted(rec) == sorted(ref), (eid, sorted(rec), sorted(ref))
    for comp, fields in rec.items():
        assert sorted(fields) == sorted(ref[comp]), (eid, comp)
        for f, v in fields.items():
            same(v, ref[comp][f], f"{eid} {comp}.{f}")

for expr in ["status=ok", "status=failed", "has:ObjectPoints", "not has:ObjectPoints",
             'object=bunny or object="box"', "(status=ok and not object=box) or status=failed",
             "split=none", "label=0", "label:3", "object!=spider"]:
    mine = sorted(int(i) for i in s.query(expr))
    theirs = sorted(int(x) for x in run("query", whole, "--where", expr).split())
    assert mine == theirs, (expr, mine, theirs)

# Deep or long expressions: Store.query parses what `freehoi query` parses and fails where it
# fails, with QueryError (not RecursionError; the CLI exits 2, not with SIGSEGV).
long_or = " or ".join(f"object={w}" for w in ["bunny", "box", "spider"] * 2000)
deep_ok = "(" * 100 + "status=ok" + ")" * 100
for expr in [long_or, deep_ok, " and ".join(["not object=box"] * 5000)]:
    mine = sorted(int(i) for i in s.query(expr))
    theirs = sorted(int(x) for x in run("query", whole, "--where", expr).split())
    assert mine == theirs and mine, (expr[:40], mine, theirs)
for expr in ["(" * 14000, "not " * 20000 + "status=ok", "(" + deep_ok + ")"]:
    p = subprocess.run([freehoi_bin, "query", whole, "--where", expr], capture_output=True, text=True)
    assert p.returncode == 2 and "more than 100 nested" in p.stderr, (expr[:20], p.returncode, p.stderr)
    try:
        s.query(expr)
        raise AssertionError(f"Store.query parsed {expr[:20]!r}...")
    except freehoi.QueryError as e:
        assert "more than 100 nested" in str(e), e

ix = s.index()
assert list(ix["entity_id"]) == list(s.ids)
assert set(ix["status"]) <= {"ok", "failed"}
assert ix["has"]["SourceFile"].all()

both = freehoi.Store(parts)
assert sorted(int(i) for i in both.ids) == sorted(ids)
assert sorted(int(i) for i in both.query("status=ok")) == sorted(int(i) for i in s.query("status=ok"))

for bad, kind in [(lambda: freehoi.Store("/etc"), ValueError),
                  (lambda: freehoi.Store(os.path.join(work, "missing")), FileNotFoundError),
                  (lambda: s.read(12345), KeyError),
                  (lambda: s.query("colour=red"), freehoi.QueryError),
                  (lambda: s.query('object="open'), freehoi.QueryError),
                  (lambda: s.query("label:9"), freehoi.QueryError)]:
    try:
        bad()
        raise AssertionError(f"no {kind.__name__}")
    except kind as e:
        assert str(e), kind

ds = freehoi.torch.HOIDataset(whole, ["ObjectPoints.points", "ObjectPoints.scale", "SourceFile.key"],
                              where="has:ObjectPoints")
loader = torch.utils.data.DataLoader(ds, batch_size=None, num_workers=2)
seen = 0
for item in loader:
    rec = s.read(item["id"], ["ObjectPoints", "SourceFile"])
    assert torch.equal(item["ObjectPoints.points"], torch.from_numpy(rec["ObjectPoints"]["points"]))
    assert float(item["ObjectPoints.scale"]) == float(rec["ObjectPoints"]["scale"])
    assert item["SourceFile.key"] == rec["SourceFile"]["key"]
    seen += 1
assert seen == len(s.query("has:ObjectPoints")) > 0

# Batched loading: ds.loader() fetches whole batches, shuffled by a seeded generator, in 2
# workers (shared-memory batch tensors filled by read_direct); every batch equals the per-entity
# reads, ragged fields of unequal lengths come as lists, and the batches cover each entity once.
fields = ["ObjectPoints.points", "ObjectPoints.scale", "ObjectPoints.centre", "ObjectMesh.vertices",
          "SourceFile.key"]
ds = freehoi.torch.HOIDataset(both, fields, where="has:ObjectPoints and has:ObjectMesh")
batched = []
for batch in ds.loader(3, shuffle=True, generator=torch.Generator().manual_seed(7), num_workers=2):
    assert batch["id"].dtype == torch.int64 and batch["ObjectPoints.points"].shape[1:] == (3000, 3)
    assert batch["ObjectPoints.scale"].shape == (len(batch["id"]),)
    for j, eid in enumerate(batch["id"].tolist()):
        rec = s.read(eid, ["ObjectPoints", "ObjectMesh", "SourceFile"])
        assert torch.equal(batch["ObjectPoints.points"][j], torch.from_numpy(rec["ObjectPoints"]["points"]))
        assert torch.equal(batch["ObjectPoints.centre"][j], torch.from_numpy(rec["ObjectPoints"]["centre"]))
        assert float(batch["ObjectPoints.scale"][j]) == float(rec["ObjectPoints"]["scale"])
        assert torch.equal(batch["ObjectMesh.vertices"][j], torch.from_numpy(rec["ObjectMesh"]["vertices"])), eid
        assert batch["SourceFile.key"][j] == rec["SourceFile"]["key"]
    batched += batch["id"].tolist()
assert sorted(batched) == sorted(int(i) for i in s.query("has:ObjectPoints and has:ObjectMesh"))
assert batched != sorted(batched), "shuffle=True gave the store order"
assert isinstance(ds.batch(range(len(ds)))["ObjectMesh.vertices"], list), \
    "meshes of different sizes should batch as a list"

# ds.loader()'s slot ring (BatchSlots): batches arrive in its slots, and a slot is reused only
# after every tensor of its batch is gone. Kept alive all at once (more batches than slots), the
# batches keep their values and the ones past the ring's size come in new shared memory; dropped,
# they give every slot back; streamed, every batch comes in a slot; an iteration broken off
# leaves no slot held for the next; a spawned worker (no ring inherited) still gives the values.
pts = freehoi.torch.HOIDataset(whole, fields[:3], where="has:ObjectPoints")
pts.ids = np.concatenate([pts.ids] * 4)  # repeats: more one-sample batches than slots
ref = {int(i): s.read(int(i), ["ObjectPoints"])["ObjectPoints"] for i in pts.ids}
loader = pts.loader(1, num_workers=2, prefetch_factor=1)
ring = loader.slots
lo = np.frombuffer(ring.data, np.uint8).ctypes.data
hi = lo + len(ring.data)


def in_ring(batch):
    return all(lo <= batch[f].data_ptr() < hi for f in ["id"] + fields[:3])


def check(batch):
    eid = int(batch["id"][0])
    assert torch.equal(batch["ObjectPoints.points"][0], torch.from_numpy(ref[eid]["points"])), eid
    assert torch.equal(batch["ObjectPoints.centre"][0], torch.from_numpy(ref[eid]["centre"])), eid
    assert float(batch["ObjectPoints.scale"][0]) == float(ref[eid]["scale"]), eid


slot_count = len(ring.state)
assert len(pts) > slot_count == 2 * 3, (len(pts), slot_count)
kept = list(loader)
assert [int(b["id"][0]) for b in kept] == [int(i) for i in pts.ids]
for b in kept:
    check(b)
assert sum(in_ring(b) for b in kept) == slot_count, [in_ring(b) for b in kept]
del kept, b
assert not ring.live and bytes(ring.state) == bytes(slot_count), (ring.live, bytes(ring.state))
streamed = 0
for b in loader:
    check(b)
    assert in_ring(b), int(b["id"][0])
    streamed += 1
del b
assert streamed == len(pts) and not ring.live
for _ in range(3):  # each broken-off iteration leaves the batches it had queued in slots
    for j, b in enumerate(loader):
        if j == 2:
            break
    del b
again = 0
for b in loader:
    check(b)
    assert in_ring(b), ("a slot stayed held after the broken-off iteration", bytes(ring.state))
    again += 1
del b
assert again == len(pts) and bytes(ring.state) == bytes(slot_count)
# Spawned workers re-import the main module: a script of its own, with a main guard.
spawn_script = os.path.join(work, "spawned.py")
with open(spawn_script, "w") as f:
    f.write(f'''import sys
sys.path.insert(0, {target!r})
import numpy as np, torch, freehoi, freehoi.torch
if __name__ == "__main__":
    s = freehoi.Store({whole!r})
    ds = freehoi.torch.HOIDataset(s, ["ObjectPoints.points"], where="has:ObjectPoints")
    got = []
    for b in ds.loader(2, num_workers=1, multiprocessing_context="spawn"):
        for j, eid in enumerate(b["id"].tolist()):
            want = s.read(eid, ["ObjectPoints"])["ObjectPoints"]["points"]
            assert torch.equal(b["ObjectPoints.points"][j], torch.from_numpy(want)), eid
            got.append(eid)
    assert got == [int(i) for i in ds.ids], got
    print("spawned", len(got))
''')
spawned = subprocess.run([sys.executable, spawn_script], capture_output=True, text=True)
assert spawned.returncode == 0 and "spawned" in spawned.stdout, spawned.stderr[-2000:]

whole_ds = freehoi.torch.HOIDataset(whole, fields[:3], where="has:ObjectPoints")
n = len(whole_ds)
for order in [list(range(n)), [0, 2, 3, 5, 1, 4][:n], [n - 1, 1, 2, 0, n - 2], [3, 3, 4]]:
    ref = torch.utils.data.default_collate([whole_ds[i] for i in order])
    mine = whole_ds[order]  # in this process; neighbouring rows are read in one run
    for f in ["id"] + fields[:3]:
        assert torch.equal(torch.as_tensor(ref[f]), mine[f]), (order, f)
many = s.read_many([ids[2], ids[0], ids[2]], ["ObjectPoints"])
assert [float(m["ObjectPoints"]["scale"]) for m in many] == [
    float(s.read(i)["ObjectPoints"]["scale"]) for i in [ids[2], ids[0], ids[2]]]
print(f"python package: {len(ids)} entities match freehoi show, 10 queries match freehoi query, "
      f"{seen} DataLoader items, {len(batched)} entities in shuffled batches")
