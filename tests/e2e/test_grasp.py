"""End-to-end: `hands grasp` on a block, a sphere, a cylinder and a cone on the table (and the
sample mug): the JSON report's keys; the .glb passes the Khronos validator with no error and
three.js loads one clip of the report's duration; three.js reads the BVH back with the
timeline's frame count; the contacts at the end touch the surface (within 0.5 mm) and no link is
deeper than 0.5 mm; every hand angle inside the model's limits and every arm posture inside the
arm's (`hands arm-fk`); the thumb-finger aperture peaks within 55-80% of the transport, 1-4 cm
wider than the contact distance; Blender imports the block's files. With --validate: the demo
mug, a 2 cm ball (the small tripod) and thick cylinders (6-10 cm, power wraps) hold in all six
directions, force closure. An
unreachable object exits 1 and writes nothing. Run: python3 tests/e2e/test_grasp.py PATH/TO/hands"""
import json
import math
import os
import shutil
import subprocess
import tempfile

from e2e import SOURCE, check, finish, js, run

CLIENTS = os.path.join(SOURCE, 'tests', 'clients')
MUG = '/usr/share/mujoco/model/mug/mug.obj'
tmp = tempfile.mkdtemp()


def node(script, *args):
    p = subprocess.run(['node', os.path.join(CLIENTS, script), *args], capture_output=True, text=True,
                       timeout=300, cwd=CLIENTS)
    try:
        return p.returncode, json.loads(p.stdout)
    except json.JSONDecodeError:
        return p.returncode, {'stderr': p.stderr[-1000:]}


def scene(name, kind, attrs, **extra):
    path = os.path.join(tmp, name + '.json')
    target = {'name': name, 'primitive': {'type': kind, 'attributes': attrs}}
    target.update(extra)
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.scene', 'version': 1, 'target': target}, f)
    return path


def limits():
    m = js('model')
    out = []
    for d in ('thumb', 'index', 'middle', 'ring', 'little'):
        out += [(j['lower'], j['upper']) for j in m['fingers'][d]['dh']]
    return out


HAND_LIMITS = limits()
# the skin's joints' radii by WebXR name (the model's, as `posture show --json` gives them)
JOINT_RADIUS = {j['name']: j['radius'] for j in js('posture', 'show', 'rest')['joints']}
# the default scene's table: a box whose top is z = 0, its near edge at x = -0.12 (world, m)
TABLE_NEAR_EDGE = -0.12


def table_clear(name, r, g):
    """No frame in which the hand or the arm goes into the table: every skinned joint of the
    glTF, as three.js poses it, at least its radius above the top (to the closing's 0.5 mm);
    over the table the arm's elbow and wrist centres, and the forearm between them, 2 cm above
    it (a forearm rests on a table, its flesh giving; beyond the near edge the elbow may drop)."""
    low = []
    for joint, ps in g.get('positions', {}).items():
        rad = JOINT_RADIUS.get(joint)
        check(rad is not None, f'{name}: the skin joint {joint} has a radius')
        low += [(p[1] - (rad or 0), joint, i) for i, p in enumerate(ps)]  # glTF: Y up
    worst = min(low)
    check(worst[0] >= -5e-4, f'{name}: the hand stays above the table (least {1e3 * worst[0]:.1f} mm, {worst[1]}, '
                             f'frame {worst[2]})')
    arm = r['tracks']['arm']
    core = []
    for i in range(0, len(arm), 2):
        a = js('arm-fk', '--angles', *arm[i])
        e, w = a['elbow'], a['wrist']
        for t in (k / 8 for k in range(9)):
            x, z = e[0] + t * (w[0] - e[0]), e[2] + t * (w[2] - e[2])
            if x >= TABLE_NEAR_EDGE:
                core.append((z, i))
    if core:
        least = min(core)
        check(least[0] >= 0.02 - 1e-6, f'{name}: the forearm stays 2 cm over the table (least {1e3 * least[0]:.1f} mm, '
                                       f'frame {least[1]})')


