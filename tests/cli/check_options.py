#!/usr/bin/env python3
"""The option rules every p2m command shares (app/cli_setup.h over CLI11): generated help that
lists what the usage line names, and for every misuse of an option one stderr line naming it,
a non-zero exit and no exception escaping. Standard library only.

usage: check_options.py P2M SAMPLES_DIR"""
import pathlib
import re
import sys

from cli_checks import Checks

p2m, samples = sys.argv[1], pathlib.Path(sys.argv[2])
c = Checks(p2m, timeout=120)
dog, trex = samples / 'dog_walk_short.bvh', samples / 'trex_poses.bvh'
COMMANDS = ('inspect', 'convert', 'train', 'pair', 'retarget', 'eval', 'render')

# `p2m --help` lists every command with its summary; `p2m` alone shows it too, with exit 2.
r = c.run('--help')
c.check('--help lists every command', r.returncode == 0 and all(re.search(rf'^\s+{k}\s+\w', r.stdout, re.M) for k in COMMANDS),
        r.stdout)
r = c.run()
c.check('no command: help and exit 2', r.returncode == 2 and r.stdout.startswith('usage: p2m COMMAND'), (r.returncode, r.stdout[:80]))

# Each command's help: the usage first, then an options section holding every option the usage names.
for cmd in COMMANDS:
    r = c.run(cmd, '--help')
    usage = r.stdout.split('\n\n')[0]
    listed = set(re.findall(r'^\s+(--[a-z-]+)', r.stdout, re.M))
    named = set(re.findall(r'(--[a-z-]+)', usage))
    c.check(f'{cmd} --help starts with its usage', r.returncode == 0 and usage.startswith('usage: p2m ' + cmd), r.stdout[:200])
    c.check(f'{cmd} --help lists every option of its usage', named and named <= listed, sorted(named - listed))
    c.check(f'{cmd} -h is --help', c.run(cmd, '-h').stdout == r.stdout)
    # Only the named command declares its options (app/p2m_main.cpp): the help flag before it too.
    c.check(f'--help {cmd} is {cmd} --help', c.run('--help', cmd).stdout == r.stdout)
r = c.run('train', '--help')
c.check('train --help says what --steps takes and its default', re.search(r'^\s+--steps N\s+total training steps \(default \d+\)', r.stdout, re.M),
        r.stdout)
c.check('train --help marks what is required', re.search(r'^\s+--source CLIP \.\.\. \(required\)', r.stdout, re.M), r.stdout)
r = c.run('render', '--help')
c.check('render --help ends with its details', 'On failure no output file is left behind.' in r.stdout, r.stdout[-200:])

train = ['train', '--source', dog, '--target', trex, '--out', 'never.p2m']
# A bad value: one line naming the option, what it takes and what it got.
c.expect_error('--steps abc', [*train, '--steps', 'abc'], "--steps: bad value; expected an integer in [1, 100000000], found 'abc'")
c.expect_error('--steps 0', [*train, '--steps', '0'], '--steps: bad value')
c.expect_error('--steps in octal', [*train, '--steps', '010'], "found '010'")
c.expect_error('--fps nan', [*train, '--fps', 'nan'], "--fps: bad value; expected a number in [1, 1000], found 'nan'")
c.expect_error('--ablate unknown', [*train, '--ablate', 'all'], "--ablate: unknown ablation; expected contact, ee, dm-to-g or root")
c.expect_error('--loss-weight unknown term', [*train, '--loss-weight', 'feet=3'], "--loss-weight: bad value; expected NAME=W with NAME one of adversarial_pose,")
c.expect_error('--loss-weight negative', [*train, '--loss-weight', 'contact=-1'], "found 'contact=-1'")
c.expect_error('--loss-weight without a value', [*train, '--loss-weight', 'contact='], "found 'contact='")
c.expect_error('--size', ['render', '--input', dog, '--out', 'x.png', '--size', 'big'], "--size: bad value; expected WxH")
# Misplaced words: each names the option or the word.
c.expect_error('a value missing at the end', [*train, '--steps'], '--steps: missing value; expected N, found nothing')
c.expect_error('an option where a value goes', ['train', '--source', dog, '--target', trex, '--out', '--steps', '3'],
               "--out: missing value; expected MODEL.p2m, found the option '--steps'")
c.expect_error('an option given twice', [*train, '--steps', '3', '--steps', '4'], '--steps: given 2 times; expected once')
c.expect_error('a flag given a value', ['inspect', dog, '--json=yes'], '--json: takes no value')
c.expect_error('an unknown option with a value', ['inspect', dog, '--bogus=3'], "inspect: unknown option '--bogus'")
c.expect_error('an extra argument', ['train', 'stray', *train[1:]], "train: unexpected argument 'stray'; expected options only")
c.expect_error('an extra file', ['inspect', dog, trex], f"inspect: unexpected argument '{trex}'; expected FILE and options")
c.expect_error('a required option missing', ['train', '--source', dog, '--target', trex], 'train: --out is required')
c.expect_error('a required argument missing', ['convert', dog], 'convert: OUT is required')
c.expect_error('options that exclude each other', ['render', '--input', dog, '--out', 'x.png', '--frame', '1', '--frames', '1:2'],
               'excludes')
c.expect_error('an unknown option of the program', ['--bogus'], "unknown option '--bogus' (see `p2m --help`)")
r = c.run('train', '--steps', 'abc')
c.check('the error points at the command help', r.stderr.strip().endswith('(see `p2m train --help`)'), r.stderr)

# Words after `--` and words named like a command are files, not options or commands.
c.expect_error('-- ends the options', ['inspect', '--', '--json'], "--json")
r = c.run('inspect', '--', '--json')
c.check('-- makes --json a file name', 'unknown option' not in r.stderr and 'takes no value' not in r.stderr, r.stderr)
c.expect_error('a file named like a command', ['inspect', 'convert'], 'convert')
c.check('... is not read as the command', 'unknown command' not in c.run('inspect', 'convert').stderr)

# Repeated and multi-word options: `--source A B` is `--source A --source B`; --source-ee takes one word.
a = c.run('pair', '--source', dog, samples / 'dog_gaits.bvh', '--target', trex, '--json')
b = c.run('pair', '--target', trex, '--source', dog, '--json', '--source', samples / 'dog_gaits.bvh')
c.check('--source A B == --source A --source B', a.returncode == 0 and a.stdout == b.stdout, a.stderr + b.stderr)
c.expect_error('--source-ee takes one ROLE=JOINT', ['pair', '--source', dog, '--target', trex, '--source-ee', 'head=Head', 'stray'],
               "pair: unexpected argument 'stray'")
sys.exit(c.finish())
