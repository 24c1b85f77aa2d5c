"""End-to-end checks of hands model / fk / ik: JSON keys, FK -> IK round trips for every
finger, left-hand mirroring, clamped targets, model files, and bad arguments."""
import json
import math
import os
import random
import tempfile

from e2e import run, js, check, finish

FINGERS = ['thumb', 'index', 'middle', 'ring', 'little']


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


# --- model
m = js('model')
check(set(m['fingers']) == set(FINGERS), 'model lists the five digits')
check(m['hand_length'] == 0.19 and m['hand_breadth'] == 0.085 and m['side'] == 'right', 'model defaults')
for f in FINGERS:
    d = m['fingers'][f]
    check(len(d['dh']) == (5 if f == 'thumb' else 4), f'{f}: DH rows')
    check(0.05 < d['reach'] < 0.15, f'{f}: reach {d["reach"]}')
    check(all(r['lower'] <= r['upper'] for r in d['dh']), f'{f}: limits ordered')
    if f != 'thumb':
        check(abs(d['reach'] - sum(d['lengths'])) < 1e-12, f'{f}: reach of the straight finger = sum of phalanges')
        check(d['coupling'] == {'kind': 'linear', 'ratio': 2 / 3}, f'{f}: coupling')
small = js('model', '--hand-length', 0.15, '--hand-breadth', 0.07, '--side', 'left')
check(small['side'] == 'left' and abs(small['fingers']['index']['reach'] / m['fingers']['index']['reach'] - 0.15 / 0.19) < 1e-12,
      'model scales with the hand length')
rc, out, err = run('model')
check(rc == 0 and 'index' in out and 'coupled' in out, 'model prints a readable table')
# the presets: the paper's hand squares the finger pads (tip alpha 0) and flattens the palm; the
# default turns the index pad 12 degrees toward the thumb
paper = js('model', '--preset', 'paper')
check(all(paper['fingers'][f]['dh'][3]['alpha'] == 0 and paper['fingers'][f]['base']['position'][2] == 0
          for f in FINGERS[1:]), 'preset paper: pads square, knuckles in the palm plane')
check(abs(m['fingers']['index']['dh'][3]['alpha'] - math.radians(12)) < 0.005, 'anatomical: index pad turned 12 deg')

# --- fk -> ik round trips
rnd = random.Random(3)
for f in FINGERS:
    for side in ['right', 'left']:
        for _ in range(4):
            if f == 'thumb':
                q = [rnd.uniform(-0.2, 0.6), rnd.uniform(0.1, 0.6), rnd.uniform(0, 0.5), rnd.uniform(0, 0.5), rnd.uniform(0, 0.6)]
            else:
                q = [rnd.uniform(-0.1, 0.1), rnd.uniform(0, 1.2), rnd.uniform(0.1, 1.3)]
            fk = js('fk', '--finger', f, '--angles', *q, '--side', side)
            check(fk['finger'] == f and len(fk['angles']) == (5 if f == 'thumb' else 4), f'fk {f}: keys')
            if f != 'thumb':
                check(abs(fk['angles'][3] - 2 / 3 * q[2]) < 1e-12, f'fk {f}: q4 follows the coupling')
            ik = js('ik', '--finger', f, '--target', *fk['tip'], '--side', side)
            check(ik['status'] == 'reached', f'ik {f} {side}: status {ik["status"]}')
            tol = 1e-5 if f == 'thumb' else 1e-6
            check(ik['error'] <= tol and dist(ik['tip'], fk['tip']) <= tol, f'ik {f} {side}: error {ik["error"]}')
            if f != 'thumb':
                a = ik['angles']
                check(abs(a[3] - 2 / 3 * a[2]) <= 1e-9, f'ik {f}: coupling')

# left = mirror of right
r = js('fk', '--finger', 'ring', '--angles', 0.05, 0.7, 0.8)
l = js('fk', '--finger', 'ring', '--angles', 0.05, 0.7, 0.8, '--side', 'left')
check(dist(l['tip'], [r['tip'][0], -r['tip'][1], r['tip'][2]]) < 1e-15, 'left hand mirrors y')

# unreachable: clamped, exit 0, the error is the distance left
for f in ['index', 'thumb']:
    ik = js('ik', '--finger', f, '--target', 0.5, 0, 0)
    check(ik['status'] == 'clamped' and ik['error'] > 0.2 and abs(dist(ik['tip'], [0.5, 0, 0]) - ik['error']) < 1e-12,
          f'ik {f}: far target clamped')

# thumb pad direction
ik = js('ik', '--finger', 'thumb', '--target', 0.09, 0.03, -0.06, '--direction', 0, 0, 1)
check(ik['status'] in ('reached', 'clamped') and 'error' in ik, 'ik thumb with a direction')

# model files: save, use, break
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, 'hand.json')
    rc, out, err = run('model', '--save', path)
    check(rc == 0 and os.path.exists(path), 'model --save writes the file')
    doc = json.load(open(path))
    check(doc['schema'] == 'hands.hand-model' and doc['version'] == 1, 'saved schema and version')
    a = js('fk', '--finger', 'middle', '--angles', 0, 0.5, 0.5)
    b = js('fk', '--finger', 'middle', '--angles', 0, 0.5, 0.5, '--model', path)
    check(a['tip'] == b['tip'], 'a saved model gives the same FK')
    doc['fingers']['index']['links'][2]['a'] = -0.01
    json.dump(doc, open(path, 'w'))
    rc, out, err = run('fk', '--finger', 'index', '--angles', 0, 0, 0, '--model', path)
    check(rc == 1 and 'fingers.index.links[2].a' in err and out == '', f'bad model file named: {err.strip()}')

# bad arguments: usage on stderr, exit 2, nothing on stdout
bad = [
    (['fk', '--finger', 'pinky', '--angles', 0, 0, 0], 'pinky'),
    (['fk', '--finger', 'index', '--angles', 0, 0], '3 angles'),
    (['fk', '--finger', 'thumb', '--angles', 0, 0, 0], '5 angles'),
    (['fk', '--finger', 'index', '--angles', 0, 'abc', 0], 'abc'),
    (['fk', '--finger', 'index', '--angles', 0, 2.5, 0], 'q2'),
    (['fk', '--finger', 'thumb', '--angles', 0, 0.3, 0.2, 0.2, 3], 'q5'),
    (['fk', '--angles', 0, 0, 0], '--finger'),
    (['ik', '--finger', 'index'], '--target'),
    (['ik', '--finger', 'index', '--target', 0.1, 0], '3 numbers'),
    (['ik', '--finger', 'index', '--target', 'nan', 0, 0], 'nan'),
    (['ik', '--finger', 'ring', '--target', 0.1, 0, 0, '--direction', 0, 0, 1], 'thumb only'),
    (['model', '--hand-length', 0.5], 'hand_length'),
    (['model', '--side', 'up'], '--side'),
    (['model', '--preset', 'flat'], '--preset'),
    (['model', '--frobnicate'], 'frobnicate'),
]
for args, needle in bad:
    rc, out, err = run(*args, '--json')
    check(rc == 2 and needle in err and 'usage' in err and out == '', f'hands {" ".join(map(str, args))}: rc={rc} err={err.strip()[:80]}')

finish()
