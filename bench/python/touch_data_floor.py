"""The data's own spread, against which a generator's MPVPE and P-IoU on a store are read.

    touch_data_floor.py STORE [--split test|all] [--format md|json]

For each sample of the split, the other samples of the same object (SourceFile.path) with the
same action group (ClipMeta.action_group) are equally valid answers to its caption's verb and
object. Their ground-truth hands against the sample's give what a generator that samples the
data's own distribution exactly would score:
  - MPVPE (mm): the mean over the others (a perfect sampler's expected error) and the nearest;
  - P-IoU: the same over the 17 part contacts (PartContacts.parts), mean over the others.
A generator's MPVPE near the mean is as close to the truth as another true interaction is. Read
with h5py only (freehoi's python reader); nothing is generated."""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from freehoi.store import Store  # noqa: E402

kTest = 3  # components/split.hpp: 0 none, 1 train, 2 val, 3 test


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("store")
    ap.add_argument("--split", default="test", choices=["test", "all"])
    ap.add_argument("--format", default="md", choices=["md", "json"])
    a = ap.parse_args()
    s = Store(a.store)
    by_key = {}
    for i in s.ids:
        r = s.read(i, ["HandVertices", "ClipMeta", "SourceFile", "Split", "PartContacts"])
        if "HandVertices" not in r or "PartContacts" not in r:
            continue  # failed samples have no hand
        split = int(r["Split"]["split"]) if "Split" in r else 0
        if a.split == "test" and split != kTest:
            continue
        key = (r["SourceFile"]["path"], r["ClipMeta"]["action_group"])
        by_key.setdefault(key, []).append(
            (r["HandVertices"]["vertices"].astype(np.float64), r["PartContacts"]["parts"] != 0))
    rows = {}
    for (_, group), hands in by_key.items():
        for k, (v, parts) in enumerate(hands):
            others = [h for j, h in enumerate(hands) if j != k]
            if not others:
                continue
            d = [np.linalg.norm(v - w, axis=1).mean() * 1000 for w, _ in others]
            iou = [(parts & p).sum() / max(1, (parts | p).sum()) for _, p in others]
            rows.setdefault(group, []).append((np.mean(d), np.min(d), np.mean(iou)))
    out = []
    for group in sorted(rows) + ["all"]:
        x = np.array(sum(rows.values(), []) if group == "all" else rows[group])
        if len(x) == 0:
            continue
        out.append({"group": group, "samples": int(len(x)), "mpvpe_mm_mean": float(x[:, 0].mean()),
                    "mpvpe_mm_nearest": float(x[:, 1].mean()), "p_iou_mean": float(x[:, 2].mean())})
    if a.format == "json":
        print(json.dumps(out, indent=1))
        return
    print("| another true hand (same object, same action) | samples | MPVPE (mm), mean | MPVPE (mm), nearest | P-IoU, mean |")
    print("|---|---:|---:|---:|---:|")
    for r in out:
        print(f"| {r['group']} | {r['samples']} | {r['mpvpe_mm_mean']:.1f} | {r['mpvpe_mm_nearest']:.1f} | {r['p_iou_mean']:.3f} |")


if __name__ == "__main__":
    main()
