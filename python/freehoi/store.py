"""Store: a freehoi sample store (a directory of HDF5 shards), read with h5py."""
import glob
import json
import os

import h5py
import numpy as np

from . import query as _query

FORMAT_NAME = "freehoi-store-shard"
FORMAT_VERSION = 2  # engine/store/store_format.hpp; 1 reads the same here


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _ragged_strings(group):
    """A ragged UTF-8 column (values + offsets) as a list of str."""
    v, o = group["values"][()], group["offsets"][()]
    return [v[o[i]:o[i + 1]].tobytes().decode() for i in range(len(o) - 1)]


class _Shard:
    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            if _text(f.attrs.get("freehoi_format", "")) != FORMAT_NAME:
                raise ValueError(f"{path}: not a freehoi store shard")
            if int(f.attrs["format_version"]) > FORMAT_VERSION:
                raise ValueError(f"{path}: store format {int(f.attrs['format_version'])}, "
                                 f"this package reads up to {FORMAT_VERSION}")
            ix = f["index"]
            self.ids = ix["entity_id"][()].astype(np.uint64)
            self.rows = {int(i): r for r, i in enumerate(self.ids)}
            self.components = {name: int(g["entity_id"].shape[0]) for name, g in f["components"].items()}


class Store:
    """A store, or several (a list of directories: the parts of a scaled-out run).

    Shards are opened on first use in each process (handles are never shared across a fork),
    so a Store is safe to use from DataLoader workers."""

    def __init__(self, path):
        paths = [path] if isinstance(path, (str, os.PathLike)) else list(path)
        self.paths = [os.fspath(p) for p in paths]
        self._shards = []
        for p in self.paths:
            if not os.path.isdir(p):
                raise FileNotFoundError(f"{p}: no such store directory")
            files = sorted(glob.glob(os.path.join(p, "shard-*.h5")))
            if not files and not os.path.exists(os.path.join(p, "freehoi-store.json")):
                raise ValueError(f"{p} is not a freehoi store (no shard files and no freehoi-store.json)")
            self._shards += [_Shard(f) for f in files]
        self._open = {}  # (pid, shard) -> h5py.File: handles are per process (DataLoader workers)
        self._rows = {}  # (pid, shard, component) -> (rows by id, fields)
        self._where = {}
        for s, shard in enumerate(self._shards):
            for i, r in shard.rows.items():
                self._where[i] = (s, r)
        self._index = None

    # --- entities -------------------------------------------------------------------------
    @property
    def ids(self):
        """Entity ids (uint64) in store order."""
        return np.concatenate([s.ids for s in self._shards]) if self._shards else np.zeros(0, np.uint64)

    def __len__(self):
        return len(self._where)

    def __contains__(self, entity_id):
        return int(entity_id) in self._where

    # --- the index ------------------------------------------------------------------------
    def index(self):
        """The index as numpy columns, one row per entity in store order: entity_id (uint64),
        status ("ok"/"failed"), review ("none"/"accepted"/"rejected") and review_note, presence (uint64 bits, see component_names), source_key (str),
        and the declared columns decoded: name and enum columns as str (None where absent),
        bit fields as uint8; and "has": {component: bool per row}."""
        if self._index is None:
            self._index, self._kinds = _query.load_index([s.path for s in self._shards])
            reviews = _query.load_reviews(self.paths)
            self._index["review"] = np.array(
                [reviews.get(int(i), ("none", ""))[0] for i in self._index["entity_id"]], dtype=object)
            self._index["review_note"] = np.array(
                [reviews.get(int(i), ("none", ""))[1] for i in self._index["entity_id"]], dtype=object)
        return self._index

    def query(self, expression):
        """Ids of the entities matching EXPR (the language of `freehoi query --where`)."""
        ix = self.index()
        mask = _query.Query(expression, self._kinds).evaluate(ix)
        return ix["entity_id"][mask]

    # --- components -----------------------------------------------------------------------
    def read(self, entity_id, components=None, fields=None):
        """One entity's components: {name: {field: value}}; fixed and ragged fields as numpy
        arrays (units in docs/store-format.md: metres inside), strings as str, string lists as
        lists. `components` limits what is read, `fields` ("Component.field" names) further.
        KeyError for an id not in the store."""
        key = int(entity_id)
        if key not in self._where:
            raise KeyError(f"entity {key} is not in {', '.join(self.paths)}")
        s, _ = self._where[key]
        only = None if fields is None else set(fields)
        if components is None and only is not None:
            components = sorted({f.split(".", 1)[0] for f in only})
        out = {}
        for name in self._shards[s].components if components is None else components:
            c = self._component(s, name)
            if c is None:
                continue
            rows, fields = c
            r = rows.get(key)
            if r is None:
                continue
            out[name] = {fname: _read_field(obj, kind, r) for fname, kind, obj in fields
                         if only is None or name + "." + fname in only}
        return out

    def read_many(self, entity_ids, components=None, fields=None):
        """read() for several entities at once: a list of {name: {field: value}} in the order of
        entity_ids (repeats allowed). Rows that lie next to each other in a shard are read with
        one h5py call per field, so a batch of neighbouring samples costs a few reads, not one
        per sample and field (what HOIDataset's batched fetch uses). KeyError for an id not in
        the store."""
        keys = [int(e) for e in entity_ids]
        for key in keys:
            if key not in self._where:
                raise KeyError(f"entity {key} is not in {', '.join(self.paths)}")
        only = None if fields is None else set(fields)
        if components is None and only is not None:
            components = sorted({f.split(".", 1)[0] for f in only})
        out = {key: {} for key in keys}
        by_shard = {}
        for key in dict.fromkeys(keys):
            by_shard.setdefault(self._where[key][0], []).append(key)
        for s, shard_keys in by_shard.items():
            for name in self._shards[s].components if components is None else components:
                c = self._component(s, name)
                if c is None:
                    continue
                rows, fields_here = c
                present = sorted((rows[k], k) for k in shard_keys if k in rows)
                for k in (k for _, k in present):
                    out[k][name] = {}
                for fname, kind, obj in fields_here:
                    if only is not None and name + "." + fname not in only:
                        continue
                    for run in _runs(present):
                        values = _read_run(obj, kind, run[0][0], run[-1][0] + 1)
                        for (_, k), v in zip(run, values):
                            out[k][name][fname] = v
        return [out[key] for key in keys]

    def _cell(self, entity_id, component, field):
        """Where one field of one entity lies: (kind, reader, row, shard) with reader as
        _field_reader gives it, or None when the entity lacks the component. KeyError for an
        id not in the store or a field the component does not have."""
        key = int(entity_id)
        if key not in self._where:
            raise KeyError(f"entity {key} is not in {', '.join(self.paths)}")
        s, _ = self._where[key]
        c = self._component(s, component)
        if c is None or key not in c[0]:
            return None
        for fname, kind, obj in c[1]:
            if fname == field:
                return kind, obj, c[0][key], s
        raise KeyError(f"{component} has no field {field!r}")

    def _component(self, s, name):
        """(rows by id, [(field, kind, h5py object)]) of a component in shard s, cached per
        process; None when the shard lacks it."""
        k = (os.getpid(), s, name)
        c = self._rows.get(k)
        if c is None:
            if name not in self._shards[s].components:
                return None
            g = self._file(s)["components"][name]
            schema = json.loads(_text(g.attrs["schema"]))
            rows = {int(i): r for r, i in enumerate(g["entity_id"][()])}
            fields = [(fd["name"], fd["kind"], _field_reader(g[fd["name"]], fd["kind"]))
                      for fd in schema["fields"]]
            c = self._rows[k] = (rows, fields)
        return c

    def _file(self, s):
        """Shard s opened read-only, once per process: a forked DataLoader worker opens its own."""
        k = (os.getpid(), s)
        f = self._open.get(k)
        if f is None:
            self._open = {key: v for key, v in self._open.items() if key[0] == os.getpid()}
            f = self._open[k] = h5py.File(self._shards[s].path, "r")
        return f

    def close(self):
        for (pid, _), f in list(self._open.items()):
            if pid == os.getpid():
                f.close()
        self._open, self._rows = {}, {}

    def __getstate__(self):  # pickled into spawned workers without open handles
        d = dict(self.__dict__)
        d["_open"], d["_rows"] = {}, {}
        return d

    def schema(self, component):
        """A component's schema (JSON as dict) from the first shard that has it."""
        for shard in self._shards:
            with h5py.File(shard.path, "r") as f:
                if component in f["components"]:
                    return json.loads(_text(f["components"][component].attrs["schema"]))
        raise KeyError(f"no shard holds {component}")