def grasp(name, *src):
    glb, bvh, rep = (os.path.join(tmp, name + e) for e in ('.glb', '.bvh', '.report.json'))
    rc, out, err = run('grasp', *src, '-o', glb, '--bvh', bvh, '--json', rep, timeout=300)
    if rc != 0:
        check(False, f'{name}: hands grasp exits 0 ({err.strip()[-300:]})')
        return None
    r = json.load(open(rep))
    for k in ('plan', 'fps', 'duration', 'phases', 'tracks', 'wrist', 'aperture', 'contacts', 'max_penetration',
              'timings_ms'):
        check(k in r, f'{name}: the report has {k}')
    for c in r['contacts']:
        for k in ('digit', 'link', 'point', 'normal', 'depth'):
            check(k in c, f'{name}: a contact has {k}')
    frames = len(r['tracks']['hand'])
    check(abs(r['duration'] - (frames - 1) / r['fps']) < 1e-9, f'{name}: duration = (frames - 1) / fps')
    # the exports, read by real clients
    rcv, v = node('validate.mjs', glb)
    check(rcv == 0 and v.get('errors') == 0, f'{name}: the validator reports no error ({v.get("messages", v)})')
    rcg, g = node('three_check.mjs', glb)
    check(rcg == 0 and len(g.get('clips', [])) == 1 and abs(g['clips'][0]['duration'] - r['duration']) < 1e-5,
          f'{name}: three.js loads one clip of {r["duration"]} s')
    if rcg == 0:
        table_clear(name, r, g)
    rcb, b = node('three_check.mjs', bvh)
    check(rcb == 0 and b.get('clips') and b['clips'][0]['keys'] == frames, f'{name}: three.js reads the BVH\'s {frames} frames')
    # the closing: contacts on the surface, nothing deeper than 0.5 mm
    digits = {'pinch': 2, 'three': 3, 'four': 4, 'five': 5}[r['plan']['structure'].split('-')[0]]
    check(len(r['contacts']) >= digits,
          f'{name}: at least a contact per digit of {r["plan"]["structure"]} ({len(r["contacts"])})')
    check(all(c['depth'] <= 5e-4 for c in r['contacts']), f'{name}: every contact within 0.5 mm')
    check(r['max_penetration'] <= 5e-4, f'{name}: max penetration {r["max_penetration"]} <= 0.5 mm')
    # limits in every frame
    bad = [i for i, q in enumerate(r['tracks']['hand'])
           if any(not (lo - 1e-9 <= a <= hi + 1e-9) for a, (lo, hi) in zip(q, HAND_LIMITS))]
    check(not bad, f'{name}: hand angles inside the limits (frames {bad[:5]})')
    arm = r['tracks']['arm']
    for i in range(0, frames, max(1, frames // 6)):
        check(js('arm-fk', '--angles', *arm[i])['within_limits'], f'{name}: frame {i}: arm inside its limits')
    # the aperture's peak during the transport
    close = [p for p in r['phases'] if p['name'] == 'close'][0]
    ap = r['aperture']
    transport = [i for i in range(frames) if i / r['fps'] <= close['start'] + 1e-9]
    k = max(transport, key=lambda i: ap[i])
    share = (k / r['fps']) / close['start']
    check(0.55 <= share <= 0.80, f'{name}: the aperture peaks at {share:.2f} of the transport')
    print(f'{name}: {r["plan"]["structure"]} {r["plan"]["mode"]}, {len(r["contacts"])} contacts, '
          f'penetration {1e3 * r["max_penetration"]:.2f} mm, peak {share:.2f}, {frames} frames')
    return glb, bvh, r


block = grasp('block', scene('block', 'block', {'dx': 0.05, 'dy': 0.05, 'dz': 0.06}))
grasp('sphere', scene('sphere', 'sphere', {'r': 0.03}))
grasp('cylinder', scene('cylinder', 'cylinder', {'r': 0.025, 'h': 0.1}))
grasp('cone', scene('cone', 'cone', {'r': 0.035, 'h': 0.08}))
mug = grasp('mug', MUG, '--units', 'cm', '--up', 'y')

# Blender reads the block's files
if block and shutil.which('blender'):
    expr = f"exec(open({os.path.join(CLIENTS, 'blender_check.py')!r}).read())"
    env = dict(os.environ, PATH='/usr/bin:/bin:' + os.environ.get('PATH', ''))
    for path in block[:2]:
        p = subprocess.run([shutil.which('blender'), '-b', '--factory-startup', '--python-expr', expr, '--', path],
                           capture_output=True, text=True, timeout=600, env=env)
        line = [l for l in p.stdout.splitlines() if l.startswith('HANDS-BLENDER ')]
        got = json.loads(line[0][len('HANDS-BLENDER '):]) if line else {'error': p.stderr[-300:]}
        check(got.get('result') == ['FINISHED'] and got.get('objects'), f'Blender imports {os.path.basename(path)} ({str(got)[:200]})')
elif not shutil.which('blender'):
    print('SKIP: Blender is not installed (scripts/install-deps installs it)')

# the left hand: the mirror (y -> -y) of the right hand's motion in the mirrored scene
side = {}
for name, y, hand in (('right', -0.06, 'right'), ('left', 0.06, 'left')):
    path = os.path.join(tmp, f'mirror-{name}.json')
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.scene', 'version': 1, 'hand': {'side': hand},
                   'target': {'name': 'b', 'primitive': {'type': 'block', 'attributes': {'dx': 0.05, 'dy': 0.05, 'dz': 0.06}},
                              'pose': {'position': [0.02, y, 0.03]}}}, f)
    rep = os.path.join(tmp, f'mirror-{name}.report.json')
    rc, _, err = run('grasp', path, '--hand', 'default', '--json', rep, '--quiet', timeout=300)
    check(rc == 0, f'mirror {name}: exit 0 ({err.strip()[-200:]})')
    side[name] = json.load(open(rep)) if rc == 0 else None
