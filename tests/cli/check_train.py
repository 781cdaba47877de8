#!/usr/bin/env python3
"""End-to-end checks of p2m train / retarget / eval on the project's samples: plain progress lines when
piped, --resume byte-identical to an uninterrupted run, a retargeted BVH on the target's skeleton, eval
JSON keys, and for every bad input one stderr line, a non-zero exit and no output file."""
import json, pathlib, re, sys, tempfile

from cli_checks import Checks

p2m, samples = sys.argv[1], pathlib.Path(sys.argv[2])
tmp = pathlib.Path(tempfile.mkdtemp(prefix='p2m_train_'))
source, target = samples / 'dog_walk_short.bvh', samples / 'trex_poses.bvh'
TINY = ['--batch', '2', '--window', '16', '--threads', '1', '--seed', '3']

checks = Checks(p2m, timeout=300)
run, check, expect_error = checks.run, checks.check, checks.expect_error


def bvh_joints(text):
    return re.findall(r'^\s*(?:ROOT|JOINT)\s+(\S+)', text, re.M)


def bvh_frames(text):
    return int(re.search(r'^Frames:\s*(\d+)', text, re.M).group(1))


# Training, piped: plain lines every --progress-every steps and at the end, no carriage returns.
model = tmp / 'm.p2m'
r = run('train', '--source', source, '--target', target, '--out', model, '--steps', 4, '--progress-every', 2, *TINY)
check('train exits 0', r.returncode == 0, r.stderr)
check('train writes the model', model.exists() and not list(tmp.glob('m.p2m.tmp*')))
lines = [l for l in r.stdout.splitlines() if l.startswith('step ')]
check('piped progress is plain periodic lines', [l.split()[1] for l in lines] == ['2/4', '4/4'] and '\r' not in r.stdout,
      r.stdout)
check('a progress line has losses, steps/s and ETA',
      bool(lines) and all(k in lines[0] for k in ('G ', 'cyc', 'D_P', 'steps/s', 'ETA')), lines[:1])
check('the model file starts with its magic', model.read_bytes()[:8] == b'P2M\0MODL')

# --resume continues to the same file, byte for byte, as the uninterrupted run.
half = tmp / 'half.p2m'
r = run('train', '--source', source, '--target', target, '--out', half, '--steps', 2, *TINY)
check('first half trains', r.returncode == 0, r.stderr)
r = run('train', '--source', source, '--target', target, '--out', half, '--steps', 4, '--resume', *TINY)
check('resume exits 0', r.returncode == 0, r.stderr)
check('resume reports where it continues', 'from step 2' in r.stdout, r.stdout)
check('resumed model is byte-identical to the straight run', half.read_bytes() == model.read_bytes())

# --loss-weight sets one weight: contact=0 is --ablate contact byte for byte, the default value is no
# option at all, and another value trains a different model.
def trained(name, *extra):
    path = tmp / name
    r = run('train', '--source', source, '--target', target, '--out', path, '--steps', 4, *TINY, *extra)
    check(f'train {name} exits 0', r.returncode == 0, r.stderr)
    return path.read_bytes() if path.exists() else b''
check('--loss-weight contact=0 is --ablate contact', trained('w0.p2m', '--loss-weight', 'contact=0') == trained('a.p2m', '--ablate', 'contact'))
check('--loss-weight at the default value changes nothing', trained('w5.p2m', '--loss-weight', 'contact=5') == model.read_bytes())
check('--loss-weight another value trains another model', trained('w50.p2m', '--loss-weight', 'contact=50') != model.read_bytes())
# --learning-rate at the default and a constant schedule are no options at all; a linear fall trains another model.
check('--learning-rate 1e-4 --learning-rate-schedule constant is the default',
      trained('lr.p2m', '--learning-rate', '1e-4', '--learning-rate-schedule', 'constant') == model.read_bytes())
check('--learning-rate-schedule linear trains another model',
      trained('lin.p2m', '--learning-rate-schedule', 'linear') != model.read_bytes())

# Retarget: any clip of the source skeleton, written on the target's skeleton.
out = tmp / 'out.bvh'
r = run('retarget', '--model', model, '--input', samples / 'dog_gaits.bvh', '--out', out)
check('retarget exits 0', r.returncode == 0, r.stderr)
text = out.read_text() if out.exists() else ''
check('retarget keeps the target joints', bvh_joints(text) == bvh_joints(target.read_text()),
      (bvh_joints(text)[:5], bvh_joints(target.read_text())[:5]))
gaits = (samples / 'dog_gaits.bvh').read_text()
src_frames = bvh_frames(gaits)
src_dt = float(re.search(r'^Frame Time:\s*(\S+)', gaits, re.M).group(1))
expected = int((src_frames - 1) * src_dt * 30 + 1e-6) + 1
check('retarget writes the whole clip at 30 fps', text and bvh_frames(text) == expected, (text and bvh_frames(text), expected))

# Eval: the metrics as JSON, per clip and averaged.
r = run('eval', '--model', model, '--input', samples / 'dog_gaits.bvh', source, '--json')
check('eval exits 0', r.returncode == 0, r.stderr)
try:
    j = json.loads(r.stdout)
except ValueError:
    j = {}
