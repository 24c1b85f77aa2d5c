"""End-to-end tests of `hands classify`: the JSON contract, overrides, scenes, errors."""
import json
import math
import os
import tempfile

from e2e import check, finish, js, run

MUG = '/usr/share/mujoco/model/mug/mug.obj'
tmp = tempfile.mkdtemp(prefix='hands-classify-')


def write(name, text):
    path = os.path.join(tmp, name)
    with open(path, 'w') as f:
        f.write(text)
    return path


def box_obj(dx, dy, dz, cx=0.0, cy=0.0, cz=0.0):
    """An OBJ box (metres) with outward faces."""
    v = [(cx + (dx if i & 1 else -dx) / 2, cy + (dy if i & 2 else -dy) / 2, cz + (dz if i & 4 else -dz) / 2)
         for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    lines = ['v %.9f %.9f %.9f' % p for p in v] + ['f %d %d %d %d' % tuple(i + 1 for i in q) for q in quads]
    return '\n'.join(lines) + '\n'


# ---- the mug: the JSON contract and its body ----
if os.path.exists(MUG):
    r = js('classify', MUG, '--units', 'cm', '--up', 'y')
    for key in ('primitive', 'attributes', 'pose', 'scores', 'parts', 'volume', 'timing_ms'):
        check(key in r, f'mug: key {key} in the JSON')
    check(sorted(r['scores']) == sorted(['block', 'sphere', 'cylinder', 'cone', 'torus']), 'mug: five scores')
    check(all(0 <= s <= 1 for s in r['scores'].values()), 'mug: scores are IoUs in [0, 1]')
    check(len(r['pose']['position']) == 3 and len(r['pose']['orientation']) == 4, 'mug: pose shapes')
    check(len(r['parts']) >= 2, f'mug: body and handle ({len(r["parts"])} parts)')
    body = r['parts'][0]
    for key in ('primitive', 'attributes', 'pose', 'iou', 'volume_fraction'):
        check(key in body, f'mug part: key {key}')
    check(body['primitive'] == 'cylinder', f'mug body is a cylinder, not {body["primitive"]}')
    check(0.035 <= body['attributes'].get('r', 0) <= 0.046, f'mug body radius {body["attributes"]}')
    check(0.069 <= body['attributes'].get('h', 0) <= 0.075, f'mug body height {body["attributes"]}')
    check(abs(sum(p['volume_fraction'] for p in r['parts']) - 1) < 0.1, 'mug: the parts hold (nearly) all the volume')
    rc, out, err = run('classify', MUG, '--units', 'cm', '--up', 'y')
    check(rc == 0 and 'cylinder' in out and 'scores' in out, 'mug: readable text without --json')
else:
    print('mug not installed: skipped')

# ---- a box: a block of its size ----
box = write('box.obj', box_obj(0.12, 0.05, 0.03, 0.2, -0.1, 0.015))
r = js('classify', box)
check(r['primitive'] == 'block', f'box classified as {r["primitive"]}')
dims = sorted(r['attributes'].values())
check(all(abs(a - b) < 1e-6 for a, b in zip(dims, [0.03, 0.05, 0.12])), f'box attributes {dims}')
check(all(abs(a - b) < 1e-6 for a, b in zip(r['pose']['position'], [0.2, -0.1, 0.015])), 'box centre')
check(r['scores']['block'] > 0.99, 'box IoU near 1')
check(abs(r['volume'] - 0.12 * 0.05 * 0.03) < 0.03 * 0.12 * 0.05 * 0.03, 'box volume (on the voxel grid)')
r = js('classify', write('box_cm.obj', box_obj(12, 5, 3)), '--units', 'cm')
check(abs(max(r['attributes'].values()) - 0.12) < 1e-6, '--units cm scales to metres')

# ---- overrides ----
r = js('classify', box, '--primitive', 'cylinder')
check(r['primitive'] == 'cylinder' and r['forced'], 'forced type')
check(r['scores']['block'] > r['scores']['cylinder'], 'scores still rank the block first')
r = js('classify', box, '--primitive', 'cylinder', '--attributes', '0.05', '0.1', '--position', '0.2', '-0.1', '0.015',
       '--orientation', '2', '0', '0', '0')
check(r['attributes'] == {'r': 0.05, 'h': 0.1}, f'forced attributes {r["attributes"]}')
check(r['pose']['position'] == [0.2, -0.1, 0.015] and r['pose']['orientation'] == [1, 0, 0, 0], 'forced pose (normalized)')
r = js('classify', box, '--position', '0.2', '-0.1', '0.015')
check(r['primitive'] == 'block' and abs(max(r['attributes'].values()) - 0.12) < 1e-6, 'forced pose: attributes fitted')

r = js('classify', box, '--primitive', 'block', '--orientation', str(math.cos(math.pi / 8)), '0', '0', str(math.sin(math.pi / 8)))
d = sorted(r['attributes'].values())
check(abs(d[0] - 0.03) < 1e-6 and abs(d[2] - 0.17 / math.sqrt(2)) < 1e-6, f'forced orientation (45 deg): {d}')
check(all(abs(a - b) < 1e-6 for a, b in zip(r['pose']['position'], [0.2, -0.1, 0.015])), 'forced orientation: centre fitted')

# ---- a scene: a block on the table, a wall touching its +y face ----
scene = write('scene.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'brick', 'primitive': {'type': 'block', 'attributes': {'dx': 0.1, 'dy': 0.06, 'dz': 0.04}},
               'pose': {'position': [0.5, 0, 0.02]}},
    'obstacles': [{'name': 'wall', 'primitive': {'type': 'block', 'attributes': {'dx': 0.05, 'dy': 0.05, 'dz': 0.05}},
                   'pose': {'position': [0.5, 0.055, 0.025]}}],
    'arm': {'shoulder': {'position': [0, 0.2, 0.4]}},
    'task': {'goal': 'drink'}}))
