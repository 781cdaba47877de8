#!/usr/bin/env bash
# Issues 4 and 15's speed acceptance: one training iteration of ours (p2m-bench iteration) against the
# PyTorch reference (shared/bench/p2m_reference.py) in fp32 and with --bf16 (autocast to bfloat16), same
# configuration, run alternately in one invocation: each round runs the reference fp32, the reference
# bf16 and ours. Prints every JSON line, each round's ratios, and the median ratios of wall and process
# CPU time against each reference.
#
#   tests/bench/compare_iteration.sh [BUILD_DIR] [--threads N] [--rounds N] [--iters N] [--batch B] [--window T]
#                                    [--config reference|default] [--precision auto|fp32|bf16]
#
# --precision is ours (p2m-bench iteration --precision; default auto: bf16 products where the CPU has
# AVX-512 BF16, as `p2m train` does).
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
threads=2 rounds=3 iters=10 batch=16 window=64 config=reference precision=auto
# shellcheck source=bench_args.sh
source "$here/bench_args.sh"
bench_args compare_iteration.sh "threads rounds iters batch window config precision" "$@"
bench="$build/bin/p2m-bench"
reference="${P2M_REFERENCE:-$root/../shared/bench/p2m_reference.py}"
python="${P2M_PYTHON:-/usr/bin/python3}"
[[ -x "$bench" ]] || { echo "compare_iteration.sh: no $bench (build the p2m-bench target)" >&2; exit 2; }
[[ -f "$reference" ]] || { echo "compare_iteration.sh: no reference at $reference" >&2; exit 2; }

# Runs the reference with time.perf_counter wrapped: the last two calls bracket its timed loop.
# Extra arguments (--bf16) go to the reference.
run_reference() {
  "$python" - "$reference" --threads "$threads" --iters "$iters" --batch "$batch" --window "$window" "$@" <<'EOF'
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

ours_lines=() ref_lines=() ref_bf16_lines=()
# Both programs share the machine with whatever else runs: the load average says how busy it was.
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= rounds; ++r)); do
  ref="$(run_reference)"
  ref_bf16="$(run_reference --bf16)"
  ours="$("$bench" iteration --threads "$threads" --iters "$iters" --batch "$batch" --window "$window" --config "$config" \
          --precision "$precision")"
  echo "reference fp32: $ref"
  echo "reference bf16: $ref_bf16"
  echo "ours:           $ours"
  ref_lines+=("$ref") ref_bf16_lines+=("$ref_bf16") ours_lines+=("$ours")
done

echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$python" - "${#ref_lines[@]}" "${ref_lines[@]}" "${ref_bf16_lines[@]}" "${ours_lines[@]}" "$config" <<'EOF'
import json, statistics, sys
n = int(sys.argv[1])
refs = [json.loads(s) for s in sys.argv[2:2 + n]]
refs_bf16 = [json.loads(s) for s in sys.argv[2 + n:2 + 2 * n]]
ours = [json.loads(s) for s in sys.argv[2 + 2 * n:2 + 3 * n]]
def ratios(key, against):
    return [r[key] / o[key] for r, o in zip(against, ours)]
wall, cpu = ratios("ms_per_iter", refs), ratios("cpu_ms_per_iter", refs)
wall_bf16, cpu_bf16 = ratios("ms_per_iter", refs_bf16), ratios("cpu_ms_per_iter", refs_bf16)
for i in range(n):
    print(f"round {i + 1}: against fp32 wall {wall[i]:.2f}x cpu {cpu[i]:.2f}x; against bf16 wall {wall_bf16[i]:.2f}x "
          f"cpu {cpu_bf16[i]:.2f}x (ours / reference: {1 / wall[i]:.3f} and {1 / wall_bf16[i]:.3f})")
print(json.dumps({"config": sys.argv[-1], "threads": ours[0]["threads"], "batch": ours[0]["batch"], "window": ours[0]["window"],
                  "precision": ours[0].get("precision", "fp32"),
                  "median_wall_ratio": round(statistics.median(wall), 2),
                  "median_cpu_ratio": round(statistics.median(cpu), 2),
                  "median_wall_ratio_bf16": round(statistics.median(wall_bf16), 2),
                  "median_cpu_ratio_bf16": round(statistics.median(cpu_bf16), 2),
                  "ours_ms_median": statistics.median(o["ms_per_iter"] for o in ours),
                  "reference_ms_median": statistics.median(r["ms_per_iter"] for r in refs),
                  "reference_bf16_ms_median": statistics.median(r["ms_per_iter"] for r in refs_bf16)}))
EOF
