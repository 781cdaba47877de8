"""The harness of the CLI checks (check_cli.py, check_train.py): run p2m, count checks, and the
bad-input contract of docs/architecture.md and the README (a non-zero exit, one stderr line naming the problem, no output file
and no temporary left behind). Standard library only."""
import pathlib
import subprocess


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
