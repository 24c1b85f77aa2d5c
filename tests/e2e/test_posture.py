"""End-to-end: hands posture. System postures (pinch gaps over hand sizes), the library round
trip, concurrent writers, a corrupt library left untouched, group control against hand-computed
angles, usage errors. Run: python3 tests/e2e/test_posture.py PATH/TO/hands"""
import json
import math
import os
import subprocess
import tempfile
import threading

from e2e import EXE, check, finish, js, run

DIGITS = ['thumb', 'index', 'middle', 'ring', 'little']


def flat(angles):
    return [a for d in DIGITS for a in angles[d]]


def one_json(*args):
    """Runs with --json; checks stdout is exactly one JSON object; returns it (or None)."""
    rc, out, err = run(*args, '--json')
    lines = out.strip().splitlines()
    if rc != 0 or len(lines) != 1:
        check(False, f'{args}: rc {rc}, {len(lines)} lines, {err.strip()[:200]}')
        return None
    obj = json.loads(lines[0])
    check(isinstance(obj, dict), f'{args}: not an object')
    return obj


def pinches(tmp):
    lib = os.path.join(tmp, 'pinch.json')
    for length in [0.14, 0.17, 0.19, 0.22]:
        for p in ['TI', 'TM', 'TR', 'TL']:
            # global options after the subcommand word as well as before
            r = one_json('posture', 'show', f'pinch-{p}', '--library', lib, '--hand-length', length)
            if r is None:
                continue
            check(r['name'] == f'pinch-{p}' and r['kind'] == 'system', f'pinch-{p}: name/kind {r}')
            check(0 <= r['tip_gap'] <= 1e-4, f'pinch-{p} at L={length}: tip gap {r["tip_gap"]}')
            check(sorted(r['angles']) == sorted(DIGITS) and len(r['angles']['thumb']) == 5
                  and all(len(r['angles'][d]) == 4 for d in DIGITS[1:]), f'pinch-{p}: angles shape')
            check(all(len(r['tips'][d]) == 3 for d in DIGITS), f'pinch-{p}: tips shape')
            # the tips are pad centres about two pad radii apart, far less than a finger length
            d = math.dist(r['tips']['thumb'], r['tips'][{'TI': 'index', 'TM': 'middle', 'TR': 'ring',
                                                          'TL': 'little'}[p]])
            check(0.005 < d < 0.04 * length / 0.19, f'pinch-{p}: tips {d:.4f} m apart')
    a = one_json('posture', '--library', lib, 'pinch', 'TM')
    b = one_json('posture', '--library', lib, 'show', 'pinch-TM')
    check(a is not None and b is not None and a == b, 'pinch TM == show pinch-TM')


def round_trip(tmp):
    lib = os.path.join(tmp, 'lib.json')
    src = one_json('posture', '--library', lib, 'show', 'pinch-TM')
    s = one_json('posture', '--library', lib, 'save', 'my-grip', '--from', 'pinch-TM', '--description', 'grip')
    r = one_json('posture', '--library', lib, 'show', 'my-grip')
    check(r is not None and r['kind'] == 'user' and r['description'] == 'grip', f'show my-grip: {r}')
    check(r is not None and flat(r['angles']) == flat(src['angles']), 'my-grip keeps pinch-TM\'s angles')
    check(r is not None and 'tip_gap' not in r, 'a user posture has no tip_gap')
    listed = one_json('posture', '--library', lib, 'list')
    kinds = {p['name']: p['kind'] for p in listed['postures']}
    check(all(kinds.get(n) == 'system' for n in ['rest', 'fist', 'flat', 'pinch-TI', 'pinch-TM', 'pinch-TR',
                                                 'pinch-TL']), f'list: system postures {kinds}')
    check(kinds.get('my-grip') == 'user', 'list: my-grip is a user posture')
    # overwrite only when asked
    rc, _, err = run('posture', '--library', lib, 'save', 'my-grip', '--from', 'fist')
    check(rc == 1 and 'exists' in err, f'save over an existing posture: rc {rc} {err.strip()}')
    rc, _, _ = run('posture', '--library', lib, 'save', 'my-grip', '--from', 'fist', '--overwrite')
    fist = one_json('posture', '--library', lib, 'show', 'fist')
    r = one_json('posture', '--library', lib, 'show', 'my-grip')
    check(rc == 0 and flat(r['angles']) == flat(fist['angles']), 'save --overwrite replaces')
    # typed angles: clamped to the limits and coupled (index q4 = 2/3 q3)
    typed = [0.1, 0.5, 0.3, 0.2, 0.4] + [0.05, 0.6, 0.9, 0.0] * 4
    typed[6] = 3.0   # index q2 above its 1.57 limit
    one_json('posture', '--library', lib, 'save', 'typed', '--angles', *typed)
    r = one_json('posture', '--library', lib, 'show', 'typed')
    check(r['angles']['index'][1] == 1.57 and abs(r['angles']['index'][3] - 0.6) < 1e-12,
          f'typed angles clamped and coupled: {r["angles"]["index"]}')
    check(r['angles']['thumb'] == typed[:5], 'typed thumb angles kept')
    # rename, delete, and then the name is gone
    one_json('posture', '--library', lib, 'rename', 'my-grip', 'grip2')
    r = one_json('posture', '--library', lib, 'show', 'grip2')
    check(r is not None and r['name'] == 'grip2', 'renamed posture shows under its new name')
    one_json('posture', '--library', lib, 'delete', 'grip2')
    rc, out, err = run('posture', '--library', lib, 'show', 'grip2', '--json')
    check(rc == 1 and "hands: no posture named 'grip2'" in err and out == '', f'deleted: rc {rc} {err.strip()}')
    rc, _, err = run('posture', '--library', lib, 'show', 'nothing')
    check(rc == 1 and err.strip() == "hands: no posture named 'nothing'", f'unknown posture: {err.strip()}')
    # reserved names and system postures cannot be saved over, deleted or renamed
    for args in [('save', 'fist', '--from', 'rest'), ('save', 'Pinch-TI', '--from', 'rest'),
                 ('rename', 'typed', 'rest'), ('delete', 'rest'), ('rename', 'flat', 'x')]:
        rc, _, err = run('posture', '--library', lib, *args)
        check(rc == 2 and err, f'{args}: rc {rc}')
    # the default library lives under XDG_DATA_HOME
    env = dict(os.environ, XDG_DATA_HOME=os.path.join(tmp, 'xdg'))
    p = subprocess.run([EXE, 'posture', 'save', 'home', '--from', 'flat'], env=env, capture_output=True, text=True)
    check(p.returncode == 0 and os.path.exists(os.path.join(tmp, 'xdg', 'hands', 'postures.json')),
          f'default library path: rc {p.returncode} {p.stderr.strip()}')


