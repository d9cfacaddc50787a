"""HOIDataset: a PyTorch Dataset over a freehoi store (import freehoi.torch; needs torch).

    ds = HOIDataset("dataset", fields=["ObjectPoints.points", "ManoParams.hand_pose"],
                    where="status=ok and has:ManoParams")
    loader = torch.utils.data.DataLoader(ds, batch_size=32, num_workers=2)

Each item is {"id": int, "Component.field": tensor (numeric fields) or str/list (text)}.
Files are opened in each worker on first use, never shared across a fork.

Batched loading (faster: each worker reads a batch's rows straight into reused shared buffers):

    loader = ds.loader(batch_size=32, num_workers=2, shuffle=True)

wraps DataLoader(ds, batch_size=None, sampler=BatchSampler(...)): ds[list of indices] gives a
collated batch, {"id": int64 tensor (B,), "Component.field": tensor (B, ...) when every sample's
value has the same shape, else a list of B tensors; text fields a list of B values}.

How a worker's batch reaches the main process. A plain DataLoader worker puts each batch into
new shared memory, and the main process maps it: on a VM every never-touched page costs a
fault (13 µs a page measured here), several times what reading the rows costs. ds.loader()
instead maps one shared buffer ring before the workers fork (BatchSlots: a few slots per worker,
each sized for the largest batch the fields can make). A worker claims one of its own slots,
fills it with h5py's read_direct and sends only the slot's number and layout; the main process
hands out tensors that view the slot, and the slot is free again when the last of those tensors
(and every view of them) is gone. A worker that finds all its slots still held (a caller
keeping many batches alive) falls back to new shared memory for that batch, so holding batches
is always safe, only slower. Where the workers do not fork (multiprocessing_context="spawn")
the ring is not inherited and every batch takes the plain path."""
import mmap
import os
import threading
import weakref

import numpy as np
import torch

from .store import Store, _read_field

_ALIGN = 64  # bytes: each field of a slot starts on a cache line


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
        self._slots = None  # set in a worker of ds.loader() by its worker_init_fn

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
        """A BatchLoader over whole batches (see the module's docstring): iterate it as a
        DataLoader; kwargs go to DataLoader (num_workers, prefetch_factor, pin_memory, ...)."""
        data = torch.utils.data
        order = data.RandomSampler(self, generator=generator) if shuffle else data.SequentialSampler(self)
        workers = kwargs.get("num_workers", 0)
        slots = None
        if workers > 0 and not self.transform:
            per_worker = (kwargs.get("prefetch_factor") or 2) + 2  # queued + held + being filled
            slots = BatchSlots(workers, per_worker, self._slot_bytes(batch_size))
            kwargs["worker_init_fn"] = _SlotsInit(slots, kwargs.get("worker_init_fn"))
        sampler = data.BatchSampler(order, batch_size, drop_last)
        return BatchLoader(data.DataLoader(self, batch_size=None, sampler=sampler, **kwargs), slots)

    def batch(self, indices):
        """The collated batch of the samples at these positions (see the module's docstring)."""
        indices = [int(i) for i in indices]
        if self.transform:  # the transform is per item: collate what it returns
            return torch.utils.data.default_collate([self[i] for i in indices])
        eids = [int(self.ids[i]) for i in indices]
        stacked = {}  # field -> (cells, batch shape, dtype): one (B, ...) array each
        out = {"id": None}
        for f in self.fields:
            comp, field = f.split(".", 1)
            cells = []
            for e in eids:
                c = self.store._cell(e, comp, field)
                if c is None:
                    raise KeyError(f"entity {e} has no {comp} (asked for {f})")
                cells.append(c)
            shapes = {_shape(c) for c in cells} if all(c[0] in ("fixed", "ragged") for c in cells) else ()
            if len(shapes) == 1:
                shape, dtype = shapes.pop()
                stacked[f] = (cells, (len(cells),) + tuple(shape), dtype)
            else:  # text, or rows of different lengths: one value per sample
                out[f] = [_value(_read_field(obj, kind, r)) for kind, obj, r, _ in cells]
        worker = torch.utils.data.get_worker_info()
        if worker is not None and self._slots is not None:
            layout = [("id", (len(eids),), np.dtype(np.int64))] + [(f, s[1], s[2]) for f, s in stacked.items()]
            slot = self._slots.claim(worker.id, layout)
            if slot is not None:
                try:
                    views = self._slots.views(slot)
                    views["id"][:] = eids
                    for f, (cells, _, _) in stacked.items():
                        _fill(cells, views[f])
                except BaseException:
                    self._slots.state[slot] = 0
                    raise
                return _SlotBatch(slot, self._slots.layouts[slot], {k: v for k, v in out.items() if k != "id"},
                                  ["id"] + self.fields)
        shared = worker is not None
        out["id"] = torch.tensor(eids, dtype=torch.int64)
        for f, (cells, full, dtype) in stacked.items():
            dest = _empty(full, dtype, shared)
            _fill(cells, dest.numpy())
            out[f] = dest
        return {k: out[k] for k in ["id"] + self.fields}

    def _slot_bytes(self, batch_size):
        """The most bytes one batch of these fields can take in a slot: per field the largest
        row (ragged: the longest in any shard) times batch_size, each field 64-byte aligned."""
        total = _aligned(8 * batch_size)  # ids
        for f in self.fields:
            comp, field = f.split(".", 1)
            row = 0
            for s in range(len(self.store._shards)):
                c = self.store._component(s, comp)
                for fname, kind, obj in c[1] if c else ():
                    if fname != field or kind not in ("fixed", "ragged"):
                        continue
                    if kind == "fixed":
                        row = max(row, obj.dtype.itemsize * int(np.prod(obj.shape[1:])))
                    else:
                        values, o = obj
                        longest = int(np.diff(o).max()) if len(o) > 1 else 0
                        row = max(row, longest * values.dtype.itemsize * int(np.prod(values.shape[1:])))
            total += _aligned(row * batch_size)
        return total

    def _item(self, eid, rec):
        item = {"id": eid}
        for f in self.fields:
            comp, field = f.split(".", 1)
            if comp not in rec:
                raise KeyError(f"entity {eid} has no {comp} (asked for {f})")
            item[f] = _value(rec[comp][field])
        return self.transform(item) if self.transform else item


