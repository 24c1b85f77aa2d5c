"""End-to-end: `hands posture export` writes .glb and .bvh files that real clients accept:
the Khronos glTF validator (zero errors), three.js in plain Node (GLTFLoader: one clip of the
asked duration, the joints by WebXR name; BVHLoader: the same frame count and joint names), and
Blender's importers (glTF and BVH). With the hand built from the WebXR rig the file carries the
rig's skin, and the skinned joints that three.js computes from the file lie within 2 mm of the
model's joints (tips from `hands posture show`, placed by `hands arm-fk`), in every frame the
glTF and the BVH agree. A bad output name or folder fails and leaves no file.

The clients are installed by scripts/install-deps (make test runs it): a missing client is a
failure, not a skip. Run: python3 tests/e2e/test_export.py PATH/TO/hands"""
import json
import math
import os
import shutil
import subprocess
import tempfile

from e2e import SOURCE, check, finish, js, run

CLIENTS = os.path.join(SOURCE, 'tests', 'clients')
RIG = {'right': os.path.join(SOURCE, 'data', 'generic-hand', 'right.glb'),
       'left': os.path.join(SOURCE, 'data', 'generic-hand', 'left.glb')}
JOINTS = ['wrist', 'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip'] + [
    f'{d}-finger-{j}' for d in ('index', 'middle', 'ring', 'pinky')
    for j in ('metacarpal', 'phalanx-proximal', 'phalanx-intermediate', 'phalanx-distal', 'tip')] + ['palm']
SKELETON = ['upper-arm', 'forearm'] + JOINTS
TIPS = {'thumb': 'thumb-tip', 'index': 'index-finger-tip', 'middle': 'middle-finger-tip',
        'ring': 'ring-finger-tip', 'little': 'pinky-finger-tip'}
REST_ARM = [math.radians(a) for a in (30, 20, 15, 70, 25, -10, 0)]  # hands_arm_default_rest
OPEN = [0.2, 0.0, 0.1, 0.1, 0.1] + [0, 0.1, 0.1, 0] * 4
GRIP = [0.3, 0.2, 0.3, 0.5, 0.6] + [0, 1.2, 1.3, 0] + [0, 1.3, 1.4, 0] * 3

tmp = tempfile.mkdtemp()
lib = os.path.join(tmp, 'postures.json')


def ok(cond, what):
    check(cond, what)
    return cond


def have_clients():
    ok = True
    if not shutil.which('node') or not os.path.isdir(os.path.join(CLIENTS, 'node_modules')):
        check(False, f'node and {CLIENTS}/node_modules are installed (run scripts/install-deps)')
        ok = False
    if not shutil.which('blender'):
        check(False, 'blender is installed (run scripts/install-deps)')
        ok = False
    return ok


def node(script, *args):
    p = subprocess.run(['node', os.path.join(CLIENTS, script), *args], capture_output=True, text=True,
                       timeout=300, cwd=CLIENTS)
    try:
        return p.returncode, json.loads(p.stdout)
    except json.JSONDecodeError:
        return p.returncode, {'stderr': p.stderr[-2000:], 'stdout': p.stdout[-500:]}


def blender(path):
    expr = f"exec(open({os.path.join(CLIENTS, 'blender_check.py')!r}).read())"
    # Blender's embedded Python takes its prefix from the first python3 on PATH: a Python of
    # its own (pyenv, a virtualenv) before the system's would hide Debian's numpy from it.
    env = dict(os.environ, PATH='/usr/bin:/bin:' + os.environ.get('PATH', ''))
    p = subprocess.run([shutil.which('blender'), '-b', '--factory-startup', '--python-expr', expr, '--', path],
                       capture_output=True, text=True, timeout=600, env=env)
    for line in p.stdout.splitlines():
        if line.startswith('HANDS-BLENDER '):
            return json.loads(line[len('HANDS-BLENDER '):])
    return {'error': (p.stdout + p.stderr)[-2000:]}


def export(name, out, *args):
    return js('posture', '--library', lib, 'export', name, '-o', out, *args)


def y_up(p):
    return [p[0], p[2], -p[1]]


