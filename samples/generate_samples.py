#!/usr/bin/env python3
"""Authors the project's own sample creatures and motions as BVH files in samples/.

Python 3 standard library only and fully deterministic: running it rewrites the files
byte-identically. `--check` parses the written files back and validates them with an
independent reader and forward kinematics; `--render DIR` draws side-view stick figures (PNG).

    python3 samples/generate_samples.py            # write samples/*.bvh
    python3 samples/generate_samples.py --check    # validate them (exit 1 on failure)
    python3 samples/generate_samples.py --render /tmp/p2m_samples
"""

import math
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
FPS = 30
FRAME_TIME = 1.0 / FPS

# ----------------------------------------------------------------------------------------
# Vectors (3-tuples) and rotation matrices (3 row tuples), column-vector convention.
# ----------------------------------------------------------------------------------------


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    return scale(a, 1.0 / n)


def lerp(a, b, t):
    return a + (b - a) * t


def vlerp(a, b, t):
    return (lerp(a[0], b[0], t), lerp(a[1], b[1], t), lerp(a[2], b[2], t))


def clamp(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


def smoothstep(x):
    x = clamp(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
UP = (0.0, 1.0, 0.0)


def mat_mul(a, b):
    return tuple(tuple(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3))
                 for i in range(3))


def mat_vec(m, v):
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def transpose(m):
    return ((m[0][0], m[1][0], m[2][0]), (m[0][1], m[1][1], m[2][1]), (m[0][2], m[1][2], m[2][2]))


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def rxyz(x_deg=0.0, y_deg=0.0, z_deg=0.0):
    """A local rotation built as pitch (X) then yaw (Y) then roll (Z) about the parent's axes."""
    return mat_mul(rot_z(math.radians(z_deg)), mat_mul(rot_y(math.radians(y_deg)), rot_x(math.radians(x_deg))))


def frame_of(direction, normal):
    """Orthonormal frame whose first column is `direction` and second lies along `normal`."""
    e1 = normalize(direction)
    e2 = normalize(sub(normal, scale(e1, dot(normal, e1))))
    e3 = cross(e1, e2)
    return ((e1[0], e2[0], e3[0]), (e1[1], e2[1], e3[1]), (e1[2], e2[2], e3[2]))


def aim(rest_dir, rest_normal, new_dir, new_normal):
    """The rotation taking rest_dir onto new_dir while keeping the hinge normal aligned."""
    return mat_mul(frame_of(new_dir, new_normal), transpose(frame_of(rest_dir, rest_normal)))


def euler_from_matrix(m, order):
    """Degrees, in the listed order, for R = R_order[0] * R_order[1] * R_order[2]."""
    if order == "ZXY":
        x = math.asin(clamp(m[2][1], -1.0, 1.0))
        y = math.atan2(-m[2][0], m[2][2])
        z = math.atan2(-m[0][1], m[1][1])
        return (math.degrees(z), math.degrees(x), math.degrees(y))
    if order == "ZYX":
        y = math.asin(clamp(-m[2][0], -1.0, 1.0))
        x = math.atan2(m[2][1], m[2][2])
        z = math.atan2(m[1][0], m[0][0])
        return (math.degrees(z), math.degrees(y), math.degrees(x))
    raise ValueError("unsupported rotation order " + order)


# ----------------------------------------------------------------------------------------
# Rig: joints in depth-first file order (parents before children), End Sites as leaves.
# ----------------------------------------------------------------------------------------


class Rig:
    def __init__(self, order):
        self.order = order
        self.names, self.parents, self.offsets, self.end = [], [], [], []

    def joint(self, name, parent, offset):
        self.names.append(name)
        self.parents.append(parent)
        self.offsets.append(tuple(float(v) for v in offset))
        self.end.append(False)
        return len(self.names) - 1

    def end_site(self, parent, offset):
        j = self.joint(self.names[parent] + "_End", parent, offset)
        self.end[j] = True
        return j

    def index(self, name):
        return self.names.index(name)

    def children(self, j):
        return [c for c, p in enumerate(self.parents) if p == j]

    def fk(self, root_pos, local):
        """World positions and rotations; `local` maps joint index to a rotation matrix."""
        n = len(self.names)
        wp, wr = [None] * n, [None] * n
        for j in range(n):
            r = local.get(j, IDENTITY)
            p = self.parents[j]
            if p < 0:
                wp[j], wr[j] = root_pos, r
            else:
                wp[j] = add(wp[p], mat_vec(wr[p], self.offsets[j]))
                wr[j] = mat_mul(wr[p], r)
        return wp, wr

    def refresh(self, wp, wr, local, j):
        """Recomputes one joint's world transform from its (already current) parent."""
        p = self.parents[j]
        wp[j] = add(wp[p], mat_vec(wr[p], self.offsets[j]))
        wr[j] = mat_mul(wr[p], local.get(j, IDENTITY))


def solve_leg(rig, wp, wr, local, chain, distal_target, distal_dir, normal, bend):
    """Two-bone analytic IK: places chain[2] at distal_target (upper joint chain[0], middle
    chain[1]) bending in the plane whose normal is `normal` (bend +1: middle joint ahead of
    the line, -1: behind), then points chain[2]'s child bone along distal_dir. Returns the
    reach ratio |target - upper| / (l1 + l2) so callers can flag unreachable stances."""
    a, b, c, tip = chain
    rig.refresh(wp, wr, local, a)
    pa = wp[a]
    l1, l2 = length(rig.offsets[b]), length(rig.offsets[c])
    to = sub(distal_target, pa)
    d = length(to)
    reach = d / (l1 + l2)
    u = scale(to, 1.0 / d)
    d = clamp(d, abs(l1 - l2) + 1e-3, (l1 + l2) * (1.0 - 1e-6))
    n = normalize(sub(normal, scale(u, dot(normal, u))))
    v = scale(cross(u, n), bend)
    cos_a = clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0)
    sin_a = math.sqrt(1.0 - cos_a * cos_a)
    pb = add(pa, scale(add(scale(u, cos_a), scale(v, sin_a)), l1))
    pc = add(pa, scale(u, d))
    lateral = (1.0, 0.0, 0.0)
    w_a = aim(rig.offsets[b], lateral, sub(pb, pa), n)
    w_b = aim(rig.offsets[c], lateral, sub(pc, pb), n)
    w_c = aim(rig.offsets[tip], lateral, distal_dir, n)
    parent_rot = wr[rig.parents[a]]
    local[a] = mat_mul(transpose(parent_rot), w_a)
    local[b] = mat_mul(transpose(w_a), w_b)
    local[c] = mat_mul(transpose(w_b), w_c)
    wr[a], wr[b], wr[c] = w_a, w_b, w_c
    wp[b], wp[c] = pb, pc
    wp[tip] = add(pc, mat_vec(w_c, rig.offsets[tip]))
    return reach


def distal_direction(angle_deg, fwd):
    """Direction from a distal joint (wrist, hock, ankle) down to its contact point; a
    positive angle swings the contact point backwards, as when a paw rolls off or folds."""
    a = math.radians(angle_deg)
    return add(scale(UP, -math.cos(a)), scale(fwd, -math.sin(a)))


# ----------------------------------------------------------------------------------------
# BVH writer (LF line endings, fixed formatting so the output is byte-identical).
# ----------------------------------------------------------------------------------------


def fmt(v):
    s = "%.4f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write_bvh(path, rig, frames, unwrap=True):
    """frames: list of (root_position, {joint: local rotation})."""
    axis_names = {"X": "Xrotation", "Y": "Yrotation", "Z": "Zrotation"}
    rot_channels = " ".join(axis_names[a] for a in rig.order)
    lines = ["HIERARCHY"]

    def emit(j, depth):
        pad = "  " * depth
        off = " ".join(fmt(v) for v in rig.offsets[j])
        if rig.end[j]:
            lines.extend([pad + "End Site", pad + "{", pad + "  OFFSET " + off, pad + "}"])
            return
        if rig.parents[j] < 0:
            lines.append(pad + "ROOT " + rig.names[j])
            channels = "CHANNELS 6 Xposition Yposition Zposition " + rot_channels
        else:
            lines.append(pad + "JOINT " + rig.names[j])
            channels = "CHANNELS 3 " + rot_channels
        lines.extend([pad + "{", pad + "  OFFSET " + off, pad + "  " + channels])
        for c in rig.children(j):
            emit(c, depth + 1)
        lines.append(pad + "}")

    emit(0, 0)
    lines.extend(["MOTION", "Frames: %d" % len(frames), "Frame Time: %.8f" % FRAME_TIME])
    animated = [j for j in range(len(rig.names)) if not rig.end[j]]
    previous = None
    for root_pos, local in frames:
        values = list(root_pos)
        for j in animated:
            values.extend(euler_from_matrix(local.get(j, IDENTITY), rig.order))
        if unwrap and previous is not None:
            # Keep each angle channel continuous across frames (same rotation, +-360 degrees).
            for i in range(3, len(values)):
                values[i] += 360.0 * round((previous[i] - values[i]) / 360.0)
        previous = values
        lines.append(" ".join(fmt(v) for v in values))
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


