"""An independent linear blend skinning of a glTF/GLB, in numpy, straight from the file's accessors:
node TRS (or matrix), one animation sampled at a time (LINEAR / STEP, slerp for rotations), node world
matrices down the scene tree, joint matrices world(joint) @ inverseBind, v' = sum_k w_k J_k v.
Shares nothing with p2m's C++ or with Blender's importer; used by check_gltf_import.py."""
import json
import struct

import numpy as np

_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_COMPONENTS = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT2': 4, 'MAT3': 9, 'MAT4': 16}


class Gltf:
    def __init__(self, path):
        data = open(path, 'rb').read()
        if data[:4] == b'glTF':
            (json_len,) = struct.unpack_from('<I', data, 12)
            self.json = json.loads(data[20:20 + json_len])
            at = 20 + json_len
            self.bin = data[at + 8:at + 8 + struct.unpack_from('<I', data, at)[0]] if at < len(data) else b''
        else:
            self.json = json.loads(data)
            self.bin = None
        self.buffers = []
        for b in self.json.get('buffers', []):
            uri = b.get('uri')
            if uri is None:
                self.buffers.append(self.bin)
            elif uri.startswith('data:'):
                import base64
                self.buffers.append(base64.b64decode(uri.split(',', 1)[1]))
            else:
                raise ValueError('external buffers are not expected in an export: ' + uri)
        self.nodes = self.json['nodes']
        self.parent = [-1] * len(self.nodes)
        for i, n in enumerate(self.nodes):
            for c in n.get('children', []):
                self.parent[c] = i

    def accessor(self, index):
        a = self.json['accessors'][index]
        dtype, comps = np.dtype(_DTYPES[a['componentType']]), _COMPONENTS[a['type']]
        v = self.json['bufferViews'][a['bufferView']]
        buf = self.buffers[v['buffer']]
        start = v.get('byteOffset', 0) + a.get('byteOffset', 0)
        stride = v.get('byteStride', dtype.itemsize * comps)
        rows = [np.frombuffer(buf, dtype, comps, start + i * stride) for i in range(a['count'])]
        out = np.array(rows, dtype=np.float64)
        if a.get('normalized'):
            out = out / float(np.iinfo(dtype).max)
        return out

    def local_matrix(self, node, trs):
        if node in trs:
            t, r, s = trs[node]
        else:
            n = self.nodes[node]
            if 'matrix' in n:
                return np.array(n['matrix'], dtype=np.float64).reshape(4, 4).T  # column-major
            t, r, s = n.get('translation', [0, 0, 0]), n.get('rotation', [0, 0, 0, 1]), n.get('scale', [1, 1, 1])
        m = np.eye(4)
        m[:3, :3] = quat_matrix(np.asarray(r, dtype=np.float64)) * np.asarray(s, dtype=np.float64)
        m[:3, 3] = t
        return m

    def animated_trs(self, animation_name, time_s):
        """node -> (t, r, s) of every node the animation touches, at time_s."""
        anims = [a for a in self.json.get('animations', []) if a.get('name') == animation_name]
        if len(anims) != 1:
            raise ValueError('expected one animation named %r, found %d' % (animation_name, len(anims)))
        anim, trs = anims[0], {}
        for ch in anim['channels']:
            node, path = ch['target']['node'], ch['target']['path']
            s = anim['samplers'][ch['sampler']]
            times, values = self.accessor(s['input'])[:, 0], self.accessor(s['output'])
            value = sample(times, values, time_s, s.get('interpolation', 'LINEAR'), path == 'rotation')
            n = self.nodes[node]
            cur = trs.get(node, (n.get('translation', [0, 0, 0]), n.get('rotation', [0, 0, 0, 1]), n.get('scale', [1, 1, 1])))
            key = {'translation': 0, 'rotation': 1, 'scale': 2}[path]
            cur = tuple(value if k == key else cur[k] for k in range(3))
            trs[node] = cur
        return trs

    def world_matrices(self, trs):
        world = [None] * len(self.nodes)

        def get(i):
            if world[i] is None:
                local = self.local_matrix(i, trs)
                world[i] = local if self.parent[i] < 0 else get(self.parent[i]) @ local
            return world[i]

        return [get(i) for i in range(len(self.nodes))]

    def skinned_positions(self, mesh_node, animation_name, time_s, primitive=0):
        """World positions of a skinned primitive's vertices at time_s (glTF: the mesh node's own
        transform does not apply to a skinned mesh), and the rest positions (POSITION)."""
        node = self.nodes[mesh_node]
        prim = self.json['meshes'][node['mesh']]['primitives'][primitive]
        skin = self.json['skins'][node['skin']]
        pos = self.accessor(prim['attributes']['POSITION'])
        joints = self.accessor(prim['attributes']['JOINTS_0']).astype(int)
        weights = self.accessor(prim['attributes']['WEIGHTS_0'])
        ibm = self.accessor(skin['inverseBindMatrices']).reshape(-1, 4, 4).transpose(0, 2, 1)
        world = self.world_matrices(self.animated_trs(animation_name, time_s))
        jm = np.array([world[j] @ ibm[k] for k, j in enumerate(skin['joints'])])
        homo = np.c_[pos, np.ones(len(pos))]
        out = np.zeros((len(pos), 3))
        for k in range(4):
            out += weights[:, k:k + 1] * np.einsum('vij,vj->vi', jm[joints[:, k]], homo)[:, :3]
        return out, pos


def quat_matrix(q):
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def slerp(a, b, u):
    d = float(np.dot(a, b))
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        q = a + u * (b - a)
    else:
        th = np.arccos(d)
        q = (np.sin((1 - u) * th) * a + np.sin(u * th) * b) / np.sin(th)
    return q / np.linalg.norm(q)


def sample(times, values, t, interpolation, rotation):
    if interpolation == 'CUBICSPLINE':
        raise ValueError('CUBICSPLINE is not expected in an export')
    if t <= times[0]:
        return values[0]
    if t >= times[-1]:
        return values[-1]
    k = int(np.searchsorted(times, t, side='right')) - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    if interpolation == 'STEP':
        return values[k]
    return slerp(values[k], values[k + 1], u) if rotation else values[k] + u * (values[k + 1] - values[k])
