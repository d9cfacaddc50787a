"""The Python package (python/freehoi) against freehoi's own reader, on stores freehoi writes.

usage: test_freehoi_package.py FREEHOI_BIN SOURCE_DIR
Installs the package with pip (--target, no network), then checks: Store.read equals
`freehoi show --full` for every entity and component; Store.query equals `freehoi query` for a
set of expressions; several stores (parts) read as one; HOIDataset through a DataLoader with 2
workers yields the stored values; bad input is a clear error. Exits non-zero on the first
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
print(f"python package: {len(ids)} entities match freehoi show, 10 queries match freehoi query, "
      f"{seen} DataLoader items")
