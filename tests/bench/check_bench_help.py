#!/usr/bin/env python3
"""`p2m-bench NAME --help` describes each benchmark and runs nothing: every benchmark listed by
`p2m-bench --help` answers with its usage and a description of what it measures and prints,
at once (a benchmark run takes seconds and prints a JSON line)."""
import subprocess, sys, time

bench = sys.argv[1]
listing = subprocess.run([bench, "--help"], capture_output=True, text=True, timeout=30)
assert listing.returncode == 0, listing
names = [line.split()[0] for line in listing.stdout.splitlines() if line.startswith("  ") and not line[2].isspace()]
assert {"bvh", "fk", "layer"} <= set(names), f"expected at least bvh, fk and layer in the listing, found {names}"
failures = []
for name in names:
    for flag in ("--help", "-h"):
        t0 = time.perf_counter()
        r = subprocess.run([bench, name, flag], capture_output=True, text=True, timeout=30)
        seconds = time.perf_counter() - t0
        out = r.stdout
        if r.returncode != 0: failures.append(f"{name} {flag}: exit {r.returncode}")
        if not out.startswith(f"usage: p2m-bench {name} "): failures.append(f"{name} {flag}: no usage line: {out[:80]!r}")
        if "Measures" not in out or "Prints" not in out: failures.append(f"{name} {flag}: no description of what it measures and prints")
        if "(no description registered)" in out: failures.append(f"{name} {flag}: no P2M_BENCH_HELP")
        if any(line.lstrip().startswith("{") for line in out.splitlines()): failures.append(f"{name} {flag}: ran the benchmark")
        if seconds > 2.0: failures.append(f"{name} {flag}: took {seconds:.1f} s, as if it ran")
# --help after other arguments is still help.
r = subprocess.run([bench, "layer", "--iters", "1", "--help"], capture_output=True, text=True, timeout=30)
if r.returncode != 0 or not r.stdout.startswith("usage: p2m-bench layer"): failures.append("layer --iters 1 --help: not help")
r = subprocess.run([bench, "no_such_bench", "--help"], capture_output=True, text=True, timeout=30)
if r.returncode == 0 or "unknown benchmark 'no_such_bench'" not in r.stderr: failures.append("an unknown benchmark is not refused")
if failures:
    sys.exit("\n".join(failures))
print(f"ok: {len(names)} benchmarks describe themselves: {', '.join(names)}")