class BatchSlots:
    """The shared buffer ring of one ds.loader(): `workers` x `per_worker` slots of `slot_bytes`
    bytes each in one anonymous shared mapping (made in the main process, inherited by the forked
    workers), a state byte per slot (0 free, 1 in use) and a lock that makes a claim atomic
    across processes. Worker w uses only slots [w * per_worker, (w + 1) * per_worker)."""

    def __init__(self, workers, per_worker, slot_bytes):
        import multiprocessing
        self.workers, self.per_worker, self.slot_bytes = workers, per_worker, _aligned(max(slot_bytes, 1))
        count = workers * per_worker
        self.data = mmap.mmap(-1, count * self.slot_bytes)  # MAP_SHARED | MAP_ANONYMOUS
        self.state = mmap.mmap(-1, count)
        self.lock = multiprocessing.Lock()
        self.layouts = [None] * count  # per slot, in the process that filled or unpacks it
        self.owner = os.getpid()
        self.live = set()  # main process: slots whose tensors are still alive
        self.live_lock = threading.Lock()
        self.iterating = 0  # main process: iterators of this loader now open

    def claim(self, worker_id, layout):
        """In a worker: a free slot of its own laid out for `layout` [(field, shape, dtype)], or
        None when the batch does not fit or every one of its slots is held."""
        if os.getpid() == self.owner or worker_id >= self.workers:
            return None
        placed, offset = [], 0
        for name, shape, dtype in layout:
            nbytes = int(np.prod(shape)) * np.dtype(dtype).itemsize
            placed.append((name, offset, tuple(shape), np.dtype(dtype).str))
            offset += _aligned(nbytes)
        if offset > self.slot_bytes:
            return None
        first = worker_id * self.per_worker
        with self.lock:
            for s in range(first, first + self.per_worker):
                if self.state[s] == 0:
                    self.state[s] = 1
                    self.layouts[s] = placed
                    return s
        return None

    def views(self, slot):
        """In a worker: {field: numpy array} over the slot's bytes, as claim() laid them out."""
        base = np.frombuffer(self.data, np.uint8, self.slot_bytes, slot * self.slot_bytes)
        return _views(base, self.layouts[slot])

    def tensors(self, slot, layout):
        """In the main process: {field: tensor} viewing the slot; the slot is released when the
        last view of it is gone (a finalizer on the _SlotOwner every view keeps alive)."""
        owner = _SlotOwner(np.frombuffer(self.data, np.uint8, self.slot_bytes, slot * self.slot_bytes))
        with self.live_lock:
            self.live.add(slot)
        weakref.finalize(owner, self._release, slot)
        return {name: torch.from_numpy(a) for name, a in _views(np.asarray(owner), layout).items()}

    def _release(self, slot):
        with self.live_lock:
            self.live.discard(slot)
        self.state[slot] = 0

    def reset(self):
        """Before a new iteration with no other open: free the slots no live tensor views (a
        broken-off iteration leaves the batches it had queued unclaimed)."""
        with self.live_lock, self.lock:
            for s in range(len(self.state)):
                if s not in self.live:
                    self.state[s] = 0


