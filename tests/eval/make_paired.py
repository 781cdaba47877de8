#!/usr/bin/env python3
"""Builds the paired ground-truth benchmark of issue 14 from the real data in ../shared/data (deterministic).

  tests/eval/make_paired.py OUT_DIR [--data DIR]

Two pairs, each the same motion on two skeletons (and the dog pair a second time, "dog-temporal", held out in time
instead of by clip; PAIRS says why):
  dog    the MANN dog onto "wolf": legs 1.3x, spine 1.1x (shorter for its legs), neck and head 0.85x, a spine
         joint split in two (a joint with no source counterpart), no tail, renamed joints, rotation order ZYX (MANN: ZXY), and a rest pose
         that is the standing reference dog (pan_dog_std.bvh, in the root's frame) instead of MANN's
         all-bones-along-x rest.
  human  LaFAN1 onto a Mixamo-like skeleton: `mixamorig:` names, legs 1.12x, spine 0.92x, arms 0.95x, head and
         toe End Sites of their own length, rotation order XYZ (LaFAN1: ZYX), a T-pose rest (pan_hum_std.bvh).

Ground truth, by the convention of the paper's Mixamo data: every target joint keeps the local rotation of the
source joint(s) it comes from, with the rest-pose difference composed in, and the root path scales by the leg
ratio. With the target's rest frame of joint t being C_t = W_ref(last source joint of t)^-1 W_ref(root) (W_ref:
the reference pose's world rotation; C_root = I, the root keeps the source root's frame), the target's local
rotation is
    R'_t = C_parent^-1 (R_g0 R_g1 ...) C_t        (g0, g1: the source joints merged into t, in chain order)
so that its world rotation is W'_t = W_g C_t and each target bone points where its source bone points, at the
target's length. Root translation: leg_ratio * the source's.

Written into OUT_DIR/<pair>/:
  target_poses.bvh   the target's training input: every 4th frame of the TRAINING clips' ground truth, shuffled
                     (seeded), horizontal root position zeroed (a pose set, not a motion)
  train/*.bvh        training source clips written here (a clip cut from a longer one); pair.json lists all
  eval_src/*.bvh     held-out source clips at 30 fps (never trained on), eval_gt/*.bvh their ground truth
  pair.json          clips, the joint map target -> source joints, foot map, leg ratio
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bvh  # noqa: E402
import walk_spans  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

# Target joints in file order: (name, parent, source joints merged into it, scale of the offset from the parent
# as (horizontal, vertical) in the reference pose's world frame, or a number for both).
# End Sites: source given as "SRC_end"; an explicit `tip` (length along the source parent's x axis) replaces a
# zero-length source End Site. A split joint has no source joints and a (A, B, fraction) point on bone A -> B.
# Why split and not merge: merging MANN's Spine and Spine1 (one rotation for two bones) moves the whole front
# half by 8 cm median from where the source puts it (Spine1 turns ~19 deg from its reference), so the ground
# truth's front paws would sink and slide; a split keeps the geometry exact. The spine scales the same along
# and across the body: scaled by 0.8 along it and 1.3 across, a pitched spine (a dog sitting) puts the front
# paws 15-30 cm below the ground the hind paws stand on.
DOG_LEG = 1.3
DOG_SPINE = 1.1
DOG_NECK = 0.85
DOG = [
    ("pelvis", None, ["Hips"], 1.0),
    ("spine", "pelvis", ["Spine"], DOG_SPINE),
    # A split spine joint: halfway along MANN's Spine -> Spine1 bone, with no source counterpart (its local
    # rotation is the identity: the bone keeps pointing where the source's does).
    ("mid_spine", "spine", [], DOG_SPINE, ("Spine", "Spine1", 0.5)),
    ("chest", "mid_spine", ["Spine1"], DOG_SPINE),
    ("neck", "chest", ["Neck"], DOG_SPINE),
    ("head", "neck", ["Head"], DOG_NECK),
    ("head_end", "head", ["Head_end"], DOG_NECK),
]
for side, s in (("l", "Left"), ("r", "Right")):
    DOG += [
        (f"{side}_scapula", "chest", [f"{s}Shoulder"], DOG_SPINE),
        (f"{side}_humerus", f"{side}_scapula", [f"{s}Arm"], DOG_LEG),
        (f"{side}_radius", f"{side}_humerus", [f"{s}ForeArm"], DOG_LEG),
        (f"{side}_front_paw", f"{side}_radius", [f"{s}Hand"], DOG_LEG),
        (f"{side}_front_paw_end", f"{side}_front_paw", [f"{s}Hand_end"], DOG_LEG),
    ]
for side, s in (("l", "Left"), ("r", "Right")):
    DOG += [
        (f"{side}_femur", "pelvis", [f"{s}UpLeg"], DOG_LEG),
        (f"{side}_tibia", f"{side}_femur", [f"{s}Leg"], DOG_LEG),
        (f"{side}_hind_paw", f"{side}_tibia", [f"{s}Foot"], DOG_LEG),
        (f"{side}_hind_paw_end", f"{side}_hind_paw", [f"{s}Foot_end"], DOG_LEG),
    ]

HUM_LEG, HUM_SPINE, HUM_ARM = 1.12, 0.92, 0.95
HUMAN = [("mixamorig:Hips", None, ["Hips"], 1.0)]
for s in ("Left", "Right"):
    HUMAN += [
        (f"mixamorig:{s}UpLeg", "mixamorig:Hips", [f"{s}UpLeg"], HUM_LEG),
        (f"mixamorig:{s}Leg", f"mixamorig:{s}UpLeg", [f"{s}Leg"], HUM_LEG),
        (f"mixamorig:{s}Foot", f"mixamorig:{s}Leg", [f"{s}Foot"], HUM_LEG),
        (f"mixamorig:{s}ToeBase", f"mixamorig:{s}Foot", [f"{s}Toe"], HUM_LEG),
        (f"mixamorig:{s}ToeBase_end", f"mixamorig:{s}ToeBase", [f"{s}Toe_end"], HUM_LEG, 7.0),
    ]
HUMAN += [
    ("mixamorig:Spine", "mixamorig:Hips", ["Spine"], HUM_SPINE),
    ("mixamorig:Spine1", "mixamorig:Spine", ["Spine1"], HUM_SPINE),
    ("mixamorig:Spine2", "mixamorig:Spine1", ["Spine2"], HUM_SPINE),
    ("mixamorig:Neck", "mixamorig:Spine2", ["Neck"], HUM_SPINE),
    ("mixamorig:Head", "mixamorig:Neck", ["Head"], 1.0),
    ("mixamorig:Head_end", "mixamorig:Head", ["Head_end"], 1.0, 18.0),
]
for s in ("Left", "Right"):
    HUMAN += [
        (f"mixamorig:{s}Shoulder", "mixamorig:Spine2", [f"{s}Shoulder"], HUM_SPINE),
        (f"mixamorig:{s}Arm", f"mixamorig:{s}Shoulder", [f"{s}Arm"], HUM_ARM),
        (f"mixamorig:{s}ForeArm", f"mixamorig:{s}Arm", [f"{s}ForeArm"], HUM_ARM),
        (f"mixamorig:{s}Hand", f"mixamorig:{s}ForeArm", [f"{s}Hand"], HUM_ARM),
        (f"mixamorig:{s}Hand_end", f"mixamorig:{s}Hand", [f"{s}Hand_end"], HUM_ARM, 9.0),
    ]

PAIRS = {
    "dog": dict(spec=DOG, leg_ratio=DOG_LEG, order="ZYX", reference="dog/pan_dog_std.bvh",
                # Held out: a walk/trot and the long walking clip (feet planted >= 50 % of frames).
                # The long walk first: p2m analyzed a skeleton on its first clip's first frame, and D1_004
                # starts seated with the tail on the ground.
                train=[("dog/D1_053_KAN01_002.bvh", None), ("dog/D1_004_KAN01_001.bvh", None),
                       ("dog/D1_007_KAN01_001.bvh", None), ("dog/D1_008_KAN01_001.bvh", None),
                       ("dog/D1_010_KAN01_002.bvh", None), ("dog/D1_010_KAN01_004.bvh", None)],
                eval=[("dog/D1_009_KAN01_002.bvh", None), ("dog/D1_ex03_KAN02_012.bvh", None)],
                feet={"l_front_paw_end": "LeftHand_end", "r_front_paw_end": "RightHand_end",
                      "l_hind_paw_end": "LeftFoot_end", "r_hind_paw_end": "RightFoot_end"}),
    # The same bodies, held out in time instead of by clip (the human pair's kind of split): the last ~20 % of
    # each of the three clips with the most frames, after a gap of 100 source frames (60 fps) from the part
    # trained on; every other clip trained on. The report's dog split holds out a clip whose first 40 % has no near pose
    # in the training set (its right upper arm carries a roll no other clip has, docs/status.md); this one
    # measures the method where the pose set covers the held-out poses (tests/eval/split_floor.py prints both floors).
    "dog-temporal": dict(spec=DOG, leg_ratio=DOG_LEG, order="ZYX", reference="dog/pan_dog_std.bvh",
                         train=[*((f"dog/{c}.bvh", span) for c, span in walk_spans.TRAINED.items()),
                                ("dog/D1_004_KAN01_001.bvh", None), ("dog/D1_007_KAN01_001.bvh", None),
                                ("dog/D1_008_KAN01_001.bvh", None), ("dog/D1_010_KAN01_002.bvh", None),
                                ("dog/D1_010_KAN01_004.bvh", None), ("dog/D1_009_KAN01_002.bvh", (0, 400))],
                         eval=[*((f"dog/{c}.bvh", span) for c, span in walk_spans.HELD_OUT.items()),
                               ("dog/D1_009_KAN01_002.bvh", (450, 548))],
                         feet={"l_front_paw_end": "LeftHand_end", "r_front_paw_end": "RightHand_end",
                               "l_hind_paw_end": "LeftFoot_end", "r_hind_paw_end": "RightFoot_end"}),
    "human": dict(spec=HUMAN, leg_ratio=HUM_LEG, order="XYZ", reference="human/pan_hum_std.bvh",
                  # The walk is cut in two: its first 2900 frames train, frames 3000..4199 are held out.
                  train=[("human/lafan1_dance1_subject1.bvh", None), ("human/lafan1_push1_subject2.bvh", None),
                         ("human/lafan1_walk4_subject1.bvh", (0, 2900))],
                  eval=[("human/lafan1_walk4_subject1.bvh", (3000, 4200))],
                  feet={"mixamorig:LeftToeBase_end": "LeftToe_end", "mixamorig:RightToeBase_end": "RightToe_end"}),
}
POSE_STRIDE = 4
SEED = 14


def extra(spec_row):
    return spec_row[4] if len(spec_row) > 4 else None


class Pairing:
    """The target skeleton of a pair and the map from a source motion to its ground truth."""

    def __init__(self, src_sk, ref, spec, leg_ratio, order):
        self.src_sk, self.spec, self.leg_ratio = src_sk, spec, leg_ratio
        ref_wr, ref_wp = bvh.fk(ref)
        ref_wr, ref_wp = ref_wr[0], ref_wp[0]
        # The target's root frame is the source's (C_root = I): the root keeps the source root's rotation, as in
        # the paper's Mixamo pairs, so frame-level's root rule (copy the rotation, scale the path) is the ground
        # truth's own; every other joint's rest frame is the reference pose relative to that root.
        ref_root = ref_wr[src_sk.parents.index(-1)]
        up = 1  # both data sets are Y-up
        names = [row[0] for row in spec]
        self.sk = bvh.Skeleton()
        self.groups, self.rest, ref_at = [], [], []
        for row in spec:
            name, parent, group, scale = row[:4]
            pi = names.index(parent) if parent else -1
            gi = [src_sk.index(g) for g in group]
            if gi:
                end = src_sk.end[gi[0]]
                last = gi[-1]
                # The target's rest frame: the reference pose's world rotation of its last source joint, undone.
                c = ref_wr[src_sk.parents[last]] if end else ref_wr[last]
                self.rest.append(np.linalg.inv(c) @ ref_root)
                ref_at.append(ref_wp[gi[0]])
            else:  # a split joint: its parent's frame, a point on the source bone
                a, b, frac = extra(row)
                end = False
                self.rest.append(self.rest[pi])
                ref_at.append(ref_wp[src_sk.index(a)] + frac * (ref_wp[src_sk.index(b)] - ref_wp[src_sk.index(a)]))
            self.groups.append(gi)
            if parent is None:
                offset = np.zeros(3)
                channels = ["Xposition", "Yposition", "Zposition"] + [a + "rotation" for a in order]
            else:
                # The bone in the reference pose's world frame, from the parent's place to ours.
                v = ref_at[-1] - ref_at[pi]
                tip = extra(row)
                if gi and tip is not None:
                    v = ref_wr[src_sk.parents[gi[0]]] @ np.array([tip, 0.0, 0.0])
                h, vert = (scale, scale) if np.isscalar(scale) else scale
                vs = v * h
                vs[up] = v[up] * vert
                # In the reference pose every target joint's world rotation is the root's (W_ref C_t): the offset
                # is that bone in the root's frame.
                offset = ref_root.T @ vs
                channels = [] if end else [a + "rotation" for a in order]
            self.sk.add(name, names.index(parent) if parent else -1, offset, channels, end)

    def ground_truth(self, src):
        F = src.frames
        J = len(self.sk.names)
        rot = np.broadcast_to(np.eye(3), (F, J, 3, 3)).copy()
        trans = np.broadcast_to(np.stack(self.sk.offsets), (F, J, 3)).copy()
        for t, gi in enumerate(self.groups):
            if self.sk.end[t]:
                continue
            if not gi:  # split joint: identity (C_t = C_parent)
                continue
            r = src.rotations[:, gi[0]]
            for g in gi[1:]:
                r = r @ src.rotations[:, g]
            p = self.sk.parents[t]
            left = self.rest[p].T if p >= 0 else np.eye(3)  # C_parent^-1 (C is a rotation)
            rot[:, t] = left @ r @ self.rest[t]
        root = self.sk.parents.index(-1)
        trans[:, root] = self.leg_ratio * src.translations[:, self.groups[root][0]]
        return bvh.Motion(self.sk, rot, trans, src.frame_time)

    def joint_map(self):
        return {self.sk.names[t]: [self.src_sk.names[g] for g in gi] for t, gi in enumerate(self.groups)}


def cut(m, span, step=1):
    a, b = span if span else (0, m.frames)
    return bvh.Motion(m.skeleton, m.rotations[a:b:step], m.translations[a:b:step], m.frame_time * step)


def clip_name(path, span):
    base = os.path.splitext(os.path.basename(path))[0]
    return f"{base}_{span[0]}_{span[1]}" if span else base


def build(pair, cfg, data, out):
    d = os.path.join(out, pair)
    for sub in ("train", "eval_src", "eval_gt"):
        os.makedirs(os.path.join(d, sub), exist_ok=True)
    ref = bvh.read(os.path.join(data, cfg["reference"]))
    first = bvh.read(os.path.join(data, cfg["train"][0][0]))
    pairing = Pairing(first.skeleton, ref, cfg["spec"], cfg["leg_ratio"], cfg["order"])
    poses, train_paths = [], []
    for path, span in cfg["train"]:
        m = bvh.read(os.path.join(data, path))
        if span:
            m = cut(m, span)
            p = os.path.join(d, "train", clip_name(path, span) + ".bvh")
            bvh.write(p, m)
            train_paths.append(os.path.abspath(p))
        else:
            train_paths.append(os.path.abspath(os.path.join(data, path)))
        gt = pairing.ground_truth(m)
        keep = slice(0, None, POSE_STRIDE)
        poses.append((gt.rotations[keep], gt.translations[keep]))
    rot = np.concatenate([p[0] for p in poses])
    trans = np.concatenate([p[1] for p in poses])
    order = np.random.default_rng(SEED).permutation(rot.shape[0])
    # The pose with all feet down goes first: p2m finds a skeleton's feet on its first pose.
    gt_probe = bvh.Motion(pairing.sk, rot[order], trans[order], 1 / 30)
    _, wp = bvh.fk(gt_probe)
    feet = [pairing.sk.index(f) for f in cfg["feet"]]
    up = wp[:, :, 1]
    spread = up[:, feet].max(axis=1) - up[:, feet].min(axis=1)
    lift = (up[:, feet].min(axis=1) - up.min(axis=1))  # a foot not the lowest point: lying or sitting
    lead = int(np.argmin(spread + lift))
    order = np.concatenate([[order[lead]], np.delete(order, lead)])
    rot, trans = rot[order], trans[order]
    trans[:, 0, 0] = 0
    trans[:, 0, 2] = 0
    bvh.write(os.path.join(d, "target_poses.bvh"), bvh.Motion(pairing.sk, rot, trans, 1 / 30))
    evals = []
    for path, span in cfg["eval"]:
        m = bvh.read(os.path.join(data, path))
        step = max(1, int(round((1 / 30) / m.frame_time)))  # held-out clips at 30 fps: the trainer's rate
        m = cut(m, span, step)
        name = clip_name(path, span)
        bvh.write(os.path.join(d, "eval_src", name + ".bvh"), m)
        bvh.write(os.path.join(d, "eval_gt", name + ".bvh"), pairing.ground_truth(m))
        evals.append(name)
    info = dict(pair=pair, leg_ratio=cfg["leg_ratio"], train=train_paths, feet=cfg["feet"], eval=evals, poses=int(rot.shape[0]),
                joint_map=pairing.joint_map(),
                source_skeleton=first.skeleton.names, target_skeleton=pairing.sk.names)
    tmp = os.path.join(d, "pair.json.tmp")
    with open(tmp, "w") as f:
        json.dump(info, f, indent=1)
    os.replace(tmp, os.path.join(d, "pair.json"))
    return info


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "..", "shared", "data"))
    ap.add_argument("--pairs", default="dog,human")
    a = ap.parse_args()
    for pair in a.pairs.split(","):
        info = build(pair, PAIRS[pair], a.data, a.out)
        print(f"{pair}: {len(info['train'])} training clips, {info['poses']} target poses, eval {info['eval']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
