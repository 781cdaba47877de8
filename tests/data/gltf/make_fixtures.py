#!/usr/bin/env python3
"""Writes the tiny glTF/GLB fixtures of tests/engine/gltf_reader_test.cpp (run from anywhere).

Good fixtures exercise one reader behaviour each (interpolation, scale baking, naming, ...);
bad ones break exactly one thing. The expected numbers are derived by hand in the test."""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
FLOAT, SHORT, UBYTE, USHORT = 5126, 5122, 5121, 5123


class Doc:
    """A glTF document with one embedded buffer; add_* return accessor indices."""

    def __init__(self):
        self.blob = bytearray()
        self.j = {"asset": {"version": "2.0", "generator": "p2m make_fixtures.py"},
                  "buffers": [], "bufferViews": [], "accessors": [], "nodes": [], "skins": [],
                  "animations": []}

    def _view(self, data):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.j["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        self.blob += data
        return len(self.j["bufferViews"]) - 1

    def add(self, values, kind, comp=FLOAT, normalized=False):
        fmt = {FLOAT: "f", SHORT: "h", UBYTE: "B", USHORT: "H"}[comp]
        flat = [x for v in values for x in (v if isinstance(v, (list, tuple)) else [v])]
        view = self._view(struct.pack("<%d%s" % (len(flat), fmt), *flat))
        acc = {"bufferView": view, "componentType": comp, "count": len(values), "type": kind}
        if normalized:
            acc["normalized"] = True
        if kind == "SCALAR" and comp == FLOAT:
            acc["min"], acc["max"] = [min(values)], [max(values)]
        self.j["accessors"].append(acc)
        return len(self.j["accessors"]) - 1

    def node(self, **kw):
        self.j["nodes"].append(kw)
        return len(self.j["nodes"]) - 1

    def channel(self, name, node, path, times, values, interp="LINEAR", kind=None, **acc_kw):
        kind = kind or ("VEC4" if path == "rotation" else "VEC3")
        anim = next((a for a in self.j["animations"] if a.get("name") == name), None)
        if anim is None:
            anim = {"name": name, "channels": [], "samplers": []}
            self.j["animations"].append(anim)
        anim["samplers"].append({"input": self.add(times, "SCALAR"), "output": self.add(values, kind, **acc_kw),
                                 "interpolation": interp})
        anim["channels"].append({"sampler": len(anim["samplers"]) - 1, "target": {"node": node, "path": path}})
        return anim

    def finish(self):
        j = json.loads(json.dumps(self.j))
        if self.blob:
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()
            j["buffers"] = [{"byteLength": len(self.blob), "uri": uri}]
        # Empty top-level arrays are invalid glTF (and an empty data URI upsets tinygltf).
        for key in [k for k, v in j.items() if v == []]:
            del j[key]
        roots = set(range(len(j["nodes"]))) - {c for n in j["nodes"] for c in n.get("children", [])}
        j["scenes"], j["scene"] = [{"nodes": sorted(roots)}], 0
        return j

    def write(self, name, mutate=None):
        j = self.finish()
        if mutate:
            mutate(j)
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(j, f, indent=1, allow_nan=True)
            f.write("\n")

    def write_glb(self, name):
        j = self.finish()
        j["buffers"] = [{"byteLength": len(self.blob)}]
        js = json.dumps(j).encode()
        js += b" " * (-len(js) % 4)
        bin_ = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
        body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(bin_), 0x004E4942) + bin_
        data = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
        return data


def two_joint_chain():
    """root (node 0) -> tip (node 1, 1 unit along x); the skin lists both."""
    d = Doc()
    d.node(name="root", children=[1])
    d.node(name="tip", translation=[1, 0, 0])
    d.j["skins"].append({"joints": [0, 1]})
    return d


def quat_z(deg):
    h = math.radians(deg) / 2
    return [0, 0, math.sin(h), math.cos(h)]