def concurrent(tmp):
    lib = os.path.join(tmp, 'shared.json')
    failures = []

    def saver(tag):
        try:
            save_all(tag)
        except Exception as e:  # a crashed thread must fail the test, not vanish
            failures.append(repr(e))

    def save_all(tag):
        for i in range(100):
            p = subprocess.run([EXE, 'posture', '--library', lib, 'save', f'{tag}-{i:03d}', '--angles',
                                *[str(0.01 * (i % 7))] * 21], capture_output=True, text=True, timeout=60)
            if p.returncode != 0:
                failures.append(p.stderr.strip())

    threads = [threading.Thread(target=saver, args=(t,)) for t in ['a', 'b']]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    check(not failures, f'concurrent saves failed: {failures[:3]}')
    names = {p['name'] for p in one_json('posture', '--library', lib, 'list')['postures'] if p['kind'] == 'user'}
    want = {f'{t}-{i:03d}' for t in 'ab' for i in range(100)}
    check(names == want, f'concurrent saves: {len(want - names)} lost, {len(names - want)} extra')


def corrupt(tmp):
    lib = os.path.join(tmp, 'corrupt.json')
    with open(lib, 'w') as f:
        f.write('{"postures": [1, 2,')
    before = open(lib, 'rb').read()
    for args in [('save', 'x', '--from', 'fist'), ('delete', 'x'), ('rename', 'x', 'y'), ('list',), ('show', 'x'),
                 ('close', '--group', 'I', '--amount', '0.5', '--save', 'x')]:
        rc, out, err = run('posture', '--library', lib, *args)
        check(rc == 1 and lib in err, f'corrupt library, {args}: rc {rc}, message {err.strip()[:120]!r}')
        check(open(lib, 'rb').read() == before, f'corrupt library changed by {args}')
    # system postures need no library
    rc, _, _ = run('posture', '--library', lib, 'show', 'rest')
    check(rc == 0, 'show rest works beside a corrupt library')


