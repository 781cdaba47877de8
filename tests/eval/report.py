#!/usr/bin/env python3
"""The paired ground-truth report of issue 14, in one command (Debian's python3 with numpy and matplotlib).

  tests/eval/report.py BUILD OUT [--steps N] [--models DIR] [--pairs dog,dog-temporal,human] [--seeds2] [--threads K]
                       [--retarget-p2m P2M] [--no-train]

Builds the paired data (make_paired.py) into OUT/paired, trains every model the tables need that is not
already in --models (default OUT/models; two trainings at a time, --threads 1 each, the same --steps for
every variant), retargets the held-out clips with `p2m retarget` (with `--cleanup on|off` where that option
exists), scores the files written against the ground truth (gt_metrics.py) and writes OUT/index.html with its
PNGs beside it: the tables, precision/recall curves, per-joint errors, source vs target contact strips, loss
curves from the model files (`p2m eval --history`) and film strips (`p2m render --input SRC --target OUT`).
"""
import argparse
import concurrent.futures
import html
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gt_metrics  # noqa: E402
import make_paired  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

# Variant name -> p2m train options. The ablations are the full method less one part (docs/method.md §9).
VARIANTS = {
    "p2m": ["--variant", "p2m"],
    "frame-level": ["--variant", "frame-level"],
    "no-gan": ["--variant", "no-gan"],
    "no-dm-to-g": ["--variant", "p2m", "--ablate", "dm-to-g"],
    "no-contact": ["--variant", "p2m", "--ablate", "contact"],
    "no-ee": ["--variant", "p2m", "--ablate", "ee"],
}
LABEL = {"p2m": "Pose-to-Motion (method)", "frame-level": "frame-level", "no-gan": "no GAN",
         "no-dm-to-g": "D_M not fed to G", "no-contact": "no contact loss", "no-ee": "no end-effector loss",
         "no-cleanup": "no cleanup (raw)", "gt": "ground truth (copy)"}
# What each pair trains: (variant, seed). Seed 2 where the acceptance comparison turns on it.
RUNS = {
    "dog": [("p2m", 1), ("frame-level", 1), ("no-gan", 1), ("no-dm-to-g", 1), ("no-contact", 1), ("no-ee", 1)],
    "dog-temporal": [("p2m", 1), ("frame-level", 1), ("no-gan", 1), ("no-contact", 1), ("no-ee", 1)],
    "human": [("p2m", 1), ("no-gan", 1)],
}
# Seed 2 where the acceptance turns on a comparison: the dog's method against frame-level (errors) and
# against no-gan (precision), the human's method against no-gan (precision).
SEED2 = {"dog": [("p2m", 2), ("frame-level", 2), ("no-gan", 2)], "dog-temporal": [("p2m", 2), ("frame-level", 2), ("no-gan", 2)],
         "human": [("p2m", 2), ("no-gan", 2)]}

COLUMNS = [("angle_error", "angle err (deg)", "{:.2f}"), ("angle_error_body", "angle err w/o root", "{:.2f}"),
           ("swing_error", "bone direction err (deg)", "{:.2f}"),
           ("rr_error", "root-rel err x1000/H²", "{:.2f}"),
           ("global_error", "global err x1000/H²", "{:.2f}"), ("jitter", "jitter x100", "{:.3f}"),
           ("contact", "contact vs source", "{:.1%}"), ("contact_gt", "contact vs GT", "{:.1%}"),
           ("foot_height", "planted-foot height %H", "{:.2f}"), ("penetration", "penetration", "{:.1%}"),
           ("foot_slide", "foot slide %H/frame", "{:.3f}"), ("precision", "precision@ε", "{:.1%}"),
           ("recall", "recall@ε", "{:.1%}")]


def run(cmd, log=None):
    if log:
        with open(log, "w") as f:
            r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    else:
        r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"failed ({r.returncode}): {' '.join(cmd)}" + (f"; see {log}" if log else f": {r.stderr}"))
    return r


