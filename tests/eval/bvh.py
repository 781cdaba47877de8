"""A small BVH reader, forward kinematics and writer for the evaluation scripts (numpy only).

Written independently of the C++ engine so that the benchmark's ground truth and metrics do not share
code with what they judge. Conventions (the format's, as the README states them): rotation channels
multiply in the order listed (`Zrotation Xrotation Yrotation` is R = Rz Rx Ry), position channels
replace the offset components they name, End Sites are kept as leaf joints (named PARENT_end here).
"""
import numpy as np

AXES = {"X": 0, "Y": 1, "Z": 2}


class Skeleton:
    """Joints in file order (parents before children); End Sites are joints with `end` set."""

    def __init__(self):
        self.names, self.parents, self.offsets, self.channels, self.end = [], [], [], [], []

    def add(self, name, parent, offset, channels, end=False):
        self.names.append(name)
        self.parents.append(parent)
        self.offsets.append(np.asarray(offset, dtype=float))
        self.channels.append(list(channels))
        self.end.append(end)
        return len(self.names) - 1

    def index(self, name):
        return self.names.index(name)

    def children(self, j):
        return [c for c, p in enumerate(self.parents) if p == j]

    @property
    def joints(self):
        """Indices of the real joints (End Sites excluded)."""
        return [j for j in range(len(self.names)) if not self.end[j]]


class Motion:
    """Per frame local rotations [F, J, 3, 3] and local translations [F, J, 3] (offsets or position channels)."""

    def __init__(self, skeleton, rotations, translations, frame_time):
        self.skeleton, self.rotations, self.translations, self.frame_time = skeleton, rotations, translations, frame_time

    @property
    def frames(self):
        return self.rotations.shape[0]


def axis_rotation(axis, degrees):
    """[N, 3, 3] rotations about one axis (0 x, 1 y, 2 z) by angles in degrees."""
    a = np.radians(np.asarray(degrees, dtype=float))
    c, s = np.cos(a), np.sin(a)
    r = np.zeros(a.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r[..., axis, axis] = 1
    r[..., i, i] = c
    r[..., j, j] = c
    r[..., i, j] = -s
    r[..., j, i] = s
    return r


def euler_to_matrix(angles, order):
    """angles [N, 3] degrees applied as R = R_order[0](a0) R_order[1](a1) R_order[2](a2); order like 'ZXY'."""
    r = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3)).copy()
    for k, ax in enumerate(order):
        r = r @ axis_rotation(AXES[ax], angles[..., k])
    return r


def matrix_to_euler(r, order):
    """Inverse of euler_to_matrix for the six Tait-Bryan orders; degrees, middle angle in [-90, 90]
    (exact away from the middle angle's +-90 deg, where motion capture practically never sits)."""
    i, j, k = (AXES[a] for a in order)
    s = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    b = np.arcsin(np.clip(s * r[..., i, k], -1, 1))
    a = np.arctan2(-s * r[..., j, k], r[..., k, k])
    c = np.arctan2(-s * r[..., i, j], r[..., i, i])
    return np.degrees(np.stack([a, b, c], axis=-1))


def read(path):
    with open(path, "r", newline=None) as f:
        tokens = f.read().split()
    sk = Skeleton()
    pos, stack, pending = 0, [], None

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    if take() != "HIERARCHY":
        raise ValueError(f"{path}: expected HIERARCHY")
    while True:
        t = take()
        if t in ("ROOT", "JOINT"):
            pending = (take(), stack[-1] if stack else -1, False)
        elif t == "End":
            take()  # "Site"
            parent = stack[-1]
            pending = (sk.names[parent] + "_end", parent, True)
        elif t == "{":
            name, parent, end = pending
            j = sk.add(name, parent, np.zeros(3), [], end)
            stack.append(j)
        elif t == "OFFSET":
            sk.offsets[stack[-1]] = np.array([float(take()) for _ in range(3)])
        elif t == "CHANNELS":
            n = int(take())
            sk.channels[stack[-1]] = [take() for _ in range(n)]
        elif t == "}":
            stack.pop()
        elif t == "MOTION":
            break
        else:
            raise ValueError(f"{path}: unexpected token {t!r} in the hierarchy")
    take()  # Frames:
    frames = int(take())
    take(), take()  # Frame Time:
    frame_time = float(take())
    width = sum(len(c) for c in sk.channels)
    data = np.array(tokens[pos:pos + frames * width], dtype=float).reshape(frames, width)
    return from_channels(sk, data, frame_time)


def from_channels(sk, data, frame_time):
    F, J = data.shape[0], len(sk.names)
    rot = np.broadcast_to(np.eye(3), (F, J, 3, 3)).copy()
    trans = np.broadcast_to(np.stack(sk.offsets), (F, J, 3)).copy()
    col = 0
    for j in range(J):
        order, angles = "", []
        for ch in sk.channels[j]:
            if ch.endswith("position"):
                trans[:, j, AXES[ch[0]]] = data[:, col]
            else:
                order += ch[0]
                angles.append(data[:, col])
            col += 1
        if order:
            r = np.broadcast_to(np.eye(3), (F, 3, 3)).copy()
            for ax, a in zip(order, angles):
                r = r @ axis_rotation(AXES[ax], a)
            rot[:, j] = r
    return Motion(sk, rot, trans, frame_time)


def fk(motion):
    """World rotations [F, J, 3, 3] and positions [F, J, 3]."""
    sk = motion.skeleton
    F, J = motion.rotations.shape[:2]
    wr = np.empty((F, J, 3, 3))
    wp = np.empty((F, J, 3))
    for j, p in enumerate(sk.parents):
        if p < 0:
            wr[:, j] = motion.rotations[:, j]
            wp[:, j] = motion.translations[:, j]
        else:
            wr[:, j] = wr[:, p] @ motion.rotations[:, j]
            wp[:, j] = wp[:, p] + np.einsum("fab,fb->fa", wr[:, p], motion.translations[:, j])
    return wr, wp


def write(path, motion):
    """Writes `motion` with its skeleton's channel lists (rotation order per joint as listed there)."""
    sk = motion.skeleton
    lines = ["HIERARCHY"]

    def emit(j, depth):
        ind = "  " * depth
        if sk.end[j]:
            lines.append(f"{ind}End Site")
        else:
            lines.append(f"{ind}{'ROOT' if sk.parents[j] < 0 else 'JOINT'} {sk.names[j]}")
        lines.append(ind + "{")
        o = sk.offsets[j]
        lines.append(f"{ind}  OFFSET {o[0]:.6f} {o[1]:.6f} {o[2]:.6f}")
        if not sk.end[j]:
            lines.append(f"{ind}  CHANNELS {len(sk.channels[j])} {' '.join(sk.channels[j])}")
        for c in sk.children(j):
            emit(c, depth + 1)
        lines.append(ind + "}")

    emit(sk.parents.index(-1), 0)
    cols = []
    for j in range(len(sk.names)):
        order = "".join(ch[0] for ch in sk.channels[j] if ch.endswith("rotation"))
        eul = matrix_to_euler(motion.rotations[:, j], order) if order else None
        k = 0
        for ch in sk.channels[j]:
            if ch.endswith("position"):
                cols.append(motion.translations[:, j, AXES[ch[0]]])
            else:
                cols.append(eul[:, k])
                k += 1
    data = np.stack(cols, axis=1) if cols else np.zeros((motion.frames, 0))
    lines += ["MOTION", f"Frames: {motion.frames}", f"Frame Time: {motion.frame_time:.9g}"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in data]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    import os
    os.replace(tmp, path)