def control(tmp):
    lib = os.path.join(tmp, 'control.json')
    rest = flat(one_json('posture', '--library', lib, 'show', 'rest')['angles'])
    fist = flat(one_json('posture', '--library', lib, 'show', 'fist')['angles'])
    r = one_json('posture', '--library', lib, 'close', '--group', 'TIM', '--amount', 0.7, '--save', 'closed')
    got = flat(r['angles'])
    group = list(range(0, 13))  # thumb 0..4, index 5..8, middle 9..12
    want = [rest[i] + 0.7 * (fist[i] - rest[i]) if i in group else rest[i] for i in range(21)]
    check(max(abs(a - b) for a, b in zip(got, want)) < 1e-12, f'close TIM 0.7: {got}')
    check(r['operation'] == 'close' and r['group'] == 'TIM' and r['name'] == 'closed', f'close output {r}')
    s = one_json('posture', '--library', lib, 'show', 'closed')
    check(s is not None and flat(s['angles']) == got, 'close --save stored the result')
    # spread, by the rule in pose.h with the default hand's knuckles and limits
    r = one_json('posture', '--library', lib, 'spread', '--group', 'IMRL', '--amount', 0.5)
    q1 = [r['angles'][d][0] for d in DIGITS[1:]]
    want = [0.175, -0.225 + 0.4 * 0.44 / 0.69, -0.225 + 0.4 * 0.21 / 0.69, -0.225]
    check(max(abs(a - b) for a, b in zip(q1, want)) < 1e-12, f'spread IMRL 0.5: {q1}')
    # paste a pinch's index onto a fist
    pinch = flat(one_json('posture', '--library', lib, 'show', 'pinch-TI')['angles'])
    r = one_json('posture', '--library', lib, 'paste', 'pinch-TI', '--group', 'I', '--from', 'fist')
    got = flat(r['angles'])
    want = [pinch[i] if 5 <= i < 9 else fist[i] for i in range(21)]
    check(got == want, 'paste pinch-TI onto the fist, index only')
    # open: toward flat
    flat_ = flat(one_json('posture', '--library', lib, 'show', 'flat')['angles'])
    got = flat(one_json('posture', '--library', lib, 'open', '--group', 'L', '--amount', 1)['angles'])
    check(got[17:] == flat_[17:] and got[:17] == rest[:17], 'open L 1 = flat little finger')
    sp = one_json('posture', '--library', lib, 'spreads')
    pairs = sp['max_spread']
    check(sorted(pairs) == ['TI', 'TL', 'TM', 'TR'] and sp['hand_max_spread'] == max(pairs.values())
          and 0.08 < sp['hand_max_spread'] < 0.18, f'spreads {sp}')


def usage():
    for args in [(), ('frobnicate',), ('show',), ('show', 'a', 'b'), ('save', 'x'), ('close', '--group', 'TIM'),
                 ('close', '--group', 'TIX', '--amount', '0.5'), ('close', '--group', 'I', '--amount', '1.5'),
                 ('spread', '--amount', '0.5'), ('save', 'x', '--angles', '1', '2'), ('pinch', 'IM'),
                 ('list', '--hand-length', '0.5'), ('list', '--bogus')]:
        rc, out, err = run('posture', *args)
        check(rc == 2 and err.strip(), f'usage {args}: rc {rc}')
    rc, out, _ = run('posture', '--help')
    check(rc == 0 and 'usage' in out, 'posture --help')
    rc, out, _ = run('--help')
    check('posture' in out, 'hands --help lists posture')


def rotate(q, v):
    """v rotated by the unit quaternion q = (w, x, y, z)."""
    w, x, y, z = q
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz, v[2] + w * tz + x * ty - y * tx)


def joints():
    """The 26 joint poses of `posture show --json`: names in WebXR order, unit quaternions, -Z of
    each joint along its bone (from the positions given beside them), tips as the tips object."""
    webxr = ['wrist', 'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip']
    for f in ['index', 'middle', 'ring', 'pinky']:
        webxr += [f'{f}-finger-{b}' for b in ['metacarpal', 'phalanx-proximal', 'phalanx-intermediate',
                                              'phalanx-distal', 'tip']]
    for name in ['rest', 'fist', 'pinch-TM']:
        for side in ['right', 'left']:
            d = js('posture', '--side', side, 'show', name)
            J = d['joints']
            check([j['name'] for j in J] == webxr + ['palm'], f'{name} {side}: joint names in WebXR order')
            check(all(abs(sum(c * c for c in j['orientation']) - 1) < 1e-12 and j['radius'] > 0 for j in J),
                  f'{name} {side}: unit orientations, positive radii')
            worst = 0.0
            for first, n in [(1, 4), (5, 5), (10, 5), (15, 5), (20, 5)]:
                for i in range(n):
                    k = first + i
                    a, b = (k, k + 1) if i + 1 < n else (k - 1, k)
                    bone = [J[b]['position'][c] - J[a]['position'][c] for c in range(3)]
                    length = math.sqrt(sum(c * c for c in bone))
                    minus_z = rotate(J[k]['orientation'], (0, 0, -1))
                    worst = max(worst, 1 - sum(minus_z[c] * bone[c] for c in range(3)) / length)
            check(worst < 1e-12, f'{name} {side}: -Z along every bone (worst 1 - cos {worst:.1e})')
            tips = [J[k]['position'] for k in (4, 9, 14, 19, 24)]
            check(tips == [d['tips'][f] for f in ['thumb', 'index', 'middle', 'ring', 'little']],
                  f'{name} {side}: tip joints are the tips')


with tempfile.TemporaryDirectory() as tmp:
    joints()
    pinches(tmp)
    round_trip(tmp)
    concurrent(tmp)
    corrupt(tmp)
    control(tmp)
    usage()
finish()
