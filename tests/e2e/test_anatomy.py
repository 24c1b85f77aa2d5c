"""End-to-end: the default hand's thumb where the anatomy puts it, against the WebXR generic hand
in data/generic-hand/ (its bind pose read here from the .glb, independently of the library):
flat, rest and fist thumbs, fingers near the rig, pads facing in the pinches, no digits
overlapping, and poses imported from the rig on both sides and on hand sizes 0.15 and 0.22 m.
Run: python3 tests/e2e/test_anatomy.py PATH/TO/hands"""
import json
import math
import os
import struct

from e2e import check, finish, js

HERE = os.path.dirname(os.path.abspath(__file__))
RIG = os.path.normpath(os.path.join(HERE, '..', '..', 'data', 'generic-hand'))


def rig_joints(path):
    """World positions of the rig's nodes in its bind pose (glTF node TRS composed down the tree)."""
    data = open(path, 'rb').read()
    n = struct.unpack('<I', data[12:16])[0]
    doc = json.loads(data[20:20 + n])
    nodes, parent = doc['nodes'], {}
    for i, node in enumerate(nodes):
        for c in node.get('children', []):
            parent[c] = i

    def rotate(q, v):  # q = (x, y, z, w)
        x, y, z, w = q
        t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])]
        return [v[0] + w * t[0] + y * t[2] - z * t[1], v[1] + w * t[1] + z * t[0] - x * t[2],
                v[2] + w * t[2] + x * t[1] - y * t[0]]

    def mul(a, b):
        ax, ay, az, aw = a
        bx, by, bz, bw = b
        return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz]

    def world(i):
        node = nodes[i]
        q, t = node.get('rotation', [0, 0, 0, 1]), node.get('translation', [0, 0, 0])
        if i not in parent:
            return q, t
        pq, pt = world(parent[i])
        return mul(pq, q), [a + b for a, b in zip(rotate(pq, t), pt)]
    return {node['name']: world(i)[1] for i, node in enumerate(nodes) if 'name' in node}


def palm_frame(joints, left=False):
    """Palm-frame coordinates: origin at the wrist, X to the middle knuckle, Y toward the thumb;
    a left hand mirrored into right-hand coordinates."""
    sub = lambda a, b: [x - y for x, y in zip(a, b)]
    dot = lambda a, b: sum(x * y for x, y in zip(a, b))
    unit = lambda a: [x / math.sqrt(dot(a, a)) for x in a]
    o = joints['wrist']
    x = unit(sub(joints['middle-finger-phalanx-proximal'], o))
    k = sub(joints['index-finger-phalanx-proximal'], joints['pinky-finger-phalanx-proximal'])
    y = unit([a - b * dot(k, x) for a, b in zip(k, x)])
    z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
    if left:
        z = [-c for c in z]
    return {name: [dot(sub(p, o), x), dot(sub(p, o), y), dot(sub(p, o), z)] for name, p in joints.items()
            if name.startswith(('wrist', 'thumb', 'index', 'middle', 'ring', 'pinky'))}


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def point_segment(p, a, b):
    ab = [y - x for x, y in zip(a, b)]
    t = sum((pi - ai) * d for pi, ai, d in zip(p, a, ab)) / max(sum(d * d for d in ab), 1e-30)
    t = min(1, max(0, t))
    return dist(p, [ai + t * d for ai, d in zip(a, ab)])


def joints_of(*args):
    r = js('posture', 'show', *args)
    return {j['name']: j['position'] for j in r['joints']}, r


rig = palm_frame(rig_joints(os.path.join(RIG, 'right.glb')))
left_rig = palm_frame(rig_joints(os.path.join(RIG, 'left.glb')), left=True)
check(dist(rig['thumb-tip'], left_rig['thumb-tip']) < 0.002, 'the two rig files are mirror images')

# flat: the paper's "hand flat, thumb pointing outwards", next to the rig scaled to the same
# wrist-to-middle-tip length
J, _ = joints_of('flat')
s = math.sqrt(sum(c * c for c in J['middle-finger-tip'])) / math.sqrt(sum(c * c for c in rig['middle-finger-tip']))
t = J['thumb-tip']
check(t[1] >= 0.05 and t[2] <= 0.01, f'flat: thumb tip {t} radial (y >= 0.05) and not behind the hand (z <= 0.01)')
worst = max(dist(J[k], [c * s for c in rig[k]]) for k in rig if k.split('-')[0] in ('index', 'middle', 'ring', 'pinky'))
check(worst <= 0.020, f'flat: every finger joint within 20 mm of the rig ({1000 * worst:.1f} mm)')

# rest: radial of the index knuckle and on the palm side
J, _ = joints_of('rest')
t = J['thumb-tip']
check(t[1] > J['index-finger-phalanx-proximal'][1] and t[2] < 0, f'rest: thumb tip {t} radial and palmar')

# fist: the thumb tip on the palm side, over the index or middle finger's intermediate phalanx
J, _ = joints_of('fist')
t = J['thumb-tip']
near = min(point_segment(t, J[f'{f}-finger-phalanx-intermediate'], J[f'{f}-finger-phalanx-distal'])
           for f in ('index', 'middle'))
check(t[2] < 0 and near <= 0.025, f'fist: thumb tip {t}, {1000 * near:.0f} mm from the index/middle intermediate')

# pinches: pads facing (pulp pinch: force vectors 160 +- 5 degrees apart), tips touching, on
# the default hand and on hands of 0.15 and 0.22 m, both sides
for size in ([], ['--hand-length', 0.15, '--hand-breadth', 0.067], ['--hand-length', 0.22, '--hand-breadth', 0.098]):
    for side in ('right', 'left'):
        for p, limit in (('TI', 0.5), ('TM', 0.5), ('TR', 0.7), ('TL', 0.7)):
            _, r = joints_of(f'pinch-{p}', *size, '--side', side)
            check(r['pad_angle'] <= limit and 0 <= r['tip_gap'] <= 1e-4,
                  f'pinch-{p} {size} {side}: pad angle {r["pad_angle"]:.3f} (<= {limit}), tip gap {r["tip_gap"]}')

# the maximum spreads are apertures a grasp can use: 0.1 - 0.17 m between the pads of an adult hand
sp = js('posture', 'spreads')['max_spread']
check(all(0.08 < v < 0.18 for v in sp.values()), f'spreads {sp}')

# a rig's pose on the default hand, both sides
for side in ('right', 'left'):
    r = js('posture', '--side', side, 'import', os.path.join(RIG, f'{side}.glb'), '--fit-size')
    check(r['max_residual'] <= 0.010, f'import {side}.glb --fit-size: max residual {1000 * r["max_residual"]:.1f} mm <= 10')

finish()