# ----------------------------------------------------------------------------------------
# The dog: MANN topology, our own proportions (a medium dog, ~56 cm at the withers), facing
# +Z with +X to its left, Y up, centimetres. The rest pose stands with straight legs.
# ----------------------------------------------------------------------------------------


DOG_SCALE = 1.06  # the proportions below, scaled to a ~56 cm (withers) dog


def dog_rig():
    r = Rig("ZXY")
    hips = r.joint("Hips", -1, (0, 0, 0))
    spine = r.joint("Spine", hips, (0, 1.5, 10))
    spine1 = r.joint("Spine1", spine, (0, 1.5, 30))
    neck = r.joint("Neck", spine1, (0, 4, 10))
    head = r.joint("Head", neck, (0, 14, 11))
    r.end_site(head, (0, -4, 19))
    for side, sx in (("Left", 1), ("Right", -1)):
        shoulder = r.joint(side + "Shoulder", spine1, (6 * sx, -1, 3))
        arm = r.joint(side + "Arm", shoulder, (0, -14, 5))
        forearm = r.joint(side + "ForeArm", arm, (0, -15, -6))
        hand = r.joint(side + "Hand", forearm, (0, -17, 0.5))
        r.end_site(hand, (0, -8, 2))
    for side, sx in (("Left", 1), ("Right", -1)):
        upleg = r.joint(side + "UpLeg", hips, (7 * sx, -3, -3))
        leg = r.joint(side + "Leg", upleg, (0, -17, 6))
        foot = r.joint(side + "Foot", leg, (0, -17, -6))
        r.end_site(foot, (0, -14, 1))
    tail = r.joint("Tail", hips, (0, 2, -12))
    tail1 = r.joint("Tail1", tail, (0, -3, -15))
    r.end_site(tail1, (0, -3, -14))
    r.offsets = [scale(o, DOG_SCALE) for o in r.offsets]
    return r


# Per gait: forward speed (cm/s), stride frequency (Hz), duty factor, phase offsets of the
# legs (left hind, right hind, left fore, right fore), body height (cm), swing heights.
# Walk: lateral sequence LH, LF, RH, RF. Trot: diagonal pairs LH+RF, RH+LF. Gallop: rotary
# LH, RH, RF, LF with a gathered suspension after the fore lift-off. Offsets are written so
# that blending them moves every leg's phase by less than half a cycle.
DOG_GAITS = [
    dict(speed=85.0, freq=1.6, duty=0.62, offsets=(0.0, 0.5, 0.25, 0.75), height=47.0,
         swing_hind=5.0, swing_fore=6.0, lateral_hind=6.5, lateral_fore=5.5),
    dict(speed=200.0, freq=2.4, duty=0.42, offsets=(0.0, 0.5, 0.5, 1.0), height=45.5,
         swing_hind=8.0, swing_fore=9.0, lateral_hind=5.5, lateral_fore=4.5),
    dict(speed=450.0, freq=2.9, duty=0.26, offsets=(0.0, 0.1, 0.55, 1.4), height=43.0,
         swing_hind=11.0, swing_fore=12.0, lateral_hind=4.0, lateral_fore=3.5),
]
DOG_LEGS = [  # (upper, middle, distal, tip, is_fore, bend)
    ("LeftUpLeg", "LeftLeg", "LeftFoot", "LeftFoot_End", False, 1.0),
    ("RightUpLeg", "RightLeg", "RightFoot", "RightFoot_End", False, 1.0),
    ("LeftArm", "LeftForeArm", "LeftHand", "LeftHand_End", True, -1.0),
    ("RightArm", "RightForeArm", "RightHand", "RightHand_End", True, -1.0),
]
# Distal segment angle (degrees, see distal_direction) at touch-down, mid-stance, lift-off,
# and the extra fold at mid-swing: the fore carpus flexes hard, the hind paw less.
DOG_DISTAL = {False: (-8.0, 0.0, 35.0, 35.0), True: (-15.0, -8.0, 45.0, 75.0)}
DOG_HALF_EXCURSION = 18.0 * DOG_SCALE  # cm: how far a paw travels either side of its girdle in stance


def gait_blend(g):
    i = min(int(g), len(DOG_GAITS) - 2)
    f = g - i
    a, b = DOG_GAITS[i], DOG_GAITS[i + 1]
    out = {}
    for k in a:
        if k == "offsets":
            out[k] = tuple(lerp(x, y, f) for x, y in zip(a[k], b[k]))
        elif k in ("speed", "freq", "duty"):
            out[k] = lerp(a[k], b[k], f)
        else:
            out[k] = lerp(a[k], b[k], f) * DOG_SCALE
    return out


def gait_weights(g):
    """Hat-function weights of walk, trot and gallop for a gait coordinate g in [0, 2]."""
    return (clamp(1.0 - g, 0.0, 1.0), clamp(1.0 - abs(g - 1.0), 0.0, 1.0), clamp(g - 1.0, 0.0, 1.0))


def keyed(keys, t):
    """Piecewise smoothstep through (time, value) keys."""
    if t <= keys[0][0]:
        return keys[0][1]
    for (t0, v0), (t1, v1) in zip(keys, keys[1:]):
        if t <= t1:
            return lerp(v0, v1, smoothstep((t - t0) / (t1 - t0)))
    return keys[-1][1]


def heading_of(s):
    """Yaw (radians) of the gently curving path as a function of distance travelled (cm)."""
    return 0.6 * math.sin(2.0 * math.pi * s / 3200.0)


class DogTimeline:
    """Integrates distance, path and stride phase on a fine grid, then answers any time."""

    DT = 1.0 / 600.0

    def __init__(self, gait_keys, duration, start=0.8, ramp=1.6):
        self.start, self.ramp, self.duration = start, ramp, duration
        self.gait_keys = gait_keys
        self.rows = []
        s = x = z = phase = 0.0
        n = int(round((duration + 2.0) / self.DT)) + 1
        for k in range(n):
            t = k * self.DT
            g = keyed(gait_keys, t)
            p = gait_blend(g)
            u = smoothstep((t - start) / ramp)
            v = u * p["speed"]
            f = p["freq"] * (0.6 + 0.4 * u) if t >= start else 0.0
            psi = heading_of(s)
            self.rows.append((s, x, z, psi, phase, g, u, v))
            s += v * self.DT
            x += math.sin(psi) * v * self.DT
            z += math.cos(psi) * v * self.DT
            phase += f * self.DT

    def state(self, t):
        k = clamp(t / self.DT, 0.0, len(self.rows) - 1.000001)
        i = int(k)
        f = k - i
        a, b = self.rows[i], self.rows[i + 1]
        s, x, z, psi, phase, g, u, v = (lerp(p, q, f) for p, q in zip(a, b))
        curvature = 0.6 * 2.0 * math.pi / 3200.0 * math.cos(2.0 * math.pi * s / 3200.0)
        return dict(t=t, s=s, x=x, z=z, psi=psi, phase=phase, g=g, u=u, v=v, curvature=curvature)