if side['right'] and side['left']:
    r, l = side['right'], side['left']
    check(r['plan']['chosen'] == l['plan']['chosen'] and len(r['wrist']) == len(l['wrist']), 'mirror: the same candidate and frames')
    d = max(max(abs(a - b) for a, b in zip([p['position'][0], -p['position'][1], p['position'][2]], q['position']))
            for p, q in zip(r['wrist'], l['wrist']))
    arm = max(max(abs(a - b) for a, b in zip(x, y)) for x, y in zip(r['tracks']['arm'], l['tracks']['arm']))
    check(d < 1e-3 and arm < 0.01, f'mirror: wrists mirrored within 1 mm ({d}), arm angles equal within 0.01 rad ({arm})')
    check(len(r['contacts']) == len(l['contacts']), 'mirror: as many contacts')

# pictures: the final grasp from three views, and a video with the timeline's frames (ffprobe)
png, mp4 = os.path.join(tmp, 'block.png'), os.path.join(tmp, 'block.mp4')
rc, _, err = run('grasp', scene('pictured', 'block', {'dx': 0.05, 'dy': 0.05, 'dz': 0.06}), '--png', png, '--video', mp4,
                 '--json', os.path.join(tmp, 'pictured.json'), '--quiet', timeout=300)
check(rc == 0, f'grasp --png --video: exit 0 ({err.strip()[-200:]})')
if rc == 0:
    with open(png, 'rb') as f:
        head = f.read(24)
    w, h = int.from_bytes(head[16:20], 'big'), int.from_bytes(head[20:24], 'big')
    check(head[:8] == b'\x89PNG\r\n\x1a\n' and (w, h) == (1536, 512), f'--png: a 1536 x 512 PNG ({w} x {h})')
    frames = len(json.load(open(os.path.join(tmp, 'pictured.json')))['tracks']['hand'])
    p = subprocess.run(['ffprobe', '-v', 'error', '-count_frames', '-select_streams', 'v:0', '-show_entries',
                        'stream=nb_read_frames', '-of', 'csv=p=0', mp4], capture_output=True, text=True)
    check(p.stdout.strip() == str(frames), f'--video: {frames} frames ({p.stdout.strip()})')