r = js('classify', '--scene', scene)
check(r['primitive'] == 'block' and r['attributes'] == {'dx': 0.1, 'dy': 0.06, 'dz': 0.04}, 'scene primitive target')
s = {x['name']: x for x in r.get('surfaces', [])}
check(len(s) == 6, f'six surfaces, got {list(s)}')
if len(s) == 6:
    check(s['-z']['blocked'] and s['-z']['blocked_by'] == 'support' and s['-z']['tag'] == 'bottom', 'bottom on the table')
    check(s['+y']['blocked'] and s['+y']['blocked_by'] == 'wall', '+y blocked by the wall')
    check(not s['+z']['blocked'] and s['+z']['blocked_by'] is None and s['+z']['tag'] == 'top', 'top free')
    check(not s['-y']['blocked'] and not s['+x']['blocked'], 'other sides free')
    check(abs(s['+x']['distance_from_shoulder'] - math.sqrt(0.55 ** 2 + 0.2 ** 2 + 0.38 ** 2)) < 1e-9, '+x distance')
    check(abs(s['+z']['distance_from_shoulder'] - math.sqrt(0.5 ** 2 + 0.2 ** 2 + 0.36 ** 2)) < 1e-9, '+z distance')
    check(not s['+z']['touch_allowed'] and not s['-z']['touch_allowed'] and s['+x']['touch_allowed'],
          'drink: top and bottom kept free, sides allowed')
    check('ends' in s['+x']['tags'], 'the ends lie across the longest edge')
rc, out, err = run('classify', scene)
check(rc == 0 and 'blocked by wall' in out, 'a .json FILE is read as a scene')
# a mesh obstacle (the box file, moved by its pose so that its +y face touches the brick's -y face)
meshscene = write('meshscene.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'brick', 'primitive': {'type': 'block', 'attributes': {'dx': 0.1, 'dy': 0.06, 'dz': 0.04}},
               'pose': {'position': [0.5, 0, 0.02]}},
    'obstacles': [{'name': 'crate', 'mesh': box, 'pose': {'position': [0.3, 0.045, 0.01]}}],
    'arm': {'shoulder': {'position': [0, 0.2, 0.4]}}}))
r = js('classify', meshscene)
s = {x['name']: x for x in r.get('surfaces', [])}
check(s.get('-y', {}).get('blocked_by') == 'crate' and not s.get('+y', {}).get('blocked', True),
      f'mesh obstacle blocks the -y face: {s.get("-y")}')
