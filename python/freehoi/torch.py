"""HOIDataset: a PyTorch Dataset over a freehoi store (import freehoi.torch; needs torch).

    ds = HOIDataset("dataset", fields=["ObjectPoints.points", "ManoParams.hand_pose"],
                    where="status=ok and has:ManoParams")
    loader = torch.utils.data.DataLoader(ds, batch_size=32, num_workers=2)

Each item is {"id": int, "Component.field": tensor (numeric fields) or str/list (text)}.
Files are opened in each worker on first use, never shared across a fork.

Batched loading (faster: each worker reads a batch's rows straight into the batch tensors):

    loader = ds.loader(batch_size=32, num_workers=2, shuffle=True)

is DataLoader(ds, batch_size=None, sampler=BatchSampler(...)): ds[list of indices] gives a
collated batch, {"id": int64 tensor (B,), "Component.field": tensor (B, ...) when every sample's
value has the same shape, else a list of B tensors; text fields a list of B values}. In a worker
the batch tensors are allocated in shared memory and filled by h5py's read_direct, so a batch
costs one copy (file to shared memory) where per-sample items cost three (file to numpy, numpy
to the collated tensor, that tensor to shared memory)."""
import numpy as np
import torch

from .store import Store, _read_field


class HOIDataset(torch.utils.data.Dataset):
    def __init__(self, store, fields, where=None, transform=None):
        """store: a path, a list of paths or a Store; fields: "Component.field" names; where:
        a query (the entities that match, in store order; default all); transform: applied to
        each item dict."""
        self.store = store if isinstance(store, Store) else Store(store)
        self.fields = list(fields)
        self.components = sorted({f.split(".", 1)[0] for f in self.fields})
        self.ids = self.store.query(where) if where else self.store.ids
        self.transform = transform

    def __len__(self):
        return len(self.ids)

    def __getitem__(self, i):
        if isinstance(i, (list, tuple, range)) or (isinstance(i, (np.ndarray, torch.Tensor)) and i.ndim == 1):
            return self.batch(i)
        eid = int(self.ids[i])
        return self._item(eid, self.store.read(eid, fields=self.fields))

    def __getitems__(self, indices):
        """A batch's items at once (the DataLoader's fetcher calls this when a dataset has it):
        the rows of neighbouring samples are read with one h5py call per field and shard."""
        eids = [int(self.ids[i]) for i in indices]
        return [self._item(e, rec) for e, rec in zip(eids, self.store.read_many(eids, fields=self.fields))]

    def loader(self, batch_size, shuffle=False, drop_last=False, generator=None, **kwargs):
        """A DataLoader that fetches whole batches (see the module's docstring); kwargs go to
        DataLoader (num_workers, pin_memory, ...)."""
        data = torch.utils.data
        order = data.RandomSampler(self, generator=generator) if shuffle else data.SequentialSampler(self)
        return data.DataLoader(self, batch_size=None, sampler=data.BatchSampler(order, batch_size, drop_last),
                               **kwargs)

    def batch(self, indices):
        """The collated batch of the samples at these positions (see the module's docstring)."""
        indices = [int(i) for i in indices]
        if self.transform:  # the transform is per item: collate what it returns
            return torch.utils.data.default_collate([self[i] for i in indices])
        eids = [int(self.ids[i]) for i in indices]
        shared = torch.utils.data.get_worker_info() is not None
        out = {"id": torch.tensor(eids, dtype=torch.int64)}
        for f in self.fields:
            comp, field = f.split(".", 1)
            cells = []
            for e in eids:
                c = self.store._cell(e, comp, field)
                if c is None:
                    raise KeyError(f"entity {e} has no {comp} (asked for {f})")
                cells.append(c)
            out[f] = _stack(cells, shared) if all(c[0] in ("fixed", "ragged") for c in cells) else [
                _value(_read_field(obj, kind, r)) for kind, obj, r, _ in cells]
        return out

    def _item(self, eid, rec):
        item = {"id": eid}
        for f in self.fields:
            comp, field = f.split(".", 1)
            if comp not in rec:
                raise KeyError(f"entity {eid} has no {comp} (asked for {f})")
            item[f] = _value(rec[comp][field])
        return self.transform(item) if self.transform else item


def _value(v):
    """A read value as an item holds it: arrays and numbers as tensors, text as it is."""
    if isinstance(v, np.ndarray):
        return torch.from_numpy(np.ascontiguousarray(v))
    return torch.tensor(v) if isinstance(v, (np.generic, int, float)) else v


def _shape(cell):
    kind, obj, r, _ = cell
    if kind == "fixed":
        return obj.shape[1:], obj.dtype
    values, o = obj
    return (int(o[r + 1]) - int(o[r]),) + values.shape[1:], values.dtype


def _stack(cells, shared):
    """One field of a batch as a (B, ...) tensor read with read_direct, one call per run of
    neighbouring rows; a list of per-sample tensors when the shapes differ."""
    shapes = [_shape(c) for c in cells]
    if len(set(shapes)) != 1:
        return [_value(_read_field(obj, kind, r)) for kind, obj, r, _ in cells]
    shape, dtype = shapes[0]
    full = (len(cells),) + tuple(shape)
    proto = torch.from_numpy(np.empty(0, dtype))
    if shared:  # as default_collate does in a worker: a shared storage, filled in place below
        dest = proto.new(proto.storage()._new_shared(int(np.prod(full)), device=proto.device)).resize_(full)
    else:
        dest = torch.from_numpy(np.empty(full, dtype))
    view = dest.numpy()
    j = 0
    while j < len(cells):
        k = j + 1  # extend the run while the next sample is the next row of the same dataset
        while k < len(cells) and cells[k][3] == cells[j][3] and cells[k][2] == cells[k - 1][2] + 1:
            k += 1
        kind, obj, r, _ = cells[j]
        r_end = cells[k - 1][2] + 1
        if view[j:k].size:
            if kind == "fixed":
                obj.read_direct(view[j:k], source_sel=np.s_[r:r_end])
            else:
                values, o = obj
                view_rows = view[j:k].reshape((-1,) + values.shape[1:])
                values.read_direct(view_rows, source_sel=np.s_[int(o[r]):int(o[r_end])])
        j = k
    return dest

