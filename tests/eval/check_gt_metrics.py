#!/usr/bin/env python3
"""Tests of the paired benchmark's construction and its metrics, against hand-computed values.

  tests/eval/check_gt_metrics.py SHARED_DATA_DIR copy|perturbed

Builds the dog pair on one short MANN clip (D1_010_KAN01_002, 155 frames) into a temporary directory, then
  copy       the ground truth scored against itself: every error 0, contact agreement with it 1, its jitter its
             own; the construction: hind paws (legs and root path both scale by the leg ratio) land exactly
             at leg_ratio x the source's hind paws; the nearest-pose oracle: 0 on frames its pose set holds, a
             plain loop's minimum elsewhere
  perturbed  (a) a constant 12 deg rotation on one joint's local rotation: angle error 12 / J_matched, with
             J_matched = 19 counted by hand from make_paired's dog table (20 joints less the split one);
             (b) the root shifted by 5 cm: global error (5 / H)^2 x 1000, root-relative error and angle error 0
"""
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bvh  # noqa: E402
import gt_metrics  # noqa: E402
import make_paired  # noqa: E402

CLIP = "D1_010_KAN01_002"
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def build(data, out):
    cfg = dict(make_paired.PAIRS["dog"])
    cfg["train"] = [(f"dog/{CLIP}.bvh", None)]
    cfg["eval"] = [(f"dog/{CLIP}.bvh", None)]
    make_paired.build("dog", cfg, data, out)
    return os.path.join(out, "dog")


def write_pred(pair_dir, out_dir, edit):
    os.makedirs(out_dir, exist_ok=True)
    gt = bvh.read(os.path.join(pair_dir, "eval_gt", CLIP + ".bvh"))
    edit(gt)
    bvh.write(os.path.join(out_dir, CLIP + ".bvh"), gt)


def test_copy(pair_dir, tmp):
    m = gt_metrics.evaluate(pair_dir, os.path.join(pair_dir, "eval_gt"))["mean"]
    for k in ("angle_error", "swing_error", "rr_error", "global_error"):
        check(abs(m[k]) < 1e-6, f"copy: {k} = {m[k]:.3g}, expected 0")
    check(m["jitter"] == m["jitter_gt"] and m["jitter"] > 0, f"copy: jitter {m['jitter']:.4f} = the ground truth's")
    check(m["contact_gt"] == 1.0, f"copy: contact agreement with the ground truth {m['contact_gt']}, expected 1")
    src = bvh.read(os.path.join(pair_dir, "eval_src", CLIP + ".bvh"))
    gt = bvh.read(os.path.join(pair_dir, "eval_gt", CLIP + ".bvh"))
    _, sp = bvh.fk(src)
    _, gp = bvh.fk(gt)
    for t, s in (("l_hind_paw_end", "LeftFoot_end"), ("r_hind_paw_end", "RightFoot_end")):
        d = np.abs(gp[:, gt.skeleton.index(t)] - make_paired.DOG_LEG * sp[:, src.skeleton.index(s)]).max()
        check(d < 1e-3, f"construction: {t} = {make_paired.DOG_LEG} x source {s} (max deviation {d:.2g} cm)")
    # The nearest-pose oracle: 0 on the frames the pose set holds, elsewhere the minimum a plain loop finds.
    rot = gt.rotations
    pose_set = rot[::3]
    near = gt_metrics.nearest_pose_angle(rot, pose_set)
    check(np.abs(near[::3]).max() < 1e-3, f"oracle: frames of the pose set score {np.abs(near[::3]).max():.2g} deg, expected 0")
    for f in (1, 2, 50):
        want = min(gt_metrics.rotation_angle_deg(rot[f], p).mean() for p in pose_set)
        check(abs(near[f] - want) < 1e-6 and want > 0, f"oracle: frame {f} scores {near[f]:.6f} deg, a loop {want:.6f}")


