"""The dataset's pictures (the paper's dataset figures) from one or more stores:

    python -m freehoi.plots STORE [STORE ...] --out DIR

writes DIR/part_contacts.png (per-part contact frequency, 17 parts), DIR/hand_heatmap.png
(mean per-vertex hand contact, two views of a sample's hand), DIR/object_categories.png,
DIR/action_groups.png, DIR/object_scale.png (s_O in cm), DIR/failures.png (failure categories),
DIR/stats.json (the numbers plotted) and DIR/index.html (one page with all of them).
numpy, h5py and matplotlib (Debian's python3-matplotlib) only."""
import argparse
import collections
import html
import json
import os
import sys

import numpy as np

from .store import Store

# components/part_contacts.hpp, systems/hand/hand_parts.cpp: the paper's order.
PART_NAMES = ["thumb pad", "index pad", "middle pad", "ring pad", "pinky pad",
              "thumb nail", "index nail", "middle nail", "ring nail", "pinky nail",
              "thumb knuckle", "index knuckle", "middle knuckle", "ring knuckle", "pinky knuckle",
              "palm", "back of palm"]


def compute(store):
    """The figures' numbers: a dict that stats.json holds."""
    ix = store.index()
    ok = ix["status"] == "ok"
    stats = {"entities": int(len(ix["entity_id"])), "ok": int(ok.sum()), "failed": int((~ok).sum())}
    count = lambda values: dict(collections.Counter(v for v in values if v))
    stats["object_categories"] = count(ix.get("object_category", [])[ok]) if "object_category" in ix else {}
    stats["action_groups"] = count(ix.get("action_group", [])[ok]) if "action_group" in ix else {}
    parts, scales, failures = np.zeros(17), [], collections.Counter()
    n_parts = 0
    hand_sum, hand_n, hand_model, hand_vertices = None, 0, None, None
    for eid, is_ok in zip(ix["entity_id"], ok):
        want = ["Failure"] if not is_ok else ["PartContacts", "ObjectPoints", "ContactMaps", "HandVertices"]
        rec = store.read(eid, want)
        if not is_ok:
            f = rec.get("Failure", {})
            failures[f.get("category") or f.get("system") or "unknown"] += 1
            continue
        if "PartContacts" in rec:
            parts += np.asarray(rec["PartContacts"]["parts"], float) > 0
            n_parts += 1
        if "ObjectPoints" in rec:
            scales.append(float(rec["ObjectPoints"]["scale"]))
        if "ContactMaps" in rec and "HandVertices" in rec:
            model = rec["HandVertices"]["model"]
            h = np.asarray(rec["ContactMaps"]["hand"], float)
            if hand_model is None:
                hand_model, hand_vertices, hand_sum = model, rec["HandVertices"]["vertices"], np.zeros_like(h)
            if model == hand_model and h.shape == hand_sum.shape:
                hand_sum += h
                hand_n += 1
    stats["samples_with_part_contacts"] = n_parts
    stats["part_contact_frequency"] = dict(zip(PART_NAMES, (parts / max(n_parts, 1)).round(6).tolist()))
    stats["object_scale_cm"] = (np.array(scales) * 100).round(4).tolist()
    stats["failure_categories"] = dict(failures)
    stats["hand_heatmap"] = {"model": hand_model, "samples": hand_n}
    return stats, (hand_vertices, hand_sum / hand_n if hand_n else None)