# --validate: the report gains the validation object with the keys
rep = os.path.join(tmp, 'validated.json')
rc, _, err = run('grasp', scene('validated', 'cylinder', {'r': 0.025, 'h': 0.1}), '--validate', '--json', rep, '--quiet',
                 timeout=300)
check(rc == 0, f'grasp --validate: exit 0 ({err.strip()[-200:]})')
if rc == 0:
    v = json.load(open(rep)).get('validation', {})
    for k in ('stable', 'directions', 'q1', 'gws_volume', 'force_closure', 'max_penetration', 'contacts'):
        check(k in v, f'validation has {k}')
    check([d['axis'] for d in v.get('directions', [])] == ['+x', '-x', '+y', '-y', '+z', '-z'] and
          all(set(d) >= {'axis', 'moved', 'turned', 'ok'} for d in v['directions']), 'six directions, each with its numbers')
    check(v.get('stable') == all(d['ok'] for d in v.get('directions', [])) and v.get('q1', -1) >= 0,
          'stable = all six directions; q1 >= 0')
    # the contacts and penetration per link: every link with a capsule (the thumb's 2-4, each
    # finger's 1-3) and the palm; the closing's contacts (the report's, one per link) are the
    # touching links, and its deepest penetration is the deepest link's
    report = json.load(open(rep))
    links = v.get('links', [])
    names = [(l.get('digit'), l.get('link')) for l in links]
    want = [('thumb', k) for k in (2, 3, 4)] + [(f, k) for f in ('index', 'middle', 'ring', 'little')
                                                for k in (1, 2, 3)] + [('palm', None)]
    check(names == want, f'validation.links: every link and the palm, in order ({names})')
    touching = sorted((l['digit'], l['link']) for l in links if l.get('contacts'))
    closing = sorted((c['digit'], c['link']) for c in report.get('contacts', []))
    check(touching == closing and sum(l.get('contacts', 0) for l in links) == v.get('contacts'),
          f'links: the touching ones are the closing\'s contacts ({touching} vs {closing})')
    deepest = max((l.get('penetration', -1) for l in links), default=-1)
    check(abs(deepest - v.get('max_penetration', 1)) < 1e-9 and all(l.get('penetration', -1) >= 0 for l in links),
          f'links: the deepest penetration is max_penetration ({deepest} vs {v.get("max_penetration")})')

# the test: the demo's grasp (the sample mug, goal drink, as scripts/demo runs it) is stable in
# all six directions, force closure, and cuts no more than half a millimetre into the mug
rep = os.path.join(tmp, 'demo-mug.json')
rc, _, err = run('grasp', MUG, '--units', 'cm', '--up', 'y', '--goal', 'drink', '--validate', '--json', rep, '--quiet',
                 timeout=300)
check(rc == 0, f'demo mug --validate: exit 0 ({err.strip()[-200:]})')
if rc == 0:
    v = json.load(open(rep))['validation']
    dirs = ', '.join(f"{d['axis']} {1e3 * d['moved']:.1f} mm {math.degrees(d['turned']):.1f} deg" for d in v['directions'])
    check(v['stable'] and all(d['ok'] for d in v['directions']), f'demo mug: stable in all six directions ({dirs})')
    check(v['force_closure'] and v['q1'] > 0 and v['max_penetration'] <= 5e-4,
          f"demo mug: force closure, Q1 {v['q1']:.3f}, penetration {1e3 * v['max_penetration']:.2f} mm")
    # the wrap's palm near the side (0.3 clearances) puts the index's and the middle's inner
    # phalanges on it too: seven links touch and Q1 is 0.128 (0.036 with the palm 1.5 cm off)
    touching = sum(1 for l in v['links'] if l['contacts'])
    check(touching >= 6 and v['q1'] > 0.1, f"demo mug: {touching} links touch, Q1 {v['q1']:.3f} > 0.1")