def test_perturbed(pair_dir, tmp):
    pair = gt_metrics.Pair(pair_dir)
    check(len(pair.matched_rot) == 19, f"matched joints with rotations: {len(pair.matched_rot)}, expected 19")
    k = 12.0

    def turn(m):
        j = m.skeleton.index("l_tibia")
        m.rotations[:, j] = m.rotations[:, j] @ bvh.axis_rotation(0, k)

    write_pred(pair_dir, os.path.join(tmp, "turned"), turn)
    m = gt_metrics.evaluate(pair_dir, os.path.join(tmp, "turned"))["mean"]
    check(abs(m["angle_error"] - k / 19) < 1e-3, f"turned: angle error {m['angle_error']:.5f}, expected {k / 19:.5f}")
    check(abs(m["angle_error_per_joint"]["l_tibia"] - k) < 1e-3, f"turned: l_tibia's own error "
          f"{m['angle_error_per_joint']['l_tibia']:.4f}, expected {k}")
    check(m["rr_error"] > 0 and m["global_error"] > 0, "turned: position errors above 0")
    # Its swing, by hand: a turn by k about x moves the unit bone u = (ux, uy, uz) to an angle theta with
    # cos theta = ux^2 + (1 - ux^2) cos k. The other joints keep their local rotations: no swing.
    sk = pair.sk
    kid = [c for c, p in enumerate(sk.parents) if p == sk.index("l_tibia")]
    check(len(kid) == 1, f"turned: l_tibia has one child ({len(kid)})")
    ux = sk.offsets[kid[0]][0] / np.linalg.norm(sk.offsets[kid[0]])
    want = np.degrees(np.arccos(ux ** 2 + (1 - ux ** 2) * np.cos(np.radians(k))))
    sw = m["swing_error_per_joint"]
    check(abs(sw["l_tibia"] - want) < 1e-3 and want > 1, f"turned: l_tibia's swing {sw['l_tibia']:.4f} deg, by hand {want:.4f}")
    others = max(v for j, v in sw.items() if j != "l_tibia")
    check(others < 1e-4, f"turned: the other joints' swing {others:.2g}, expected 0")
    check(abs(m["swing_error"] - want / len(sw)) < 1e-3, f"turned: swing error {m['swing_error']:.5f}, expected "
          f"{want / len(sw):.5f} ({len(sw)} joints)")

    def twist(m):
        j = m.skeleton.index("l_radius")
        c = [c for c, p in enumerate(m.skeleton.parents) if p == j][0]
        u = m.skeleton.offsets[c] / np.linalg.norm(m.skeleton.offsets[c])
        a = np.radians(40.0)  # Rodrigues about the bone: u stays where it is
        kx = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        m.rotations[:, j] = m.rotations[:, j] @ (np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx)

    write_pred(pair_dir, os.path.join(tmp, "twisted"), twist)
    m = gt_metrics.evaluate(pair_dir, os.path.join(tmp, "twisted"))["mean"]
    check(abs(m["angle_error_per_joint"]["l_radius"] - 40) < 1e-3, f"twisted: l_radius angle error "
          f"{m['angle_error_per_joint']['l_radius']:.4f}, expected 40")
    check(m["swing_error"] < 1e-4, f"twisted about its bone: swing error {m['swing_error']:.2g}, expected 0")

    d = 5.0

    def shift(m):
        m.translations[:, 0, 0] += d

    write_pred(pair_dir, os.path.join(tmp, "shifted"), shift)
    m = gt_metrics.evaluate(pair_dir, os.path.join(tmp, "shifted"))["mean"]
    want = (d / pair.H) ** 2 * 1000
    check(abs(m["global_error"] - want) < 1e-4 * want, f"shifted: global error {m['global_error']:.6f}, "
          f"expected (5/H)^2 x 1000 = {want:.6f} (H = {pair.H:.2f})")
    check(m["rr_error"] < 1e-8 and m["angle_error"] < 1e-4, f"shifted: root-relative {m['rr_error']:.2g} and angle "
          f"{m['angle_error']:.2g}, expected 0")


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("copy", "perturbed"):
        print("usage: check_gt_metrics.py SHARED_DATA_DIR copy|perturbed", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        pair_dir = build(sys.argv[1], tmp)
        (test_copy if sys.argv[2] == "copy" else test_perturbed)(pair_dir, tmp)
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
