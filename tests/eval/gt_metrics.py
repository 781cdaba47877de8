#!/usr/bin/env python3
"""The metrics of docs/method.md §8 with ground truth, on BVH files as written (numpy only, independent of the C++).

  tests/eval/gt_metrics.py PAIR_DIR PRED_DIR [--json]

PAIR_DIR is one pair written by make_paired.py (pair.json, eval_src/, eval_gt/, target_poses.bvh); PRED_DIR
holds one retargeted BVH per held-out clip, named as the clip (what `p2m retarget --out` wrote). Prints the
frame-weighted means over the clips (with --json, per clip too).

Definitions (H: the target's height, the bone-chain length root->foot plus root->head; the source's own H for
the source's contacts):
  angle_error      mean over matched joints and frames of the angle of R_pred^-1 R_gt (local rotations), deg;
                   matched: target joints with a source counterpart (make_paired's joint map), End Sites excluded
  angle_error_body the same without the root joint
  swing_error      the twist-free part of angle_error_body: mean over matched non-root joints with a bone below them
                   and frames of the angle between R_pred u and R_gt u, u the unit offset of each child (averaged
                   over a joint's children), deg. A turn about the bone itself (twist) moves no joint, so nothing
                   but the pose critic constrains it; this separates it from where the bones point
  rr_error         mean squared distance of matched joint positions (End Sites included) after removing the
                   root's translation and rotation, / H^2, x1000
  global_error     the same on world positions
  jitter           mean |p[t+3] - 3p[t+2] + 3p[t+1] - p[t]| over joints and frames, / H, x100 (the clip's rate)
  contact          share of (frame, foot) where the source foot's contact label equals the mapped target foot's;
                   contact: |e_t - e_(t-1)| / H < 0.003 per frame at 30 fps, frame 0 not in contact
  contact_gt       the same against the ground truth's labels (1 for a copy)
  foot_height      mean |target foot height above its planted height| / H x100 over (frame, foot) with the source
                   foot in contact; the ground: the median over the target's pose set of its lowest foot; a foot's
                   planted height: the ground plus its sole, the lower quartile over the pose set of its height
                   above the frame's lowest foot (the dog's front paw ends stand ~0.016 H above its hind ones)
  penetration      share of frames with a target foot more than 0.02 H below its planted height
  foot_slide       mean horizontal foot displacement per frame / H x100 over (frame, foot) with the source foot
                   in contact
  precision(eps)   share of retargeted poses whose root-relative pose (all joints, / H, mean joint distance) is
                   within eps of its nearest pose of the training set; recall(eps): share of training poses within
                   eps of their nearest retargeted pose
  pose_set_oracle  (no prediction) angle_error_body when every held-out frame is replaced by the pose of the training
                   set nearest its ground truth in joint angles: the floor of picking poses from the set (overall
                   and per held-out clip)
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bvh  # noqa: E402

EPSILONS = [round(0.025 * k, 3) for k in range(1, 13)]  # 0.025 .. 0.3 H
# The threshold the report names. 0.05 H (sessions 5-10) is where the held-out ground truth itself is ~100 %
# precise, and there every trained variant scored 99.6-100 % too: it could not rank them. 0.025 H, the first
# point of the curve, was named in session 11 before the models of that session's report were trained (seeds
# never run before for no-gan and for the human pair); session 9 had seen the curves of session 8's models.
NAMED_EPSILON = 0.025
CONTACT_EPS = 0.003
UP = 1  # both pairs are Y-up


def chain_length(sk, j):
    n = 0.0
    while sk.parents[j] >= 0:
        n += float(np.linalg.norm(sk.offsets[j]))
        j = sk.parents[j]
    return n


def height(sk, feet):
    """Foot chain + head chain: the head is the highest non-foot leaf of the rest pose (offsets, identity)."""
    rest = bvh.Motion(sk, np.broadcast_to(np.eye(3), (1, len(sk.names), 3, 3)).copy(),
                      np.stack(sk.offsets)[None].copy(), 1)
    _, wp = bvh.fk(rest)
    leaves = [j for j in range(len(sk.names)) if not sk.children(j) and j not in feet]
    head = max(leaves, key=lambda j: wp[0, j, UP])
    return max(chain_length(sk, f) for f in feet) + chain_length(sk, head)


def rotation_angle_deg(a, b):
    """Angle of a^-1 b for [..., 3, 3] rotations, degrees."""
    c = (np.einsum("...ji,...ji->...", a, b) - 1) / 2  # trace(a^T b)
    return np.degrees(np.arccos(np.clip(c, -1, 1)))


def root_relative(wr, wp, root=0):
    return np.einsum("fba,fjb->fja", wr[:, root], wp - wp[:, root:root + 1])


def contacts(p, H, frame_time):
    """[F, K] booleans for end positions [F, K, 3]: per-frame speed / H below eps at 30 fps."""
    step = np.linalg.norm(np.diff(p, axis=0), axis=-1) / H * (frame_time * 30) ** -1
    c = np.zeros(p.shape[:2], dtype=bool)
    c[1:] = step < CONTACT_EPS
    return c


def jitter(wp, H):
    if wp.shape[0] < 4:
        return 0.0
    d = wp[3:] - 3 * wp[2:-1] + 3 * wp[1:-2] - wp[:-3]
    return float(np.linalg.norm(d, axis=-1).mean() / H * 100)


def nearest(a, b, chunk=48):
    """For each row of a [N, J, 3], the smallest mean joint distance to a row of b [M, J, 3]."""
    out = np.empty(a.shape[0])
    for s in range(0, a.shape[0], chunk):
        d = np.linalg.norm(a[s:s + chunk, None] - b[None], axis=-1).mean(-1)
        out[s:s + chunk] = d.min(1)
    return out


class Pair:
    def __init__(self, pair_dir):
        self.dir = pair_dir
        with open(os.path.join(pair_dir, "pair.json")) as f:
            self.info = json.load(f)
        self.poses = bvh.read(os.path.join(pair_dir, "target_poses.bvh"))
        sk = self.poses.skeleton
        self.sk = sk
        self.target_feet = [sk.index(t) for t in self.info["feet"]]
        self.H = height(sk, self.target_feet)
        jm = self.info["joint_map"]
        self.matched = [sk.index(n) for n in sk.names if jm.get(n)]
        self.matched_rot = [j for j in self.matched if not sk.end[j]]
        pr, pp = bvh.fk(self.poses)
        self.pose_set = root_relative(pr, pp) / self.H
        feet_up = pp[:, self.target_feet, UP]
        lowest = feet_up.min(axis=1)
        self.ground = float(np.median(lowest))
        # Each foot's sole: the lower quartile of its height above the frame's lowest foot (the C++ foot_soles;
        # index len // 4 of the sorted heights, as there); a foot is measured from the ground plus its sole.
        above = np.sort(feet_up - lowest[:, None], axis=0)
        self.foot_grounds = self.ground + above[len(above) // 4]
        self._source_H = None

    def source_H(self, src_sk):
        if self._source_H is None:
            self._source_H = height(src_sk, [src_sk.index(s) for s in self.info["feet"].values()])
        return self._source_H


def nearest_pose_angle(rotations, pose_rotations, chunk=32):
    """For each frame of rotations [F, J, 3, 3], the smallest mean joint angle (deg) to a pose of pose_rotations
    [P, J, 3, 3]: the error of the best single pose of the set, chosen knowing the answer."""
    out = np.empty(rotations.shape[0])
    for s in range(0, rotations.shape[0], chunk):
        ang = rotation_angle_deg(rotations[s:s + chunk, None], pose_rotations[None])  # [f, P, J]
        out[s:s + chunk] = ang.mean(-1).min(1)
    return out


def pose_set_oracle_frames(pair_dir):
    """Per held-out clip, per frame: angle_error_body of an oracle that replaces the frame by the training pose
    nearest to its ground truth in joint angles."""
    pair = Pair(pair_dir)
    body = [j for j in pair.matched_rot if pair.sk.parents[j] >= 0]
    return {name: nearest_pose_angle(bvh.read(os.path.join(pair_dir, "eval_gt", name + ".bvh")).rotations[:, body],
                                     pair.poses.rotations[:, body]) for name in pair.info["eval"]}


def pose_set_oracle(pair_dir):
    """What picking poses from the target's pose set can reach at best: the oracle's frame-weighted mean."""
    return float(np.concatenate(list(pose_set_oracle_frames(pair_dir).values())).mean())


def swing_joints(sk, joints):
    """For each joint of `joints` that has children with a non-zero offset: (joint, unit offsets [C, 3])."""
    out = []
    for j in joints:
        kids = [c for c, p in enumerate(sk.parents) if p == j and np.linalg.norm(sk.offsets[c]) > 1e-9]
        if kids:
            u = np.array([sk.offsets[c] / np.linalg.norm(sk.offsets[c]) for c in kids])
            out.append((j, u))
    return out


def swing_angle_deg(ra, rb, u):
    """[F] mean over the unit vectors u [C, 3] of the angle (deg) between ra u and rb u; ra, rb [F, 3, 3]."""
    a, b = ra @ u.T, rb @ u.T  # [F, 3, C]
    cos = np.clip((a * b).sum(axis=1), -1.0, 1.0)
    return np.degrees(np.arccos(cos)).mean(axis=1)


def clip_metrics(pair, pred, gt, src):
    sk = pair.sk
    if pred.skeleton.names != gt.skeleton.names:
        raise ValueError(f"the prediction's joints {pred.skeleton.names} are not the ground truth's {gt.skeleton.names}")
    if abs(pred.frames - gt.frames) > 2 or abs(pred.frame_time - gt.frame_time) > 1e-5:
        raise ValueError(f"the prediction has {pred.frames} frames at {pred.frame_time:.6f} s, the ground truth "
                         f"{gt.frames} at {gt.frame_time:.6f} s")
    # Resampling to 30 fps may drop a last frame (LaFAN1's 0.033333 s): score the frames both have.
    F = min(pred.frames, gt.frames, src.frames)
    pred, gt, src = (bvh.Motion(x.skeleton, x.rotations[:F], x.translations[:F], x.frame_time) for x in (pred, gt, src))
    H = pair.H
    pr, pp = bvh.fk(pred)
    gr, gp = bvh.fk(gt)
    sr, sp = bvh.fk(src)
    m = {"clip": None, "frames": pred.frames}
    ang = rotation_angle_deg(pred.rotations[:, pair.matched_rot], gt.rotations[:, pair.matched_rot])
    m["angle_error"] = float(ang.mean())
    # Without the root: the root's own frame may differ from the source's by the rest-pose difference, which
    # a method must learn; this splits that from the body's pose.
    body = [k for k, j in enumerate(pair.matched_rot) if sk.parents[j] >= 0]
    m["angle_error_body"] = float(ang[:, body].mean())
    m["angle_error_per_joint"] = {sk.names[j]: float(ang[:, k].mean()) for k, j in enumerate(pair.matched_rot)}
    swings = {sk.names[j]: float(swing_angle_deg(pred.rotations[:, j], gt.rotations[:, j], u).mean())
              for j, u in swing_joints(sk, [j for j in pair.matched_rot if sk.parents[j] >= 0])}
    m["swing_error"] = float(np.mean(list(swings.values())))
    m["swing_error_per_joint"] = swings
    M = pair.matched
    prel, grel = root_relative(pr, pp), root_relative(gr, gp)
    m["rr_error"] = float((((prel[:, M] - grel[:, M]) ** 2).sum(-1)).mean() / H ** 2 * 1000)
    m["global_error"] = float((((pp[:, M] - gp[:, M]) ** 2).sum(-1)).mean() / H ** 2 * 1000)
    m["position_error_per_joint"] = {sk.names[j]: float(np.linalg.norm(pp[:, j] - gp[:, j], axis=-1).mean() / H)
                                     for j in M}
    m["jitter"] = jitter(pp, H)
    m["jitter_gt"] = jitter(gp, H)
    src_feet = [src.skeleton.index(s) for s in pair.info["feet"].values()]
    sc = contacts(sp[:, src_feet], pair.source_H(src.skeleton), src.frame_time)
    tc = contacts(pp[:, pair.target_feet], H, pred.frame_time)
    gc = contacts(gp[:, pair.target_feet], H, gt.frame_time)
    m["contact"] = float((sc == tc).mean())
    m["contact_gt"] = float((gc == tc).mean())
    m["source_contact_share"] = float(sc.mean())
    feet_h = pp[:, pair.target_feet, UP] - pair.foot_grounds[None, :]
    m["foot_height"] = float(np.abs(feet_h[sc]).mean() / H * 100) if sc.any() else 0.0
    m["penetration"] = float((feet_h < -0.02 * H).any(axis=1).mean())
    slide = np.zeros_like(feet_h)
    hor = pp[:, pair.target_feet].copy()
    hor[..., UP] = 0
    slide[1:] = np.linalg.norm(np.diff(hor, axis=0), axis=-1)
    m["foot_slide"] = float(slide[sc].mean() / H * 100) if sc.any() else 0.0
    m["contact_strips"] = {"source": sc.T.astype(int).tolist(), "target": tc.T.astype(int).tolist(),
                           "gt": gc.T.astype(int).tolist()}
    m["_poses"] = prel / H  # for precision/recall over all clips together
    return m


SCALAR = ["angle_error", "angle_error_body", "swing_error", "rr_error", "global_error", "jitter", "jitter_gt", "contact", "contact_gt",
          "source_contact_share", "foot_height", "penetration", "foot_slide"]


def evaluate(pair_dir, pred_dir, pred_of=None):
    """Per-clip metrics and their frame-weighted mean, with precision/recall curves over all clips' frames."""
    pair = Pair(pair_dir)
    clips = []
    for name in pair.info["eval"]:
        pred_path = pred_of(name) if pred_of else os.path.join(pred_dir, name + ".bvh")
        pred = bvh.read(pred_path)
        gt = bvh.read(os.path.join(pair_dir, "eval_gt", name + ".bvh"))
        src = bvh.read(os.path.join(pair_dir, "eval_src", name + ".bvh"))
        m = clip_metrics(pair, pred, gt, src)
        m["clip"] = name
        clips.append(m)
    w = np.array([c["frames"] for c in clips], dtype=float)
    mean = {k: float(np.dot(w, [c[k] for c in clips]) / w.sum()) for k in SCALAR}
    for key in ("angle_error_per_joint", "swing_error_per_joint", "position_error_per_joint"):
        mean[key] = {j: float(np.dot(w, [c[key][j] for c in clips]) / w.sum()) for j in clips[0][key]}
    poses = np.concatenate([c.pop("_poses") for c in clips])
    near_pred = nearest(poses, pair.pose_set)
    near_set = nearest(pair.pose_set, poses)
    mean["epsilons"] = EPSILONS
    mean["precision_curve"] = [float((near_pred < e).mean()) for e in EPSILONS]
    mean["recall_curve"] = [float((near_set < e).mean()) for e in EPSILONS]
    mean["precision"] = float((near_pred < NAMED_EPSILON).mean())
    mean["recall"] = float((near_set < NAMED_EPSILON).mean())
    mean["epsilon"] = NAMED_EPSILON
    mean["H"] = pair.H
    return {"clips": clips, "mean": mean}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pair_dir")
    ap.add_argument("pred_dir")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    try:
        r = evaluate(a.pair_dir, a.pred_dir)
    except (OSError, ValueError) as e:
        print(f"gt_metrics: {e}", file=sys.stderr)
        return 1
    if a.json:
        print(json.dumps(r))
        return 0
    m = r["mean"]
    for k in SCALAR + ["precision", "recall"]:
        print(f"{k:22} {m[k]:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
