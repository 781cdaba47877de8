#!/usr/bin/env python3
"""Foot metrics of a written retarget, measured independently of p2m: its own BVH reader and forward
kinematics (plain Python), the contact detector of docs/method.md §5 and the metrics of §8.

    measure_feet.py --source DOG.bvh --target OUT.bvh --poses POSES.bvh... \
        --feet SRC_FOOT=TGT_FOOT ... --source-head NAME --target-head NAME [--fps 30] [--json]

The source is sampled at the target's frame rate (frame k at time k / fps), as the model sees it. The
target's ground is where its own poses put its feet: the median over pose frames of the lowest foot. Each
foot is measured from its own planted height: the ground plus its sole, the lower quartile over pose frames
of its height above that frame's lowest foot (the Fox's wrists stand 0.05 H above its hind paws).
H = chain length (sum of bone offsets) from the first branching joint to the first mapped foot plus
to the head. Prints planted-foot height, penetration (of the feet against the ground; body_penetration: that, or
any other joint not below a foot against the floor, the ground lowered by how far the poses put their lowest joint
under their lowest foot), source contact share, foot slide (x the source's own), contact consistency and
jitter. Where a planted foot slides: `slide_by_stance_position` (the slide on source contact frames by how many
frames the frame is from the nearer end of its contact run: 0, 1, 2, 3-4, 5-7, 8+) and `slide_root_cancelled`
(the slide left once a horizontal move of the whole body cancels, frame by frame, the mean move of the feet
planted then: what a root that follows the planted feet could remove; the rest is the feet moving against
each other)."""
import argparse
import json
import math
import sys


def parse_bvh(path):
    words = open(path).read().split()
    names, parents, offsets, channels = [], [], [], []
    stack, i, pending = [], 0, None
    while words[i] != "MOTION":
        w = words[i]
        if w in ("ROOT", "JOINT"):
            pending = words[i + 1]
            i += 2
        elif w == "End":  # End Site: a leaf joint named after its parent
            pending = names[stack[-1]] + "_End"
            i += 2
        elif w == "{":
            names.append(pending)
            parents.append(stack[-1] if stack else -1)
            offsets.append((0.0, 0.0, 0.0))
            channels.append([])
            stack.append(len(names) - 1)
            i += 1
        elif w == "}":
            stack.pop()
            i += 1
        elif w == "OFFSET":
            offsets[stack[-1]] = tuple(float(x) for x in words[i + 1:i + 4])
            i += 4
        elif w == "CHANNELS":
            n = int(words[i + 1])
            channels[stack[-1]] = words[i + 2:i + 2 + n]
            i += 2 + n
        else:
            i += 1
    assert words[i + 1] == "Frames:"
    frames = int(words[i + 2])
    assert words[i + 3] == "Frame" and words[i + 4] == "Time:"
    frame_time = float(words[i + 5])
    values = [float(x) for x in words[i + 6:]]
    width = sum(len(c) for c in channels)
    assert len(values) == frames * width, (path, len(values), frames * width)
    return {"names": names, "parents": parents, "offsets": offsets, "channels": channels,
            "frames": frames, "frame_time": frame_time, "width": width, "values": values}


def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def mat_vec(a, v):
    return tuple(sum(a[r][k] * v[k] for k in range(3)) for r in range(3))


