"""Independent numpy implementation of freehoi's MANO-style LBS of the WebXR hand, reading the
.glb directly (JSON + binary chunk, no assimp): rest joints from the joint nodes'
translations, weights from JOINTS_0/WEIGHTS_0 mapped onto MANO's 16 joints; fingertip
keypoints are the distal segment's vertex farthest along the distal bone. Shape zero.

Usage: hand_lbs_reference.py HAND.glb PARAMS.f64 OUT.f64
  PARAMS: 45 hand pose + 3 global rotation + 3 translation (float64)
  OUT: posed vertices (V, 3) then 21 keypoints (21, 3), float64
"""
import json
import struct
import sys

import numpy as np
from scipy.spatial.transform import Rotation

MANO = {"wrist": 0, "index-finger-metacarpal": 0, "middle-finger-metacarpal": 0,
        "ring-finger-metacarpal": 0, "pinky-finger-metacarpal": 0,
        "index-finger-phalanx-proximal": 1, "index-finger-phalanx-intermediate": 2,
        "index-finger-phalanx-distal": 3, "middle-finger-phalanx-proximal": 4,
        "middle-finger-phalanx-intermediate": 5, "middle-finger-phalanx-distal": 6,
        "pinky-finger-phalanx-proximal": 7, "pinky-finger-phalanx-intermediate": 8,
        "pinky-finger-phalanx-distal": 9, "ring-finger-phalanx-proximal": 10,
        "ring-finger-phalanx-intermediate": 11, "ring-finger-phalanx-distal": 12,
        "thumb-metacarpal": 13, "thumb-phalanx-proximal": 14, "thumb-phalanx-distal": 15}
TIPS = ["thumb-tip", "index-finger-tip", "middle-finger-tip", "ring-finger-tip", "pinky-finger-tip"]
TIP_PARENT = [15, 3, 6, 12, 9]
PARENTS = [-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14]
ORDER = [0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20]
CTYPES = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTH = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def load(path):
    b = open(path, "rb").read()
    jlen = struct.unpack("<I", b[12:16])[0]
    j = json.loads(b[20:20 + jlen])
    binary = b[20 + jlen + 8:]

    def accessor(i):
        a = j["accessors"][i]
        bv = j["bufferViews"][a["bufferView"]]
        dt = np.dtype(CTYPES[a["componentType"]])
        n = a["count"] * WIDTH[a["type"]]
        off = bv.get("byteOffset", 0) + a.get("byteOffset", 0)
        arr = np.frombuffer(binary, dtype=dt, count=n, offset=off).reshape(a["count"], WIDTH[a["type"]])
        if a.get("normalized"):
            arr = arr.astype(np.float64) / np.iinfo(dt).max
        return arr

    prim = j["meshes"][0]["primitives"][0]
    V = accessor(prim["attributes"]["POSITION"]).astype(np.float64)
    J = accessor(prim["attributes"]["JOINTS_0"]).astype(np.int64)
    W = accessor(prim["attributes"]["WEIGHTS_0"]).astype(np.float64)
    skin = j["skins"][0]["joints"]
    names = [j["nodes"][n]["name"] for n in skin]
    pos = {j["nodes"][n]["name"]: np.array(j["nodes"][n]["translation"], dtype=np.float64) for n in skin}
    weights = np.zeros((len(V), 16))
    for slot in range(4):
        for v in range(len(V)):
            name = names[J[v, slot]]
            target = MANO[name] if name in MANO else TIP_PARENT[TIPS.index(name)]
            weights[v, target] += W[v, slot]
    weights /= weights.sum(axis=1, keepdims=True)
    rest = np.zeros((16, 3))
    for name, m in MANO.items():
        if m != 0 or name == "wrist":
            rest[m] = pos[name]
    tips = np.array([pos[t] for t in TIPS])
    return V, weights, rest, tips


def main(glb, params_path, out_path):
    V, W, Jr, tips = load(glb)
    p = np.fromfile(params_path, dtype="<f8")
    pose, glob, transl = p[:45].reshape(15, 3), p[45:48], p[48:51]
    R = [Rotation.from_rotvec(glob).as_matrix()]
    t = [Jr[0]]
    for j in range(1, 16):
        par = PARENTS[j]
        R.append(R[par] @ Rotation.from_rotvec(pose[j - 1]).as_matrix())
        t.append(R[par] @ (Jr[j] - Jr[par]) + t[par])
    A = np.stack([np.hstack([R[j], (t[j] - R[j] @ Jr[j] + transl)[:, None]]) for j in range(16)])
    Vh = np.hstack([V, np.ones((len(V), 1))])
    posed = np.einsum("vj,jab,vb->va", W, A, Vh)
    kp = []
    for k in ORDER:
        if k < 16:
            kp.append(t[k] + transl)
        else:
            # Fingertip keypoint: the distal segment's vertex farthest along the distal bone.
            d = TIP_PARENT[k - 16]
            axis = tips[k - 16] - Jr[d]
            seg = np.where(W.argmax(axis=1) == d)[0]
            v = seg[np.argmax((V[seg] - Jr[d]) @ axis)]
            kp.append(posed[v])
    np.concatenate([posed, np.array(kp)]).astype("<f8").tofile(out_path)


if __name__ == "__main__":
    main(*sys.argv[1:])
