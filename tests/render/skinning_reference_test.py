#!/usr/bin/env python3
"""Our C++ skinning (p2m_skin_dump) against linear blend skinning done here from the raw glTF.

Independent of the C++ code: this reads the GLB container, the accessors and the node tree
itself with numpy, samples the animation at the same 30 fps (LINEAR: lerp / slerp), forms full
4x4 node matrices (translation, rotation and scale, the mesh node's transform ignored as the
spec says), joint matrix = world(joint) @ inverseBindMatrix, and blends every influence the
file lists. Usage: skinning_reference_test.py P2M_SKIN_DUMP GLTF_DIR"""
import json
import struct
import subprocess
import sys

import numpy as np

FPS = 30.0
COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
NORM = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}


def load_glb(path):
    data = open(path, "rb").read()
    magic, _, _ = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF"
    at, doc, binary = 12, None, None
    while at < len(data):
        length, kind = struct.unpack_from("<II", data, at)
        chunk = data[at + 8: at + 8 + length]
        if kind == 0x4E4F534A:
            doc = json.loads(chunk)
        elif kind == 0x004E4942:
            binary = chunk
        at += 8 + length
    return doc, binary


def accessor(doc, binary, index, normalize=False):
    a = doc["accessors"][index]
    view = doc["bufferViews"][a["bufferView"]]
    dtype = np.dtype(COMPONENT[a["componentType"]]).newbyteorder("<")
    n = COUNT[a["type"]]
    stride = view.get("byteStride", 0) or dtype.itemsize * n
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    rows = [np.frombuffer(binary, dtype, n, start + i * stride) for i in range(a["count"])]
    out = np.array(rows, dtype=np.float64)
    if (normalize or a.get("normalized")) and a["componentType"] in NORM:
        out = np.maximum(out / NORM[a["componentType"]], -1.0)
    return out


def quat_matrix(q):
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(a, b, u):
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    d = np.dot(a, b)
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + u * (b - a)
        return q / np.linalg.norm(q)
    th = np.arccos(min(d, 1.0))
    return (np.sin((1 - u) * th) * a + np.sin(u * th) * b) / np.sin(th)


def sample(times, values, t, rotation):
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    k = int(np.searchsorted(times, t, side="right")) - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    return slerp(values[k], values[k + 1], u) if rotation else values[k] + u * (values[k + 1] - values[k])


def skin(doc, binary, animation, frame):
    nodes = doc["nodes"]
    trs = []
    for n in nodes:
        if "matrix" in n:
            trs.append(("m", np.array(n["matrix"], dtype=np.float64).reshape(4, 4).T))
        else:
            trs.append({"translation": np.array(n.get("translation", [0, 0, 0]), float),
                        "rotation": np.array(n.get("rotation", [0, 0, 0, 1]), float),
                        "scale": np.array(n.get("scale", [1, 1, 1]), float)})
    anim = doc["animations"][animation]
    t = frame / FPS
    for ch in anim["channels"]:
        path, node = ch["target"]["path"], ch["target"].get("node")
        if path == "weights" or node is None:
            continue
        s = anim["samplers"][ch["sampler"]]
        assert s.get("interpolation", "LINEAR") == "LINEAR"
        times = accessor(doc, binary, s["input"])[:, 0]
        values = accessor(doc, binary, s["output"], normalize=True)
        trs[node][path] = sample(times, values, t, path == "rotation")

    def local(i):
        x = trs[i]
        if isinstance(x, tuple):
            return x[1]
        m = np.eye(4)
        m[:3, :3] = quat_matrix(x["rotation"]) * x["scale"][None, :]
        m[:3, 3] = x["translation"]
        return m

    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
    world = {}

    def world_of(i):
        if i not in world:
            world[i] = (world_of(parent[i]) @ local(i)) if i in parent else local(i)
        return world[i]

    out = []
    for n in nodes:
        if "mesh" not in n or "skin" not in n:
            continue
        sk = doc["skins"][n["skin"]]
        ibm = accessor(doc, binary, sk["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)
        joints = np.array([world_of(j) @ ibm[k] for k, j in enumerate(sk["joints"])])
        for prim in doc["meshes"][n["mesh"]]["primitives"]:
            a = prim["attributes"]
            pos = accessor(doc, binary, a["POSITION"])
            blend = np.zeros((len(pos), 4, 4))
            s = 0
            while "JOINTS_%d" % s in a:
                j = accessor(doc, binary, a["JOINTS_%d" % s]).astype(int)
                w = accessor(doc, binary, a["WEIGHTS_%d" % s], normalize=True)
                for c in range(4):
                    blend += w[:, c, None, None] * joints[j[:, c]]
                s += 1
            total = blend[:, 3, 3:4]  # the weights' sum (the last row of each matrix is 0 0 0 1)
            homog = np.einsum("vij,vj->vi", blend, np.c_[pos, np.ones(len(pos))])
            out.append(homog[:, :3] / total)
    return np.vstack(out)


def ours(dump, path, animation_name, frames):
    text = subprocess.run([dump, path, animation_name] + [str(f) for f in frames], check=True,
                          capture_output=True, text=True).stdout
    result, current = {}, None
    for line in text.splitlines():
        if line.startswith("frame "):
            current = int(line.split()[1])
            result[current] = []
        else:
            result[current].append([float(v) for v in line.split()])
    return {f: np.array(v) for f, v in result.items()}


def main():
    dump, folder = sys.argv[1], sys.argv[2]
    failures = 0
    for name, animation, frames in [("Fox.glb", 1, [0, 7, 15]), ("Fox.glb", 2, [5, 20]),
                                    ("CesiumMan.glb", 0, [0, 11, 40]), ("BrainStem.glb", 0, [0, 30, 90])]:
        doc, binary = load_glb(folder + "/" + name)
        anim_name = doc["animations"][animation].get("name") or "animation_%d" % animation
        got = ours(dump, folder + "/" + name, anim_name, frames)
        for f in frames:
            want = skin(doc, binary, animation, f)
            size = np.ptp(want, axis=0).max()
            err = np.abs(got[f] - want).max() if got[f].shape == want.shape else float("inf")
            ok = err <= 1e-4 * size
            failures += not ok
            print("%s %s %-16s frame %3d: %6d vertices, max |ours - numpy| = %.3g (%.2g of size %.4g)" %
                  ("ok  " if ok else "FAIL", name, anim_name, f, len(want), err, err / size, size))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