class _SlotOwner:
    """A slot's bytes as an array-like (numpy's array interface) that is not an array itself:
    numpy gives every view the first non-array owner in its chain as base, so each field array
    and tensor made from np.asarray(owner) keeps this object alive, and its finalizer runs only
    when the last of them is gone (a memoryview would not do: np.frombuffer wraps it anew)."""

    def __init__(self, array):
        self.array = array  # keeps the mapping's export alive
        self.__array_interface__ = {"shape": array.shape, "typestr": array.dtype.str,
                                    "data": (array.ctypes.data, False), "version": 3}


class BatchLoader:
    """What ds.loader() returns: iterate it like the DataLoader it wraps (`.dataloader`), whose
    workers hand batches over in BatchSlots (see the module's docstring)."""

    def __init__(self, dataloader, slots):
        self.dataloader, self.slots = dataloader, slots

    def __len__(self):
        return len(self.dataloader)

    def __iter__(self):
        slots = self.slots
        if slots is None:
            yield from self.dataloader
            return
        if slots.iterating == 0:
            slots.reset()
        slots.iterating += 1
        try:
            pin = self.dataloader.pin_memory
            for batch in self.dataloader:
                if isinstance(batch, _SlotBatch):
                    batch = batch.unpack(slots)
                    if pin:
                        batch = torch.utils.data._utils.pin_memory.pin_memory(batch)
                yield batch
        finally:
            slots.iterating -= 1


class _SlotBatch:
    """What a worker sends for a batch in a slot: its number, layout and the values not in it."""

    def __init__(self, slot, layout, rest, order):
        self.slot, self.layout, self.rest, self.order = slot, layout, rest, order

    def unpack(self, slots):
        out = dict(self.rest)
        out.update(slots.tensors(self.slot, self.layout))
        return {k: out[k] for k in self.order}


class _SlotsInit:
    """worker_init_fn of ds.loader(): gives the worker's copy of the dataset the ring, then runs
    the caller's own worker_init_fn."""

    def __init__(self, slots, user):
        self.slots, self.user = slots, user

    def __call__(self, worker_id):
        info = torch.utils.data.get_worker_info()
        if self.slots is not None and os.getpid() != self.slots.owner and info is not None:
            info.dataset._slots = self.slots
        if self.user is not None:
            self.user(worker_id)

    def __getstate__(self):  # spawned workers get no ring (a mapping does not pickle)
        return {"slots": None, "user": self.user}


def _aligned(n):
    return (n + _ALIGN - 1) // _ALIGN * _ALIGN


def _views(base, layout):
    out = {}
    for name, offset, shape, dtype in layout:
        dt = np.dtype(dtype)
        n = int(np.prod(shape)) * dt.itemsize
        out[name] = base[offset:offset + n].view(dt).reshape(shape)
    return out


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


def _empty(full, dtype, shared):
    """A (B, ...) tensor to fill; in a worker in shared memory, as default_collate makes it."""
    proto = torch.from_numpy(np.empty(0, dtype))
    if shared:
        return proto.new(proto.storage()._new_shared(int(np.prod(full)), device=proto.device)).resize_(full)
    return torch.from_numpy(np.empty(full, dtype))


def _fill(cells, view):
    """Read one field of a batch into `view` (B, ...) with read_direct, one call per run of
    neighbouring rows of the same dataset."""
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
