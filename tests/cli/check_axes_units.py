"""Axes and units: a real dog clip turned Z-up and scaled to metres by tests/data/make_zup_fixture.py
retargets like the original. Two models trained a few steps with the same seed, one on the original
(Y-up, cm) and one on the fixture (Z-up, m), give the same Fox motion within 1e-3 of the Fox's H; and
with the dog as the target, the fixture's output is the original's turned and scaled the same way.
Positions come from an independent forward kinematics (check_inspect.fk). Standard library only.

usage: check_axes_units.py P2M SHARED_DATA_DIR WORK_DIR"""
import json
import pathlib
import subprocess
import sys

from check_inspect import fk, parse_bvh
from cli_checks import Checks

p2m, shared, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
work.mkdir(parents=True, exist_ok=True)
here = pathlib.Path(__file__).resolve().parent
c = Checks(p2m, timeout=300)
TINY = ['--batch', '2', '--window', '16', '--threads', '1', '--seed', '3', '--steps', '3']
TOL = 1e-3

dog = shared / 'dog/D1_010_KAN01_002.bvh'
fox = shared / 'gltf/Fox.glb'
zup = work / 'dog_zup_m.bvh'
r = subprocess.run([sys.executable, here.parent / 'data/make_zup_fixture.py', dog, zup], capture_output=True, text=True)
c.check('the fixture is written', r.returncode == 0 and zup.exists(), r.stderr)


def inspect(path):
    r = c.run('inspect', path, '--json')
    return json.loads(r.stdout) if r.returncode == 0 else {}


a, b = inspect(dog), inspect(zup)
c.check('the original is Y-up in cm', (a.get('up_axis'), a.get('units_guess')) == ('Y', 'cm'), a.get('up_axis'))
c.check('the fixture is Z-up in m', (b.get('up_axis'), b.get('units_guess')) == ('Z', 'm'), b.get('up_axis'))
c.check('same feet', a.get('feet') == b.get('feet'), (a.get('feet'), b.get('feet')))
c.check('H scales with the units', abs(a.get('height', 0) * 0.01 - b.get('height', 1)) < 1e-9 * a.get('height', 1),
        (a.get('height'), b.get('height')))


def pair(source, target):
    r = c.run('pair', '--source', source, '--target', target, '--json')
    return json.loads(r.stdout) if r.returncode == 0 else None


pa, pb = pair(dog, fox), pair(zup, fox)
c.check('the fixture pairs like the original', pa is not None and pb is not None and
        pa['end_effectors'] == pb['end_effectors'] and pa['source']['chains'] == pb['source']['chains'] and
        pb['source']['up_axis'] == 'Z', (pa and pa['end_effectors'], pb and pb['end_effectors']))


def positions(path):
    nodes, _, frames, nchan, values = parse_bvh(path)
    return [fk(nodes, values[f * nchan:(f + 1) * nchan]) for f in range(frames)]


def train_and_retarget(source, target, clip, name):
    model, out = work / f'{name}.p2m', work / f'{name}.bvh'
    r = c.run('train', '--source', source, '--target', target, '--out', model, *TINY)
    c.check(f'{name}: trains', r.returncode == 0, r.stderr)
    r = c.run('retarget', '--model', model, '--input', clip, '--out', out)
    c.check(f'{name}: retargets', r.returncode == 0, r.stderr)
    return positions(out) if out.exists() else []


def worst(pa, pb, transform, height):
    if not pa or len(pa) != len(pb):
        return float('inf')
    return max(max(abs(x - y) for x, y in zip(transform(p), q)) for fa, fb in zip(pa, pb) for p, q in zip(fa, fb)) / height


# Source side differs: the Fox output (Y-up, cm, the Fox's own frame) is the same.
ya = train_and_retarget(dog, fox, dog, 'dog_fox')
za = train_and_retarget(zup, fox, zup, 'zup_fox')
h_fox = inspect(fox).get('height', 1)
e = worst(ya, za, lambda p: p, h_fox)
print(f'source Z-up m vs Y-up cm: worst Fox joint difference {e:.3g} H')
c.check('a Z-up, metre source retargets like its Y-up, cm original (within 1e-3 H)', e < TOL, f'{e} H')

# Through the same model: the model trained on the original retargets the fixture like the original.
r = c.run('retarget', '--model', work / 'dog_fox.p2m', '--input', zup, '--out', work / 'zup_by_dog_fox.bvh')
c.check('the Y-up model retargets the Z-up clip', r.returncode == 0, r.stderr)
e = worst(ya, positions(work / 'zup_by_dog_fox.bvh') if r.returncode == 0 else [], lambda p: p, h_fox)
print(f'one model, Z-up m input vs Y-up cm input: worst Fox joint difference {e:.3g} H')
c.check('one model retargets a Z-up, metre clip like its Y-up, cm original (within 1e-3 H)', e < TOL, f'{e} H')

# Target side differs: the dog output, taken back to Y-up cm, is the same.
yb = train_and_retarget(fox, dog, fox, 'fox_dog')
zb = train_and_retarget(fox, zup, fox, 'fox_zup')
e = worst(zb, yb, lambda p: [p[0] * 100, p[2] * 100, -p[1] * 100], a.get('height', 1))
print(f'target Z-up m vs Y-up cm: worst dog joint difference {e:.3g} H')
c.check('a Z-up, metre target is written in its own frame, like its Y-up, cm original (within 1e-3 H)', e < TOL,
        f'{e} H')
def offsets(path):
    return [x for n in parse_bvh(path)[0] for x in n.get('offset', [])]


written = offsets(work / 'fox_zup.bvh') if (work / 'fox_zup.bvh').exists() else []
c.check("the Z-up output is written on the fixture's own skeleton (its offsets, in metres)",
        len(written) == len(offsets(zup)) and all(abs(x - y) <= 1e-6 * (1 + abs(y)) for x, y in zip(written, offsets(zup))))
sys.exit(c.finish())
