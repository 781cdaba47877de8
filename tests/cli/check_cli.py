#!/usr/bin/env python3
"""The CLI contract (README, The command line): help and version, options before or after files, and for every
bad input one line on stderr, a non-zero exit and no output file left behind."""
import pathlib, subprocess, sys, tempfile

from cli_checks import Checks, shared_file

p2m, fixtures, shared = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])

checks = Checks(p2m, timeout=120)
run, check, expect_error = checks.run, checks.check, checks.expect_error

tmp = pathlib.Path(tempfile.mkdtemp())
dog = shared_file(shared, 'dog/D1_010_KAN01_002.bvh')
fox = shared_file(shared, 'gltf/Fox.glb')

# The harness itself: a missing real data file is one line naming it and its origin, exit 1.
r = subprocess.run([sys.executable, '-c', 'import cli_checks; cli_checks.shared_file("/nonexistent_p2m", "dog/D1_x.bvh")'],
                   capture_output=True, text=True, cwd=pathlib.Path(__file__).parent)
check('missing shared data is one line', r.returncode == 1 and r.stderr.splitlines() ==
      ['missing shared data file /nonexistent_p2m/dog/D1_x.bvh (MANN dog motion capture (AI4Animation, SIGGRAPH 2018); '
       'see docs/data.md to obtain it)'], r.stderr)

r = run('--help')
check('--help', r.returncode == 0 and 'inspect' in r.stdout and 'convert' in r.stdout, r.stdout)
r = run('--version')
check('--version', r.returncode == 0 and r.stdout.startswith('p2m '), r.stdout)
for cmd in ('inspect', 'convert'):
    r = run(cmd, '--help')
    check(cmd + ' --help', r.returncode == 0 and r.stdout.startswith('usage: p2m ' + cmd), r.stdout)

a, b = run('inspect', '--json', dog), run('inspect', dog, '--json')
check('options before or after the file', a.returncode == 0 and a.stdout == b.stdout, a.stderr + b.stderr)

expect_error('unknown command', ['frobnicate'], 'unknown command')
expect_error('unknown option', ['inspect', dog, '--bogus'], '--bogus')
expect_error('missing file', ['inspect', tmp / 'nope.bvh'], 'nope.bvh')
expect_error('wrong extension', ['inspect', tmp / 'x.txt'], 'x.txt')
expect_error('positions out of range', ['inspect', dog, '--positions', '100000'], 'frame')
expect_error('bad positions value', ['inspect', dog, '--positions', 'abc'], '--positions')
expect_error('convert needs two files', ['convert', dog], 'convert')
expect_error('convert to an unsupported type', ['convert', dog, tmp / 'out.xyz'], 'out.xyz', tmp / 'out.xyz')

bad = sorted(fixtures.glob('bvh/bad_*.bvh')) + sorted(fixtures.glob('gltf/bad_*.gl*'))
check('bad fixtures exist', len(bad) >= 10, f'{len(bad)} found')
for f in bad:
    out = tmp / (f.stem + '.bvh')
    expect_error('inspect ' + f.name, ['inspect', f], f.name)
    expect_error('convert ' + f.name, ['convert', f, out], f.name, out)

out = tmp / 'dog.bvh'
r = run('convert', dog, out)
check('convert writes a file', r.returncode == 0 and out.exists(), r.stderr)
r = run('convert', fox, tmp / 'fox.bvh', '--animation', 'Walk')
check('glTF to BVH', r.returncode == 0 and (tmp / 'fox.bvh').exists(), r.stderr)
expect_error('missing glTF animation', ['convert', fox, tmp / 'f2.bvh', '--animation', 'Fly'],
             'Fly', tmp / 'f2.bvh')
leftovers = [p.name for p in tmp.iterdir() if p.name not in ('dog.bvh', 'fox.bvh')]
check('no temporary files left', not leftovers, str(leftovers))

sys.exit(checks.finish())
