#!/usr/bin/env python3
"""Writes a Z-up, metres copy of a Y-up, centimetre BVH (the MANN dog): the same motion as Blender
and many tools would write it. Every offset and position channel is scaled by --scale (default
0.01: cm -> m), and the root's translation and rotation are turned by +90 degrees about X (Y-up ->
Z-up: (x, y, z) -> (x, -z, y)). The root's rotation is rewritten in Z Y X order, which has no
gimbal lock for a creature standing along Z. Standard library only; generated at test time.

usage: make_zup_fixture.py IN.bvh OUT.bvh [--scale S]"""
import math
import sys


def axis(a, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return {'X': [[1, 0, 0], [0, c, -s], [0, s, c]],
            'Y': [[c, 0, s], [0, 1, 0], [-s, 0, c]],
            'Z': [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[a]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def zyx_degrees(r):
    """Angles (z, y, x) with r = Rz(z) Ry(y) Rx(x)."""
    y = math.asin(max(-1.0, min(1.0, -r[2][0])))
    return [math.degrees(math.atan2(r[1][0], r[0][0])), math.degrees(y), math.degrees(math.atan2(r[2][1], r[2][2]))]


TO_Z_UP = axis('X', 90)


def convert(lines, scale):
    out, channels, in_motion, root_seen = [], [], False, False
    root_channels_line = None
    for line in lines:
        s = line.strip()
        indent = line[:len(line) - len(line.lstrip())]
        if in_motion:
            if s.startswith('Frames') or s.startswith('Frame Time') or not s:
                out.append(line)
                continue
            values = [float(x) for x in s.split()]
            row, k = [], 0
            for j, chans in enumerate(channels):
                vals = values[k:k + len(chans)]
                k += len(chans)
                pos = [0.0, 0.0, 0.0]
                rot = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
                for c, v in zip(chans, vals):
                    if c.endswith('position'):
                        pos['XYZ'.index(c[0])] = v
                    else:
                        rot = mul(rot, axis(c[0], v))
                if j == 0:
                    p = apply(TO_Z_UP, [x * scale for x in pos])
                    row += p + zyx_degrees(mul(TO_Z_UP, rot))
                else:
                    row += [v * scale if c.endswith('position') else v for c, v in zip(chans, vals)]
            out.append(' '.join(repr(x) for x in row) + '\n')
            continue
        if s.startswith('OFFSET'):
            v = [float(x) * scale for x in s.split()[1:4]]
            if not root_seen:
                v = apply(TO_Z_UP, v)
                root_seen = True
            out.append(f'{indent}OFFSET {v[0]!r} {v[1]!r} {v[2]!r}\n')
        elif s.startswith('CHANNELS'):
            chans = s.split()[2:]
            if not channels:
                if sorted(c for c in chans if c.endswith('position')) != ['Xposition', 'Yposition', 'Zposition']:
                    sys.exit('make_zup_fixture: the root needs X, Y and Z position channels')
                chans_out = ['Xposition', 'Yposition', 'Zposition', 'Zrotation', 'Yrotation', 'Xrotation']
                out.append(f'{indent}CHANNELS 6 {" ".join(chans_out)}\n')
            else:
                out.append(line)
            channels.append(chans)
        elif s == 'MOTION':
            in_motion = True
            out.append(line)
        else:
            out.append(line)
    return out


def main():
    args = sys.argv[1:]
    scale = 0.01
    if '--scale' in args:
        i = args.index('--scale')
        scale = float(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    with open(args[0], newline='') as f:
        lines = [l.replace('\r\n', '\n') for l in f]
    with open(args[1], 'w') as f:
        f.writelines(convert(lines, scale))


if __name__ == '__main__':
    main()