def train(p2m, pair_dir, info, variant, seed, steps, threads, models):
    name = f"{os.path.basename(pair_dir)}-{variant}-s{seed}"
    out = os.path.join(models, name + ".p2m")
    if os.path.exists(os.path.join(models, name + ".seconds")):  # written once the training has finished
        return name
    # A model file without it is the checkpoint of an interrupted training: continue that (bit-identically).
    resume = ["--resume"] if os.path.exists(out) else []
    t0 = time.time()
    run([p2m, "train", "--source", *info["train"], "--target", os.path.join(pair_dir, "target_poses.bvh"),
         "--out", out, "--steps", str(steps), "--seed", str(seed), "--threads", str(threads),
         "--progress-every", "25", *VARIANTS[variant], *resume], log=os.path.join(models, name + ".train.log"))
    with open(os.path.join(models, name + ".seconds"), "w") as f:
        f.write(f"{time.time() - t0:.0f}\n")
    return name


def has_cleanup(p2m):
    r = subprocess.run([p2m, "retarget", "--help"], capture_output=True, text=True)
    return "--cleanup" in r.stdout


def retarget(p2m, pair_dir, info, model, pred_dir, extra=()):
    os.makedirs(pred_dir, exist_ok=True)
    for clip in info["eval"]:
        out = os.path.join(pred_dir, clip + ".bvh")
        if not os.path.exists(out):
            run([p2m, "retarget", "--model", model, "--input", os.path.join(pair_dir, "eval_src", clip + ".bvh"),
                 "--out", out, *extra])


def scored(pair_dir, pred_dir):
    """gt_metrics.evaluate, cached in PRED_DIR/metrics.json (the predictions there are written once)."""
    cache = os.path.join(pred_dir, "metrics.json")
    if os.path.exists(cache):
        with open(cache) as f:
            return json.load(f)
    r = gt_metrics.evaluate(pair_dir, pred_dir)
    with open(cache + ".tmp", "w") as f:
        json.dump(r, f)
    os.replace(cache + ".tmp", cache)
    return r


def history(p2m, model):
    r = run([p2m, "eval", "--model", model, "--history"])
    return json.loads(r.stdout)["history"]


def mean_spread(values):
    v = np.array(values, dtype=float)
    return float(v.mean()), (float(v.max() - v.min()) if len(v) > 1 else None)


def fmt(col_fmt, v, spread):
    s = col_fmt.format(v)
    if spread is not None:
        s += " ± " + col_fmt.format(spread / 2)
    return s


def table_html(rows):
    head = "".join(f"<th>{html.escape(t)}</th>" for _, t, _ in COLUMNS)
    out = [f"<table><tr><th>variant</th><th>seeds</th><th>train s</th>{head}</tr>"]
    for r in rows:
        cells = "".join(f"<td>{fmt(f, *r['cols'][k])}</td>" for k, _, f in COLUMNS)
        out.append(f"<tr><td>{html.escape(r['label'])}</td><td>{r['seeds']}</td><td>{r['seconds']}</td>{cells}</tr>")
    out.append("</table>")
    return "\n".join(out)


def table_md(rows):
    head = "| variant | seeds | " + " | ".join(t for _, t, _ in COLUMNS) + " |"
    out = [head, "|" + "---|" * (len(COLUMNS) + 2)]
    for r in rows:
        out.append(f"| {r['label']} | {r['seeds']} | " + " | ".join(fmt(f, *r["cols"][k]) for k, _, f in COLUMNS) + " |")
    return "\n".join(out)


