"""End-to-end: hand poses from a rig (`hands posture import`) and a hand model from a rig
(`hands model --from-rig`), on the WebXR generic hand in data/generic-hand/, the joint list that
`posture show --json` writes, and broken files. Run: python3 tests/e2e/test_rig_import.py PATH/TO/hands"""
import json
import math
import os
import struct
import tempfile

from e2e import check, finish, js, run

HERE = os.path.dirname(os.path.abspath(__file__))
RIG = os.path.normpath(os.path.join(HERE, '..', '..', 'data', 'generic-hand'))
RIGHT, LEFT = os.path.join(RIG, 'right.glb'), os.path.join(RIG, 'left.glb')
DIGITS = {'thumb': 5, 'index': 4, 'middle': 4, 'ring': 4, 'little': 4}


def flat(angles):
    return [a for d in DIGITS for a in angles[d]]


def check_report(r, what):
    """The keys and types of an import report; max and rms agree with the residuals."""
    for k in ('name', 'angles', 'hand_length', 'hand_breadth', 'residuals', 'max_residual', 'rms_residual'):
        check(k in r, f'{what}: key {k}')
    a = r.get('angles', {})
    check(sorted(a) == sorted(DIGITS) and all(len(a[d]) == n and all(isinstance(x, (int, float)) for x in a[d])
                                              for d, n in DIGITS.items()), f'{what}: angles shape {a}')
    res = r.get('residuals', {})
    check(isinstance(res, dict) and len(res) >= 25 and all(isinstance(v, (int, float)) and v >= 0 for v in res.values()),
          f'{what}: residuals {res}')
    check('wrist' in res and 'thumb-tip' in res and 'pinky-finger-tip' in res, f'{what}: residuals by joint name')
    others = [v for k, v in res.items() if k != 'wrist']
    check(abs(r['max_residual'] - max(others)) < 1e-12, f'{what}: max_residual is the largest residual')
    rms = math.sqrt(sum(v * v for v in others) / len(others))
    check(abs(r['rms_residual'] - rms) < 1e-9, f'{what}: rms_residual {r["rms_residual"]} vs {rms}')
    check(0.12 <= r['hand_length'] <= 0.25 and 0.05 <= r['hand_breadth'] <= 0.13, f'{what}: size')


def write_glb(path, doc):
    data = json.dumps(doc).encode()
    data += b' ' * ((4 - len(data) % 4) % 4)
    with open(path, 'wb') as f:
        f.write(struct.pack('<III', 0x46546C67, 2, 20 + len(data)) + struct.pack('<II', len(data), 0x4E4F534A) + data)


def rig_files(tmp):
    for path, side in ((RIGHT, []), (LEFT, ['--side', 'left'])):
        name = os.path.basename(path)
        for extra in ([], ['--fit-size']):
            r = js('posture', *side, 'import', path, *extra)
            check_report(r, f'{name} {extra}')
            check(r['name'] is None and r.get('side') == ('left' if side else 'right'), f'{name}: name null, side')
            # the default hand is not the rig's; a sanity bound only (the figures: README)
            check(r['max_residual'] < 0.03, f'{name} {extra}: max residual {r["max_residual"]}')
            if extra:
                print(f'{name} --fit-size: L {r["hand_length"]:.4f} B {r["hand_breadth"]:.4f} max '
                      f'{1000 * r["max_residual"]:.1f} mm rms {1000 * r["rms_residual"]:.1f} mm')
    # without --side the rig's own names give its side
    r = js('posture', 'import', LEFT)
    check(r.get('side') == 'left', f'left.glb without --side: side {r.get("side")}')
    rc, out, err = run('posture', '--side', 'right', 'import', LEFT)
    check(rc == 1 and LEFT in err and 'left' in err and out == '', f'left.glb as a right hand: rc {rc} {err.strip()}')
    rc, out, err = run('posture', 'import', RIGHT)
    check(rc == 0 and 'max residual' in out and 'thumb' in out, f'text summary: rc {rc} {out[:200]}')