def _field_reader(obj, kind):
    """What reading a row of a field needs, opened once: the dataset, and for the ragged kinds
    the offsets (read whole: one uint64 per row) and the values dataset."""
    if kind == "fixed":
        return obj
    if kind in ("ragged", "string"):
        return (obj["values"], obj["offsets"][()])
    if kind == "string_list":
        return (obj["values"], obj["offsets"][()], obj["item_offsets"][()])
    raise ValueError(f"unknown field kind {kind}")


def _read_field(obj, kind, r):
    if kind == "fixed":
        return obj[r]
    if kind == "ragged":
        values, o = obj
        return values[int(o[r]):int(o[r + 1])]
    if kind == "string":
        values, o = obj
        return values[int(o[r]):int(o[r + 1])].tobytes().decode()
    values, o, io = obj
    items = io[int(o[r]):int(o[r + 1]) + 1]
    if len(items) < 2:
        return []
    v = values[int(items[0]):int(items[-1])]
    return [v[items[i] - items[0]:items[i + 1] - items[0]].tobytes().decode() for i in range(len(items) - 1)]


def _runs(rows_and_keys):
    """Split sorted (row, key) pairs into runs of consecutive rows."""
    run = []
    for rk in rows_and_keys:
        if run and rk[0] != run[-1][0] + 1:
            yield run
            run = []
        run.append(rk)
    if run:
        yield run


def _read_run(obj, kind, r0, r1):
    """Rows r0..r1-1 of a field, one value per row as _read_field gives it, with one read of the
    values for the whole run (ragged kinds: values[o[r0]:o[r1]], then split by the offsets)."""
    if kind == "fixed":
        return list(obj[r0:r1])
    if kind in ("ragged", "string"):
        values, o = obj
        base = int(o[r0])
        block = values[base:int(o[r1])]
        parts = [block[int(o[r]) - base:int(o[r + 1]) - base] for r in range(r0, r1)]
        return parts if kind == "ragged" else [p.tobytes().decode() for p in parts]
    return [_read_field(obj, kind, r) for r in range(r0, r1)]
