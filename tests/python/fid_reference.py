"""scipy reference for the Fréchet distance (pytorch-fid / Point-E formula with
scipy.linalg.sqrtm). Usage: fid_reference.py A.f64 B.f64 D   -> prints the distance."""
import sys

import numpy as np
from scipy import linalg


def fid(a, b):
    mu1, mu2 = a.mean(0), b.mean(0)
    s1, s2 = np.cov(a, rowvar=False), np.cov(b, rowvar=False)
    covmean, _ = linalg.sqrtm(s1.dot(s2), disp=False)
    if not np.isfinite(covmean).all():
        off = np.eye(s1.shape[0]) * 1e-6
        covmean = linalg.sqrtm((s1 + off).dot(s2 + off))
    covmean = covmean.real
    return float(((mu1 - mu2) ** 2).sum() + np.trace(s1) + np.trace(s2) - 2 * np.trace(covmean))


if __name__ == "__main__":
    d = int(sys.argv[3])
    A = np.fromfile(sys.argv[1], dtype="<f8").reshape(-1, d)
    B = np.fromfile(sys.argv[2], dtype="<f8").reshape(-1, d)
    print(repr(fid(A, B)))