def png_2x2():
    """A 2x2 RGBA PNG: red, green / blue, white (top row first)."""
    rows = [bytes([255, 0, 0, 255, 0, 255, 0, 255]), bytes([0, 0, 255, 255, 255, 255, 255, 255])]
    raw = b"".join(b"\0" + r for r in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def skinned_chain(weights=None, joints=None, ibm=None, root_scale=None, extra_sets=None, triangles=None):
    """two_joint_chain with a skinned 4-vertex mesh (two triangles) on a textured material.

    v0 (0,0,0) on root, v1 (2,0,0) on tip, v2 (1,0.5,0) and v3 (1,-0.5,0) half and half.
    Inverse bind matrices invert the joints' rest world transforms (root at 0, tip at x=1)."""
    d = two_joint_chain()
    if root_scale:
        d.j["nodes"][0]["scale"] = [root_scale] * 3
    s = root_scale or 1
    positions = [[0, 0, 0], [2 * s, 0, 0], [s, 0.5 * s, 0], [s, -0.5 * s, 0]]
    joints = joints or [[0, 0, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]]
    weights = weights or [[1, 0, 0, 0], [1, 0, 0, 0], [0.5, 0.5, 0, 0], [0.5, 0.5, 0, 0]]
    inv = 1.0 / s
    # column-major; root: x -> x / s; tip (world x -> s x + (s,0,0)): x -> x / s - (1,0,0)
    ibm = ibm or [[inv, 0, 0, 0, 0, inv, 0, 0, 0, 0, inv, 0, 0, 0, 0, 1],
                  [inv, 0, 0, 0, 0, inv, 0, 0, 0, 0, inv, 0, -1, 0, 0, 1]]
    attributes = {"POSITION": d.add(positions, "VEC3"), "JOINTS_0": d.add(joints, "VEC4", comp=UBYTE),
                  "WEIGHTS_0": d.add(weights, "VEC4"), "TEXCOORD_0": d.add([[0, 0], [1, 0], [0, 1], [1, 1]], "VEC2")}
    acc = d.j["accessors"]
    acc[attributes["POSITION"]]["min"] = [min(p[i] for p in positions) for i in range(3)]
    acc[attributes["POSITION"]]["max"] = [max(p[i] for p in positions) for i in range(3)]
    for k, (j1, w1) in enumerate(extra_sets or []):
        attributes["JOINTS_%d" % (k + 1)] = d.add(j1, "VEC4", comp=UBYTE)
        attributes["WEIGHTS_%d" % (k + 1)] = d.add(w1, "VEC4")
    indices = d.add(triangles or [0, 2, 3, 2, 1, 3], "SCALAR", comp=USHORT)
    d.j["accessors"][indices].pop("min", None)
    d.j["skins"][0]["inverseBindMatrices"] = d.add(ibm, "MAT4")
    d.j["meshes"] = [{"name": "strip", "primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}]
    d.j["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.25, 1], "baseColorTexture": {"index": 0}}}]
    d.j["textures"] = [{"source": 0}]
    d.j["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_2x2()).decode()}]
    d.node(name="strip", mesh=0, skin=0)
    return d


def mesh_fixtures():
    """The skinned-mesh fixtures of tests/engine/gltf_mesh_test.cpp: one good, one scaled, one
    per warning and one per failure."""
    d = skinned_chain()
    d.channel("bend", 1, "rotation", [0, 1], [quat_z(0), quat_z(90)])
    d.write("mesh.gltf")
    skinned_chain(root_scale=2).write("mesh_scaled.gltf")
    # Warnings: weights summing to 0.5 (normalized), all zero (bound to the root), eight
    # influences through JOINTS_1/WEIGHTS_1 (the 4 largest kept and renormalized).
    skinned_chain(weights=[[0.5, 0, 0, 0], [1, 0, 0, 0], [0.25, 0.25, 0, 0], [0.5, 0.5, 0, 0]]).write("mesh_weights_half.gltf")
    skinned_chain(weights=[[0, 0, 0, 0], [1, 0, 0, 0], [0.5, 0.5, 0, 0], [0.5, 0.5, 0, 0]]).write("mesh_weights_zero.gltf")
    # Six influences through JOINTS_1/WEIGHTS_1 on a six-joint chain (identity bind matrices):
    # v0 has j0 .1, j1 .3, j2 .05, j3 .15, j4 .25, j5 .15.
    d = Doc()
    for k in range(6):
        d.node(name="j%d" % k, translation=[0 if k == 0 else 1, 0, 0], children=[k + 1] if k < 5 else [])
    for n in d.j["nodes"]:
        if not n["children"]:
            del n["children"]
    d.j["skins"].append({"joints": list(range(6))})
    one = [[1, 0, 0, 0]] * 3
    attributes = {"POSITION": d.add([[0, 0, 0], [1, 0, 0], [0, 1, 0]], "VEC3"),
                  "JOINTS_0": d.add([[0, 1, 2, 3], [0, 0, 0, 0], [0, 0, 0, 0]], "VEC4", comp=UBYTE),
                  "WEIGHTS_0": d.add([[0.1, 0.3, 0.05, 0.15]] + one[1:], "VEC4"),
                  "JOINTS_1": d.add([[4, 5, 0, 0]] * 3, "VEC4", comp=UBYTE),
                  "WEIGHTS_1": d.add([[0.25, 0.15, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]], "VEC4")}
    pos = d.j["accessors"][attributes["POSITION"]]
    pos["min"], pos["max"] = [0, 0, 0], [1, 1, 0]
    d.j["meshes"] = [{"primitives": [{"attributes": attributes}]}]
    d.node(name="m", mesh=0, skin=0)
    d.write("mesh_six_weights.gltf")

    def bad(name, mutate=None, **kw):
        skinned_chain(**kw).write(name, mutate)

    def attr(j, key):
        return j["accessors"][j["meshes"][0]["primitives"][0]["attributes"][key]]

    bad("mesh_bad_ibm_singular.gltf", ibm=[[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], [0] * 15 + [1]])
    bad("mesh_bad_ibm_nan.gltf", ibm=[[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                                      [1, 0, 0, 0, 0, float("nan"), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]])
    bad("mesh_bad_ibm_short.gltf", lambda j: j["accessors"][j["skins"][0]["inverseBindMatrices"]].update(count=1))
    bad("mesh_bad_no_position.gltf", lambda j: j["meshes"][0]["primitives"][0]["attributes"].pop("POSITION"))
    bad("mesh_bad_short_weights.gltf", lambda j: attr(j, "WEIGHTS_0").update(count=2))
    bad("mesh_bad_no_weights.gltf", lambda j: j["meshes"][0]["primitives"][0]["attributes"].pop("WEIGHTS_0"))
    bad("mesh_bad_weights_past_view.gltf", lambda j: attr(j, "WEIGHTS_0").update(count=400))
    bad("mesh_bad_joint_range.gltf", joints=[[0, 0, 0, 0], [7, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]])
    bad("mesh_bad_negative_weight.gltf", weights=[[1, 0, 0, 0], [1, 0, 0, 0], [1.5, -0.5, 0, 0], [0.5, 0.5, 0, 0]])
    bad("mesh_bad_index_range.gltf", triangles=[0, 2, 3, 2, 9, 3])


def main():
    mesh_fixtures()

    # LINEAR: translation (0,0,0) -> (2,4,6) and rotation 0 -> 90 deg about z over one second.
    d = two_joint_chain()
    d.channel("move", 0, "translation", [0, 1], [[0, 0, 0], [2, 4, 6]])
    d.channel("move", 1, "rotation", [0, 1], [quat_z(0), quat_z(90)])
    d.write("linear.gltf")

    # STEP: the value holds until the next key.
    d = two_joint_chain()
    d.channel("hold", 0, "translation", [0, 1], [[1, 1, 1], [5, 5, 5]], interp="STEP")
    d.write("step.gltf")

    # CUBICSPLINE over two keys 2 s apart; per key: in-tangent, value, out-tangent.
    d = two_joint_chain()
    d.channel("curve", 0, "translation", [0, 2],
              [[9, 9, 9], [0, 0, 0], [1, 4, 0], [2, 0, 0], [1, 0, 0], [7, 7, 7]], interp="CUBICSPLINE")
    d.write("cubic.gltf")

    # Rotation keys as normalized SHORT: 32767 -> 1.0; (0,0,-23170,23170) ~ -90 deg about z (signed).
    d = two_joint_chain()
    d.channel("short", 1, "rotation", [0, 1], [[0, 0, 0, 32767], [0, 0, -23170, 23170]], interp="STEP",
              comp=SHORT, normalized=True)
    d.write("normalized_short.gltf")

    # Scale baking and a folded non-joint ancestor: "world" (not a joint) turns 90 deg about z and
    # moves (10,0,0); joint "hip" has uniform scale 2; "knee" is 1 along x, "foot" 1 along y.
    d = Doc()
    d.node(name="world", translation=[10, 0, 0], rotation=quat_z(90), children=[1])
    d.node(name="hip", scale=[2, 2, 2], children=[2])
    d.node(name="knee", translation=[1, 0, 0], children=[3])
    d.node(name="foot", translation=[0, 1, 0])
    d.j["skins"].append({"joints": [1, 2, 3]})
    d.channel("grow", 1, "scale", [0, 1], [[2, 2, 2], [3, 3, 3]])
    # The non-joint ancestor is animated too: "world" slides from x=10 to x=20.
    d.channel("slide", 0, "translation", [0, 1], [[10, 0, 0], [20, 0, 0]])
    d.write("scaled.gltf")

    # Non-uniform scale: kept as a warning, approximated by the geometric mean.
    d = two_joint_chain()
    d.j["nodes"][0]["scale"] = [1, 2, 4]
    d.write("nonuniform_scale.gltf")

    # A node matrix (90 deg about x, then (1,2,3)); the joint set lists the child first.
    d = Doc()
    d.node(name="root", matrix=[1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 1, 2, 3, 1], children=[1])
    d.node(name="end", translation=[0, 1, 0])
    d.j["skins"].append({"joints": [1, 0]})
    d.write("matrix.gltf")

    # Two roots: joined under a synthetic root. Unnamed and duplicate names get unique names.
    d = Doc()
    d.node(children=[1])
    d.node(name="bone")
    d.node(name="bone", translation=[0, 0, 3])
    d.j["skins"].append({"joints": [0, 1, 2]})
    d.write("two_roots_names.gltf")

    # A GLB twin of linear.gltf, and broken containers made from it.
    d = two_joint_chain()
    d.channel("move", 0, "translation", [0, 1], [[0, 0, 0], [2, 4, 6]])
    glb = d.write_glb("tiny.glb")
    with open(os.path.join(HERE, "bad_truncated.glb"), "wb") as f:
        f.write(glb[:-9])
    with open(os.path.join(HERE, "bad_magic.glb"), "wb") as f:
        f.write(b"glTX" + glb[4:])
    with open(os.path.join(HERE, "bad_chunk_length.glb"), "wb") as f:
        f.write(glb[:12] + struct.pack("<I", len(glb)) + glb[16:])
    with open(os.path.join(HERE, "bad_not_json.gltf"), "w") as f:
        f.write("{ this is not json\n")

    # One broken thing each.
    d = Doc()
    d.node(name="lonely")
    d.write("bad_no_skin.gltf")

    def bad(name, mutate, channel_values=None, times=(0, 1), **kw):
        d = two_joint_chain()
        d.channel("bad", 0, "translation", list(times), channel_values or [[0, 0, 0], [1, 1, 1]], **kw)
        d.write(name, mutate)

    def sampler(j):
        return j["animations"][0]["samplers"][0]

    bad("bad_accessor_index.gltf", lambda j: sampler(j).update(output=99))
    bad("bad_accessor_count.gltf", lambda j: j["accessors"][sampler(j)["output"]].update(count=1000))
    bad("bad_absurd_count.gltf", lambda j: j["accessors"][sampler(j)["output"]].update(count=10 ** 12))
    bad("bad_view_past_buffer.gltf", lambda j: j["bufferViews"][1].update(byteLength=10 ** 6))
    bad("bad_view_index.gltf", lambda j: j["accessors"][sampler(j)["input"]].update(bufferView=42))
    bad("bad_nan_key.gltf", None, channel_values=[[0, 0, 0], [1, float("nan"), 1]])
    bad("bad_decreasing_times.gltf", None, times=(1, 0.5))
    bad("bad_count_mismatch.gltf", None, channel_values=[[0, 0, 0], [1, 1, 1], [2, 2, 2]])
    bad("bad_interpolation.gltf", lambda j: sampler(j).update(interpolation="BOUNCY"))
    bad("bad_output_type.gltf", lambda j: j["accessors"][sampler(j)["output"]].update(type="VEC2"))
    bad("bad_sampler_index.gltf", lambda j: j["animations"][0]["channels"][0].update(sampler=5))
    bad("bad_target_node.gltf", lambda j: j["animations"][0]["channels"][0]["target"].update(node=77))
    bad("bad_too_long.gltf", None, times=(0, 1e9))
    bad("bad_joint_node.gltf", lambda j: j["skins"][0]["joints"].append(12))
    bad("bad_cycle.gltf", lambda j: j["nodes"][1].update(children=[0]))
    bad("bad_node_translation.gltf", lambda j: j["nodes"][1].update(translation=[1, 2]))


if __name__ == "__main__":
    main()
