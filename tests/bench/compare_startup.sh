#!/usr/bin/env bash
# Issue 15's start-up acceptance: whole-process wall time and peak memory of `p2m --version` and
# `p2m inspect FILE` against `assimp info FILE` (the peer), run alternately, median of N rounds.
#
#   tests/bench/compare_startup.sh [BUILD_DIR] [--rounds N] [--file FILE.bvh]
#
# Wall time is measured by python3 around posix_spawn/wait (no shell in between); peak memory by a
# separate run under GNU time (%M): a child's ru_maxrss from python would count python's own pages. Prints each command's median and min wall ms and max RSS, the
# ratio inspect/assimp of the medians, the limits of issue 15 and the load average.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build"
rounds=9 file="$root/../shared/data/human/lafan1_walk4_subject1.bvh"
# shellcheck source=bench_args.sh
source "$here/bench_args.sh"
bench_args compare_startup.sh "rounds file" "$@"
p2m="$build/bin/p2m"
[[ -x "$p2m" ]] || { echo "compare_startup.sh: no $p2m (build the p2m target)" >&2; exit 2; }
[[ -f "$file" ]] || { echo "compare_startup.sh: no file $file" >&2; exit 2; }
command -v assimp >/dev/null || { echo "compare_startup.sh: no assimp (Debian: assimp-utils)" >&2; exit 2; }

exec python3 - "$p2m" "$file" "$rounds" <<'PY'
import os, statistics, sys, time
p2m, path, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
cmds = {"p2m --version": [p2m, "--version"],
        "p2m inspect": [p2m, "inspect", path],
        "assimp info": ["assimp", "info", path]}

import shutil, subprocess
null = os.open(os.devnull, os.O_WRONLY)
gnu_time = "/usr/bin/time"

def run(argv):
    exe = shutil.which(argv[0])
    t0 = time.perf_counter()
    pid = os.posix_spawn(exe, argv, os.environ, file_actions=[(os.POSIX_SPAWN_DUP2, null, 1), (os.POSIX_SPAWN_DUP2, null, 2)])
    _, status = os.waitpid(pid, 0)
    wall = (time.perf_counter() - t0) * 1e3
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"compare_startup.sh: {' '.join(argv)} failed ({os.waitstatus_to_exitcode(status)})")
    return wall

def max_rss_mb(argv):
    r = subprocess.run([gnu_time, "-f", "%M"] + argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=True)
    return int(r.stderr.strip().splitlines()[-1]) / 1024.0

for argv in cmds.values(): run(argv)  # warm the page cache and the loader
wall = {k: [] for k in cmds}; rss = {k: 0.0 for k in cmds}
load0 = os.getloadavg()
for _ in range(rounds):
    for k, argv in cmds.items():   # alternate: one of each per round
        wall[k].append(run(argv))
        if os.path.exists(gnu_time): rss[k] = max(rss[k], max_rss_mb(argv))
load1 = os.getloadavg()
size_mb = os.path.getsize(path) / 2**20
for k in cmds:
    print(f"{k:14s} median {statistics.median(wall[k]):7.1f} ms  min {min(wall[k]):7.1f} ms  max RSS {rss[k]:6.1f} MB")
ratio = statistics.median(wall["p2m inspect"]) / statistics.median(wall["assimp info"])
print(f"inspect / assimp info (medians of {rounds}): {ratio:.2f}  (limit 0.5)")
print(f"p2m --version median {statistics.median(wall['p2m --version']):.1f} ms  (limit 5)")
print(f"inspect max RSS {rss['p2m inspect']:.1f} MB  (limit 2 x {size_mb:.2f} + 16 = {2*size_mb+16:.1f} MB)")
print(f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
PY
