"""Imports a BVH with Blender's own importer and checks it against what we computed.

Run: blender -b --factory-startup --python-exit-code 1 --python check_bvh_import.py -- FILE.bvh EXPECTED.json
EXPECTED.json (from p2m_bvh_roundtrip_tool): bone_count, frame_count, tolerance, and for a few
0-based frames the world head position of every bone in BVH space (Y up). Any mismatch raises,
which --python-exit-code turns into a failing exit status.
"""
import builtins
import json
import sys

# Debian's Blender 3.4 importer opens files with mode 'rU', which Python 3.11 rejects.
_real_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _real_open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

import bpy  # noqa: E402  (after the open() fix, before the importer runs)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    if len(argv) != 2:
        raise SystemExit("usage: ... -- FILE.bvh EXPECTED.json")
    bvh_path, expected_path = argv
    with _real_open(expected_path) as f:
        expected = json.load(f)

    before = set(bpy.data.objects)
    # Defaults spelled out: BVH Y up / -Z forward, scale 1, first frame 1, native Euler orders.
    result = bpy.ops.import_anim.bvh(filepath=bvh_path, axis_forward="-Z", axis_up="Y", global_scale=1.0,
                                     frame_start=1, rotate_mode="NATIVE", use_fps_scale=False)
    if result != {"FINISHED"}:
        raise RuntimeError("import failed: %s" % result)
    new = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"]
    if len(new) != 1:
        raise RuntimeError("expected one new armature, found %d" % len(new))
    arm = new[0]
    problems = []

    bones = len(arm.data.bones)
    if bones != expected["bone_count"]:
        problems.append("bone count: expected %d, found %d" % (expected["bone_count"], bones))

    frames = expected["frame_count"]
    action = arm.animation_data.action
    first, last = action.frame_range
    if (round(first), round(last)) != (1, frames):
        problems.append("frame range: expected 1..%d, found %g..%g" % (frames, first, last))
    keys = {len(fc.keyframe_points) for fc in action.fcurves}
    if keys != {frames}:
        problems.append("keyframes per curve: expected %d, found %s" % (frames, sorted(keys)))

    scene = bpy.context.scene
    tol = expected["tolerance"]
    worst = 0.0
    checked = 0
    for entry in expected["frames"]:
        scene.frame_set(1 + entry["frame"])
        for name, (x, y, z) in entry["heads"].items():
            pb = arm.pose.bones.get(name)
            if pb is None:
                problems.append("no bone named %r" % name)
                continue
            head = arm.matrix_world @ pb.head
            want = (x, -z, y)  # BVH (Y up, -Z forward) in Blender's Z-up world
            err = max(abs(head[i] - want[i]) for i in range(3))
            worst = max(worst, err)
            checked += 1
            if err > tol:
                problems.append("frame %d bone %r: head %s, expected %s (error %.3g > %.3g)"
                                % (entry["frame"], name, tuple(head), want, err, tol))

    print("check_bvh_import: %s: %d bones, frames 1..%d, %d heads checked, worst error %.3g (%.2e of extent %.4g)"
          % (bvh_path, bones, frames, checked, worst, worst / expected["extent"], expected["extent"]))
    if problems:
        raise RuntimeError("Blender reads %s differently:\n  %s" % (bvh_path, "\n  ".join(problems[:20])))


main()