def axis_matrix(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == "X":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "Y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def world_positions(b, frame):
    """All joints' world positions at a frame: rotations multiply in the order their channels are listed."""
    row = b["values"][frame * b["width"]:(frame + 1) * b["width"]]
    k, pos, rot = 0, [], []
    for j, chans in enumerate(b["channels"]):
        t = list(b["offsets"][j])
        r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        for c in chans:
            v = row[k]
            k += 1
            if c.endswith("position"):
                t["XYZ".index(c[0])] = v
            else:
                r = mat_mul(r, axis_matrix(c[0], v))
        p = b["parents"][j]
        if p < 0:
            pos.append(tuple(t))
            rot.append(r)
        else:
            d = mat_vec(rot[p], t)
            pos.append(tuple(pos[p][i] + d[i] for i in range(3)))
            rot.append(mat_mul(rot[p], r))
    return pos


def index(b, name):
    if name not in b["names"]:
        sys.exit(f"measure_feet.py: no joint '{name}' in the file; it has {', '.join(b['names'])}")
    return b["names"].index(name)


def chain_length(b, joint):
    """Bone lengths from the first branching joint (the reduced root) down to `joint`."""
    children = [0] * len(b["names"])
    for p in b["parents"]:
        if p >= 0:
            children[p] += 1
    top = 0
    while children[top] == 1:
        top = b["parents"].index(top)
    total, j = 0.0, joint
    while j != top and j >= 0:
        total += math.sqrt(sum(x * x for x in b["offsets"][j]))
        j = b["parents"][j]
    return total


def dist(a, b):
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))


def hdist(a, b, up):
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3) if i != up))


def labels(track, height, eps):
    """docs/method.md §5: 1 when the foot moved less than eps * H since the previous frame (frame 0: 0)."""
    return [0] + [1 if dist(track[t], track[t - 1]) / height < eps else 0 for t in range(1, len(track))]


