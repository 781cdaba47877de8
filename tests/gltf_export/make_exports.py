#!/usr/bin/env python3
"""Writes the glTF exports the consumer checks (validate.js, check_gltf_import.py) read, with p2m
itself: real retargets with models trained a few steps (dog -> Fox.glb, dog -> a BVH T-rex), and
conversions of CesiumMan and BrainStem. Writes OUT_DIR/exports.json: per case the file, the asset it
came from, the animation name and the frame count expected from the inputs (not from p2m's output).
Usage: make_exports.py P2M SHARED_DATA SAMPLES OUT_DIR"""
import json
import pathlib
import re
import struct
import subprocess
import sys

p2m, shared, samples, out = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), pathlib.Path(sys.argv[4])
out.mkdir(parents=True, exist_ok=True)
TINY = ['--steps', '2', '--batch', '2', '--window', '16', '--threads', '1', '--seed', '1']


def run(*args):
    r = subprocess.run([p2m, *map(str, args)], capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit('p2m %s failed: %s' % (' '.join(map(str, args)), r.stderr))


def bvh_frames(path):
    text = path.read_text()
    return int(re.search(r'^Frames:\s*(\d+)', text, re.M).group(1)), float(re.search(r'^Frame Time:\s*(\S+)', text, re.M).group(1))


def gltf_duration(path, index):
    data = path.read_bytes()
    doc = json.loads(data[20:20 + struct.unpack_from('<I', data, 12)[0]])
    anim = doc['animations'][index]
    return max(doc['accessors'][s['input']]['max'][0] for s in anim['samplers'])


def frames_at_30(duration_s):
    return int(duration_s * 30 + 1e-3) + 1


cases = {}
dog = shared / 'dog' / 'D1_010_KAN01_002.bvh'
n, dt = bvh_frames(dog)
dog_frames_30 = frames_at_30((n - 1) * dt)  # retargets run at the model's 30 fps

# Fox: a real model, the Fox's own asset with the retarget added beside Survey/Walk/Run.
run('train', '--source', dog, '--target', shared / 'gltf' / 'Fox.glb', '--out', out / 'fox.p2m', *TINY)
run('retarget', '--model', out / 'fox.p2m', '--input', dog, '--out', out / 'fox_retarget.glb')
cases['fox'] = dict(file='fox_retarget.glb', asset=str(shared / 'gltf' / 'Fox.glb'), animation=dog.stem, frames=dog_frames_30,
                    vertices=True)

# A BVH target: a real model onto the sample T-rex, written as a proxy character.
# (A shared MANN clip as input: its frame time 0.0166667 is close enough to 1/60 that every frame
# survives the resampling to 30 fps; the samples' 0.03333333 loses the last one to retarget's slack.)
run('train', '--source', dog, '--target', samples / 'trex_poses.bvh', '--out', out / 'trex.p2m', *TINY)
walk = shared / 'dog' / 'D1_009_KAN01_002.bvh'
n, dt = bvh_frames(walk)
run('retarget', '--model', out / 'trex.p2m', '--input', walk, '--out', out / 'trex_retarget.glb')
cases['trex'] = dict(file='trex_retarget.glb', asset=None, animation=walk.stem, frames=frames_at_30((n - 1) * dt), vertices=True)

# CesiumMan as glTF JSON, its own animation replaced by the resampled one (unnamed: 'animation_0').
run('convert', shared / 'gltf' / 'CesiumMan.glb', out / 'cesiumman.gltf', '--replace-animations')
cases['cesiumman'] = dict(file='cesiumman.gltf', asset=str(shared / 'gltf' / 'CesiumMan.glb'), animation='animation_0',
                          frames=frames_at_30(gltf_duration(shared / 'gltf' / 'CesiumMan.glb', 0)), vertices=True)

# BrainStem: 59 primitives, several skin roots; its (unnamed) animation kept, ours added.
run('convert', shared / 'gltf' / 'BrainStem.glb', out / 'brainstem.glb')
cases['brainstem'] = dict(file='brainstem.glb', asset=str(shared / 'gltf' / 'BrainStem.glb'), animation='animation_0',
                          frames=frames_at_30(gltf_duration(shared / 'gltf' / 'BrainStem.glb', 0)), vertices=True)

(out / 'exports.json').write_text(json.dumps(cases, indent=1))
print('wrote %d exports to %s' % (len(cases), out))
