#!/usr/bin/env python3
"""End-to-end check of the foot lock through the CLI: a tiny model (4 steps, so its raw feet float, sink
and slide) retargets the sample dog walk onto the sample T.rex (a biped: the dog's hind feet drive its two) with --cleanup off and on; the written
BVH files are measured by measure_feet.py (its own BVH reader and FK). With cleanup the planted feet must
sit on the ground, not sink and hardly slide; without it they must not (else the
check proves nothing). A bad --cleanup value is one error line and no file."""
import json
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / 'cli'))
from cli_checks import Checks  # noqa: E402

p2m, samples = sys.argv[1], pathlib.Path(sys.argv[2])
tmp = pathlib.Path(tempfile.mkdtemp(prefix='p2m_cleanup_'))
source, target = samples / 'dog_walk_short.bvh', samples / 'trex_poses.bvh'
checks = Checks(p2m, timeout=300)
run, check, expect_error = checks.run, checks.check, checks.expect_error

model = tmp / 'm.p2m'
r = run('train', '--source', source, '--target', target, '--out', model, '--steps', 4, '--batch', 2, '--window', 16,
        '--threads', 1, '--seed', 3)
check('train exits 0', r.returncode == 0, r.stderr)
FEET = ['LeftFoot_End=LeftToe_End', 'RightFoot_End=RightToe_End']
m = {}
for mode in ('off', 'on'):
    out = tmp / f'{mode}.bvh'
    r = run('retarget', '--model', model, '--input', source, '--out', out, '--cleanup', mode)
    check(f'retarget --cleanup {mode} exits 0', r.returncode == 0, r.stderr)
    meas = subprocess.run([sys.executable, str(HERE / 'measure_feet.py'), '--source', str(source), '--target', str(out),
                           '--poses', str(target), '--feet', *FEET, '--source-head', 'Head_End',
                           '--target-head', 'Head_End', '--json'], capture_output=True, text=True, timeout=300)
    check(f'measure_feet on --cleanup {mode} exits 0', meas.returncode == 0, meas.stderr)
    m[mode] = json.loads(meas.stdout) if meas.returncode == 0 else {}
on, off = m.get('on', {}), m.get('off', {})
print('off', json.dumps(off))
print('on ', json.dumps(on))
check('the dog walk has planted feet', on.get('source_contact', 0) > 0.2, on.get('source_contact'))
check('raw feet are off the ground where the dog plants (else this proves nothing)',
      off.get('contact_height', 0) > 0.03 or off.get('penetration', 0) > 0.01 or off.get('slide_ratio', 0) > 2, off)
check('cleanup: planted feet on the ground (<= 0.03 H)', on.get('contact_height', 1) <= 0.03, on.get('contact_height'))
check('cleanup: no foot 0.02 H under the ground on more than 1 % of frames', on.get('penetration', 1) <= 0.01,
      on.get('penetration'))
# Any joint: the tail and the head are lifted, the body raised; a leg's own joint may still dip while its foot
# is pinned (this 4-step model's toe joint: 0.022 H under on 2 of 119 frames).
check('cleanup: no joint at all 0.02 H under the ground on more than 2 % of frames',
      on.get('body_penetration', 1) <= 0.02, (on.get('body_penetration'), off.get('body_penetration')))
# The procedural dog's planted feet do not move at all, so a ratio to its own slide means nothing here.
check('cleanup: planted feet slide under a tenth of the raw ones', on.get('foot_slide', 9) <= 0.1 * off.get('foot_slide', 0),
      (on.get('foot_slide'), off.get('foot_slide')))
check('cleanup: contact consistency >= 0.92', on.get('contact_consistency', 0) >= 0.92, on.get('contact_consistency'))
expect_error('a bad --cleanup value', ['retarget', '--model', model, '--input', source, '--out', tmp / 'bad.bvh',
                                       '--cleanup', 'maybe'], "--cleanup: bad value; expected on or off", tmp / 'bad.bvh')
sys.exit(checks.finish())