check(r.get('goal') == 'pick' and all(x['touch_allowed'] for x in s.values()), 'pick allows every surface')

# ---- a primitive without a pose rests on the support: a 6 x 6 x 10 cm block stands on the table ----
standing = write('standing.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'block', 'primitive': {'type': 'block', 'attributes': {'dx': 0.06, 'dy': 0.06, 'dz': 0.1}}}}))
r = js('classify', standing)
check(r['pose']['position'] == [0, 0, 0.05], f'pose-less block centred 5 cm above the table: {r["pose"]["position"]}')
s = {x['name']: x for x in r.get('surfaces', [])}
check(all(not s[n]['blocked'] for n in ('+x', '-x', '+y', '-y', '+z')),
      f'its sides and top are free: {[(n, s[n]["blocked_by"]) for n in s]}')
check(s['-z']['blocked'] and s['-z']['blocked_by'] == 'support', 'only its bottom is blocked, by the support')
# --shoulder moves the scene's shoulder: the top face's centre (0, 0, 0.1) is 0.9 m from (0, 0, 1)
r = js('classify', standing, '--shoulder', '0', '0', '1')
s = {x['name']: x for x in r.get('surfaces', [])}
check(r['shoulder'] == [0, 0, 1] and abs(s['+z']['distance_from_shoulder'] - 0.9) < 1e-12,
      f'--shoulder with a scene: {r["shoulder"]}, {s["+z"]["distance_from_shoulder"]}')
# a mesh obstacle without a pose rests on the table at the origin too (the file has the crate
# at (0.2, -0.1)): there its +x face touches the -x face of a brick placed at x = 0.11
restscene = write('restscene.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'brick', 'primitive': {'type': 'block', 'attributes': {'dx': 0.1, 'dy': 0.06, 'dz': 0.04}},
               'pose': {'position': [0.11, 0, 0.02]}},
    'obstacles': [{'name': 'crate', 'mesh': box}]}))
r = js('classify', restscene)
s = {x['name']: x for x in r.get('surfaces', [])}
check(s['-x']['blocked_by'] == 'crate' and not s['+x']['blocked'], f'the pose-less crate rests at the origin: {s["-x"]}')
# on a plane 0.1 m high
raised = write('raised.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'block', 'primitive': {'type': 'block', 'attributes': {'dx': 0.06, 'dy': 0.06, 'dz': 0.1}}},
    'support': {'type': 'plane', 'height': 0.1}}))
r = js('classify', raised)
check(abs(r['pose']['position'][2] - 0.15) < 1e-12, f'on a plane at 0.1 m the centre is at 0.15 m: {r["pose"]["position"]}')

# the power grasp mode is read from a scene (with the hammer's goal, which prefers it)
power = write('power.json', json.dumps({
    'schema': 'hands.scene', 'version': 1,
    'target': {'name': 'handle', 'primitive': {'type': 'cylinder', 'attributes': {'r': 0.015, 'h': 0.3}},
               'pose': {'position': [0, 0, 0.015], 'orientation': [math.sqrt(0.5), 0, math.sqrt(0.5), 0]}},
    'task': {'goal': 'pound', 'grasp_mode': 'power'}}))
rc, out, err = run('classify', power, '--json')
check(rc == 0 and json.loads(out).get('goal') == 'pound', f'grasp_mode power accepted ({rc}, {err.strip()})')
bad_mode = write('bad_mode.json', json.dumps({
    'schema': 'hands.scene', 'version': 1, 'target': {'primitive': {'type': 'sphere', 'attributes': {'r': 0.04}}},
    'task': {'grasp_mode': 'hook'}}))
rc, out, err = run('classify', bad_mode)
check(rc == 1 and 'task.grasp_mode' in err and 'power' in err, f'a bad grasp mode names the key and the modes ({err.strip()})')

