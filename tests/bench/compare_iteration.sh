#!/usr/bin/env bash
# Issue 4's speed acceptance: one training iteration of ours (p2m-bench iteration) against the PyTorch
# reference (shared/bench/p2m_reference.py), same configuration, run alternately in one invocation.
# Prints every JSON line, each round's ratios, and the median ratios of wall and process CPU time.
#
#   tests/bench/compare_iteration.sh [BUILD_DIR] [--threads N] [--rounds N] [--iters N] [--batch B] [--window T]
#                                    [--config reference|default]
#
# --config reference (the default here) runs our iteration with the choices the reference script makes
# (the released code's: no D_M term in the G step, one alpha per batch in the penalty): the same work.
# --config default runs our training default, which also back-propagates D_M into G (more work).
#
# The reference is run through a small wrapper that reads the process CPU time (getrusage) at the same
# two perf_counter() calls that bracket its timed loop, so both programs report CPU ms per iteration
# over the same kind of window (after one warm-up iteration).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build"
if [[ $# -gt 0 && "$1" != --* ]]; then build="$1"; shift; fi
threads=2 rounds=3 iters=10 batch=16 window=64 config=reference
while [[ $# -gt 0 ]]; do
  case "$1" in
    --threads) threads="$2" ;;
    --rounds) rounds="$2" ;;
    --iters) iters="$2" ;;
    --batch) batch="$2" ;;
    --window) window="$2" ;;
    --config) config="$2" ;;
    *) echo "compare_iteration.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift 2
done
bench="$build/bin/p2m-bench"
reference="${P2M_REFERENCE:-$root/../shared/bench/p2m_reference.py}"
python="${P2M_PYTHON:-/usr/bin/python3}"
[[ -x "$bench" ]] || { echo "compare_iteration.sh: no $bench (build the p2m-bench target)" >&2; exit 2; }
[[ -f "$reference" ]] || { echo "compare_iteration.sh: no reference at $reference" >&2; exit 2; }

# Runs the reference with time.perf_counter wrapped: the last two calls bracket its timed loop.
run_reference() {
  "$python" - "$reference" --threads "$threads" --iters "$iters" --batch "$batch" --window "$window" <<'EOF'
import io, json, contextlib, resource, runpy, sys, time
marks = []
real = time.perf_counter
def counted():
    u = resource.getrusage(resource.RUSAGE_SELF)
    t = real()
    marks.append((t, u.ru_utime + u.ru_stime))
    return t
time.perf_counter = counted
path = sys.argv[1]
sys.argv = sys.argv[1:]
out = io.StringIO()
with contextlib.redirect_stdout(out):
    runpy.run_path(path, run_name="__main__")
line = json.loads(out.getvalue().strip().splitlines()[-1])
iters = int(sys.argv[sys.argv.index("--iters") + 1])
(t0, c0), (t1, c1) = marks[-2], marks[-1]
line["cpu_ms_per_iter"] = round((c1 - c0) * 1000 / iters, 2)
line["window_check_ms"] = round((t1 - t0) * 1000 / iters, 2)  # must equal ms_per_iter
print(json.dumps(line))
EOF
}

ours_lines=() ref_lines=()
# Both programs share the machine with whatever else runs: the load average says how busy it was.
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= rounds; ++r)); do
  ref="$(run_reference)"
  ours="$("$bench" iteration --threads "$threads" --iters "$iters" --batch "$batch" --window "$window" --config "$config")"
  echo "reference: $ref"
  echo "ours:      $ours"
  ref_lines+=("$ref") ours_lines+=("$ours")
done

echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$python" - "${#ref_lines[@]}" "${ref_lines[@]}" "${ours_lines[@]}" "$config" <<'EOF'
import json, statistics, sys
n = int(sys.argv[1])
refs = [json.loads(s) for s in sys.argv[2:2 + n]]
ours = [json.loads(s) for s in sys.argv[2 + n:2 + 2 * n]]
wall = [r["ms_per_iter"] / o["ms_per_iter"] for r, o in zip(refs, ours)]
cpu = [r["cpu_ms_per_iter"] / o["cpu_ms_per_iter"] for r, o in zip(refs, ours)]
for i, (w, c) in enumerate(zip(wall, cpu), 1):
    print(f"round {i}: wall ratio {w:.2f}x, cpu ratio {c:.2f}x")
print(json.dumps({"config": sys.argv[-1], "threads": ours[0]["threads"], "batch": ours[0]["batch"], "window": ours[0]["window"],
                  "median_wall_ratio": round(statistics.median(wall), 2),
                  "median_cpu_ratio": round(statistics.median(cpu), 2),
                  "ours_ms_median": statistics.median(o["ms_per_iter"] for o in ours),
                  "reference_ms_median": statistics.median(r["ms_per_iter"] for r in refs)}))
EOF
