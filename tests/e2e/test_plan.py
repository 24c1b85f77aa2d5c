"""End-to-end: `hands plan` on scenes of a block on the table: the JSON keys of the issue, 24
candidates for a block (paper fig. 12), the pair of the bottom face rejected as blocked, the
chosen one feasible and cheapest, out-of-reach and picked-but-rejected cases failing with the
test named, a forced structure that does not fit listing the valid ones.
Run: python3 tests/e2e/test_plan.py PATH/TO/hands"""
import json
import math
import os
import tempfile

from e2e import check, finish, js, run

tmp = tempfile.mkdtemp()


def scene(name, **target):
    t = {'name': 'block', 'primitive': {'type': 'block', 'attributes': {'dx': 0.05, 'dy': 0.05, 'dz': 0.06}}}
    t.update(target)
    path = os.path.join(tmp, name)
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.scene', 'version': 1, 'target': t}, f)
    return path


block = scene('block.json')
p = js('plan', block)
for k in ('primitive', 'part', 'candidates', 'chosen', 'mode', 'structure', 'pinch_finger', 'preshape', 'arm'):
    check(k in p, f'plan --json has {k}')
cands = p['candidates']
check(len(cands) == 24, f'a block has 24 candidates, not {len(cands)}')
for c in cands:
    for k in ('index', 'part', 'surfaces', 'status', 'rejected_by', 'numbers', 'cost', 'wrist'):
        check(k in c, f'candidate {c.get("index")} has {k}')
check([c['index'] for c in cands] == list(range(24)), 'candidates indexed in order')
bottom = [c for c in cands if '-z' in (c['surfaces']['thumb'], c['surfaces']['fingers'])]
check(len(bottom) == 8 and all(c['rejected_by'] == 'free' for c in bottom), 'the bottom face pair: rejected as blocked')
feasible = [c for c in cands if c['status'] == 'feasible']
check(len(feasible) >= 1 and all(c['rejected_by'] is None and c['cost'] is not None for c in feasible), 'feasible ones have costs')
# the roll the pose took about the pinch line: one of the planner's 0, +-15, +-30, +-45 degrees
check(all(any(abs(c.get('roll', 9) - math.radians(d)) < 1e-4 for d in (0, 15, -15, 30, -30, 45, -45)) for c in feasible),
      f'feasible ones have their roll ({[c.get("roll") for c in feasible]})')
check(all(c['status'] == 'rejected' and c['cost'] is None for c in cands if c not in feasible), 'rejected ones have none')
# a power wrap's thumb: turned about a cylinder's axis by one of the wrap's 0.35 rad steps (up to
# 1.05 either way); a pinch has none
check(all(c.get('thumb_turn', 0) is None for c in feasible), 'a pinch has no thumb_turn')
wrap = js('plan', scene('cylinder.json', primitive={'type': 'cylinder', 'attributes': {'r': 0.04, 'h': 0.12}},
                        pose={'position': [0.35, -0.15, 0.06]}), '--mode', 'power')
turns = [c.get('thumb_turn') for c in wrap.get('candidates', []) if c['status'] == 'feasible']
check(turns and all(t is None or (abs(t) <= 1.05 + 1e-9 and abs(t / 0.35 - round(t / 0.35)) < 1e-9) for t in turns) and
      wrap['candidates'][wrap['chosen']].get('thumb_turn') is not None,
      f'a wrap\'s thumb_turn: steps of 0.35 rad, the chosen one placed ({turns})')
chosen = cands[p['chosen']]
check(chosen['status'] == 'feasible' and chosen['cost'] == min(c['cost'] for c in feasible), 'the cheapest is chosen')
check(len(p['preshape']) == 21 and len(p['arm']) == 7, 'preshape 21 angles, arm 7')
check(p['mode'] == 'palmar' and p['structure'].startswith(('pinch-', 'three-', 'four-', 'five-')), f'mode, structure {p["mode"]} {p["structure"]}')
rc, out, err = run('plan', block)
check(rc == 0 and 'chosen' in out and '24 candidates' in out, 'the text table')

# heavy: a 2 kg block (its mass given) is held in a power grasp; the default water-dense 0.15 kg one is not
heavy = scene('heavy.json', mass=2.0)
h = js('plan', heavy)
check(h['mode'] == 'power' and abs(h['grip_force'] - 2 * 2 * 9.81 / (2 * 0.5)) < 1e-9, f'2 kg: power ({h["mode"]}, {h["grip_force"]})')
check(p['mode'] == 'palmar' and p['grip_force'] < p['grip_strength'], 'the 0.15 kg water block: palmar')

