"""sklearn's KMeans (as HALO uses it) on a float64 matrix: entropy (natural log) of the
cluster counts and mean distance to the assigned centroid.
Usage: kmeans_reference.py DATA.f64 ROWS COLS CLUSTERS -> JSON {entropy, cluster_size}"""
import json
import sys

import numpy as np
from sklearn.cluster import KMeans

X = np.fromfile(sys.argv[1], dtype="<f8").reshape(int(sys.argv[2]), int(sys.argv[3]))
k = int(sys.argv[4])
km = KMeans(n_clusters=k, n_init=10, random_state=0).fit(X)
counts = np.bincount(km.labels_, minlength=k)
p = counts[counts > 0] / len(X)
centres = np.stack([X[km.labels_ == c].mean(axis=0) for c in range(k)])
size = np.linalg.norm(X - centres[km.labels_], axis=1).mean()
print(json.dumps({"entropy": float(-(p * np.log(p)).sum()), "cluster_size": float(size)}))