def library(tmp):
    lib = os.path.join(tmp, 'lib.json')
    r = js('posture', '--library', lib, 'import', RIGHT, '--name', 'rig-bind')
    check(r['name'] == 'rig-bind', f'--name: {r["name"]}')
    s = js('posture', '--library', lib, 'show', 'rig-bind')
    check(s['kind'] == 'user' and max(abs(a - b) for a, b in zip(flat(s['angles']), flat(r['angles']))) < 1e-12,
          'show returns the imported angles')
    before = open(lib, 'rb').read()
    rc, out, err = run('posture', '--library', lib, 'import', RIGHT, '--name', 'rig-bind')
    check(rc == 1 and 'exists' in err and open(lib, 'rb').read() == before, f'no overwrite: rc {rc} {err.strip()}')
    rc, out, err = run('posture', '--library', lib, 'import', RIGHT, '--name', 'rig-bind', '--overwrite')
    check(rc == 0, f'--overwrite: rc {rc} {err.strip()}')
    for reserved in ('fist', 'pinch-TX'):
        rc, out, err = run('posture', '--library', lib, 'import', RIGHT, '--name', reserved)
        check(rc == 2 and 'reserved' in err, f'--name {reserved}: rc {rc} {err.strip()}')


def rig_model(tmp):
    model = os.path.join(tmp, 'rig-hand.json')
    rc, out, err = run('model', '--from-rig', RIGHT, '--save', model)
    check(rc == 0 and os.path.exists(model) and 'index' in out, f'model --from-rig --save: rc {rc} {err.strip()}')
    m = js('model', '--from-rig', RIGHT)
    check(m.get('side') == 'right' and 0.17 < m['hand_length'] < 0.2 and set(m['fingers']) == set(DIGITS),
          f'model --from-rig --json: {str(m)[:200]}')
    r = js('posture', '--model', model, 'import', RIGHT)
    check_report(r, 'rig-built model')
    check(r['max_residual'] <= 0.002, f'the rig-built model takes the rig\'s pose: max {r["max_residual"]}')
    print(f'rig-built model: max {1000 * r["max_residual"]:.2f} mm rms {1000 * r["rms_residual"]:.2f} mm')
    m = js('model', '--from-rig', LEFT)
    check(m.get('side') == 'left', 'model --from-rig left.glb is a left hand')
    left_model = os.path.join(tmp, 'rig-left.json')
    rc, _, err = run('model', '--from-rig', LEFT, '--save', left_model)
    r = js('posture', '--model', left_model, 'import', LEFT)
    check(r['max_residual'] <= 0.002, f'left rig on its own model: max {r["max_residual"]}')
    rc, _, err = run('model', '--from-rig', RIGHT, '--hand-length', '0.2')
    check(rc == 2, f'--from-rig with --hand-length: rc {rc}')
    rc, _, err = run('posture', '--model', model, 'import', RIGHT, '--fit-size')
    check(rc == 2 and '--fit-size' in err, f'--fit-size with --model: rc {rc} {err.strip()[:100]}')
    rc, _, err = run('posture', '--model', model, 'import', LEFT)
    check(rc == 1 and 'left' in err, f'left.glb on a right model: rc {rc} {err.strip()[:100]}')


def joint_list(tmp):
    """`posture show --json` joints fed back: the posture's angles come back, on either side."""
    for name, side in (('pinch-TM', []), ('fist', []), ('pinch-TI', ['--side', 'left'])):
        s = js('posture', *side, 'show', name)
        path = os.path.join(tmp, f'{name}.json')
        with open(path, 'w') as f:
            json.dump(s['joints'], f)
        r = js('posture', *side, 'import', path)
        check(r['max_residual'] < 1e-6, f'{name} joints re-imported: max residual {r["max_residual"]}')
        fingers = [a for d in ('index', 'middle', 'ring', 'little') for a in s['angles'][d]]
        got = [a for d in ('index', 'middle', 'ring', 'little') for a in r['angles'][d]]
        check(max(abs(a - b) for a, b in zip(fingers, got)) < 1e-4, f'{name}: finger angles come back')
        # the whole `show --json` object is accepted too
        with open(path, 'w') as f:
            json.dump(s, f)
        r2 = js('posture', *side, 'import', path)
        check(r2['max_residual'] < 1e-6, f'{name}: the show object re-imported')