keys = ('jitter', 'contact_consistency', 'foot_slide', 'precision', 'recall')
check('eval JSON has the metric keys', all(k in j for k in keys) and len(j.get('clips', [])) == 2, r.stdout[:300])
check('eval shares are in [0, 1]', all(0 <= j.get(k, -1) <= 1 for k in ('contact_consistency', 'precision', 'recall')))
check('eval JSON says how it retargeted', j.get('cleanup') is True and j.get('root') == 'source', r.stdout[:300])
r = run('eval', '--model', model, '--input', source, '--json', '--cleanup', 'off', '--root', 'network')
check('eval JSON records --cleanup off --root network', r.returncode == 0 and json.loads(r.stdout or '{}').get('root') == 'network'
      and json.loads(r.stdout or '{}').get('cleanup') is False, r.stdout[:300] + r.stderr)
check('eval mean is the clips average',
      abs(j.get('jitter', 0) - sum(c['jitter'] for c in j.get('clips', [])) / max(1, len(j.get('clips', [])))) < 1e-9)

# Bad input: one line, non-zero exit, no output file.
expect_error('retarget a clip of another skeleton', ['retarget', '--model', model, '--input', target, '--out', tmp / 'x.bvh'],
             "not the model's source skeleton", tmp / 'x.bvh')
data = bytearray(model.read_bytes())
corrupt, truncated, version = tmp / 'corrupt.p2m', tmp / 'truncated.p2m', tmp / 'v3.p2m'
data_c = bytearray(data)
data_c[len(data) // 2] ^= 0x55
corrupt.write_bytes(bytes(data_c))
truncated.write_bytes(bytes(data[:len(data) // 3]))
data_v = bytearray(data)
data_v[8:12] = (99).to_bytes(4, 'little')  # a version from the future
version.write_bytes(bytes(data_v))
expect_error('corrupted model', ['retarget', '--model', corrupt, '--input', source, '--out', tmp / 'c.bvh'],
             'checksum mismatch', tmp / 'c.bvh')
expect_error('truncated model', ['retarget', '--model', truncated, '--input', source, '--out', tmp / 't.bvh'],
             'truncated', tmp / 't.bvh')
expect_error('model of another version', ['eval', '--model', version, '--input', source],
             'model file version 99 is newer than this build reads', tmp / 'none')
expect_error('eval a clip of another skeleton', ['eval', '--model', model, '--input', target],
             "not the model's source skeleton", tmp / 'none')

def poisoned_copy(src, dst, frame, column, value):
    """Writes src to dst with one value of one motion frame (0 = the first) replaced."""
    lines = src.read_text().splitlines()
    at = next(i for i, l in enumerate(lines) if l.startswith('Frame Time')) + 1 + frame
    values = lines[at].split()
    values[column] = value
    lines[at] = ' '.join(values)
    dst.write_text('\n'.join(lines) + '\n')


nan_bvh = tmp / 'nan.bvh'
poisoned_copy(source, nan_bvh, 2, 4, 'nan')
expect_error('NaN in a source clip', ['train', '--source', nan_bvh, '--target', target, '--out', tmp / 'n.p2m', *TINY],
             'nan.bvh', tmp / 'n.p2m')
nan_target = tmp / 'nan_target.bvh'
poisoned_copy(target, nan_target, 1, 5, 'inf')
expect_error('Inf in a target file', ['train', '--source', source, '--target', nan_target, '--out', tmp / 'n2.p2m', *TINY],
             'nan_target.bvh', tmp / 'n2.p2m')
stick = tmp / 'stick.bvh'
stick.write_text('HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n'
                 '  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 0\nFrame Time: 0.033333\n')
expect_error('target with no usable poses', ['train', '--source', source, '--target', stick, '--out', tmp / 's.p2m', *TINY],
             'stick.bvh', tmp / 's.p2m')
expect_error('source clip of the target skeleton',
             ['train', '--source', source, target, '--target', target, '--out', tmp / 'w.p2m', *TINY],
             "not the model's source skeleton", tmp / 'w.p2m')
expect_error('unknown variant', ['train', '--source', source, '--target', target, '--out', tmp / 'v.p2m', '--variant', 'x'],
             'unknown variant', tmp / 'v.p2m')

expect_error('unknown precision', ['train', '--source', source, '--target', target, '--out', tmp / 'q.p2m', '--precision', 'fp16'],
             '--precision', out=tmp / 'q.p2m')

expect_error('unknown learning rate schedule',
             ['train', '--source', source, '--target', target, '--out', tmp / 'k.p2m', '--learning-rate-schedule', 'cosine'],
             '--learning-rate-schedule', out=tmp / 'k.p2m')
expect_error('learning rate out of range',
             ['train', '--source', source, '--target', target, '--out', tmp / 'k.p2m', '--learning-rate', '0'],
             '--learning-rate', out=tmp / 'k.p2m')

# --precision: the start line says which products ran; fp32 is there on every CPU.
r = run('train', '--source', source, '--target', target, '--out', tmp / 'f.p2m', '--steps', 1, '--precision', 'fp32', *TINY)
check('train --precision fp32 exits 0 and says so', r.returncode == 0 and 'fp32 products' in r.stdout, r.stdout + r.stderr)
expect_error('resume without a model', ['train', '--source', source, '--target', target, '--out', tmp / 'r.p2m', '--resume'],
             'no model file to continue', tmp / 'r.p2m')
expect_error('window longer than the clips',
             ['train', '--source', source, '--target', target, '--out', tmp / 'l.p2m', '--window', 1000, *TINY[4:]],
             'no source clip is long enough', tmp / 'l.p2m')

sys.exit(checks.finish())