# a 2 cm ball: the small tripod (thumb, index and middle around it), force closure where a
# pinch's two point contacts never are
rep = os.path.join(tmp, 'marble.json')
rc, _, err = run('grasp', scene('marble', 'sphere', {'r': 0.01}), '--validate', '--json', rep, '--quiet', timeout=300)
check(rc == 0, f'2 cm ball: exit 0 ({err.strip()[-200:]})')
if rc == 0:
    got = json.load(open(rep))
    v, chosen = got['validation'], got['plan']['candidates'][got['plan']['chosen']]
    digits = sorted({c['digit'] for c in got['contacts']})
    check(chosen.get('tripod') is True and got['plan']['structure'] == 'three-TIM' and
          digits == ['index', 'middle', 'thumb'], f'2 cm ball: the small tripod, three digits touching ({digits})')
    check(v['stable'] and v['force_closure'] and v['q1'] > 0, f"2 cm ball: stable, force closure (Q1 {v['q1']:.3f})")

# thick cylinders (6, 8 and 10 cm across, 3 radii tall, at the scenes' 1000 kg/m^3: 0.25-1.2 kg) are
# taken by a power wrap, which holds them in all six directions, force closure
for r in (0.03, 0.04, 0.05):
    rep = os.path.join(tmp, f'thick-{r}.json')
    rc, _, err = run('grasp', scene(f'thick-{r}', 'cylinder', {'r': r, 'h': 3 * r}), '--validate', '--json', rep,
                     '--quiet', timeout=300)
    check(rc == 0, f'cylinder r {r}: exit 0 ({err.strip()[-200:]})')
    if rc == 0:
        got = json.load(open(rep))
        v = got['validation']
        check(got['plan']['mode'] == 'power' and v['stable'] and v['force_closure'] and v['max_penetration'] <= 5e-4,
              f"cylinder r {r}: a power wrap, stable, force closure ({got['plan']['mode']}, "
              f"{sum(d['ok'] for d in v['directions'])} of 6, Q1 {v['q1']:.3f})")

# the 8 cm cone (1.2 diameters tall): the motions of the two cheapest candidates run into the arm's
# limits; the grasp goes on past the candidates the plan's tests reject (they cost no motion) to
# one whose motion works, and that one holds
rep = os.path.join(tmp, 'cone8.report.json')
rc, _, err = run('grasp', scene('cone8', 'cone', {'r': 0.04, 'h': 0.096}), '--validate', '--json', rep, timeout=300)
check(rc == 0 and err.count('motion: no approach') >= 1, f'8 cm cone: exit 0 after motions that fail ({err.strip()[-300:]})')
if rc == 0:
    v = json.load(open(rep))['validation']
    check(v['stable'] and v['max_penetration'] <= 5e-4,
          f"8 cm cone: stable ({sum(d['ok'] for d in v['directions'])} of 6)")

# --validate tests each grasp made: the 6 cm cylinder's cheapest (a palmar side grasp) does not hold,
# so the next ones by cost are made and tested until one is stable and force closure (a power wrap);
# the report lists them in order, the kept one last; --attempts 1 keeps the first whatever it does
rep = os.path.join(tmp, 'cyl6.report.json')
cyl6 = scene('cyl6', 'cylinder', {'r': 0.03, 'h': 0.09})
rc, _, err = run('grasp', cyl6, '--validate', '--json', rep, timeout=300)
check(rc == 0, f'6 cm cylinder: exit 0 ({err.strip()[-200:]})')
if rc == 0:
    got = json.load(open(rep))
    att, v = got.get('attempts') or [], got['validation']
    check(len(att) >= 2 and not any(x['ok'] for x in att[:-1]) and att[-1]['ok'] and v['stable'] and
          v['force_closure'] and att[-1]['candidate'] == got['plan']['chosen'] and att[-1]['directions_ok'] == 6 and
          abs(att[-1]['q1'] - v['q1']) < 1e-12 and 'holds in' in err,
          f"6 cm cylinder: grasps tried until one holds ({[(x['candidate'], x['directions_ok']) for x in att]})")
    rc, _, err = run('grasp', cyl6, '--validate', '--attempts', '1', '--json', rep, timeout=300)
    one = json.load(open(rep)) if rc == 0 else {}
    check(rc == 0 and len(one.get('attempts', [])) == 1 and one['attempts'][0]['candidate'] == att[0]['candidate'] and
          one['validation']['stable'] == att[0]['stable'],
          f"--attempts 1: the first grasp kept ({rc}, {one.get('attempts')}, {err.strip()[-200:]})")
