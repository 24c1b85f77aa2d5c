"""End-to-end tests of `hands arm-fk` and `hands arm-ik`: FK -> IK round trips through the CLI,
clamped far targets, model options, bad arguments."""
import json
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from e2e import check, finish, js, run  # noqa: E402

# The documented default limits (degrees), hands/arm.h.
LIMITS = [(-60, 180), (-40, 150), (-90, 70), (0, 150), (-80, 80), (-70, 80), (-30, 20)]
SHOULDER = (-0.30, -0.15, 0.30)
ARM = (0.186 + 0.146) * 1.75  # upper arm + forearm of a 1.75 m adult


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def quat_angle(a, b):
    d = abs(sum(x * y for x, y in zip(a, b)))
    return 2 * math.acos(min(1.0, d))


def random_angles(rng):
    return [math.radians(rng.uniform(lo + 1, hi - 1)) for lo, hi in LIMITS]


# arm-fk at zero: the arm hangs straight down from the shoulder
fk = js('arm-fk', '--angles', *[0] * 7)
check(dist(fk['position'], (SHOULDER[0], SHOULDER[1], SHOULDER[2] - ARM)) < 1e-9, f'zero posture wrist {fk["position"]}')
check(dist(fk['elbow'], (SHOULDER[0], SHOULDER[1], SHOULDER[2] - 0.186 * 1.75)) < 1e-9, 'zero posture elbow')
check(fk['wrist'] == fk['position'] and fk['within_limits'] is True, 'wrist = palm origin, within limits')
check(quat_angle(fk['orientation'], (0.5, 0.5, 0.5, -0.5)) < 1e-9, f'zero posture palm {fk["orientation"]}')


def round_trip(rng, *model):
    q = random_angles(rng)
    fk = js('arm-fk', '--angles', *q, *model)
    ik = js('arm-ik', '--position', *fk['position'], '--orientation', *fk['orientation'], *model)
    ok = ik['status'] == 'reached' and ik['position_error'] <= 1e-5 and ik['angle_error'] <= 1e-4
    check(ok, f'round trip {model}: {ik["status"]} {ik["position_error"]} {ik["angle_error"]}')
    check(len(ik['angles']) == 7 and ik['joints'][0] == 'shoulder-flexion' and ik['joints'][6] == 'wrist-deviation',
          'angles and joint names')
    # an independent check: FK of the returned angles lands on the target
    back = js('arm-fk', '--angles', *ik['angles'], *model)
    check(dist(back['position'], fk['position']) <= 1e-5, 'FK of the IK angles')
    check(quat_angle(back['orientation'], fk['orientation']) <= 1e-4, 'FK orientation of the IK angles')
    check(dist(ik['position'], back['position']) < 1e-9, 'reported position is the reached one')
    check(back['within_limits'] is True, 'IK angles within limits')


rng = random.Random(5)
for _ in range(8):
    round_trip(rng)
for _ in range(2):
    round_trip(rng, '--side', 'left')
    round_trip(rng, '--stature', 1.6, '--shoulder', 0.2, 0.4, 1.1)

# the left default shoulder mirrors the right one
fk = js('arm-fk', '--angles', 0, math.pi / 2, 0, 0, 0, 0, 0, '--side', 'left')
check(dist(fk['position'], (-0.30, 0.15 + ARM, 0.30)) < 1e-9, f'left arm abducted to +Y {fk["position"]}')

# a far target: clamped, the nearest pose, exit 0
rc, out, err = run('arm-ik', '--position', 1.5, 0, 0.3, '--orientation', 1, 0, 0, 0, '--json')
check(rc == 0, f'far target exit {rc} {err}')
far = json.loads(out) if rc == 0 else {}
check(far.get('status') == 'clamped', 'far target clamped')
check(far.get('position_error', 0) > 1.0 and all(math.isfinite(v) for v in far.get('angles', [math.nan])),
      'far target: finite nearest pose')

# the lengths: the arm ends at the wrist, the reach to the fingertips adds the hand (0.19 m by default)
ik = js('arm-ik', '--position', 0.0, -0.15, 0.05, '--orientation', 1, 0, 0, 0)
check(abs(ik['arm_length'] - ARM) < 1e-12, f'arm length shoulder to wrist {ik["arm_length"]}')
check(abs(ik['hand_length'] - 0.19) < 1e-12, f'hand length {ik["hand_length"]}')
check(abs(ik['fingertip_reach'] - (ARM + 0.19)) < 1e-12, f'fingertip reach = arm + hand {ik["fingertip_reach"]}')
ik = js('arm-ik', '--position', 0.0, -0.15, 0.05, '--orientation', 1, 0, 0, 0, '--stature', 1.6)
check(abs(ik['arm_length'] - (0.186 + 0.146) * 1.6) < 1e-12, f'arm length follows stature {ik["arm_length"]}')

# readable text without --json
rc, out, err = run('arm-ik', '--position', 0.0, -0.15, 0.05, '--orientation', 1, 0, 0, 0)
check(rc == 0 and 'status: reached' in out and 'elbow-flexion' in out, f'text output: {out[:200]}')
rc, out, err = run('arm-ik', '--help')
check(rc == 0 and 'usage: hands arm-ik' in out, 'arm-ik --help')
rc, out, err = run('--help')
check('arm-fk' in out and 'arm-ik' in out, 'both commands listed')

# an arm model file
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, 'arm.json')
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.arm-model', 'version': 1, 'stature': 1.6}, f)
    fk = js('arm-fk', '--angles', *[0] * 7, '--model', path)
    check(abs(fk['position'][2] - (0.30 - 0.332 * 1.6)) < 1e-9, f'model file stature: {fk["position"]}')
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.arm-model', 'version': 1, 'stature': 'tall'}, f)
    rc, out, err = run('arm-fk', '--angles', *[0] * 7, '--model', path)
    check(rc == 1 and 'stature' in err and out == '', f'bad model file: exit {rc}, {err.strip()}')

# bad arguments: usage on stderr, exit 2, nothing on stdout
bad = [
    ['arm-ik', '--position', 0, 0, 0],
    ['arm-ik', '--orientation', 1, 0, 0, 0],
    ['arm-ik', '--position', 0, 'x', 0, '--orientation', 1, 0, 0, 0],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 0, 0, 0, 0],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 1, 0, 0, 0, '--side', 'up'],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 1, 0, 0, 0, '--stature', -1],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 1, 0, 0, 0, '--stature', 175],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 1, 0, 0, 0, '--shoulder', 1, 2],
    ['arm-ik', '--position', 0, 0, 0, '--orientation', 1, 0, 0, 0, '--frobnicate'],
    ['arm-ik', '--position', 'nan', 0, 0, '--orientation', 1, 0, 0, 0],
    ['arm-fk', '--angles', 0, 0, 0, 0, 0, 0],
    ['arm-fk'],
]
for args in bad:
    rc, out, err = run(*args, '--json')
    check(rc == 2 and 'usage: hands arm-' in err and out == '', f'{" ".join(map(str, args))}: exit {rc} {err.strip()[:120]}')

finish()
