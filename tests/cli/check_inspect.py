#!/usr/bin/env python3
"""Acceptance check of `p2m inspect`: for every BVH under the data folders, the joint and frame
counts equal the file's own header, and `--positions F` equals an independent forward
kinematics written here from scratch (4x4 matrices, per-axis rotation matrices), within
1e-4 of the skeleton height. Standard library only."""
import json, math, subprocess, sys, pathlib


def axis_matrix(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == 'X':
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == 'Y':
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def parse_bvh(path):
    """Returns (joints, end_sites, frames, header_frames, rows). Each node: name, parent, offset, channels."""
    tokens = pathlib.Path(path).read_text(errors='replace').split()
    i = 0
    nodes, stack = [], []
    header_joints = 0
    while tokens[i] != 'MOTION':
        t = tokens[i]
        if t in ('ROOT', 'JOINT'):
            header_joints += 1
            nodes.append({'name': tokens[i + 1], 'parent': stack[-1] if stack else -1, 'end': False, 'channels': []})
            i += 2
        elif t == 'End':
            nodes.append({'name': None, 'parent': stack[-1], 'end': True, 'channels': []})
            i += 2
        elif t == '{':
            stack.append(len(nodes) - 1)
            i += 1
        elif t == '}':
            stack.pop()
            i += 1
        elif t == 'OFFSET':
            nodes[stack[-1]]['offset'] = [float(x) for x in tokens[i + 1:i + 4]]
            i += 4
        elif t == 'CHANNELS':
            n = int(tokens[i + 1])
            nodes[stack[-1]]['channels'] = tokens[i + 2:i + 2 + n]
            i += 2 + n
        else:
            i += 1
    frames = int(tokens[i + 2])
    i += 6  # MOTION Frames: N Frame Time: t
    nchan = sum(len(n['channels']) for n in nodes)
    values = [float(x) for x in tokens[i:i + frames * nchan]]
    return nodes, header_joints, frames, nchan, values


def fk(nodes, row):
    pos, rot = [None] * len(nodes), [None] * len(nodes)
    k = 0
    for j, n in enumerate(nodes):
        t = list(n['offset'])
        r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        for ch in n['channels']:
            v = row[k]
            k += 1
            if ch.lower().endswith('position'):
                t['XYZ'.index(ch[0].upper())] = v
            else:
                r = mat_mul(r, axis_matrix(ch[0].upper(), v))
        p = n['parent']
        if p < 0:
            pos[j], rot[j] = t, r
        else:
            d = mat_vec(rot[p], t)
            pos[j] = [pos[p][a] + d[a] for a in range(3)]
            rot[j] = mat_mul(rot[p], r)
    return pos


def main():
    p2m, folders = sys.argv[1], sys.argv[2:]
    for d in folders:
        if not pathlib.Path(d).is_dir():
            print(f'missing data folder {d} (../shared/data: see docs/data.md to obtain it; samples/: the project\'s own)',
                  file=sys.stderr)
            sys.exit(1)
    files = sorted(f for d in folders for f in pathlib.Path(d).rglob('*.bvh'))
    assert files, 'no BVH files found under ' + ' '.join(folders)
    failures = 0
    for f in files:
        nodes, header_joints, frames, nchan, values = parse_bvh(f)
        for frame in sorted({0, frames // 2, frames - 1}):
            out = subprocess.run([p2m, 'inspect', str(f), '--json', '--positions', str(frame)],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                print(f'FAIL {f}: p2m exited {out.returncode}: {out.stderr.strip()}')
                failures += 1
                break
            js = json.loads(out.stdout)
            if js['joints'] != header_joints or js['frames'] != frames:
                print(f"FAIL {f}: joints {js['joints']} vs header {header_joints}, frames {js['frames']} vs {frames}")
                failures += 1
                break
            expected = fk(nodes, values[frame * nchan:(frame + 1) * nchan])
            ours = js['positions']['joints'] + js['positions']['end_sites']
            order = [j for j, n in enumerate(nodes) if not n['end']] + [j for j, n in enumerate(nodes) if n['end']]
            tol = 1e-4 * js['height']
            worst = max(math.dist(ours[i], expected[j]) for i, j in enumerate(order))
            if worst > tol:
                print(f'FAIL {f} frame {frame}: max position error {worst:.3g} > {tol:.3g}')
                failures += 1
        print(f'ok   {f.name}: {header_joints} joints, {frames} frames')
    print(f'{len(files) - failures} passed, {failures} failed')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
