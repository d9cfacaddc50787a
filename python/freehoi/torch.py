"""HOIDataset: a PyTorch Dataset over a freehoi store (import freehoi.torch; needs torch).

    ds = HOIDataset("dataset", fields=["ObjectPoints.points", "ManoParams.hand_pose"],
                    where="status=ok and has:ManoParams")
    loader = torch.utils.data.DataLoader(ds, batch_size=32, num_workers=2)

Each item is {"id": int, "Component.field": tensor (numeric fields) or str/list (text)}.
Files are opened in each worker on first use, never shared across a fork."""
import numpy as np
import torch

from .store import Store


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
        eid = int(self.ids[i])
        rec = self.store.read(eid, fields=self.fields)
        item = {"id": eid}
        for f in self.fields:
            comp, field = f.split(".", 1)
            if comp not in rec:
                raise KeyError(f"entity {eid} has no {comp} (asked for {f})")
            v = rec[comp][field]
            item[f] = torch.from_numpy(np.ascontiguousarray(v)) if isinstance(v, np.ndarray) else (
                torch.tensor(v) if isinstance(v, (np.generic, int, float)) else v)
        return self.transform(item) if self.transform else item
