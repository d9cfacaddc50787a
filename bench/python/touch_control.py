"""How closely generated hands follow the hand parts their text names (bench/touch-control).

    touch_control.py STORE [STORE ...] [--format md|json]

Each STORE is one `freehoi generate --objects ... --text T` run. Per store (one text), over its
samples: P-IoU between the generated hand's 17 part contacts (PartContacts.parts) and the parts
the text names (Captions.dsc_hand_contact, as generate parsed them); how often the generated
7-bit label (PartContacts.label7) equals the named parts' label (bits 0-4 the pads, 5 the palm,
6 the dorsal side: nails, knuckles, back of palm; systems/hand/hand_parts.hpp); and the share of
hands touching their object (Quality "contact"). Read with h5py only."""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from freehoi.plots import PART_NAMES  # noqa: E402
from freehoi.store import Store  # noqa: E402


def category(part):
    return part if part < 5 else 5 if part == 15 else 6


def label7(parts):
    return sum(1 << category(p) for p in range(17) if parts[p])


def measure(path):
    s = Store(path)
    ious, same, touch, text = [], [], [], ""
    for i in s.ids:
        r = s.read(i, ["Captions", "PartContacts", "Quality"])
        if "PartContacts" not in r:
            continue
        text = r["Captions"]["ssc"]
        named = np.zeros(17, bool)
        for name in r["Captions"]["dsc_hand_contact"]:
            named[PART_NAMES.index(name)] = True
        got = r["PartContacts"]["parts"] != 0
        ious.append((got & named).sum() / max(1, (got | named).sum()))
        same.append(int(r["PartContacts"]["label7"]) == label7(named))
        q = dict(zip(r["Quality"]["names"], r["Quality"]["values"]))
        touch.append(q.get("contact", np.nan))
    return {"text": text, "store": path, "samples": len(ious), "p_iou": float(np.mean(ious)),
            "label_match": float(np.mean(same)), "contact": float(np.nanmean(touch))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("stores", nargs="+")
    ap.add_argument("--format", default="md", choices=["md", "json"])
    a = ap.parse_args()
    rows = [measure(p) for p in a.stores]
    if a.format == "json":
        print(json.dumps(rows, indent=1))
        return
    print("| text | samples | P-IoU with the named parts | 7-bit label = the text's | contact ratio |")
    print("|---|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['text']} | {r['samples']} | {r['p_iou']:.3f} | {100 * r['label_match']:.0f} % | {r['contact']:.3f} |")
    n = sum(r["samples"] for r in rows)
    print(f"| all | {n} | {sum(r['p_iou'] * r['samples'] for r in rows) / n:.3f} | "
          f"{100 * sum(r['label_match'] * r['samples'] for r in rows) / n:.0f} % | "
          f"{sum(r['contact'] * r['samples'] for r in rows) / n:.3f} |")


if __name__ == "__main__":
    main()
