"""Renders one frame of glTF exports side by side with Blender (Workbench), to look at a retarget
the way an animator first sees it. Not a test: a tool for closing notes and reviews.

Run: blender -b --factory-startup --python render_in_blender.py -- OUT.png FRAME FPS FILE:ANIMATION...
Each FILE is imported with Blender's glTF importer, its armature set to ANIMATION at FRAME, and the
files are placed next to each other (left to right, in the order given), seen from the side.
"""
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer still uses numpy.bool

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402


def world_box(objects):
    pts = [o.matrix_world @ Vector(c) for o in objects for c in o.bound_box]
    lo = Vector((min(p.x for p in pts), min(p.y for p in pts), min(p.z for p in pts)))
    hi = Vector((max(p.x for p in pts), max(p.y for p in pts), max(p.z for p in pts)))
    return lo, hi


def main():
    argv = sys.argv[sys.argv.index('--') + 1:]
    out, frame, fps, items = argv[0], int(argv[1]), int(argv[2]), argv[3:]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = fps
    groups = []
    for item in items:
        path, animation = item.rsplit(':', 1)
        before = set(bpy.data.objects)
        bpy.ops.import_scene.gltf(filepath=path)
        new = [o for o in bpy.data.objects if o not in before]
        arm = next(o for o in new if o.type == 'ARMATURE')
        action = next(a for a in bpy.data.actions if a.name in (animation, animation + '_' + arm.name))
        arm.animation_data.action = action
        groups.append((arm, [o for o in new if o.type == 'MESH']))
    scene.frame_set(frame)
    bpy.context.view_layer.update()
    # Side by side along Blender's Y (glTF Z), each group's box moved next to the previous one.
    at = 0.0
    for arm, meshes in groups:
        roots = [o for o in [arm] + meshes if o.parent is None]
        lo, hi = world_box(meshes)
        shift = at - lo.y
        for o in roots:
            o.location.y += shift
        at += (hi.y - lo.y) * 1.15
        bpy.context.view_layer.update()
    lo, hi = world_box([m for _, ms in groups for m in ms])
    centre, extent = (lo + hi) / 2, hi - lo
    cam = bpy.data.objects.new('cam', bpy.data.cameras.new('cam'))
    scene.collection.objects.link(cam)
    cam.data.type = 'ORTHO'
    cam.data.ortho_scale = max(extent.y, extent.z * 1.8) * 1.1
    cam.location = centre + Vector((max(extent) * 3, 0, 0))
    cam.rotation_euler = (1.5708, 0, 1.5708)  # looking along -X, Z up
    scene.camera = cam
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.display.shading.light = 'STUDIO'
    scene.display.shading.color_type = 'TEXTURE'
    scene.render.resolution_x, scene.render.resolution_y = 1280, 720
    scene.render.filepath = out
    bpy.ops.render.render(write_still=True)
    print('rendered', out, 'frame', frame)


main()