def _bar(plt, path, labels, values, title, ylabel, horizontal=False):
    fig, ax = plt.subplots(figsize=(8, max(3, 0.3 * len(labels)) if horizontal else 4))
    if not labels:
        ax.text(0.5, 0.5, "none in this store", ha="center", va="center")
        ax.set_axis_off()
    elif horizontal:
        ax.barh(range(len(labels)), values, color="#4a7fb5")
        ax.set_yticks(range(len(labels)), labels)
        ax.invert_yaxis()
        ax.set_xlabel(ylabel)
    else:
        ax.bar(range(len(labels)), values, color="#4a7fb5")
        ax.set_xticks(range(len(labels)), labels, rotation=45, ha="right")
        ax.set_ylabel(ylabel)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw(stats, hand, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out, exist_ok=True)
    pf = stats["part_contact_frequency"]
    _bar(plt, os.path.join(out, "part_contacts.png"), list(pf) if stats["samples_with_part_contacts"] else [],
         list(pf.values()), f"Per-part contact frequency ({stats['samples_with_part_contacts']} samples)",
         "fraction of samples", horizontal=True)
    for key, name, title in [("object_categories", "object_categories.png", "Object categories"),
                             ("action_groups", "action_groups.png", "Action groups"),
                             ("failure_categories", "failures.png", "Failure categories")]:
        items = sorted(stats[key].items(), key=lambda kv: -kv[1])
        _bar(plt, os.path.join(out, name), [k for k, _ in items], [v for _, v in items], title, "samples")
    fig, ax = plt.subplots(figsize=(6, 4))
    if stats["object_scale_cm"]:
        ax.hist(stats["object_scale_cm"], bins=20, color="#4a7fb5")
        ax.set_xlabel("object scale s_O (cm, radius of the point cloud)")
        ax.set_ylabel("samples")
    else:
        ax.text(0.5, 0.5, "no ObjectPoints", ha="center", va="center")
        ax.set_axis_off()
    ax.set_title("Object scale")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "object_scale.png"), dpi=110)
    plt.close(fig)
    vertices, heat = hand
    fig, axes = plt.subplots(1, 2, figsize=(8, 4))
    if heat is None:
        for ax in axes:
            ax.set_axis_off()
        axes[0].text(0.5, 0.5, "no ContactMaps with HandVertices", ha="center", va="center")
    else:
        v = np.asarray(vertices, float)
        v = v - v.mean(0)
        _, _, basis = np.linalg.svd(v, full_matrices=False)  # the hand's own axes
        p = v @ basis.T
        for ax, sign, name in [(axes[0], 1, "one side"), (axes[1], -1, "the other side")]:
            order = np.argsort(sign * p[:, 2])
            sc = ax.scatter(p[order, 0], p[order, 1], c=heat[order], cmap="inferno", s=6, vmin=0,
                            vmax=max(float(heat.max()), 1e-9))
            ax.set_aspect("equal")
            ax.set_axis_off()
            ax.set_title(name)
        fig.colorbar(sc, ax=axes, shrink=0.8, label="mean contact")
    fig.suptitle(f"Hand contact heat map ({stats['hand_heatmap']['samples']} samples)")
    fig.savefig(os.path.join(out, "hand_heatmap.png"), dpi=110)
    plt.close(fig)
    with open(os.path.join(out, "stats.json"), "w") as f:
        json.dump(stats, f, indent=1)
    rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{v}</td></tr>"
                   for k, v in [("entities", stats["entities"]), ("ok", stats["ok"]), ("failed", stats["failed"])])
    images = "".join(f'<figure><img src="{n}" alt="{n}"><figcaption>{n}</figcaption></figure>'
                     for n in ["part_contacts.png", "hand_heatmap.png", "object_categories.png",
                               "action_groups.png", "object_scale.png", "failures.png"])
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("<!doctype html><meta charset=utf-8><title>freehoi dataset summary</title>"
                "<style>body{font-family:sans-serif}figure{display:inline-block;margin:8px}"
                "img{max-width:560px}</style><h1>Dataset summary</h1>"
                f"<table>{rows}</table>{images}<p>Numbers: <a href=stats.json>stats.json</a></p>")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m freehoi.plots", description=__doc__.split("\n\n")[0])
    ap.add_argument("stores", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    stats, hand = compute(Store(a.stores if len(a.stores) > 1 else a.stores[0]))
    draw(stats, hand, a.out)
    print(f"wrote {a.out}/index.html and 6 PNG ({stats['entities']} entities)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