def dog_body(rig, tl, t):
    """Root transform and the local rotations of the spine, neck, head and tail at time t."""
    st = tl.state(t)
    g, u, ph = st["g"], st["u"], st["phase"]
    p = gait_blend(g)
    ww, wt, wg = gait_weights(g)
    two_pi = 2.0 * math.pi
    duty = p["duty"]
    # Walk and trot: the body is lowest at the middle of each diagonal/lateral support,
    # twice per stride. Gallop: highest in the gathered suspension (phase ~0.9), nose up
    # while the hind legs push (~0.2), spine flexed when gathered and extended at ~0.4.
    bob2 = -math.cos(2.0 * two_pi * (ph - duty * 0.5))
    gal = math.cos(two_pi * (ph - 0.9))
    height = p["height"] + u * (ww * 0.8 * bob2 + wt * 1.4 * bob2 + wg * 2.0 * gal)
    pitch_up = u * (ww * 0.8 * math.sin(2.0 * two_pi * ph) + wt * 1.0 * bob2 +
                    wg * 6.0 * math.cos(two_pi * (ph - 0.2)))
    flex = u * wg * 9.0 * gal
    lateral_bend = u * (ww * 3.0 + wt * 1.5) * math.sin(two_pi * ph)
    sway = u * (ww * 0.7 + wt * 0.3) * math.sin(two_pi * (ph - 0.1))
    bank = -0.5 * math.degrees(math.atan(st["v"] ** 2 * st["curvature"] / 981.0))
    roll = bank + u * (ww * 1.5 + wt * 1.0) * math.sin(two_pi * ph + 0.5)
    yaw = st["psi"] + math.radians(u * (ww * 2.0 + wt * 1.0) * math.sin(two_pi * ph + 1.0))
    root_rot = mat_mul(rot_y(yaw), mat_mul(rot_x(math.radians(-pitch_up)), rot_z(math.radians(roll))))
    side = (math.cos(st["psi"]), 0.0, -math.sin(st["psi"]))
    root_pos = add((st["x"], height, st["z"]), scale(side, sway))
    local = {0: root_rot}
    local[rig.index("Spine")] = rxyz(flex * 0.5, lateral_bend * 0.5)
    local[rig.index("Spine1")] = rxyz(flex * 0.5, lateral_bend * 0.5)
    # Head: the neck lowers and reaches forward with speed and counters the body pitch so
    # the head stays steady; it looks into the curve and glances around while walking.
    chest_pitch_down = -pitch_up + flex
    neck_pitch = ww * 0.0 + wt * 12.0 + wg * 28.0 - 0.7 * chest_pitch_down
    look = math.degrees(st["curvature"]) * 150.0 + ww * 14.0 * math.sin(two_pi * t / 5.3) * u
    local[rig.index("Neck")] = rxyz(neck_pitch + 5.0 * math.sin(two_pi * t / 4.1) * ww, look * 0.5,
                                    -lateral_bend * 0.5)
    head_pitch = 6.0 - neck_pitch * 0.55 + u * (ww * 1.5 + wt * 2.0) * math.sin(2.0 * two_pi * ph - 1.0)
    local[rig.index("Head")] = rxyz(head_pitch, look * 0.5)
    # Tail: raised and wagging at the walk, lower at the trot, streaming back and swinging
    # with the body wave at the gallop; the tip lags the base.
    wag = ww * 22.0 + wt * 10.0 + wg * 3.0
    tail_up = ww * 28.0 + wt * 12.0 + wg * -2.0
    tail_wave = wg * 14.0 * math.cos(two_pi * (ph - 0.9) - 0.8)
    tail_base_yaw = wag * math.sin(two_pi * ph)
    tail_tip_yaw = wag * 0.9 * math.sin(two_pi * ph - 1.1)
    local[rig.index("Tail")] = rxyz(tail_up + u * tail_wave, u * tail_base_yaw)
    local[rig.index("Tail1")] = rxyz(-8.0 + u * tail_wave * 0.8 * math.cos(0.3), u * tail_tip_yaw)
    return st, p, root_pos, local


def girdle_ground_point(rig, tl, t, leg, lateral):
    """Where a leg's paw sits at mid-stance: under its girdle joint at time t, at the gait's
    track width."""
    st, p, root_pos, local = dog_body(rig, tl, t)
    wp, wr = rig.fk(root_pos, local)
    upper = rig.index(leg[0])
    joint = wp[upper]
    side = (math.cos(st["psi"]), 0.0, -math.sin(st["psi"]))
    sign = 1.0 if leg[0].startswith("Left") else -1.0
    fwd = (math.sin(st["psi"]), 0.0, math.cos(st["psi"]))
    centre = add(root_pos, scale(fwd, dot(sub(joint, root_pos), fwd)))
    return add((centre[0], 0.0, centre[2]), scale(side, sign * lateral))


class DogLegPlan:
    """Stance intervals of one leg (from its phase) and the paw position of each stance."""

    def __init__(self, rig, tl, leg_index):
        leg = DOG_LEGS[leg_index]
        self.leg = leg
        stances = []
        in_stance = True
        t_down = 0.0
        for k, row in enumerate(tl.rows):
            t = k * tl.DT
            g = row[5]
            p = gait_blend(g)
            # A leg touches down when the stride phase reaches its offset.
            phase = row[4] - p["offsets"][leg_index]
            stance = t < tl.start or (phase - math.floor(phase)) < p["duty"]
            if stance and not in_stance:
                t_down = t
            elif in_stance and not stance:
                stances.append((t_down, t))
            in_stance = stance
        if in_stance:
            stances.append((t_down, math.inf))
        self.stances = []
        for i, (td, lo) in enumerate(stances):
            if i == 0:
                tm = 0.0
            else:
                tm = 0.5 * (td + lo) if lo != math.inf else td + 0.1
            lateral = gait_blend(tl.state(tm)["g"])["lateral_fore" if leg[4] else "lateral_hind"]
            self.stances.append((td, lo, girdle_ground_point(rig, tl, tm, leg, lateral)))

    def at(self, t):
        """('stance', paw) or ('swing', from_paw, to_paw, s, t_lift, t_down)."""
        for i, (td, lo, paw) in enumerate(self.stances):
            if td <= t < lo:
                return ("stance", paw)
            if i + 1 < len(self.stances) and lo <= t < self.stances[i + 1][0]:
                nxt = self.stances[i + 1]
                return ("swing", paw, nxt[2], (t - lo) / (nxt[0] - lo), lo, nxt[0])
        raise ValueError("time outside the leg plan")


def stance_distal_angle(is_fore, rel):
    """Distal angle from the paw's fore-aft place relative to its girdle (-1 behind .. +1
    ahead): the paw stays flat until late stance, then rolls off."""
    a_td, a_mid, a_lo, _ = DOG_DISTAL[is_fore]
    if rel >= 0.0:
        return lerp(a_mid, a_td, min(rel, 1.2))
    return lerp(a_mid, a_lo, min(-rel, 1.2) ** 2)


def paw_relative(rig, wp, st, leg, paw):
    fwd = (math.sin(st["psi"]), 0.0, math.cos(st["psi"]))
    return dot(sub(paw, wp[rig.index(leg[0])]), fwd) / DOG_HALF_EXCURSION


def dog_pose(rig, tl, plans, t, stats):
    st, p, root_pos, local = dog_body(rig, tl, t)
    wp, wr = rig.fk(root_pos, local)
    fwd = (math.sin(st["psi"]), 0.0, math.cos(st["psi"]))
    lateral_axis = mat_vec(wr[0], (1.0, 0.0, 0.0))
    for li, plan in enumerate(plans):
        leg = plan.leg
        is_fore = leg[4]
        upper, middle, distal, tip = (rig.index(n) for n in leg[:4])
        event = plan.at(t)
        if event[0] == "stance":
            paw = event[1]
            angle = stance_distal_angle(is_fore, paw_relative(rig, wp, st, leg, paw))
        else:
            _, paw0, paw1, s, t_lift, t_down = event
            horizontal = vlerp(paw0, paw1, smoothstep((s - 0.12) / 0.76))
            lift = p["swing_fore" if is_fore else "swing_hind"] * math.sin(math.pi * s) ** 2
            paw = (horizontal[0], lift, horizontal[2])
            # The distal angle at the ends of the swing equals the stance angle there.
            st0, _, rp0, l0 = dog_body(rig, tl, t_lift)
            st1, _, rp1, l1 = dog_body(rig, tl, t_down)
            a0 = stance_distal_angle(is_fore, paw_relative(rig, rig.fk(rp0, l0)[0], st0, leg, paw0))
            a1 = stance_distal_angle(is_fore, paw_relative(rig, rig.fk(rp1, l1)[0], st1, leg, paw1))
            fold = DOG_DISTAL[is_fore][3] * math.sin(math.pi * s ** 0.75)
            angle = lerp(a0, a1, smoothstep(s)) + fold
            # A folded paw must not push its wrist or hock through the ground.
            distal_len = length(rig.offsets[tip])
            angle = min(angle, math.degrees(math.acos(clamp((1.0 - lift) / distal_len, -1.0, 1.0))))
        if is_fore:
            # The scapula swings the shoulder joint towards the paw (it is a free girdle).
            shoulder = rig.parents[upper]
            local[shoulder] = IDENTITY
            rig.refresh(wp, wr, local, shoulder)
            rig.refresh(wp, wr, local, upper)
            rel_fwd = dot(sub(paw, wp[upper]), fwd)
            theta = clamp(-0.5 * math.atan2(rel_fwd, 35.0), math.radians(-16), math.radians(16))
            local[shoulder] = rot_x(theta)
            rig.refresh(wp, wr, local, shoulder)
        d = distal_direction(angle, fwd)
        target = sub(paw, scale(d, length(rig.offsets[tip])))
        reach = solve_leg(rig, wp, wr, local, (upper, middle, distal, tip), target, d, lateral_axis,
                          leg[5])
        if event[0] == "stance":
            stats["max_stance_reach"] = max(stats.get("max_stance_reach", 0.0), reach)
    return root_pos, local