def rotate(q, v):
    w, x, y, z = q
    c = [y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0]]
    d = [y * c[2] - z * c[1], z * c[0] - x * c[2], x * c[1] - y * c[0]]
    return [v[i] + 2 * (w * c[i] + d[i]) for i in range(3)]


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def model_tips(posture, side, *model):
    """The model's five tips and wrist in the file's axes (m): `posture show` in the palm frame,
    placed by the arm's rest pose."""
    s = js('posture', '--library', lib, 'show', posture, *model)
    palm = js('arm-fk', '--angles', *REST_ARM, '--side', side)
    at = lambda p: y_up([a + b for a, b in zip(rotate(palm['orientation'], p), palm['position'])])
    tips = {TIPS[d]: at(p) for d, p in s['tips'].items()}
    tips['wrist'] = y_up(palm['position'])
    return tips


def check_validator(path):
    rc, rep = node('validate.mjs', path)
    check(rc == 0 and rep.get('errors') == 0, f'{path}: the Khronos validator reports no error ({rep})')
    print(f'validator: {os.path.basename(path)}: {rep.get("errors")} errors, {rep.get("warnings")} warnings,'
          f' {rep.get("infos")} infos {[m["code"] for m in rep.get("messages", [])]}')
    return rep


def check_glb(path, frames, duration, skinned):
    rc, g = node('three_check.mjs', path)
    if not ok(rc == 0 and 'clips' in g, f'three.js GLTFLoader loads {path} ({g})'):
        return g
    check(len(g['clips']) == 1, f'{path}: one clip')
    c = g['clips'][0]
    check(abs(c['duration'] - duration) < 1e-5 and c['keys'] == frames,
          f'{path}: the clip lasts {duration} s over {frames} keys ({c})')
    check(g['skinned'] == skinned, f'{path}: skinned {skinned}')
    check(all(n in g['nodes'] for n in SKELETON), f'{path}: every joint node by name')
    if skinned:
        check(sorted(g['skin_joints']) == sorted(JOINTS[:25]), f'{path}: the skin\'s joints are the 25 WebXR ones')
    return g


def check_bvh(path, frames, fps):
    rc, b = node('three_check.mjs', path)
    if not ok(rc == 0 and 'clips' in b, f'three.js BVHLoader reads {path} ({b})'):
        return b
    check(b['joints'] == SKELETON, f'{path}: the joint names, in order ({b.get("joints")})')
    c = b['clips'][0]
    check(c['keys'] == frames and abs(c['duration'] - (frames - 1) / fps) < 1e-4,
          f'{path}: {frames} frames ({c})')
    return b


def check_agree(g, b, what):
    """The glTF's joints (skinned when there is a skin) and the BVH's, every frame, every joint."""
    worst = max(dist(p, q) for n in SKELETON if n in g['positions']
                for p, q in zip(g['positions'][n], b['positions'][n]))
    n = min(len(v) for v in g['positions'].values())
    print(f'{what}: glTF vs BVH joints over {n} frames: {worst * 1000:.4f} mm at worst')
    check(n == len(b['times']) and worst < 1e-3, f'{what}: glTF and BVH joints agree in all {n} frames ({worst * 1000:.4f} mm)')


def check_tips(g, first, last, what):
    worst = 0
    for frame, want in ((0, first), (-1, last)):
        for name, p in want.items():
            worst = max(worst, dist(g['positions'][name][frame], p))
    print(f'{what}: skinned tips and wrist vs the model: {worst * 1000:.4f} mm at worst')
    check(worst < 0.002, f'{what}: the skinned joints are within 2 mm of the model\'s at both ends ({worst * 1000:.4f} mm)')