rc, _, err = run('grasp', cyl6, '--validate', '--attempts', '9')
check(rc == 2 and '--attempts' in err, f'--attempts 9: a usage error ({rc}, {err.strip()[-120:]})')

# none of a block's grasps is ok: the best one tested (ok, then the directions held, then Q1) is
# made again and kept, whatever was tried after it, also when every later candidate is rejected by
# the plan's tests (a 7.7 x 6.6 x 5.4 cm box: the pick that failed had replaced the plan, and the
# report's summary read a candidate -1)
def box_obj(dx, dy, dz):
    v = [((dx if i & 1 else -dx) / 2, (dy if i & 2 else -dy) / 2, (dz if i & 4 else -dz) / 2) for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return '\n'.join(['v %.9f %.9f %.9f' % p for p in v] + ['f %d %d %d %d' % tuple(i + 1 for i in q) for q in quads])


def best_kept(what, path):
    rc, _, err = run('grasp', path, '--validate', '--json', rep, '-o', os.path.join(tmp, 'best.glb'), timeout=300)
    check(rc == 0, f'{what}: exit 0 ({rc}, {err.strip()[-200:]})')
    if rc != 0:
        return
    got = json.load(open(rep))
    att, v, chosen = got['attempts'], got['validation'], got['plan']['chosen']
    best = max(att, key=lambda x: (x['ok'], x['directions_ok'], x['q1']))
    check(chosen >= 0 and chosen == best['candidate'] and abs(v['q1'] - best['q1']) < 1e-12 and
          sum(d['ok'] for d in v['directions']) == best['directions_ok'],
          f"{what}: the best of {[(x['candidate'], x['directions_ok'], round(x['q1'], 3)) for x in att]} kept ({chosen})")


rep = os.path.join(tmp, 'best.report.json')
box = os.path.join(tmp, 'box13.obj')
with open(box, 'w') as f:
    f.write(box_obj(0.076844, 0.066254, 0.053982) + '\n')
best_kept('7.7 cm box', box)
best_kept('5.4 x 6.6 x 7.7 cm block', scene('block13', 'block', {'dx': 0.054, 'dy': 0.066, 'dz': 0.077}))

# a candidate the user picks is the one made and tested, whatever it holds
rc, _, err = run('grasp', cyl6, '--validate', '--pick', '11', '--json', rep, timeout=300)
got = json.load(open(rep)) if rc == 0 else {}
check(rc == 0 and got['plan']['chosen'] == 11 and len(got.get('attempts', [])) == 1,
      f"--pick 11 --validate: candidate 11 kept ({rc}, {got.get('attempts')}, {err.strip()[-160:]})")
rc, _, err = run('grasp', cyl6, '--attempts', '2')
check(rc == 2 and '--validate' in err, f'--attempts without --validate: a usage error ({rc}, {err.strip()[-120:]})')

# unreachable: exit 1, a message naming the tests, no file written
far = scene('far', 'block', {'dx': 0.05, 'dy': 0.05, 'dz': 0.06}, pose={'position': [1.6, 0, 0.03]})
out = os.path.join(tmp, 'far.glb')
rc, _, err = run('grasp', far, '-o', out, '--json', os.path.join(tmp, 'far.report.json'))
check(rc == 1 and 'reach' in err and not os.path.exists(out) and not os.path.exists(os.path.join(tmp, 'far.report.json')),
      f'unreachable: exit 1, the tests named, nothing written ({rc}, {err.strip()[-200:]})')

finish()