def make_dog_clip(gait_keys, duration):
    rig = dog_rig()
    tl = DogTimeline(gait_keys, duration)
    plans = [DogLegPlan(rig, tl, i) for i in range(len(DOG_LEGS))]
    stats = {}
    frames = [dog_pose(rig, tl, plans, f * FRAME_TIME, stats) for f in range(int(round(duration * FPS)))]
    return rig, frames, stats




# ----------------------------------------------------------------------------------------
# Pose sets: every frame is one pose (order does not matter). Limbs are placed by a contact
# point plus the directions of their distal segments, solved back to the 2-bone IK target.
# ----------------------------------------------------------------------------------------


def place_limb(rig, wp, wr, local, names, contact, segment_dirs, normal, bend):
    """names: upper, middle, distal joint, then the joints/End Site of the distal segments;
    segment_dirs: world direction of each distal segment; contact: where the last one ends."""
    idx = [rig.index(n) for n in names]
    tail = idx[2:]
    p = contact
    for j, d in zip(reversed(tail[1:]), reversed(segment_dirs)):
        p = sub(p, scale(normalize(d), length(rig.offsets[j])))
    reach = solve_leg(rig, wp, wr, local, idx[:4], p, segment_dirs[0], normal, bend)
    for k in range(1, len(segment_dirs)):
        j, child = tail[k], tail[k + 1]
        w = aim(rig.offsets[child], (1.0, 0.0, 0.0), segment_dirs[k], normal)
        local[j] = mat_mul(transpose(wr[rig.parents[j]]), w)
        wr[j] = w
        wp[child] = add(wp[j], mat_vec(w, rig.offsets[child]))
    return reach


def pitched(direction, pitch_down_deg):
    """`direction` turned about the creature's lateral (X) axis, tip going down when positive."""
    return mat_vec(rot_x(math.radians(pitch_down_deg)), direction)


def trex_rig():
    r = Rig("ZYX")
    hips = r.joint("Hips", -1, (0, 0, 0))
    spine = r.joint("Spine", hips, (0, 4, 60))
    spine1 = r.joint("Spine1", spine, (0, 4, 75))
    spine2 = r.joint("Spine2", spine1, (0, 0, 75))
    spine3 = r.joint("Spine3", spine2, (0, -6, 70))
    neck = r.joint("Neck", spine3, (0, 28, 45))
    head = r.joint("Head", neck, (0, 38, 32))
    r.end_site(head, (0, -12, 140))
    for side, sx in (("Left", 1), ("Right", -1)):
        arm = r.joint(side + "Arm", spine3, (40 * sx, -55, 10))
        forearm = r.joint(side + "ForeArm", arm, (0, -36, 12))
        hand = r.joint(side + "Hand", forearm, (0, -6, 26))
        r.end_site(hand, (0, -6, 16))
    for side, sx in (("Left", 1), ("Right", -1)):
        upleg = r.joint(side + "UpLeg", hips, (45 * sx, -20, 0))
        leg = r.joint(side + "Leg", upleg, (0, -130, 50))
        foot = r.joint(side + "Foot", leg, (0, -122, -40))
        toe = r.joint(side + "Toe", foot, (0, -66, -14))
        r.end_site(toe, (0, -8, 42))
    parent = hips
    for i, off in enumerate(((0, 6, -70), (0, -4, -130), (0, -8, -130), (0, -8, -120), (0, -8, -110))):
        parent = r.joint("Tail" + ("" if i == 0 else str(i)), parent, off)
    r.end_site(parent, (0, -6, -100))
    return r


TREX_DEFAULT = dict(height=305.0, pitch=0.0, roll=0.0, yaw=0.0, spine_pitch=0.0, spine_yaw=0.0,
                    neck_pitch=0.0, neck_yaw=0.0, head_pitch=0.0, head_yaw=0.0, head_roll=0.0,
                    arm_pitch=0.0, arm_spread=0.0, elbow=0.0, tail_pitch=0.0, tail_yaw=0.0,
                    tail_wave=0.0, tail_phase=0.0,
                    # per leg (left, right): toe-tip fore-aft place (cm from the hip), lift
                    # (cm), metatarsus angle (deg, + = ball behind the ankle), toe pitch down.
                    feet=((35.0, 0.0, -22.0, 0.0), (5.0, 0.0, -18.0, 0.0)))


def trex_pose(rig, q):
    q = dict(TREX_DEFAULT, **q)
    root_rot = mat_mul(rot_y(math.radians(q["yaw"])),
                       mat_mul(rot_x(math.radians(-q["pitch"])), rot_z(math.radians(q["roll"]))))
    local = {0: root_rot}
    for i, name in enumerate(("Spine", "Spine1", "Spine2", "Spine3")):
        local[rig.index(name)] = rxyz(q["spine_pitch"] * (0.5 + 0.25 * i) / 1.75, q["spine_yaw"] * 0.25)
    local[rig.index("Neck")] = rxyz(q["neck_pitch"], q["neck_yaw"])
    local[rig.index("Head")] = rxyz(q["head_pitch"], q["head_yaw"], q["head_roll"])
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        local[rig.index(side + "Arm")] = rxyz(q["arm_pitch"], 0.0, -sx * q["arm_spread"])
        local[rig.index(side + "ForeArm")] = rxyz(q["elbow"])
        local[rig.index(side + "Hand")] = rxyz(q["elbow"] * 0.5)
    for i, name in enumerate(("Tail", "Tail1", "Tail2", "Tail3", "Tail4")):
        wave = q["tail_wave"] * math.sin(q["tail_phase"] - 0.7 * i)
        local[rig.index(name)] = rxyz(q["tail_pitch"] * (1.0 if i == 0 else 0.35), q["tail_yaw"] * 0.2 + wave)
    wp, wr = rig.fk((0.0, q["height"], 0.0), local)
    yaw = rot_y(math.radians(q["yaw"]))
    fwd = mat_vec(yaw, (0.0, 0.0, 1.0))
    normal = mat_vec(yaw, (1.0, 0.0, 0.0))
    reach = 0.0
    for (side, sx), (z, lift, meta, toe) in zip((("Left", 1.0), ("Right", -1.0)), q["feet"]):
        hip = wp[rig.index(side + "UpLeg")]
        contact = add(add((hip[0], lift, hip[2]), scale(normal, sx * -5.0)), scale(fwd, z))
        toe_dir = mat_vec(yaw, pitched(rig.offsets[rig.index(side + "Toe_End")], toe))
        reach = max(reach, place_limb(rig, wp, wr, local, [side + n for n in ("UpLeg", "Leg", "Foot", "Toe", "Toe_End")],
                                      contact, [distal_direction(meta, fwd), toe_dir], normal, 1.0))
    return (0.0, q["height"], 0.0), local, reach


def trex_gait_pose(phase, run):
    """A snapshot of the procedural walk (duty 0.62) or run (duty 0.52, always a foot down)."""
    duty, stride, swing, h0, bob = (0.52, 270.0, 55.0, 290.0, 9.0) if run else (0.62, 180.0, 32.0, 303.0, 5.0)
    feet = []
    for offset in (0.0, 0.5):
        q = (phase + offset) % 1.0
        if q < duty:
            s = q / duty
            feet.append((15.0 + stride * (0.5 - s), 0.0, lerp(-34.0, 22.0, s), 0.0))
        else:
            s = (q - duty) / (1.0 - duty)
            z = 15.0 + stride * (smoothstep((s - 0.1) / 0.8) - 0.5)
            feet.append((z, swing * math.sin(math.pi * s) ** 2, lerp(22.0, -34.0, smoothstep(s)) + 30.0 * math.sin(math.pi * s),
                         40.0 * math.sin(math.pi * s)))
    two_pi = 2.0 * math.pi
    # A walking giant vaults over its stance leg (highest at mid-stance); a run compresses.
    vault = math.cos(2.0 * two_pi * (phase - duty * 0.5))
    return dict(height=h0 + (bob * vault if not run else -bob * vault),
                pitch=(-6.0 if run else -1.0) + 1.5 * math.sin(2.0 * two_pi * phase),
                roll=4.0 * math.sin(two_pi * phase + 0.6),
                yaw=3.0 * math.sin(two_pi * phase),
                spine_yaw=-4.0 * math.sin(two_pi * phase),
                neck_pitch=(12.0 if run else 4.0) - 3.0 * vault, head_pitch=(8.0 if run else 6.0) + 2.0 * vault,
                neck_yaw=-3.0 * math.sin(two_pi * phase), arm_pitch=-15.0 + 8.0 * math.sin(two_pi * phase),
                elbow=20.0, tail_pitch=(6.0 if run else 2.0), tail_yaw=-6.0 * math.sin(two_pi * phase),
                tail_wave=(4.0 if run else 3.0), tail_phase=two_pi * phase, feet=tuple(feet))