# ---- a scene with the mug on the table (default placement) ----
if os.path.exists(MUG):
    mugscene = write('mug.json', json.dumps({
        'schema': 'hands.scene', 'version': 1,
        'target': {'name': 'mug', 'mesh': MUG, 'units': 'cm', 'up': 'y'},
        'task': {'goal': 'drink'}}))
    r = js('classify', '--scene', mugscene)
    bottoms = [x for x in r['surfaces'] if x['tag'] == 'bottom']
    check(len(bottoms) == 1 and bottoms[0]['blocked'] and bottoms[0]['blocked_by'] == 'support',
          f'the mug stands on the table: {bottoms}')
    check(abs(r['parts'][0]['pose']['position'][2] - 0.0719 / 2) < 0.003, 'default placement: the body rests on z = 0')
    check(all(x['distance_from_shoulder'] > 0.2 for x in r['surfaces']), 'distances from the default shoulder')
    check(r['goal'] == 'drink' and not any(x['touch_allowed'] for x in r['surfaces'] if x['tag'] == 'top'),
          'drink keeps the top free')

# ---- errors ----
rc, out, err = run('classify', os.path.join(tmp, 'missing.obj'))
check(rc == 1 and err.startswith('hands: ') and 'missing.obj' in err, f'missing file: exit 1 naming it ({rc}, {err.strip()})')
flat = write('flat.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')
rc, out, err = run('classify', flat)
check(rc == 1 and err.startswith('hands: ') and 'flat.obj' in err, f'flat mesh: exit 1 ({rc}, {err.strip()})')
for bad in (['--primitive', 'pyramid'], ['--attributes', '0.1'], ['--primitive', 'cylinder', '--attributes', '0.1'],
            ['--primitive', 'torus', '--attributes', '0.01', '0.02'], ['--orientation', '0', '0', '0', '0'],
            ['--position', '1', '2'], ['--frobnicate'], ['--grid', '3']):
    rc, out, err = run('classify', box, *bad)
    check(rc == 2 and err.startswith('hands: '), f'bad usage {bad}: exit 2 ({rc}, {err.strip()[:80]})')
rc, out, err = run('classify')
check(rc == 2, 'no FILE: exit 2')
# a hand the hand model refuses (length 0.12 .. 0.25 m): the scene refuses it too, naming the JSON path
bighand = write('bighand.json', json.dumps({
    'schema': 'hands.scene', 'version': 1, 'target': {'primitive': {'type': 'sphere', 'attributes': {'r': 0.04}}},
    'hand': {'length': 0.28}}))
rc, out, err = run('classify', bighand)
check(rc == 1 and 'bighand.json: hand.length: 0.28 m' in err and '0.25' in err,
      f'hand length 0.28 m: exit 1 naming hand.length ({rc}, {err.strip()})')
badscene = write('bad.json', '{"schema": "hands.scene", "version": 1, "target": {"mesh": "x.obj", "units": "furlong"}}')
rc, out, err = run('classify', '--scene', badscene)
check(rc == 1 and 'bad.json' in err and 'units' in err, f'bad scene names the file and key ({err.strip()})')

# ---- the outer envelope: what the hand closes around (appended by the classification work) ----


def open_box_obj(dx, dy, dz, wall):
    """An OBJ box (metres) on z = 0 without its lid: walls and floor `wall` thick."""
    o = [(x, y, z) for z in (0, dz) for y in (-dy / 2, dy / 2) for x in (-dx / 2, dx / 2)]
    i = [(x, y, z) for z in (wall, dz) for y in (-dy / 2 + wall, dy / 2 - wall) for x in (-dx / 2 + wall, dx / 2 - wall)]
    quads = [(0, 2, 3, 1), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5),  # outside: bottom and sides
             (8, 9, 11, 10), (8, 12, 13, 9), (10, 11, 15, 14), (8, 10, 14, 12), (9, 13, 15, 11),  # inside
             (4, 5, 13, 12), (5, 7, 15, 13), (7, 6, 14, 15), (6, 4, 12, 14)]  # the rim
    lines = ['v %.9f %.9f %.9f' % p for p in o + i] + ['f %d %d %d %d' % tuple(k + 1 for k in q) for q in quads]
    return '\n'.join(lines) + '\n'