# out of reach: every candidate rejected by the reach test; exit 1 and the count
far = scene('far.json', pose={'position': [1.5, 0, 0.03]})
rc, out, err = run('plan', far)
check(rc == 1 and '24 of 24 rejected by reach' in err, f'out of reach: exit 1 counting the rejections ({rc}, {err.strip()})')
rc, out, err = run('plan', far, '--json')
check(rc == 1 and json.loads(out)['chosen'] is None, 'out of reach --json: the candidates, chosen null')

# picking a rejected candidate names its test; picking a feasible one chooses it
rej = next(c['index'] for c in cands if c['rejected_by'] == 'free')
rc, out, err = run('plan', block, '--pick', rej)
check(rc == 1 and 'free' in err, f'--pick {rej}: rejected by free ({rc}, {err.strip()})')
q = js('plan', block, '--pick', feasible[-1]['index'])
check(q['chosen'] == feasible[-1]['index'], '--pick a feasible one')

# a forced structure that does not fit lists the valid ones
thin = scene('thin.json', primitive={'type': 'block', 'attributes': {'dx': 0.02, 'dy': 0.02, 'dz': 0.06}},
             pose={'position': [0.1, -0.2, 0.03]})
rc, out, err = run('plan', thin, '--structure', 'five-TIMRL')
check(rc == 2 and 'valid:' in err and 'pinch-TI' in err, f'--structure five-TIMRL on a 2 cm block ({rc}, {err.strip()})')

for bad in (['--mode', 'hook'], ['--structure', 'six'], ['--pick', '-1'], ['--frobnicate']):
    rc, out, err = run('plan', block, *bad)
    check(rc == 2 and 'usage' in err, f'bad usage {bad}: exit 2')
# the sample mug with the goal drink: its body and its handle are parts with candidates of their
# own, named by part; the chosen grasp holds the body by its side or the handle, never the rim:
# no feasible candidate touches the body's top or puts the palm over the opening
MUG = '/usr/share/mujoco/model/mug/mug.obj'
m = js('plan', MUG, '--units', 'cm', '--up', 'y', '--goal', 'drink')
parts = {c['part'] for c in m['candidates']}
check(parts == {'body', 'handle'}, f'the mug\'s candidates are named by part ({parts})')
chosen = m['candidates'][m['chosen']]
check(chosen['part'] == 'handle' or (chosen['part'] == 'body' and chosen['family'] == 'side'),
      f'drink takes the mug by the body\'s side or the handle ({chosen["part"]} {chosen["family"]})')
for c in m['candidates']:
    if c['part'] == 'body' and c['status'] == 'feasible':
        check(c['surfaces']['palm_side'][2] < 0.71 and c['family'] != 'end', f'mug candidate {c["index"]}: not over the rim')
top = [c for c in m['candidates'] if c['part'] == 'body' and c['family'] == 'top' and c['surfaces']['palm_side'][2] > 0.7]
check(top and all(c['rejected_by'] == 'goal' for c in top), 'the palm over the opening: rejected by the goal')

# --oppose: the default puts the thumb opposite the grasp fingers' middle, the paper's placement
# opposite the pinch finger; with more than one finger the two wrists lie apart, across the
# fingers by less than a hand's breadth
paper = js('plan', block, '--oppose', 'pinch-finger')
check(p['structure'] != 'pinch-TI' and paper['chosen'] == p['chosen'],
      f'the block is held by more than one finger ({p["structure"]}), the same candidate either way')
if p['structure'] != 'pinch-TI' and paper['chosen'] == p['chosen']:
    a, b = p['candidates'][p['chosen']]['wrist']['position'], paper['candidates'][paper['chosen']]['wrist']['position']
    apart = sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5
    check(0.002 < apart < 0.05, f'--oppose pinch-finger moves the wrist {1e3 * apart:.1f} mm')
rc, _, err = run('plan', block, '--oppose', 'thumb')
check(rc == 2 and '--oppose' in err, 'a bad --oppose is bad usage')

rc, out, err = run('plan', os.path.join(tmp, 'missing.obj'))
check(rc == 1 and 'missing.obj' in err, 'a missing file is named')
finish()