def trex_poses():
    poses = [dict()]  # the neutral stance first: the reference pose of the set
    poses += [trex_gait_pose(k / 12.0, False) for k in range(12)]
    poses += [trex_gait_pose(0.05 + k / 10.0, True) for k in range(10)]
    planted = ((30.0, 0.0, -22.0, 0.0), (-10.0, 0.0, -16.0, 0.0))
    for k in range(4):  # idle: breathing and shifting weight
        poses.append(dict(height=305.0 - 3.0 * k % 2, spine_pitch=-2.0 + 2.0 * k, neck_pitch=3.0 * k - 4.0,
                          head_yaw=(-8.0, 5.0, 12.0, -3.0)[k], roll=(-2.0, 2.0, -1.0, 1.0)[k],
                          tail_yaw=(10.0, -12.0, 6.0, -4.0)[k], tail_wave=3.0, tail_phase=k,
                          arm_pitch=-10.0 - 4.0 * k, elbow=25.0, feet=planted if k % 2 else TREX_DEFAULT["feet"]))
    for k in range(5):  # roar: rear up, neck raised, head thrown back and to a side
        a = 0.6 + 0.1 * k
        poses.append(dict(height=300.0 + 6.0 * a, pitch=8.0 * a, spine_pitch=-10.0 * a,
                          neck_pitch=-20.0 * a, head_pitch=-14.0 * a, head_yaw=(-20.0, -8.0, 0.0, 10.0, 22.0)[k],
                          neck_yaw=(-12.0, -4.0, 0.0, 6.0, 12.0)[k], head_roll=(-8.0, 0.0, 0.0, 4.0, 10.0)[k],
                          arm_pitch=-40.0 * a, arm_spread=25.0 * a, elbow=-10.0, tail_pitch=-8.0 * a,
                          tail_yaw=(8.0, -6.0, 0.0, 6.0, -8.0)[k],
                          feet=((45.0, 0.0, -26.0, 0.0), (-25.0, 0.0, -12.0, 0.0)) if k % 2 else planted))
    for k in range(6):  # look around: the neck turns, the head follows further
        y = (-55.0, -30.0, -12.0, 15.0, 35.0, 60.0)[k]
        poses.append(dict(neck_yaw=y * 0.45, head_yaw=y * 0.55, head_pitch=(10.0, -6.0, 18.0, 4.0, -10.0, 8.0)[k],
                          neck_pitch=(0.0, -10.0, 12.0, -4.0, -14.0, 4.0)[k], spine_yaw=y * 0.25, yaw=y * 0.1,
                          tail_yaw=-y * 0.3, arm_pitch=-12.0, elbow=25.0,
                          feet=planted if k % 2 else TREX_DEFAULT["feet"]))
    for k in range(2):  # crouch and sniff the ground
        poses.append(dict(height=255.0 + 15.0 * k, pitch=-14.0 + 4.0 * k, spine_pitch=8.0, neck_pitch=26.0 - 6.0 * k,
                          head_pitch=8.0, head_yaw=(-10.0, 14.0)[k], tail_pitch=12.0, arm_pitch=10.0, elbow=40.0,
                          feet=((60.0, 0.0, -40.0, 0.0), (10.0, 0.0, -34.0, 0.0))))
    return poses


def hamster_rig():
    r = Rig("ZXY")
    hips = r.joint("Hips", -1, (0, 0, 0))
    # A round body: the spine arches over the belly and the head sits low, with no visible neck.
    spine = r.joint("Spine", hips, (0, 0.6, 1.9))
    spine1 = r.joint("Spine1", spine, (0, -0.1, 2.3))
    neck = r.joint("Neck", spine1, (0, 0.1, 1.0))
    head = r.joint("Head", neck, (0, 0.0, 0.9))
    r.end_site(head, (0, -0.6, 1.9))
    for side, sx in (("Left", 1), ("Right", -1)):
        arm = r.joint(side + "Arm", spine1, (0.9 * sx, -1.0, 0.3))
        forearm = r.joint(side + "ForeArm", arm, (0, -0.8, -0.3))
        hand = r.joint(side + "Hand", forearm, (0, -0.8, 0.15))
        r.end_site(hand, (0, -0.25, 0.5))
    for side, sx in (("Left", 1), ("Right", -1)):
        upleg = r.joint(side + "UpLeg", hips, (1.1 * sx, -0.6, 0.1))
        leg = r.joint(side + "Leg", upleg, (0, -0.9, 0.5))
        foot = r.joint(side + "Foot", leg, (0, -0.8, -0.5))
        r.end_site(foot, (0, -0.35, 1.0))
    tail = r.joint("Tail", hips, (0, 0.3, -1.6))
    r.end_site(tail, (0, 0.0, -0.8))
    return r


HAMSTER_DEFAULT = dict(height=2.15, pitch=0.0, roll=0.0, yaw=0.0, spine_pitch=0.0, spine_yaw=0.0,
                       neck_pitch=0.0, neck_yaw=0.0, head_pitch=0.0, head_yaw=0.0, head_roll=0.0, tail_pitch=0.0,
                       tail_yaw=0.0,
                       # per leg (LH, RH, LF, RF): contact fore-aft (cm from the girdle joint), lift,
                       # heel/wrist lift (deg); or a 'hands' override: chest-frame targets.
                       feet=((0.35, 0.0, 0.0), (0.35, 0.0, 0.0), (0.2, 0.0, 0.0), (0.2, 0.0, 0.0)),
                       hands=None)
HAMSTER_LEGS = (("Left", "UpLeg", "Leg", "Foot", 1.0, 1.0), ("Right", "UpLeg", "Leg", "Foot", -1.0, 1.0),
                ("Left", "Arm", "ForeArm", "Hand", 1.0, -1.0), ("Right", "Arm", "ForeArm", "Hand", -1.0, -1.0))


def hamster_pose(rig, q):
    q = dict(HAMSTER_DEFAULT, **q)
    root_rot = mat_mul(rot_y(math.radians(q["yaw"])),
                       mat_mul(rot_x(math.radians(-q["pitch"])), rot_z(math.radians(q["roll"]))))
    local = {0: root_rot}
    local[rig.index("Spine")] = rxyz(q["spine_pitch"] * 0.5, q["spine_yaw"] * 0.5)
    local[rig.index("Spine1")] = rxyz(q["spine_pitch"] * 0.5, q["spine_yaw"] * 0.5)
    local[rig.index("Neck")] = rxyz(q["neck_pitch"], q["neck_yaw"])
    local[rig.index("Head")] = rxyz(q["head_pitch"], q["head_yaw"], q["head_roll"])
    local[rig.index("Tail")] = rxyz(q["tail_pitch"], q["tail_yaw"])
    wp, wr = rig.fk((0.0, q["height"], 0.0), local)
    yaw = rot_y(math.radians(q["yaw"]))
    fwd = mat_vec(yaw, (0.0, 0.0, 1.0))
    normal = mat_vec(yaw, (1.0, 0.0, 0.0))
    reach = 0.0
    for i, ((side, a, b, c, sx, bend), (z, lift, heel)) in enumerate(zip(HAMSTER_LEGS, q["feet"])):
        names = [side + a, side + b, side + c, side + c + "_End"]
        girdle = wp[rig.index(names[0])]
        rest_dir = rig.offsets[rig.index(names[3])]
        if i >= 2 and q["hands"] is not None:
            # Paws held up (sitting, grooming): a target in the chest's frame, palms inward.
            chest = wr[rig.index("Spine1")]
            target = add(wp[rig.index("Spine1")], mat_vec(chest, (sx * q["hands"][0], q["hands"][1], q["hands"][2])))
            direction = mat_vec(chest, pitched(rest_dir, q["hands"][3]))
            reach = max(reach, place_limb(rig, wp, wr, local, names, target, [direction], mat_vec(chest, (1.0, 0.0, 0.0)), bend))
            continue
        contact = add(add((girdle[0], lift, girdle[2]), scale(normal, sx * -0.15)), scale(fwd, z))
        direction = mat_vec(yaw, pitched(rest_dir, heel))
        reach = max(reach, place_limb(rig, wp, wr, local, names, contact, [direction], normal, bend))
    return (0.0, q["height"], 0.0), local, reach