def not_below(b, feet):
    """Every joint but those hanging below a foot (toes under a foot joint where they branch)."""
    below = set()
    for j, p in enumerate(b["parents"]):
        if p >= 0 and (p in below or p in feet):
            below.add(j)
    return [j for j in range(len(b["names"])) if j not in below]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--target", required=True)
    ap.add_argument("--poses", nargs="+", required=True)
    ap.add_argument("--feet", nargs="+", required=True, help="SRC=TGT pairs of foot joint names")
    ap.add_argument("--source-head", required=True)
    ap.add_argument("--target-head", required=True)
    ap.add_argument("--up", type=int, default=1)
    ap.add_argument("--epsilon", type=float, default=0.003)
    ap.add_argument("--hips", help="a body joint of the target: report its median height over the ground (/ H)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    up = a.up
    src, tgt = parse_bvh(a.source), parse_bvh(a.target)
    pairs = [p.split("=") for p in a.feet]
    sf = [index(src, s) for s, _ in pairs]
    tf = [index(tgt, t) for _, t in pairs]
    hs = chain_length(src, sf[0]) + chain_length(src, index(src, a.source_head))
    ht = chain_length(tgt, tf[0]) + chain_length(tgt, index(tgt, a.target_head))
    # Ground from the target's own poses.
    # The floor: the ground lowered by how far the poses put their lowest joint (toes below a foot aside)
    # under their lowest foot, median over pose frames.
    lowest, under_feet, above_lowest = [], [], [[] for _ in pairs]
    for path in a.poses:
        pb = parse_bvh(path)
        pf = [index(pb, t) for _, t in pairs]
        pbody = not_below(pb, pf)
        for f in range(pb["frames"]):
            p = world_positions(pb, f)
            lowest.append(min(p[j][up] for j in pf))
            under_feet.append(min(0.0, min(p[j][up] for j in pbody) - lowest[-1]))
            for k, j in enumerate(pf):
                above_lowest[k].append(p[j][up] - lowest[-1])
    lowest.sort()
    under_feet.sort()
    ground = lowest[len(lowest) // 2]
    floor = ground + under_feet[len(under_feet) // 2]
    soles = [sorted(v)[len(v) // 4] for v in above_lowest]
    foot_ground = [ground + s for s in soles]
    frames = tgt["frames"]
    step = tgt["frame_time"] / src["frame_time"]
    src_frames = [min(src["frames"] - 1, int(round(k * step))) for k in range(frames)]
    tpos = [world_positions(tgt, f) for f in range(frames)]
    spos = [world_positions(src, f) for f in src_frames]
    n = len(pairs)
    sl = [labels([spos[t][sf[k]] for t in range(frames)], hs, a.epsilon) for k in range(n)]
    tl = [labels([tpos[t][tf[k]] for t in range(frames)], ht, a.epsilon) for k in range(n)]
    contact = sum(sum(x) for x in sl)
    height_sum = slide_t = slide_s = 0.0
    for k in range(n):
        for t in range(frames):
            if sl[k][t]:
                height_sum += abs(tpos[t][tf[k]][up] - foot_ground[k]) / ht
                slide_t += hdist(tpos[t][tf[k]], tpos[t - 1][tf[k]], up) / ht
                slide_s += hdist(spos[t][sf[k]], spos[t - 1][sf[k]], up) / hs
    # Runs of source contact per foot; each contact frame's distance to the nearer end of its run.
    bins = [(0, 1), (1, 2), (2, 3), (3, 5), (5, 8), (8, 1 << 30)]
    by_bin = [[0.0, 0] for _ in bins]
    for k in range(n):
        t = 0
        while t < frames:
            if not sl[k][t]:
                t += 1
                continue
            end = t
            while end < frames and sl[k][end]:
                end += 1
            for q in range(max(t, 1), end):
                e = min(q - t, end - 1 - q)
                b = next(i for i, (lo, hi) in enumerate(bins) if lo <= e < hi)
                by_bin[b][0] += hdist(tpos[q][tf[k]], tpos[q - 1][tf[k]], up) / ht
                by_bin[b][1] += 1
            t = end
    cancelled, cancelled_count = 0.0, 0
    for t in range(1, frames):
        planted = [k for k in range(n) if sl[k][t]]
        if not planted:
            continue
        moves = [[tpos[t][tf[k]][i] - tpos[t - 1][tf[k]][i] for i in range(3)] for k in planted]
        mean = [sum(m[i] for m in moves) / len(moves) for i in range(3)]
        for m in moves:
            cancelled += math.sqrt(sum((m[i] - mean[i]) ** 2 for i in range(3) if i != up)) / ht
            cancelled_count += 1

    def feet_under(t):
        return any(tpos[t][tf[k]][up] < foot_ground[k] - 0.02 * ht for k in range(len(tf)))
    under = sum(1 for t in range(frames) if feet_under(t))
    body = not_below(tgt, tf)
    any_under = sum(1 for t in range(frames) if min(tpos[t][j][up] for j in body) < floor - 0.02 * ht or feet_under(t))
    agree = sum(1 for k in range(n) for t in range(frames) if sl[k][t] == tl[k][t])
    jit, count = 0.0, 0
    joints = len(tgt["names"])
    for t in range(frames - 3):
        for j in range(joints):
            d = [tpos[t + 3][j][i] - 3 * tpos[t + 2][j][i] + 3 * tpos[t + 1][j][i] - tpos[t][j][i] for i in range(3)]
            jit += math.sqrt(sum(x * x for x in d)) / ht
            count += 1
    out = {
        "target": a.target, "frames": frames, "H_target": ht, "H_source": hs, "ground": ground, "floor": floor, "soles": soles,
        "source_contact": contact / (n * frames),
        "contact_height": height_sum / max(1, contact),
        "penetration": under / frames,
        "body_penetration": any_under / frames,
        "foot_slide": 100 * slide_t / max(1, contact),
        "source_foot_slide": 100 * slide_s / max(1, contact),
        "slide_ratio": slide_t / slide_s if slide_s > 0 else float("inf"),
        "contact_consistency": agree / (n * frames),
        "jitter": 100 * jit / max(1, count),
        "slide_by_stance_position": {f"{lo}" + ("+" if hi > 1000 else "" if hi == lo + 1 else f"-{hi - 1}"):
                                     100 * v / max(1, c) for (lo, hi), (v, c) in zip(bins, by_bin)},
        "slide_root_cancelled": 100 * cancelled / max(1, cancelled_count),
    }
    if a.hips:
        j = index(tgt, a.hips)
        heights = sorted((tpos[t][j][up] - ground) / ht for t in range(frames))
        out["hips_height"] = heights[len(heights) // 2]
    if a.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            if isinstance(v, dict):
                v = "  ".join(f"{b}: {x:.4f}" for b, x in v.items())
            print(f"{k:20s} {v:.4f}" if isinstance(v, float) else f"{k:20s} {v}")


if __name__ == "__main__":
    main()
