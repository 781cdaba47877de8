#!/usr/bin/env python3
"""End-to-end checks of glTF output and batches through p2m retarget / convert: a batch loads the model
once, writes one file per good clip, reports each bad clip on one stderr line and exits non-zero at the
end with nothing half-written; plain progress lines when piped; the model's stored target asset, its
override and their errors; --root-motion in-place; bad output paths. Standard library only.
Usage: check_export_cli.py P2M SHARED_DATA"""
import os
import pathlib
import re
import shutil
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / 'cli'))
from cli_checks import Checks  # noqa: E402

p2m, shared = sys.argv[1], pathlib.Path(sys.argv[2])
tmp = pathlib.Path(tempfile.mkdtemp(prefix='p2m_export_cli_'))
checks = Checks(p2m, timeout=300)
run, check, expect_error = checks.run, checks.check, checks.expect_error
dog = shared / 'dog'
TINY = ['--steps', '2', '--batch', '2', '--window', '16', '--threads', '1', '--seed', '2']


def no_temporaries(folder):
    return [p.name for p in pathlib.Path(folder).iterdir() if '.tmp' in p.name]


def bvh_root_positions(path):
    text = path.read_text()
    rows = text.split('MOTION', 1)[1].splitlines()[3:]
    return [tuple(float(x) for x in r.split()[:3]) for r in rows if r.strip()]


# The target asset lives in a folder of its own so that the model's stored path can go missing.
assets = tmp / 'assets'
assets.mkdir()
shutil.copy(shared / 'gltf' / 'Fox.glb', assets / 'Fox.glb')
model = tmp / 'fox.p2m'
r = run('train', '--source', dog / 'D1_010_KAN01_002.bvh', '--target', assets / 'Fox.glb', '--out', model, *TINY)
check('train a Fox model', r.returncode == 0, r.stderr)

# A batch with two bad clips among good ones, piped: plain lines, one error line per bad clip.
out = tmp / 'batch'
out.mkdir()
good = [dog / 'D1_010_KAN01_002.bvh', dog / 'D1_009_KAN01_002.bvh', dog / 'D1_010_KAN01_004.bvh']
bad = [shared / 'human' / 'pan_hum_std.bvh', tmp / 'missing.bvh']
r = run('retarget', '--model', model, '--input', good[0], bad[0], good[1], bad[1], good[2], '--out-dir', out, '--format', 'glb')
errors = r.stderr.strip().splitlines()
check('a batch with bad clips exits non-zero', r.returncode != 0, r.returncode)
check('one stderr line per bad clip, naming it', len(errors) == 2 and 'pan_hum_std.bvh' in errors[0] and 'missing.bvh' in errors[1]
      and all(e.startswith('p2m: ') for e in errors), errors)
check('every good clip is written, as GLB', all((out / (g.stem + '.glb')).read_bytes()[:4] == b'glTF' for g in good),
      sorted(os.listdir(out)))
check('nothing for the bad clips', not (out / 'pan_hum_std.glb').exists() and not (out / 'missing.glb').exists())
check('no temporary left', not no_temporaries(out), no_temporaries(out))
lines = [l for l in r.stdout.splitlines() if l.startswith('retarget ')]
check('piped progress: one plain line per clip', [l.split()[1] for l in lines] == ['%d/5:' % k for k in range(1, 6)]
      and '\r' not in r.stdout and '\r' not in r.stderr, r.stdout)
check('the summary gives clips per second', re.search(r'retargeted 3 of 5 clips .* clips/s', r.stdout) is not None, r.stdout)

# BVH batch (the default format), all good: exit 0.
out2 = tmp / 'batch_bvh'
out2.mkdir()
r = run('retarget', '--model', model, '--input', *good, '--out-dir', out2)
check('an all-good batch exits 0', r.returncode == 0, r.stderr)
check('BVH by default', sorted(os.listdir(out2)) == sorted(g.stem + '.bvh' for g in good), os.listdir(out2))

expect_error('two inputs with the same name', ['retarget', '--model', model, '--input', good[0], tmp / 'D1_010_KAN01_002.bvh',
                                               '--out-dir', out2], 'same output')
expect_error('--out with several inputs', ['retarget', '--model', model, '--input', *good, '--out', tmp / 'x.bvh'], '--out-dir')
expect_error('a missing --out-dir', ['retarget', '--model', model, '--input', *good, '--out-dir', tmp / 'nowhere'], 'nowhere')
expect_error('an unknown --format', ['retarget', '--model', model, '--input', *good, '--out-dir', out2, '--format', 'fbx'], 'fbx')

# The stored target asset, its override, and their failures.
single = tmp / 'one.glb'
r = run('retarget', '--model', model, '--input', good[0], '--out', single)
check('retarget to GLB finds the stored asset', r.returncode == 0 and single.read_bytes()[:4] == b'glTF', r.stderr)
expect_error('--target-asset of another skeleton', ['retarget', '--model', model, '--input', good[0], '--out', tmp / 'cm.glb',
                                                    '--target-asset', shared / 'gltf' / 'CesiumMan.glb'], 'CesiumMan.glb', tmp / 'cm.glb')
(assets / 'Fox.glb').rename(assets / 'Fox_moved.glb')
expect_error('the stored asset is missing', ['retarget', '--model', model, '--input', good[0], '--out', tmp / 'm.glb'],
             'Fox.glb', tmp / 'm.glb')
r = run('retarget', '--model', model, '--input', good[0], '--out', tmp / 'moved.glb', '--target-asset', assets / 'Fox_moved.glb')
check('--target-asset overrides the stored path', r.returncode == 0 and (tmp / 'moved.glb').exists(), r.stderr)
r = run('retarget', '--model', model, '--input', good[0], '--out', tmp / 'still.bvh')
check('BVH output needs no asset', r.returncode == 0, r.stderr)

# Root motion: in place keeps the root's ground position (Y is up in MANN files), its height moves.
r = run('retarget', '--model', model, '--input', good[0], '--out', tmp / 'inplace.bvh', '--root-motion', 'in-place')
check('--root-motion in-place exits 0', r.returncode == 0, r.stderr)
moving, still = bvh_root_positions(tmp / 'still.bvh'), bvh_root_positions(tmp / 'inplace.bvh')
check('in place: x and z constant', len({(p[0], p[2]) for p in still}) == 1, still[:3])
check('in place: the height is the moving clip\'s', [p[1] for p in still] == [p[1] for p in moving])
check('keep: the root travels', abs(moving[-1][0] - moving[0][0]) + abs(moving[-1][2] - moving[0][2]) > 1, moving[::30])
expect_error('an unknown --root-motion', ['retarget', '--model', model, '--input', good[0], '--out', tmp / 'r.bvh', '--root-motion', 'fly'], 'fly')

# convert: glTF out, and the bad-path contract.
r = run('convert', dog / 'D1_010_KAN01_002.bvh', tmp / 'dog.gltf')
check('convert BVH -> glTF (proxy character)', r.returncode == 0 and b'"skins"' in (tmp / 'dog.gltf').read_bytes(), r.stderr)
expect_error('convert to a folder that does not exist', ['convert', dog / 'D1_010_KAN01_002.bvh', tmp / 'no' / 'x.glb'],
             str(tmp / 'no' / 'x.glb'), tmp / 'no' / 'x.glb')
expect_error('convert to an unknown type', ['convert', dog / 'D1_010_KAN01_002.bvh', tmp / 'x.fbx'], 'x.fbx', tmp / 'x.fbx')
sys.exit(checks.finish())