def hamster_gait_pose(phase, scurry):
    """Walk: lateral sequence, duty 0.68. Scurry: diagonal pairs, duty 0.55 (a foot always down)."""
    two_pi = 2.0 * math.pi
    if scurry:
        duty, stride, swing, h0, offsets = 0.55, 2.0, 0.6, 1.9, (0.0, 0.5, 0.5, 0.0)
    else:
        duty, stride, swing, h0, offsets = 0.68, 1.3, 0.45, 2.1, (0.0, 0.5, 0.25, 0.75)
    feet = []
    for i, off in enumerate(offsets):
        q = (phase + off) % 1.0
        centre = 0.35 if i < 2 else 0.2
        if q < duty:
            s = q / duty
            feet.append((centre + stride * (0.5 - s), 0.0, 35.0 * smoothstep((s - 0.7) / 0.3)))
        else:
            s = (q - duty) / (1.0 - duty)
            feet.append((centre + stride * (smoothstep((s - 0.1) / 0.8) - 0.5), swing * math.sin(math.pi * s) ** 2,
                         lerp(35.0, -10.0, smoothstep(s)) + 25.0 * math.sin(math.pi * s)))
    bob = math.cos(2.0 * two_pi * phase)
    return dict(height=h0 + (0.06 if scurry else 0.04) * bob, pitch=(-4.0 if scurry else 0.0) + 1.5 * bob,
                spine_yaw=5.0 * math.sin(two_pi * phase), roll=3.0 * math.sin(two_pi * phase + 0.5),
                spine_pitch=(6.0 if scurry else 0.0) - 4.0 * bob, neck_pitch=(4.0 if scurry else 0.0) + 3.0 * bob,
                head_yaw=-4.0 * math.sin(two_pi * phase), tail_yaw=10.0 * math.sin(two_pi * phase - 1.0),
                tail_pitch=-10.0, feet=tuple(feet))


def hamster_poses():
    poses = [dict()]
    poses += [hamster_gait_pose(k / 12.0, False) for k in range(12)]
    poses += [hamster_gait_pose(0.04 + k / 10.0, True) for k in range(10)]
    for k in range(6):  # sitting up on the haunches, paws at the mouth or the chest
        up = (55.0, 62.0, 70.0, 75.0, 66.0, 80.0)[k]
        poses.append(dict(height=1.2 + 0.6 * up / 80.0, pitch=up, spine_pitch=-12.0, neck_pitch=up * 0.6,
                          head_pitch=6.0 + 3.0 * k, head_yaw=(-25.0, 0.0, 15.0, 30.0, -10.0, 5.0)[k],
                          tail_pitch=up * 0.9,
                          feet=((0.9, 0.0, 0.0), (0.9, 0.0, 0.0), (0, 0, 0), (0, 0, 0)),
                          hands=((0.35, -1.1, 1.7, -60.0), (0.45, -1.4, 1.4, -40.0), (0.3, -1.0, 1.8, -70.0),
                                 (0.55, -1.5, 1.2, -30.0), (0.35, -1.1, 1.75, -65.0), (0.6, -1.7, 1.0, -10.0))[k]))
    for k in range(6):  # sniffing: head up, down and to the sides, body stretched or bunched
        poses.append(dict(height=2.15 + (0.0, -0.1, 0.0, 0.0, -0.15, 0.0)[k],
                          pitch=(0.0, -5.0, 0.0, 0.0, -6.0, 0.0)[k],
                          neck_pitch=(-25.0, 12.0, -35.0, -5.0, 16.0, -15.0)[k],
                          head_pitch=(-10.0, 15.0, -15.0, 0.0, 10.0, -5.0)[k],
                          neck_yaw=(0.0, 10.0, -20.0, 30.0, -10.0, -30.0)[k],
                          head_yaw=(5.0, 5.0, -15.0, 25.0, -10.0, -25.0)[k], head_roll=(0, 0, 8.0, -6.0, 0, 6.0)[k],
                          spine_yaw=(0.0, 4.0, -10.0, 12.0, -4.0, -12.0)[k],
                          feet=((0.3, 0.0, 0.0), (0.45, 0.0, 0.0), (0.25 + 0.05 * k, 0.0, 0.0), (0.1, 0.0, 0.0))))
    for k in range(3):  # grooming crouch: body bunched, head down to the paws
        poses.append(dict(height=1.9, pitch=10.0 + 8.0 * k, spine_pitch=15.0, neck_pitch=35.0, head_pitch=20.0,
                          head_yaw=(-15.0, 0.0, 15.0)[k], tail_pitch=10.0 + 8.0 * k,
                          feet=((0.6, 0.0, 0.0), (0.6, 0.0, 0.0), (0, 0, 0), (0, 0, 0)),
                          hands=((0.35, -1.4, 1.5, -30.0), (0.3, -1.3, 1.7, -40.0), (0.35, -1.5, 1.4, -20.0))[k]))
    for k in range(2):  # a long stretch, and a look back over the shoulder
        if k == 0:
            poses.append(dict(height=2.0, pitch=-4.0, spine_pitch=-10.0, neck_pitch=-10.0,
                              feet=((-0.4, 0.0, 0.0), (-0.4, 0.0, 0.0), (1.1, 0.0, 0.0), (1.1, 0.0, 0.0))))
        else:
            poses.append(dict(spine_yaw=30.0, neck_yaw=35.0, head_yaw=40.0, roll=4.0, tail_yaw=-20.0,
                              feet=((0.5, 0.0, 0.0), (0.2, 0.0, 0.0), (0.0, 0.0, 0.0), (0.4, 0.0, 0.0))))
    return poses


def make_pose_set(rig, pose_fn, poses):
    frames, worst = [], 0.0
    for q in poses:
        root_pos, local, reach = pose_fn(rig, q)
        frames.append((root_pos, local))
        worst = max(worst, reach)
    return frames, worst

# ----------------------------------------------------------------------------------------
# --check: an independent reader (tokens, channel lists, per-axis Euler composition) and
# forward kinematics over the written text, with assertions on what a user would notice.
# ----------------------------------------------------------------------------------------


class ParsedBvh:
    def __init__(self, path):
        with open(path, "rb") as f:
            raw = f.read()
        if b"\r" in raw:
            raise AssertionError(path + ": expected LF line endings, found CR")
        tokens = raw.decode("ascii").split()
        self.names, self.parents, self.offsets, self.channels, self.end = [], [], [], [], []
        i = 0
        stack = []
        assert tokens[0] == "HIERARCHY", path + ": no HIERARCHY"
        i = 1
        while tokens[i] != "MOTION":
            tok = tokens[i]
            if tok in ("ROOT", "JOINT"):
                self.names.append(tokens[i + 1])
                self.parents.append(stack[-1] if stack else -1)
                self.end.append(False)
                i += 2
            elif tok == "End":
                assert tokens[i + 1] == "Site"
                self.names.append(self.names[stack[-1]] + "_End")
                self.parents.append(stack[-1])
                self.end.append(True)
                i += 2
            elif tok == "{":
                stack.append(len(self.names) - 1)
                self.channels.append([])
                i += 1
            elif tok == "}":
                stack.pop()
                i += 1
            elif tok == "OFFSET":
                self.offsets.append(tuple(float(v) for v in tokens[i + 1:i + 4]))
                i += 4
            elif tok == "CHANNELS":
                n = int(tokens[i + 1])
                self.channels[stack[-1]] = tokens[i + 2:i + 2 + n]
                i += 2 + n
            else:
                raise AssertionError("%s: unexpected token %r" % (path, tok))
        assert not stack, path + ": unbalanced braces"
        assert tokens[i + 1] == "Frames:" and tokens[i + 3] == "Frame" and tokens[i + 4] == "Time:"
        self.frame_count = int(tokens[i + 2])
        self.frame_time = float(tokens[i + 5])
        values = [float(v) for v in tokens[i + 6:]]
        per_frame = sum(len(c) for c in self.channels)
        assert len(values) == per_frame * self.frame_count, path + ": value count"
        for v in values:
            assert math.isfinite(v), path + ": non-finite value"
        self.frames = [values[f * per_frame:(f + 1) * per_frame] for f in range(self.frame_count)]

    def world_positions(self, frame):
        return self.world_transforms(frame)[0]

    def world_transforms(self, frame):
        values = self.frames[frame]
        k = 0
        pos, rot = [], []
        axes = {"X": rot_x, "Y": rot_y, "Z": rot_z}
        for j in range(len(self.names)):
            r = IDENTITY
            t = self.offsets[j]
            for ch in self.channels[j]:
                v = values[k]
                k += 1
                if ch.endswith("position"):
                    t = tuple(v if "XYZ"[a] == ch[0] else t[a] for a in range(3))
                else:
                    r = mat_mul(r, axes[ch[0]](math.radians(v)))
            p = self.parents[j]
            if p < 0:
                pos.append(t)
                rot.append(r)
            else:
                pos.append(add(pos[p], mat_vec(rot[p], t)))
                rot.append(mat_mul(rot[p], r))
        return pos, rot

    def chains(self):
        """Chains as in docs/method.md §3: from each child of the root and of every branching joint down to a
        leaf or the next branching joint; returned as (start, member names)."""
        kids = [[c for c, p in enumerate(self.parents) if p == j] for j in range(len(self.names))]
        out = []
        for j in range(len(self.names)):
            if j == 0 or len(kids[j]) > 1:
                for c in kids[j]:
                    members = [c]
                    while len(kids[members[-1]]) == 1:
                        members.append(kids[members[-1]][0])
                    out.append((self.names[j], [self.names[m] for m in members]))
        return out

    def chain_length(self, j):
        """Bone lengths from the root down to joint j, not counting j's own offset (docs/method.md §2)."""
        total = 0.0
        p = self.parents[j]
        while p > 0:
            total += length(self.offsets[p])
            p = self.parents[p]
        return total


