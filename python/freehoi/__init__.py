"""freehoi's sample stores from Python, with numpy and h5py only (docs/store-format.md).

    import freehoi
    s = freehoi.Store("dataset")            # or a list of stores (the parts of a run)
    ids = s.query("group=push and label:0")  # the same language as `freehoi query`
    sample = s.read(ids[0])                  # {"ObjectPoints": {"points": array, ...}, ...}
    s.index()["object_category"]             # the index as numpy columns

freehoi.torch.HOIDataset is a PyTorch Dataset over a store (import freehoi.torch).
"""
from .query import QueryError
from .store import Store

__all__ = ["Store", "QueryError"]
