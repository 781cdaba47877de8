"""The harness of the CLI checks (check_cli.py, check_train.py): run p2m, count checks, and the
bad-input contract of docs/architecture.md and the README (a non-zero exit, one stderr line naming the problem, no output file
and no temporary left behind). Standard library only."""
import pathlib
import subprocess
import sys

# Where a file of ../shared/data comes from, by folder and name prefix (docs/data.md has the table).
ORIGINS = [('dog/pan_', "PAN retargeting code's reference frame of the MANN dog"),
           ('dog/', 'MANN dog motion capture (AI4Animation, SIGGRAPH 2018)'),
           ('zoo/ganimator_', "GANimator's data, from Truebones"), ('zoo/truebones_', 'Truebones Zoo'),
           ('human/cmu_', 'CMU Graphics Lab Motion Capture Database'), ('human/lafan1_', 'Ubisoft La Forge LaFAN1'),
           ('human/mixamo_', "Mixamo, from GANimator's data"), ('human/xia_', "Xia et al. style dataset, from GANimator's data"),
           ('human/pan_', "PAN retargeting code's reference frame of LaFAN1"), ('gltf/', 'Khronos glTF Sample Models')]


def shared_file(root, rel):
    """The path of a real data file under `root` (../shared/data); a missing one ends the check with one
    line naming the file and where it comes from."""
    path = pathlib.Path(root) / rel
    if not path.exists():
        origin = next((what for prefix, what in ORIGINS if rel.startswith(prefix)), 'an unknown source')
        print(f'missing shared data file {path} ({origin}; see docs/data.md to obtain it)', file=sys.stderr)
        sys.exit(1)
    return path


class Checks:
    def __init__(self, p2m, timeout):
        self.p2m, self.timeout = p2m, timeout
        self.failures, self.passed = [], 0

    def run(self, *args):
        return subprocess.run([self.p2m, *map(str, args)], capture_output=True, text=True, timeout=self.timeout)

    def check(self, name, cond, detail=''):
        if cond:
            self.passed += 1
        else:
            self.failures.append(f'{name}: {detail}')
            print(f'FAIL {name}: {detail}')

    def expect_error(self, name, args, substring='', out=None):
        r = self.run(*args)
        lines = r.stderr.strip().splitlines()
        self.check(name + ' exits non-zero', r.returncode != 0, f'exit {r.returncode}')
        self.check(name + ' prints one stderr line', len(lines) == 1 and lines[0].startswith('p2m: '), repr(r.stderr))
        if substring:
            self.check(name + ' names the problem', substring in r.stderr, f'{substring!r} not in {r.stderr!r}')
        if out is not None:
            out = pathlib.Path(out)
            temps = list(out.parent.glob(out.name + '.tmp*')) if out.parent.is_dir() else []
            self.check(name + ' leaves no output', not out.exists() and not temps, f'{out} or {temps} exists')

    def finish(self):
        """Prints the tally; returns the process exit code."""
        print(f'{self.passed} passed, {len(self.failures)} failed')
        return 1 if self.failures else 0