class Checker:
    def __init__(self):
        self.failures = 0

    def expect(self, ok, what):
        print(("  ok    " if ok else "  FAIL  ") + what)
        if not ok:
            self.failures += 1


DOG_TOPOLOGY = [  # (joint, parent) in file order, End Sites as <parent>_End
    ("Hips", None), ("Spine", "Hips"), ("Spine1", "Spine"), ("Neck", "Spine1"), ("Head", "Neck"),
    ("Head_End", "Head"), ("LeftShoulder", "Spine1"), ("LeftArm", "LeftShoulder"),
    ("LeftForeArm", "LeftArm"), ("LeftHand", "LeftForeArm"), ("LeftHand_End", "LeftHand"),
    ("RightShoulder", "Spine1"), ("RightArm", "RightShoulder"), ("RightForeArm", "RightArm"),
    ("RightHand", "RightForeArm"), ("RightHand_End", "RightHand"), ("LeftUpLeg", "Hips"),
    ("LeftLeg", "LeftUpLeg"), ("LeftFoot", "LeftLeg"), ("LeftFoot_End", "LeftFoot"),
    ("RightUpLeg", "Hips"), ("RightLeg", "RightUpLeg"), ("RightFoot", "RightLeg"),
    ("RightFoot_End", "RightFoot"), ("Tail", "Hips"), ("Tail1", "Tail"), ("Tail1_End", "Tail1"),
]


def topology(b):
    return [(n, None if p < 0 else b.names[p]) for n, p in zip(b.names, b.parents)]


def contact_labels(positions, feet, height):
    """docs/method.md §5 at 30 fps: a foot is in contact when it moved less than 0.003 H."""
    labels = []
    for f in range(len(positions)):
        row = []
        for k in feet:
            if f == 0:
                row.append(False)
            else:
                row.append(length(sub(positions[f][k], positions[f - 1][k])) / height < 0.003)
        labels.append(row)
    return labels


def check_dog(c, path, gait_segments):
    b = ParsedBvh(path)
    name = os.path.basename(path)
    c.expect(topology(b) == DOG_TOPOLOGY, name + ": MANN dog topology (21 joints + 6 End Sites, same order)")
    c.expect(sum(1 for e in b.end if not e) == 21, name + ": 21 joints")
    c.expect(b.channels[0][:3] == ["Xposition", "Yposition", "Zposition"] and
             all(ch[-3:] == ["Zrotation", "Xrotation", "Yrotation"] for ch in b.channels if ch),
             name + ": root 6 channels, Zrotation Xrotation Yrotation everywhere")
    mann = os.path.join(HERE, "..", "..", "shared", "data", "dog", "pan_dog_std.bvh")
    if os.path.exists(mann):
        with open(mann, "rb") as f:
            text = f.read().replace(b"\r\n", b"\n")
        tmp = "/tmp/_p2m_mann_check.bvh"
        with open(tmp, "wb") as f:
            f.write(text)
        c.expect(topology(ParsedBvh(tmp)) == topology(b), name + ": topology equals the MANN dog file's")
    c.expect(abs(b.frame_time - 1.0 / 30.0) < 1e-6, name + ": 30 fps")
    positions = [b.world_positions(f) for f in range(b.frame_count)]
    feet = [b.names.index(n) for n in ("LeftFoot_End", "RightFoot_End", "LeftHand_End", "RightHand_End")]
    height = b.chain_length(feet[0]) + b.chain_length(b.names.index("Head_End"))
    lowest = min(p[1] for frame in positions for p in frame)
    c.expect(lowest > -0.5, name + ": nothing below the ground (lowest %.2f cm)" % lowest)
    rest = positions[0]
    c.expect(all(abs(rest[k][1]) < 0.05 for k in feet), name + ": first frame stands on all four paws")
    withers = rest[b.names.index("LeftShoulder")][1]
    c.expect(48.0 < withers < 60.0, name + ": shoulder blade top at %.1f cm" % withers)
    # Planted paws: a paw near the ground (y < 0.5 cm) in two consecutive frames slides less
    # than 0.5 cm along the ground; a paw on it (y < 0.05 cm) does not slide at all.
    worst_low = worst_on = 0.0
    planted = 0
    for f in range(1, b.frame_count):
        for k in feet:
            a, p = positions[f][k], positions[f - 1][k]
            if a[1] < 0.5 and p[1] < 0.5:
                worst_low = max(worst_low, math.hypot(a[0] - p[0], a[2] - p[2]))
            if a[1] < 0.05 and p[1] < 0.05:
                worst_on = max(worst_on, math.hypot(a[0] - p[0], a[2] - p[2]))
                planted += 1
    c.expect(worst_low < 0.5, name + ": paws near the ground slide < 0.5 cm/frame (worst %.3f)" % worst_low)
    c.expect(worst_on < 0.02 and planted > b.frame_count,
             name + ": planted paws stay put (worst %.4f cm/frame over %d paw-frames)" % (worst_on, planted))
    labels = contact_labels(positions, feet, height)
    misplaced = sum(1 for f in range(b.frame_count) for i, k in enumerate(feet)
                    if labels[f][i] and positions[f][k][1] > 1.0)
    c.expect(misplaced == 0, name + ": every detected contact is on the ground (%d off)" % misplaced)
    root_path = sum(length(sub((positions[f][0][0], 0, positions[f][0][2]),
                               (positions[f - 1][0][0], 0, positions[f - 1][0][2])))
                    for f in range(1, b.frame_count))
    print("    H = %.1f cm, root travels %.0f cm" % (height, root_path))
    for gait, (t0, t1) in gait_segments.items():
        rows = labels[int(t0 * 30):int(t1 * 30)]
        n = len(rows)
        duty = [sum(r[i] for r in rows) / n for i in range(4)]
        airborne = sum(1 for r in rows if not any(r)) / n
        diagonal = sum(1 for r in rows if r[0] == r[3] and r[1] == r[2]) / n
        print("    %-6s duty LH %.2f RH %.2f LF %.2f RF %.2f, airborne %.2f, diagonal pairs agree %.2f" %
              (gait, duty[0], duty[1], duty[2], duty[3], airborne, diagonal))
        # Footfall sequence: which paw touches down after which (LH 0, RH 1, LF 2, RF 3).
        downs = sorted((f, i) for f in range(1, n) for i in range(4) if rows[f][i] and not rows[f - 1][i])
        successor = {"walk": {0: 2, 2: 1, 1: 3, 3: 0}, "gallop": {0: 1, 1: 3, 3: 2, 2: 0}}.get(gait)
        if successor:
            pairs = list(zip(downs, downs[1:]))
            right = sum(1 for (_, a), (_, b) in pairs if successor[a] == b) / max(1, len(pairs))
            sequence = "LH LF RH RF" if gait == "walk" else "LH RH RF LF"
            c.expect(right > 0.9, name + ": %s footfalls in order %s (%.0f%% of %d)" %
                     (gait, sequence, 100 * right, len(pairs)))
        if gait == "walk":
            c.expect(all(0.5 < d < 0.8 for d in duty) and airborne == 0.0, name + ": walk duty 0.5-0.8, never airborne")
        if gait == "trot":
            c.expect(all(0.3 < d < 0.55 for d in duty) and diagonal > 0.8, name + ": trot in diagonal pairs")
        if gait == "gallop":
            c.expect(all(0.15 < d < 0.4 for d in duty) and airborne > 0.08, name + ": gallop with suspension")
    return positions