def frame_obj(side, hole, dz):
    """An OBJ square frame (a ring, metres): side x side x dz with a hole x hole through it along z."""
    o, h = side / 2, hole / 2
    v = [(x, y, z) for z in (0, dz) for (x, y) in ((-o, -o), (o, -o), (o, o), (-o, o))]
    v += [(x, y, z) for z in (0, dz) for (x, y) in ((-h, -h), (h, -h), (h, h), (-h, h))]
    quads = []
    for k in range(4):
        a, b = k, (k + 1) % 4
        quads += [(a, b, b + 4, a + 4), (8 + b, 8 + a, 12 + a, 12 + b),  # outer and inner sides
                  (a, 8 + a, 8 + b, b), (4 + a, 4 + b, 12 + b, 12 + a)]  # bottom and top
    lines = ['v %.9f %.9f %.9f' % p for p in v] + ['f %d %d %d %d' % tuple(k + 1 for k in q) for q in quads]
    return '\n'.join(lines) + '\n'


# a box without its lid (10 x 8 x 6 cm, walls 5 mm) is the block it fills: IoU near 1, where its
# hollow solid would give (480 - 9 x 7 x 5.5) / 480 = 0.28
r = js('classify', write('open_box.obj', open_box_obj(0.1, 0.08, 0.06, 0.005)))
dims = sorted(r['attributes'].values())
check(r['primitive'] == 'block' and r['iou'] > 0.95, f'open box: a block of IoU {r["iou"]:.3f} ({r["primitive"]})')
check(all(abs(a - b) < 1e-6 for a, b in zip(dims, [0.06, 0.08, 0.1])), f'open box: the outside box {dims}')
check(abs(r['volume'] - (0.1 * 0.08 * 0.06 - 0.09 * 0.07 * 0.055)) < 0.05 * 0.1 * 0.08 * 0.06,
      f'open box: volume is still the solid\'s ({r["volume"]:.3g} m^3)')
# a ring (a square frame 10 x 10 x 2 cm with a 6 x 6 cm hole) keeps its hole: the block around it
# holds (100 - 36) / 100 of its volume
r = js('classify', write('frame.obj', frame_obj(0.1, 0.06, 0.02)))
check(abs(r['scores']['block'] - 0.64) < 0.03, f'frame: the hole stays empty (block IoU {r["scores"]["block"]:.3f})')

# the mug: a cylinder (its body, scored on the envelope: IoU >= 0.8, not 0.27 as on its hollow
# solid), the handle a torus part of its own beside the body (radius 4.47 cm)
if os.path.exists(MUG):
    r = js('classify', MUG, '--units', 'cm', '--up', 'y')
    check(r['primitive'] == 'cylinder' and r['iou'] >= 0.8, f'mug: a cylinder of IoU {r["iou"]:.3f} ({r["primitive"]})')
    body = r['parts'][0]
    check(body['primitive'] == 'cylinder' and body['iou'] >= 0.8, f'mug body: cylinder IoU {body["iou"]:.3f}')
    check(r['attributes'] == body['attributes'], 'mug: the primitive is the body\'s')
    handles = [p for p in r['parts'][1:] if p['primitive'] == 'torus']
    check(len(handles) == 1, f'mug: the handle is a torus part ({[p["primitive"] for p in r["parts"]]})')
    if handles:
        hd = handles[0]
        check(hd['pose']['position'][0] > 0.0447 and abs(hd['pose']['position'][1]) < 0.002,
              f'mug handle beside the body: {hd["pose"]["position"]}')
        check(0.01 < hd['attributes']['R'] < 0.03 and hd['attributes']['r'] < hd['attributes']['R'],
              f'mug handle ring: {hd["attributes"]}')
        check(0.03 < hd['volume_fraction'] < 0.1, f'mug handle share {hd["volume_fraction"]:.3f}')

# the CLI reports the envelope's volume and a torus part's arc (the mug's handle)
if os.path.exists(MUG):
    r = js('classify', MUG, '--units', 'cm', '--up', 'y')
    check(r['envelope_volume'] > r['volume'], f'the envelope holds the cup\'s inside: {r["envelope_volume"]} > {r["volume"]}')
    tori = [p for p in r['parts'] if p['primitive'] == 'torus']
    check(len(tori) == 1 and 0 < tori[0]['arc'] < 2 * math.pi, f'the handle is a torus arc: {tori}')
finish()