def bad_files(tmp):
    lib = os.path.join(tmp, 'keep.json')
    js('posture', '--library', lib, 'save', 'keep', '--from', 'fist')
    before = open(lib, 'rb').read()
    whole = open(RIGHT, 'rb').read()
    rest = js('posture', 'show', 'rest')['joints']
    cases = {}
    cases['truncated.glb'] = ('wb', whole[:2000])
    cases['truncated-bin.glb'] = ('wb', whole[:-100])
    cases['no-joints.glb'] = None
    cases['no-wrist.json'] = ('w', json.dumps([j for j in rest if j['name'] != 'wrist']))
    bad = [dict(j) for j in rest]
    bad[4]['position'] = [float('nan'), 0.0, 0.0]
    cases['nan.json'] = ('w', json.dumps(bad))  # Python writes NaN, which JSON does not allow
    odd = [dict(j) for j in rest]
    odd[3]['name'] = 'thumb-phalanx-middle'
    cases['unknown.json'] = ('w', json.dumps(odd))
    flat_palm = [dict(j) for j in rest]
    for j in flat_palm:
        if j['name'] == 'middle-finger-phalanx-proximal':
            j['position'] = [0, 0, 0]
    cases['wrist-at-knuckles.json'] = ('w', json.dumps(flat_palm))
    cases['empty.glb'] = ('wb', b'')
    cases['text.glb'] = ('w', 'this is no rig')
    expect = {'truncated.glb': 'truncated', 'truncated-bin.glb': 'truncated', 'no-joints.glb': 'no hand joints',
              'no-wrist.json': 'wrist', 'nan.json': 'NaN', 'unknown.json': 'thumb-phalanx-middle',
              'wrist-at-knuckles.json': 'degenerate', 'empty.glb': 'not a glTF', 'text.glb': 'not a glTF'}
    for name, spec in cases.items():
        path = os.path.join(tmp, name)
        if spec is None:
            write_glb(path, {'asset': {'version': '2.0'}, 'nodes': [{'name': 'Cube', 'mesh': 0}], 'meshes': [{}]})
        else:
            with open(path, spec[0]) as f:
                f.write(spec[1])
        rc, out, err = run('posture', '--library', lib, 'import', path, '--name', 'new-one', '--json')
        check(rc == 1 and path in err and expect[name] in err and out == '',
              f'{name}: rc {rc}, message {err.strip()[:200]!r} (want the file and {expect[name]!r})')
        check(open(lib, 'rb').read() == before, f'{name}: the library is unchanged')
        saved = os.path.join(tmp, name + '.model.json')
        rc, out, err = run('model', '--from-rig', path, '--save', saved)
        check(rc == 1 and path in err and not os.path.exists(saved), f'model --from-rig {name}: rc {rc}')
    rc, out, err = run('posture', 'import', os.path.join(tmp, 'missing.glb'))
    check(rc == 1 and 'missing.glb' in err, f'missing file: rc {rc} {err.strip()}')


def usage():
    rc, out, err = run('posture', '--help')
    check(rc == 0 and 'import FILE' in out and '--fit-size' in out, 'posture --help shows import')
    rc, out, err = run('model', '--help')
    check(rc == 0 and '--from-rig' in out, 'model --help shows --from-rig')
    rc, out, err = run('posture', 'import')
    check(rc == 2, f'import without a file: rc {rc}')


with tempfile.TemporaryDirectory() as tmp:
    rig_files(tmp)
    library(tmp)
    rig_model(tmp)
    joint_list(tmp)
    bad_files(tmp)
    usage()
finish()
