"""Independent numpy versions of freehoi's differentiable silhouette terms
(systems/recon/soft_silhouette.hpp): the soft point-splat silhouette and its soft-IoU loss,
and the entropic optimal-transport (Sinkhorn) cost, log-domain, via scipy's logsumexp.

Usage: soft_silhouette_reference.py INPUT.json   prints JSON {"soft_iou_loss", "sinkhorn"}
INPUT: {"u": [[x, y]...], "sigma", "opacity", "mask": [[0/1 ...] rows] (whole image),
        "window": [x, y, w, h], "a": [[x, y]...], "b": [[x, y]...], "epsilon", "iterations"}
"""
import json
import sys

import numpy as np
from scipy.special import logsumexp


def soft_silhouette(u, sigma, opacity, window):
    x0, y0, w, h = window
    ys, xs = np.mgrid[y0:y0 + h, x0:x0 + w]
    log_t = np.zeros((h, w))
    for ux, uy in u:
        d2 = (xs - ux) ** 2 + (ys - uy) ** 2
        g3 = np.exp(-4.5)
        a = opacity * (np.exp(-d2 / (2 * sigma ** 2)) - g3) / (1 - g3)
        a[d2 > (3 * sigma) ** 2] = 0.0  # the 3-sigma cut-off
        log_t += np.log1p(-a)
    return 1 - np.exp(log_t)


def soft_iou_loss(u, sigma, opacity, mask, window):
    x0, y0, w, h = window
    S = soft_silhouette(u, sigma, opacity, window)
    M = np.zeros((h, w))
    H, W = mask.shape
    for y in range(h):
        for x in range(w):
            yy, xx = y + y0, x + x0
            if 0 <= yy < H and 0 <= xx < W:
                M[y, x] = mask[yy, xx]
    inter = (S * M).sum()
    union = (S + M - S * M).sum()
    outside = mask.sum() - M.sum()
    return 1 - inter / (union + outside)


def sinkhorn(a, b, eps, iterations):
    C = ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)
    n, m = C.shape
    f, g = np.zeros(n), np.zeros(m)
    for _ in range(iterations):
        f = -eps * logsumexp((g[None, :] - C) / eps - np.log(m), axis=1)
        g = -eps * logsumexp((f[:, None] - C) / eps - np.log(n), axis=0)
    return float(f.mean() + g.mean())  # the dual value OT_eps


def main(path):
    d = json.load(open(path))
    out = {
        "soft_iou_loss": float(soft_iou_loss(np.array(d["u"], float), d["sigma"], d["opacity"],
                                             np.array(d["mask"], float), d["window"])),
        "sinkhorn": sinkhorn(np.array(d["a"], float), np.array(d["b"], float), d["epsilon"], d["iterations"]),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
