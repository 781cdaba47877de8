"""Imports an exported glTF/GLB with Blender's own glTF importer and checks what an animator sees:
the armature with every skin joint as a bone, the animation as an action with the right name and
frame count, the mesh bound to the armature, and (with --vertices) skinned vertices evaluated by
Blender with its modifiers at a few frames against gltf_lbs.py's independent skinning of the file.

Run: blender -b --factory-startup --python-exit-code 1 --python check_gltf_import.py -- FILE
         --animation NAME --frames N [--fps 30] [--vertices]
     or ... -- --case NAME EXPORTS.json   (a case written by make_exports.py)
Any mismatch raises, which --python-exit-code turns into a failing exit status.
"""
import argparse
import os
import sys

import numpy

# Debian's Blender 3.4 glTF importer still uses numpy.bool, which numpy 1.24 removed.
numpy.bool = bool

import bpy  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gltf_lbs  # noqa: E402


def blender_to_gltf(v):
    # The importer turns glTF's Y-up into Blender's Z-up: (x, y, z) -> (x, -z, y).
    return numpy.array([v[0], v[2], -v[1]])


def main():
    argv = sys.argv[sys.argv.index('--') + 1:]
    if argv[:1] == ['--case']:
        import json
        manifest = argv[2]
        c = json.load(open(manifest))[argv[1]]
        argv = [os.path.join(os.path.dirname(manifest), c['file']), '--animation', c['animation'], '--frames', str(c['frames'])]
        argv += ['--vertices'] if c['vertices'] else []
    p = argparse.ArgumentParser()
    p.add_argument('file')
    p.add_argument('--animation', required=True)
    p.add_argument('--frames', type=int, required=True)
    p.add_argument('--fps', type=float, default=30.0)
    p.add_argument('--vertices', action='store_true')
    a = p.parse_args(argv)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = int(round(a.fps))  # so one glTF key per frame
    if bpy.ops.import_scene.gltf(filepath=a.file) != {'FINISHED'}:
        raise RuntimeError('import failed')
    g = gltf_lbs.Gltf(a.file)
    problems = []

    arms = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(arms) != 1:
        raise RuntimeError('expected one armature, found %d' % len(arms))
    arm = arms[0]
    joint_names = [g.nodes[j].get('name', '') for s in g.json['skins'] for j in s['joints']]
    missing = [n for n in joint_names if n and n not in arm.data.bones]
    if len(arm.data.bones) < len(set(joint_names)) or missing:
        problems.append('bones: %d for %d joints, missing %s' % (len(arm.data.bones), len(set(joint_names)), missing[:5]))

    # Blender 3.4 names an action ANIMATION_OBJECT.
    actions = [x for x in bpy.data.actions if x.name == a.animation or x.name == a.animation + '_' + arm.name]
    if len(actions) != 1:
        raise RuntimeError('no action for animation %r among %s' % (a.animation, [x.name for x in bpy.data.actions]))
    action = actions[0]
    first, last = action.frame_range
    if (round(first), round(last)) != (0, a.frames - 1):
        problems.append('frame range: expected 0..%d, found %g..%g' % (a.frames - 1, first, last))
    keys = {len(fc.keyframe_points) for fc in action.fcurves}
    if keys != {a.frames}:
        problems.append('keyframes per curve: expected %d, found %s' % (a.frames, sorted(keys)))

    meshes = [o for o in bpy.data.objects if o.type == 'MESH' and any(m.type == 'ARMATURE' and m.object == arm for m in o.modifiers)]
    if not meshes:
        raise RuntimeError('no mesh bound to the armature')

    if a.vertices:
        arm.animation_data.action = action
        mesh_node = next(i for i, n in enumerate(g.nodes) if 'mesh' in n and 'skin' in n)
        ob = next(o for o in meshes if o.name == g.nodes[mesh_node].get('name', o.name)) if len(meshes) > 1 else meshes[0]
        _, rest = g.skinned_positions(mesh_node, a.animation, 0.0)
        size = float(numpy.linalg.norm(rest.max(0) - rest.min(0)))
        co = numpy.array([blender_to_gltf(v.co) for v in ob.data.vertices])
        picks = [0, len(rest) // 3, 2 * len(rest) // 3, len(rest) - 1]
        match = {}
        for i in picks:  # the importer may split or merge vertices: match by rest position
            d = numpy.linalg.norm(co - rest[i], axis=1)
            match[i] = int(d.argmin())
            if d.min() > 1e-5 * size:
                problems.append('vertex %d: no Blender vertex at its rest position (nearest %g)' % (i, d.min()))
        worst = 0.0
        for frame in sorted({a.frames // 2, a.frames - 1}):
            scene.frame_set(frame)
            dg = bpy.context.evaluated_depsgraph_get()
            ev = ob.evaluated_get(dg)
            m = ev.to_mesh()
            ours, _ = g.skinned_positions(mesh_node, a.animation, frame / a.fps)
            for i in picks:
                b = blender_to_gltf(ev.matrix_world @ m.vertices[match[i]].co)
                gap = float(numpy.linalg.norm(b - ours[i]))
                worst = max(worst, gap)
                print('frame %d vertex %d: blender %s numpy %s gap %.3g (%.2g of size)' % (frame, i, b.round(4), ours[i].round(4), gap, gap / size))
            ev.to_mesh_clear()
        if worst > 1e-3 * size:
            problems.append('skinned vertices: worst gap %g > 1e-3 of the mesh size %g' % (worst, size))
        print('vertex check: worst gap %.3g = %.2g of size %.4g' % (worst, worst / size, size))

    print('%s: %d bones, action %r frames %g..%g, %d mesh object(s)' % (os.path.basename(a.file), len(arm.data.bones), action.name, first, last, len(meshes)))
    if problems:
        raise RuntimeError('; '.join(problems))


main()