if have_clients():
    rig = ('--from-rig', RIG['right'])
    js('posture', '--library', lib, 'save', 'open', '--angles', *OPEN, *rig)
    js('posture', '--library', lib, 'save', 'grip', '--angles', *GRIP, *rig)

    # the rig's hand, skinned: 1.5 s at 24 fps = 37 frames
    a_glb, a_bvh = os.path.join(tmp, 'grip.glb'), os.path.join(tmp, 'grip.bvh')
    r = export('grip', a_glb, '--from', 'open', '--duration', 1.5, '--fps', 24, *rig)
    check(r['skinned'] and r['frames'] == 37 and r['duration'] == 1.5 and r['rig_residual'] < 0.002,
          f'the rig\'s model gets the skin ({r})')
    export('grip', a_bvh, '--from', 'open', '--duration', 1.5, '--fps', 24, *rig)
    check_validator(a_glb)
    g = check_glb(a_glb, 37, 1.5, True)
    b = check_bvh(a_bvh, 37, 24)
    if 'positions' in g and 'positions' in b:
        check_agree(g, b, 'right rig')
        check_tips(g, model_tips('open', 'right', *rig), model_tips('grip', 'right', *rig), 'right rig')

    # the default hand: its own skeleton, no skin
    d_glb, d_bvh = os.path.join(tmp, 'fist.glb'), os.path.join(tmp, 'fist.bvh')
    r = export('fist', d_glb)
    check(not r['skinned'] and r['frames'] == 31 and r['rig_residual'] > 0.002, f'the default hand: no skin ({r})')
    export('fist', d_bvh)
    check_validator(d_glb)
    g = check_glb(d_glb, 31, 1.0, False)
    b = check_bvh(d_bvh, 31, 30)
    if 'positions' in g and 'positions' in b:
        check_agree(g, b, 'default hand')

    # the left rig
    l_glb = os.path.join(tmp, 'left.glb')
    r = export('fist', l_glb, '--side', 'left', '--from-rig', RIG['left'], '--fps', 60, '--duration', 0.5)
    check(r['skinned'] and r['frames'] == 31, f'the left rig: skinned ({r})')
    check_validator(l_glb)
    check_glb(l_glb, 31, 0.5, True)

    # Blender imports them all
    for path, duration in ((a_glb, 1.5), (d_glb, 1.0), (l_glb, 0.5), (a_bvh, 1.5), (d_bvh, 1.0)):
        bl = blender(path)
        if not ok(bl.get('result') == ['FINISHED'], f'Blender imports {path} ({bl})'):
            continue
        bones = [n for v in bl['bones'].values() for n in v]
        want = SKELETON if path.endswith('.bvh') else (JOINTS[:25] if path != d_glb else [])
        check(all(n in bones for n in want), f'Blender: {path} has the bones {want[:3]}...')
        meshes = [o['name'] for o in bl['objects'] if o['type'] == 'MESH']
        if path.endswith('.glb'):
            check('table' in meshes and 'upper-arm' in meshes, f'Blender: {path} has the table and the arm ({meshes})')
        # Blender keys by frame at its scene's rate (24 fps for glTF; the file's own for BVH)
        length = max((a['frame_range'][1] - a['frame_range'][0] for a in bl['actions']), default=-1) / bl['fps']
        check(abs(length - duration) < 1.01 / bl['fps'], f'Blender: {path} animates for {duration} s ({length:.3f} s)')

# failures leave no file
rc, _, err = run('posture', 'export', 'fist', '-o', os.path.join(tmp, 'fist.txt'))
check(rc == 2 and '.glb or .bvh' in err and not os.path.exists(os.path.join(tmp, 'fist.txt')), f'-o x.txt: usage error ({err})')
missing = os.path.join(tmp, 'no-such-folder', 'x.glb')
rc, _, err = run('posture', 'export', 'fist', '-o', missing)
check(rc == 1 and not os.path.exists(missing), f'an output folder that does not exist: exit 1 ({err.strip()})')
rc, _, err = run('posture', '--library', lib, 'export', 'no-such-posture', '-o', os.path.join(tmp, 'n.glb'))
check(rc == 1 and not os.path.exists(os.path.join(tmp, 'n.glb')), f'an unknown posture: exit 1, no file ({err.strip()})')
rc, _, err = run('posture', 'export', 'fist')
check(rc == 2 and '-o' in err, 'export without -o: usage error')
left_over = [f for f in os.listdir(tmp) if '.tmp.' in f]
check(not left_over, f'no temporary files left ({left_over})')

shutil.rmtree(tmp)
finish()