def check_pose_set(c, path, expect_joints, height_joint, height_range, length_range, feet_names, dog_chains):
    b = ParsedBvh(path)
    name = os.path.basename(path)
    c.expect(sum(1 for e in b.end if not e) == expect_joints, name + ": %d joints" % expect_joints)
    c.expect(abs(b.frame_time - 1.0 / 30.0) < 1e-6 and 30 <= b.frame_count <= 60,
             name + ": %d poses" % b.frame_count)
    chains = b.chains()
    c.expect(len(chains) == len(dog_chains), name + ": %d chains like the dog (%d)" % (len(chains), len(dog_chains)))
    starts = sorted(set(s for s, _ in chains))
    dog_starts = sorted(set(s for s, _ in dog_chains))
    c.expect(len(starts) == len(dog_starts), name + ": branching at %s (dog: %s)" % (starts, dog_starts))
    positions = [b.world_positions(f) for f in range(b.frame_count)]
    rest = positions[0]
    feet = [b.names.index(n) for n in feet_names]
    hip = rest[b.names.index(height_joint)][1]
    c.expect(height_range[0] <= hip <= height_range[1], name + ": %s at %.1f cm in the first pose" % (height_joint, hip))
    zs = [p[2] for p in rest]
    c.expect(length_range[0] <= max(zs) - min(zs) <= length_range[1], name + ": length %.1f cm" % (max(zs) - min(zs)))
    c.expect(all(abs(rest[k][1]) < 0.05 * hip for k in feet), name + ": first pose stands on its feet")
    lowest = min(p[1] for frame in positions for p in frame)
    c.expect(lowest > -0.01 * hip, name + ": nothing below the ground (lowest %.2f)" % lowest)
    grounded = sum(1 for frame in positions if min(frame[k][1] for k in feet) < 0.01 * hip)
    c.expect(grounded == b.frame_count, name + ": a foot on the ground in %d/%d poses" % (grounded, b.frame_count))
    return positions


def run_checks():
    c = Checker()
    print("dog_gaits.bvh")
    check_dog(c, os.path.join(HERE, "dog_gaits.bvh"),
              {"walk": (2.5, 7.0), "trot": (9.0, 13.0), "gallop": (15.0, 20.0)})
    print("dog_walk_short.bvh")
    check_dog(c, os.path.join(HERE, "dog_walk_short.bvh"), {"walk": (2.0, 4.0)})
    dog_chains = ParsedBvh(os.path.join(HERE, "dog_walk_short.bvh")).chains()
    for name, joints, hj, hr, lr, feet in POSE_SETS_TO_CHECK:
        path = os.path.join(HERE, name)
        if os.path.exists(path):
            print(name)
            check_pose_set(c, path, joints, hj, hr, lr, feet, dog_chains)
        else:
            c.expect(False, name + " exists")
    print("%d failure(s)" % c.failures)
    return c.failures == 0


POSE_SETS_TO_CHECK = [
    ("trex_poses.bvh", 26, "Hips", (270.0, 340.0), (1000.0, 1350.0), ("LeftToe_End", "RightToe_End")),
    ("hamster_poses.bvh", 18, "Hips", (1.5, 4.0), (8.0, 13.0),
     ("LeftFoot_End", "RightFoot_End", "LeftHand_End", "RightHand_End")),
]


# ----------------------------------------------------------------------------------------
# --render: side-view stick figures with a minimal PNG writer (zlib + struct).
# ----------------------------------------------------------------------------------------


def write_png(path, width, height, pixels):
    rows = b"".join(b"\x00" + bytes(pixels[y * width * 3:(y + 1) * width * 3]) for y in range(height))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


class Canvas:
    def __init__(self, width, height):
        self.w, self.h = width, height
        self.px = bytearray([255] * (width * height * 3))

    def dot(self, x, y, color, r=1):
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                xi, yi = int(x) + dx, int(y) + dy
                if 0 <= xi < self.w and 0 <= yi < self.h:
                    i = (yi * self.w + xi) * 3
                    self.px[i:i + 3] = bytes(color)

    def line(self, x0, y0, x1, y1, color, r=1):
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
        for i in range(n + 1):
            t = i / n
            self.dot(lerp(x0, x1, t), lerp(y0, y1, t), color, r)


def render_frames(path, bvh_path, frames, columns, cell, view="side"):
    b = ParsedBvh(bvh_path)
    rows = (len(frames) + columns - 1) // columns
    cv = Canvas(columns * cell, rows * cell)
    rest = b.world_positions(0)
    extent = max(max(p[2] for p in rest) - min(p[2] for p in rest), max(p[1] for p in rest)) * 1.25
    px_per_unit = cell / extent
    for n, f in enumerate(frames):
        pos, rot = b.world_transforms(f)
        # Express the frame in the root's heading frame so the figure is seen from its side.
        root = pos[0]
        heading = math.atan2(rot[0][0][2], rot[0][2][2])
        ox, oy = (n % columns) * cell, (n // columns) * cell
        ground = oy + cell * 0.85
        cv.line(ox + 2, ground, ox + cell - 2, ground, (180, 180, 180), 0)

        def project(p):
            d = sub(p, (root[0], 0.0, root[2]))
            if view == "side":
                a = d[2] * math.cos(heading) + d[0] * math.sin(heading)
                return (ox + cell * 0.5 + a * px_per_unit, ground - d[1] * px_per_unit)
            lat = d[0] * math.cos(heading) - d[2] * math.sin(heading)
            return (ox + cell * 0.5 + lat * px_per_unit, ground - d[1] * px_per_unit)

        for j, p in enumerate(b.parents):
            if p < 0:
                continue
            name = b.names[j]
            color = (40, 90, 220) if "Left" in name else (220, 50, 40) if "Right" in name else (20, 20, 20)
            x0, y0 = project(pos[p])
            x1, y1 = project(pos[j])
            cv.line(x0, y0, x1, y1, color, 1)
        for j in range(len(b.names)):
            x, y = project(pos[j])
            cv.dot(x, y, (0, 150, 0), 1)
    write_png(path, cv.w, cv.h, cv.px)


def render_all(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    dog = os.path.join(HERE, "dog_gaits.bvh")
    for gait, start in (("walk", 120), ("trot", 330), ("gallop", 500)):
        render_frames(os.path.join(out_dir, "dog_%s.png" % gait), dog, list(range(start, start + 16, 2)), 4, 240)
    render_frames(os.path.join(out_dir, "dog_front.png"), dog, [0, 150, 340, 520], 4, 240, view="front")
    for name in ("trex_poses", "hamster_poses"):
        path = os.path.join(HERE, name + ".bvh")
        if os.path.exists(path):
            n = ParsedBvh(path).frame_count
            render_frames(os.path.join(out_dir, name + ".png"), path, list(range(n)), 8, 200)
            render_frames(os.path.join(out_dir, name + "_zoom.png"), path, list(range(0, n, 3)), 5, 320)
    print("wrote PNGs to " + out_dir)


DOG_GAITS_KEYS = [(0.0, 0.0), (7.0, 0.0), (8.5, 1.0), (13.0, 1.0), (14.5, 2.0), (20.0, 2.0)]
DOG_WALK_KEYS = [(0.0, 0.0), (4.0, 0.0)]


def main(argv):
    if "--check" in argv:
        return 0 if run_checks() else 1
    if "--render" in argv:
        render_all(argv[argv.index("--render") + 1])
        return 0
    for name, keys, duration in (("dog_gaits.bvh", DOG_GAITS_KEYS, 20.0),
                                 ("dog_walk_short.bvh", DOG_WALK_KEYS, 4.0)):
        rig, frames, stats = make_dog_clip(keys, duration)
        if stats.get("max_stance_reach", 0.0) > 0.99:
            raise SystemExit("%s: a stance leg cannot reach its paw (reach %.3f)" % (name, stats["max_stance_reach"]))
        write_bvh(os.path.join(HERE, name), rig, frames)
        print("%s: %d frames, max stance reach %.3f" % (name, len(frames), stats.get("max_stance_reach", 0)))
    for name, rig, fn, poses in (("trex_poses.bvh", trex_rig(), trex_pose, trex_poses()),
                                 ("hamster_poses.bvh", hamster_rig(), hamster_pose, hamster_poses())):
        frames, reach = make_pose_set(rig, fn, poses)
        if reach > 0.99:
            raise SystemExit("%s: a limb cannot reach its target (reach %.3f)" % (name, reach))
        write_bvh(os.path.join(HERE, name), rig, frames, unwrap=False)
        print("%s: %d poses, max limb reach %.3f" % (name, len(frames), reach))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