def plot_pr(pair, results, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for key, res in results.items():
        m = res[0]["mean"]
        style = dict(lw=2.2) if key in ("p2m", "gt") else dict(lw=1.2)
        axes[0].plot(m["epsilons"], m["precision_curve"], label=LABEL[key], **style)
        axes[1].plot(m["epsilons"], m["recall_curve"], label=LABEL[key], **style)
    for ax, t in zip(axes, ("precision", "recall")):
        ax.axvline(gt_metrics.NAMED_EPSILON, color="grey", ls=":", lw=1)
        ax.set_xlabel("ε (mean joint distance / H)")
        ax.set_title(f"{pair}: {t} against the training pose set")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plot_joints(pair, results, path):
    keys = [k for k in ("p2m", "frame-level", "no-gan") if k in results]
    joints = list(results[keys[0]][0]["mean"]["angle_error_per_joint"])
    x = np.arange(len(joints))
    fig, ax = plt.subplots(figsize=(10, 3.4))
    w = 0.8 / len(keys)
    for i, k in enumerate(keys):
        v = [np.mean([r["mean"]["angle_error_per_joint"][j] for r in results[k]]) for j in joints]
        ax.bar(x + i * w, v, w, label=LABEL[k])
    # The method's error without twist: where a bar stands far above its mark, the bone points right and
    # turns about itself wrongly.
    sw = [np.mean([r["mean"]["swing_error_per_joint"].get(j, np.nan) for r in results["p2m"]]) for j in joints]
    ax.plot(x, sw, "k_", markersize=9, markeredgewidth=2, label=f"{LABEL['p2m']}: bone direction only")
    ax.set_xticks(x + 0.4 - w / 2)
    ax.set_xticklabels([j.replace("mixamorig:", "") for j in joints], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("angle error (deg)")
    ax.set_title(f"{pair}: joint angle error per matched joint (held-out clips)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plot_contacts(pair, results, clip_index, path, frames=300):
    keys = [k for k in ("p2m", "frame-level", "no-gan") if k in results]
    clip = results[keys[0]][0]["clips"][clip_index]
    strips = clip["contact_strips"]
    feet = len(strips["source"])
    rows = [("source", strips["source"]), ("ground truth", strips["gt"])]
    rows += [(LABEL[k], results[k][0]["clips"][clip_index]["contact_strips"]["target"]) for k in keys]
    fig, axes = plt.subplots(len(rows), 1, figsize=(10, 0.55 * feet * len(rows) / 2 + 1.0), sharex=True)
    src = np.array(strips["source"])[:, :frames]
    for ax, (name, s) in zip(axes, rows):
        s = np.array(s)[:, :frames]
        img = np.ones(s.shape + (3,))
        img[s == 1] = (0.95, 0.7, 0.1)  # contact
        if name != "source":
            img[(s != src)] = (0.85, 0.15, 0.15)  # disagrees with the source
        ax.imshow(img, aspect="auto", interpolation="nearest")
        ax.set_yticks([])
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
    axes[-1].set_xlabel(f"frame (30 fps) of {clip['clip']}; yellow: contact, red: disagrees with the source")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plot_losses(pair, hist, path):
    terms = [("generator_total", "G total"), ("cycle", "cycle"), ("ee_offset", "ee offset"),
             ("discriminator_pose_total", "D_P total")]
    fig, axes = plt.subplots(1, len(terms), figsize=(12, 2.8))
    for ax, (k, t) in zip(axes, terms):
        for name, h in hist.items():
            if not h:
                continue
            steps = [r["step"] for r in h]
            v = np.array([r[k] for r in h])
            n = max(1, len(v) // 30)
            smooth = np.convolve(v, np.ones(n) / n, mode="valid")
            ax.plot(steps[n - 1:], smooth, label=name, lw=1)
        ax.set_title(t, fontsize=9)
        ax.set_xlabel("step", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6)
    fig.suptitle(f"{pair}: loss history from the model files (running mean)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def film_strip(p2m, pair_dir, clip, preds, frames, path, tmp):
    """One row per prediction (label, bvh): `p2m render --input SRC --target PRED` at each frame."""
    src = os.path.join(pair_dir, "eval_src", clip + ".bvh")
    rows = []
    for label, bvh_path in preds:
        row = []
        for f in frames:
            png = os.path.join(tmp, f"{abs(hash((label, f)))}.png")
            run([p2m, "render", "--input", src, "--target", bvh_path, "--frame", str(f), "--out", png,
                 "--size", "400x240"])
            row.append(plt.imread(png)[..., :3])
        rows.append((label, np.concatenate(row, axis=1)))
    fig, axes = plt.subplots(len(rows), 1, figsize=(4 * len(frames), 2.5 * len(rows)))
    for ax, (label, img) in zip(np.atleast_1d(axes), rows):
        ax.imshow(img)
        ax.set_axis_off()
        ax.set_title(f"source (blue) and {label} (orange), frames {', '.join(map(str, frames))}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=60)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--models")
    ap.add_argument("--pairs", default="dog,dog-temporal,human")
    ap.add_argument("--seeds2", action="store_true", help="a second seed for the dog's p2m and frame-level")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2, help="trainings at once")
    ap.add_argument("--no-train", action="store_true", help="report only on the models already in --models")
    ap.add_argument("--retarget-p2m", help="the p2m that retargets (e.g. a build with `retarget --cleanup`); "
                                           "default BUILD's")
    a = ap.parse_args()
    t_start = time.time()
    p2m = os.path.abspath(os.path.join(a.build, "bin", "p2m"))
    out = os.path.abspath(a.out)
    models = os.path.abspath(a.models or os.path.join(out, "models"))
    paired = os.path.join(out, "paired")
    os.makedirs(models, exist_ok=True)
    pairs = a.pairs.split(",")
    infos = {}
    for pair in pairs:
        if not os.path.exists(os.path.join(paired, pair, "pair.json")):
            make_paired.build(pair, make_paired.PAIRS[pair], os.path.join(HERE, "..", "..", "..", "shared", "data"),
                              paired)
        with open(os.path.join(paired, pair, "pair.json")) as f:
            infos[pair] = json.load(f)

    jobs = [(pair, v, s) for pair in pairs for v, s in RUNS[pair] + (SEED2[pair] if a.seeds2 else [])]
    if a.no_train:  # only the models already trained (a finished run leaves NAME.seconds beside NAME.p2m)
        missing = [j for j in jobs if not os.path.exists(os.path.join(models, f"{j[0]}-{j[1]}-s{j[2]}.seconds"))]
        jobs = [j for j in jobs if j not in missing]
        for p, v, s in missing:
            print(f"not trained, left out: {p}-{v}-s{s}")
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(train, p2m, os.path.join(paired, p), infos[p], v, s, a.steps, a.threads, models)
                for p, v, s in jobs]
        for f in futs:
            print("trained", f.result(), flush=True)

    rp2m = os.path.abspath(a.retarget_p2m) if a.retarget_p2m else p2m
    cleanup = has_cleanup(rp2m)
    sections, md_tables, verdicts, budgets = [], [], [], set()
    for pair in pairs:
        pair_dir = os.path.join(paired, pair)
        info = infos[pair]
        results, hist, seconds = {}, {}, {}
        for p, v, s in jobs:
            if p != pair:
                continue
            name = f"{pair}-{v}-s{s}"
            model = os.path.join(models, name + ".p2m")
            # Every variant as `p2m retarget` writes it (cleanup on where it exists); the method raw beside it.
            pred_dir = os.path.join(out, "pred", name)
            retarget(rp2m, pair_dir, info, model, pred_dir, ["--cleanup", "on"] if cleanup else [])
            results.setdefault(v, []).append(scored(pair_dir, pred_dir))
            if cleanup and v == "p2m":
                raw_dir = os.path.join(out, "pred", name + "-raw")
                retarget(rp2m, pair_dir, info, model, raw_dir, ["--cleanup", "off"])
                results.setdefault("no-cleanup", []).append(scored(pair_dir, raw_dir))
            hist[f"{v} s{s}"] = history(p2m, model)
            budgets.add(hist[f"{v} s{s}"][-1]["step"] if hist[f"{v} s{s}"] else 0)
            with open(os.path.join(models, name + ".seconds")) as f:
                seconds.setdefault(v, []).append(f.read().strip())
        results["gt"] = [scored(pair_dir, os.path.join(pair_dir, "eval_gt"))]
        with open(os.path.join(out, f"{pair}_metrics.json"), "w") as f:
            json.dump({k: [{"mean": r["mean"], "clips": [{x: y for x, y in c.items() if x != "contact_strips"}
                                                         for c in r["clips"]]} for r in v]
                       for k, v in results.items()}, f, indent=1)
        rows = []
        for key in ["p2m", "frame-level", "no-gan", "no-dm-to-g", "no-contact", "no-ee", "no-cleanup", "gt"]:
            if key not in results:
                continue
            rs = results[key]
            cols = {k: mean_spread([r["mean"][k] for r in rs]) for k, _, _ in COLUMNS}
            sec = "/".join(seconds.get(key if key != "no-cleanup" else "p2m", ["-"]))
            rows.append(dict(label=LABEL[key], seeds=len(rs) if key != "gt" else "-", cols=cols, seconds=sec, key=key))
        plot_pr(pair, {k: v for k, v in results.items()}, os.path.join(out, f"{pair}_pr.png"))
        plot_joints(pair, results, os.path.join(out, f"{pair}_joints.png"))
        walk = int(np.argmax([c["source_contact_share"] for c in results["p2m"][0]["clips"]]))
        plot_contacts(pair, results, walk, os.path.join(out, f"{pair}_contacts.png"))
        plot_losses(pair, hist, os.path.join(out, f"{pair}_losses.png"))
        clip = info["eval"][walk]
        preds = [(LABEL["p2m"], os.path.join(out, "pred", f"{pair}-p2m-s1", clip + ".bvh"))]
        if "frame-level" in results:
            preds.append((LABEL["frame-level"], os.path.join(out, "pred", f"{pair}-frame-level-s1", clip + ".bvh")))
        preds.append(("ground truth", os.path.join(pair_dir, "eval_gt", clip + ".bvh")))
        film_strip(p2m, pair_dir, clip, preds, [40, 80, 120, 160], os.path.join(out, f"{pair}_film.png"),
                   os.path.join(out, "pred"))
        # The acceptance of issue 14 on this pair.
        m = {r["key"]: r["cols"] for r in rows}
        lines = []
        if "frame-level" in m and pair.startswith("dog"):
            p, f = m["p2m"], m["frame-level"]
            lines.append(("global error: method <= frame-level", p["global_error"][0] <= f["global_error"][0],
                          f"{p['global_error'][0]:.2f} vs {f['global_error'][0]:.2f}"))
            lines.append(("joint angle error: method < frame-level", p["angle_error"][0] < f["angle_error"][0],
                          f"{p['angle_error'][0]:.2f} vs {f['angle_error'][0]:.2f} deg"))
            lines.append(("root-relative error: method < frame-level", p["rr_error"][0] < f["rr_error"][0],
                          f"{p['rr_error'][0]:.2f} vs {f['rr_error'][0]:.2f}"))
            lines.append(("joint angle error < 10 deg", p["angle_error"][0] < 10, f"{p['angle_error'][0]:.2f} deg"))
        if "no-gan" in m:
            # By the seeds' extremes: the method's worst seed above no-gan's best.
            worst = min(r["mean"]["precision"] for r in results["p2m"])
            best = max(r["mean"]["precision"] for r in results["no-gan"])
            lines.append((f"precision at ε = {gt_metrics.NAMED_EPSILON} H: method's lowest seed > no-gan's highest",
                          worst > best, f"{worst:.1%} vs {best:.1%}"))
        verdicts.append((pair, lines))
        oracle_frames = gt_metrics.pose_set_oracle_frames(pair_dir)
        oracle = float(np.concatenate(list(oracle_frames.values())).mean())
        per_clip = "; ".join(f"{name} {e.mean():.2f} (median {np.median(e):.2f})" for name, e in oracle_frames.items())
        floor = (f"Nearest training pose (an oracle: every held-out frame replaced by the pose of the target's pose set "
                 f"nearest its ground truth in joint angles): {oracle:.2f} deg w/o root, against the method's "
                 f"{m['p2m']['angle_error_body'][0]:.2f}. What picking poses from the set can reach at best. Per "
                 f"clip: {per_clip}. The bone direction error is the angle error without the turn of each bone "
                 f"about itself (twist), which moves no joint.")
        md_tables.append((pair, table_md(rows) + "\n\n" + floor))
        ver = "".join(f"<li class='{'pass' if ok else 'fail'}'>{'holds' if ok else 'does not hold'}: "
                      f"{html.escape(t)} ({html.escape(v)})</li>" for t, ok, v in lines)
        gt_m = results["gt"][0]["mean"]
        sections.append(f"""
<h2>{pair}: {html.escape(', '.join(info['eval']))} (held out), H = {gt_m['H']:.1f}</h2>
<p>Trained on {len(info['train'])} source clips and a pose set of {info['poses']} shuffled ground-truth poses of
the training clips; scored on {sum(c['frames'] for c in results['gt'][0]['clips'])} held-out frames at 30 fps.
Means over the held-out clips (frame-weighted); with two seeds the mean ± half the range.</p>
{table_html(rows)}
<p>{html.escape(floor)}</p>
<ul>{ver}</ul>
<img src="{pair}_pr.png" alt="precision/recall"><br>
<img src="{pair}_joints.png" alt="per-joint errors"><br>
<img src="{pair}_contacts.png" alt="contact strips"><br>
<img src="{pair}_losses.png" alt="loss curves"><br>
<img src="{pair}_film.png" alt="film strip" class="film">""")
    elapsed = time.time() - t_start
    cleanup_note = ("every variant is scored as `p2m retarget --cleanup on` writes it; 'no cleanup' is the "
                    "method's raw output (`--cleanup off`)"
                    if cleanup else "this p2m has no `retarget --cleanup`: every row is the raw network output "
                                    "and the no-cleanup ablation is not measured")
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>Pose-to-Motion paired benchmark</title>
<style>body{{font-family:sans-serif;max-width:1300px;margin:1em auto;color:#222}}
table{{border-collapse:collapse;font-size:12px;margin:0.5em 0}}td,th{{border:1px solid #bbb;padding:3px 6px;text-align:right}}
td:first-child,th:first-child{{text-align:left}}th{{background:#eee}}.pass{{color:#070}}.fail{{color:#b00}}
img{{max-width:100%;margin:4px 0}}code{{background:#f3f3f3;padding:0 3px}}</style></head><body>
<h1>Pose-to-Motion: paired ground-truth benchmark</h1>
<p>Same motion on two skeletons, built by <code>tests/eval/make_paired.py</code> from the real data; ground truth
by the convention of the paper's Mixamo data (matched joints keep their local rotations, rest-pose differences
composed in; the root path scales by the leg ratio). Budget: <b>{'/'.join(map(str, sorted(budgets)))} steps</b> per model (batch 16,
--threads {a.threads}, {a.jobs} trainings at once), the same for every variant. Precision and recall at
ε = {gt_metrics.NAMED_EPSILON} H (named before this report's models were trained; see <code>gt_metrics.NAMED_EPSILON</code>). Metrics: <code>tests/eval/gt_metrics.py</code>; {cleanup_note}.
Report built in {elapsed / 60:.1f} min (including any training).</p>
{''.join(sections)}
</body></html>"""
    tmp = os.path.join(out, "index.html.tmp")
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, os.path.join(out, "index.html"))
    with open(os.path.join(out, "tables.md"), "w") as f:
        for pair, t in md_tables:
            f.write(f"### {pair}\n\n{t}\n\n")
        for pair, lines in verdicts:
            for t, ok, v in lines:
                f.write(f"- {pair}: {'holds' if ok else 'does not hold'}: {t} ({v})\n")
    print(f"wrote {os.path.join(out, 'index.html')} ({elapsed / 60:.1f} min)")
    for pair, lines in verdicts:
        for t, ok, v in lines:
            print(f"{pair}: {'holds' if ok else 'DOES NOT HOLD'}: {t} ({v})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
