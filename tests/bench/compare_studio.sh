#!/usr/bin/env bash
# Issue 15's studio acceptance: the studio's UI frame time while it trains, and its training speed
# against the CLI's (the peer), same data, same steps, run alternately in one invocation.
#
#   tests/bench/compare_studio.sh [BUILD_DIR] [--rounds N] [--steps N] [--size WxH]
#
# Each round runs, one after the other: `p2m-studio --headless` (OSMesa) training --steps while it
# draws, `p2m-studio` in a real window under Xvfb doing the same, and `p2m train` for the same steps.
# The studio prints `ui_frame_ms mean=.. p95=..` (each drawn frame's work, glFinish included) and its
# steps/s; the CLI's steps/s is its last progress line's. Prints each round and the medians, the
# studio's steps/s as a share of the CLI's, the limits (p95 <= 16.7 ms, share >= 75 %) and the load.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build"
rounds=3 steps=300 size=1600x900
# shellcheck source=bench_args.sh
source "$here/bench_args.sh"
bench_args compare_studio.sh "rounds steps size" "$@"
data="$root/../shared/data"
source_clip="$data/dog/D1_009_KAN01_002.bvh" target="$data/gltf/Fox.glb"
for exe in p2m p2m-studio; do
  [[ -x "$build/bin/$exe" ]] || { echo "compare_studio.sh: no $build/bin/$exe" >&2; exit 2; }
done
command -v xvfb-run >/dev/null || { echo "compare_studio.sh: no xvfb-run (Debian: xvfb)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export XDG_CONFIG_HOME="$tmp/config"  # the studio's defaults, not a saved setting

exec python3 - "$build/bin" "$source_clip" "$target" "$steps" "$size" "$rounds" "$tmp" <<'PY'
import os, re, statistics, subprocess, sys
bin_dir, source, target, steps, size, rounds, tmp = sys.argv[1:8]
w, h = size.split('x')

def studio(windowed):
    args = [f'{bin_dir}/p2m-studio', source, target, '--train-steps', steps, '--size', size]
    if windowed:
        args = ['xvfb-run', '-a', '-s', f'-screen 0 {w}x{h}x24', *args, '--exit-after', '1']
    else:
        args += ['--headless', '--screenshot', f'{tmp}/studio.png', '--frames', '1']
    out = subprocess.run(args, capture_output=True, text=True, timeout=3600).stdout
    ui = re.search(r'ui_frame_ms mean=([\d.]+) p95=([\d.]+) frames=(\d+)', out)
    rate = re.search(r'training: \w+ at step \d+/\d+, ([\d.]+) steps/s', out)
    if not ui or not rate:
        sys.exit(f'compare_studio.sh: no ui_frame_ms or training line from {" ".join(args)}:\n{out}')
    return float(ui[1]), float(ui[2]), int(ui[3]), float(rate[1])

def cli():
    out = subprocess.run([f'{bin_dir}/p2m', 'train', '--source', source, '--target', target, '--out', f'{tmp}/cli.p2m',
                          '--steps', steps, '--progress-every', steps], capture_output=True, text=True, timeout=3600).stdout
    rate = re.findall(r'([\d.]+) steps/s', out)
    if not rate:
        sys.exit(f'compare_studio.sh: no steps/s from p2m train:\n{out}')
    return float(rate[-1])

rows = {'headless': [], 'xvfb': [], 'cli': []}
for r in range(int(rounds)):
    rows['headless'].append(studio(False))
    rows['xvfb'].append(studio(True))
    rows['cli'].append(cli())
    print(f'round {r + 1}: headless mean {rows["headless"][-1][0]:.2f} p95 {rows["headless"][-1][1]:.2f} ms '
          f'({rows["headless"][-1][2]} frames) {rows["headless"][-1][3]:.2f} steps/s; xvfb mean {rows["xvfb"][-1][0]:.2f} '
          f'p95 {rows["xvfb"][-1][1]:.2f} ms ({rows["xvfb"][-1][2]} frames) {rows["xvfb"][-1][3]:.2f} steps/s; '
          f'cli {rows["cli"][-1]:.2f} steps/s', flush=True)
med = statistics.median
cli_rate = med(rows['cli'])
for name in ('headless', 'xvfb'):
    p95, rate = med(x[1] for x in rows[name]), med(x[3] for x in rows[name])
    print(f'{name}: ui_frame_ms p95 median {p95:.2f} (limit 16.7), steps/s {rate:.2f} = {100 * rate / cli_rate:.0f} % '
          f'of the cli\'s {cli_rate:.2f} (limit 75 %)')
print('load average:', ' '.join(f'{x:.2f}' for x in os.getloadavg()))
PY
