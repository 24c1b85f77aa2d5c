"""End-to-end: `hands validate` and `hands eval`.
validate: a 3 cm block grasped from a mesh file given by a relative path (`hands grasp --validate
--json REPORT`), then `hands validate REPORT --json` from another folder: exactly the keys and
values of the report's validation object; `--scene` the same as grasp --validate's; the summary
without --json; a missing, empty, truncated or foreign report, one without the grasp frame and
one whose mesh changed exit 1 naming the file (and the field).
eval: a folder of a block, a ball and a cylinder (2-8 cm), a garbage .obj, an empty .stl and a
text file: exit 0, one row per mesh file in name order (the text file skipped), the broken ones
failures of the import with their reasons, the totals those of the rows; -j 2 gives the same
rows as -j 1; a child that aborts and one past its timeout are failure rows naming the signal
and the timeout; --fit-size scales each object to its size; an unreadable or mesh-less folder
exits 1, bad usage 2.
Run: python3 tests/e2e/test_eval.py PATH/TO/hands"""
import json
import math
import os
import re
import tempfile

from e2e import check, finish, run

tmp = tempfile.mkdtemp()
VALIDATION_KEYS = {'stable', 'directions', 'q1', 'gws_volume', 'force_closure', 'max_penetration', 'contacts', 'links'}


def obj(path, verts, faces):
    with open(path, 'w') as f:
        for v in verts:
            f.write('v %.6f %.6f %.6f\n' % v)
        for t in faces:
            f.write('f %d %d %d\n' % tuple(i + 1 for i in t))


def box(path, dx, dy, dz):
    v = [(x * dx / 2, y * dy / 2, z * dz / 2) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    f = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6), (0, 2, 6),
         (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    obj(path, v, f)


def cylinder(path, r, h, n=32):
    v = [(r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n), z) for z in (0, h)
         for i in range(n)] + [(0, 0, 0), (0, 0, h)]
    f = []
    for i in range(n):
        j = (i + 1) % n
        f += [(i, j, n + j), (i, n + j, n + i), (2 * n, j, i), (2 * n + 1, n + i, n + j)]
    obj(path, v, f)


def sphere(path, r, nu=24, nv=12):
    v = [(0, 0, -r)]
    for k in range(1, nv):
        th = math.pi * k / nv - math.pi / 2
        v += [(r * math.cos(th) * math.cos(2 * math.pi * i / nu), r * math.cos(th) * math.sin(2 * math.pi * i / nu),
               r * math.sin(th)) for i in range(nu)]
    v.append((0, 0, r))
    top = len(v) - 1
    f = [(0, 1 + (i + 1) % nu, 1 + i) for i in range(nu)]
    for k in range(nv - 2):
        a, b = 1 + k * nu, 1 + (k + 1) * nu
        for i in range(nu):
            j = (i + 1) % nu
            f += [(a + i, a + j, b + j), (a + i, b + j, b + i)]
    a = 1 + (nv - 2) * nu
    f += [(a + i, a + (i + 1) % nu, top) for i in range(nu)]
    obj(path, v, f)


def hands(*args, cwd=None, env=None, timeout=300):
    return run(*args, timeout=timeout, cwd=cwd, env=env)


# ---- validate ----
box(os.path.join(tmp, 'block3.obj'), 0.03, 0.03, 0.03)
rc, _, err = hands('grasp', 'block3.obj', '--validate', '--json', 'block3.report.json', '--quiet', cwd=tmp)
check(rc == 0, f'grasp --validate of the 3 cm block: exit 0 ({err.strip()[-200:]})')
report_path = os.path.join(tmp, 'block3.report.json')
report = json.load(open(report_path)) if rc == 0 else {}
grasped = report.get('validation', {})
check(set(grasped) == VALIDATION_KEYS, f'the report\'s validation keys ({sorted(grasped)})')
for k in ('source', 'final'):
    check(k in report, f'the report has {k}, to rebuild the grasp')
src = report.get('source', {})
check(src.get('file') == os.path.realpath(os.path.join(tmp, 'block3.obj')) and src.get('scene') is None,
      f'source.file is the mesh\'s absolute path ({src.get("file")})')
fin = report.get('final', {})
check(len(fin.get('hand', [])) == 21 and len(fin.get('arm', [])) == 7 and 'palm' in fin,
      'final: the 21 hand angles, the 7 arm angles, the palm')
check(len(fin.get('contacts', [])) == len(report.get('contacts', [])) == grasped.get('contacts'),
      'final.contacts: the report\'s contacts, as many as validation.contacts')

rc, out, err = hands('validate', report_path, '--json', cwd='/')
check(rc == 0, f'validate REPORT --json from another folder: exit 0 ({err.strip()[-200:]})')
v = json.loads(out) if rc == 0 else {}
check(set(v) == VALIDATION_KEYS, f'validate --json has exactly the validation keys ({sorted(v)})')
check(v == grasped, 'validate REPORT --json: the same values as grasp --validate\'s')
check(len(v.get('directions', [])) == 6 and all(set(d) == {'axis', 'moved', 'turned', 'ok'}
                                                for d in v.get('directions', [])),
      'six directions, each with axis, moved, turned, ok')
check(v.get('stable') == all(d['ok'] for d in v.get('directions', [])), 'stable: all six directions ok')

rc, out, err = hands('validate', report_path)
check(rc == 0 and 'Q1' in out and ('stable' in out) and '+x' in out and '-z' in out,
      f'validate REPORT: a summary with Q1 and each direction ({out[:200]!r})')

# a report is validated as it was grasped: any task option is bad usage, even one at its default
for opt in (['--oppose', 'pinch-finger'], ['--hand', 'webxr'], ['--scale', '1']):
    rc, _, err = hands('validate', report_path, *opt)
    check(rc == 2 and 'task options' in err, f'validate REPORT {" ".join(opt)}: refused ({err.strip()[:120]})')

scene = os.path.join(tmp, 'block-scene.json')
with open(scene, 'w') as f:
    json.dump({'schema': 'hands.scene', 'version': 1,
               'target': {'name': 'block', 'primitive': {'type': 'block',
                                                         'attributes': {'dx': 0.03, 'dy': 0.03, 'dz': 0.03}}}}, f)
rc1, _, _ = hands('grasp', '--scene', scene, '--validate', '--json', os.path.join(tmp, 'scene.report.json'), '--quiet')
rc2, out, err = hands('validate', '--scene', scene, '--json')
check(rc1 == 0 and rc2 == 0, f'grasp --scene / validate --scene: exit 0 ({err.strip()[-200:]})')
if rc1 == 0 and rc2 == 0:
    check(json.loads(out) == json.load(open(os.path.join(tmp, 'scene.report.json')))['validation'],
          'validate --scene: the same values as grasp --scene --validate\'s')


def bad_report(name, content, *words):
    path = os.path.join(tmp, name)
    if content is not None:
        with open(path, 'wb') as f:
            f.write(content if isinstance(content, bytes) else content.encode())
    rc, out, err = hands('validate', path, '--json')
    check(rc == 1 and out == '', f'validate {name}: exit 1, nothing on stdout (rc {rc})')
    check(name in err and 'Traceback' not in err and all(w in err for w in words),
          f'validate {name}: the message names the file and {words} ({err.strip()[:200]})')


text = open(report_path).read()
bad_report('missing.json', None)
bad_report('empty.json', '', 'empty')
bad_report('truncated.json', text[:len(text) // 2], 'JSON')
bad_report('garbage.json', bytes(range(256)) * 4, 'JSON')
bad_report('foreign.json', '{"name": "not a report"}', 'report')
r = json.loads(text)
del r['final']
bad_report('no-final.json', json.dumps(r), 'final')
r = json.loads(text)
r['final']['hand'] = r['final']['hand'][:20]
bad_report('short-hand.json', json.dumps(r), 'final.hand')
box(os.path.join(tmp, 'changed.obj'), 0.03, 0.03, 0.03)
rc, _, _ = hands('grasp', 'changed.obj', '--json', 'changed.report.json', '--quiet', cwd=tmp)
box(os.path.join(tmp, 'changed.obj'), 0.04, 0.03, 0.03)
check(rc == 0, 'grasp changed.obj: exit 0')
rc, out, err = hands('validate', os.path.join(tmp, 'changed.report.json'))
check(rc == 1 and 'changed.report.json' in err and 'bounds' in err,
      f'a report whose mesh changed since: exit 1, says so ({err.strip()[:200]})')
# a scene whose object's friction or mass changed since: the grasp is not the one reported
def edited_scene(name, **target):
    path = os.path.join(tmp, name + '-scene.json')
    block = {'type': 'block', 'attributes': {'dx': 0.03, 'dy': 0.03, 'dz': 0.03}}
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.scene', 'version': 1, 'target': {'name': 'block', 'primitive': block}}, f)
    rc, _, _ = hands('grasp', '--scene', path, '--json', os.path.join(tmp, name + '.report.json'), '--quiet')
    with open(path, 'w') as f:
        json.dump({'schema': 'hands.scene', 'version': 1, 'target': dict({'name': 'block', 'primitive': block}, **target)},
                  f)
    rc2, out, err = hands('validate', os.path.join(tmp, name + '.report.json'))
    return rc, rc2, out, err


for name, edit, says in (('slippery', {'friction': 0.3}, 'source.friction 0.5'),
                         ('heavier', {'mass': 0.2}, 'source.mass 0')):
    rc, rc2, out, err = edited_scene(name, **edit)
    check(rc == 0 and rc2 == 1 and out == '' and name + '.report.json' in err and says in err,
          f'a report whose scene changed ({edit}) since: exit 1, says so ({err.strip()[:240]})')

# ---- eval ----
d = os.path.join(tmp, 'objects')
os.mkdir(d)
box(os.path.join(d, 'block3.obj'), 0.03, 0.03, 0.03)
sphere(os.path.join(d, 'ball.obj'), 0.03)
cylinder(os.path.join(d, 'cyl.obj'), 0.02, 0.08)
with open(os.path.join(d, 'garbage.obj'), 'wb') as f:
    f.write(bytes(range(256)) * 8)
open(os.path.join(d, 'empty.stl'), 'wb').close()
with open(os.path.join(d, 'notes.txt'), 'w') as f:
    f.write('not a mesh\n')
os.mkdir(os.path.join(d, 'sub.obj'))  # a folder, whatever its name
MESHES = ['ball.obj', 'block3.obj', 'cyl.obj', 'empty.stl', 'garbage.obj']
outdir = os.path.join(tmp, 'out')
os.mkdir(outdir)


def evaluate(*extra, env=None):
    out_json = os.path.join(outdir, 'eval%d.json' % len(os.listdir(outdir)))
    rc, out, err = hands('eval', d, '--json', out_json, *extra, env=env)
    doc = json.load(open(out_json)) if rc == 0 and os.path.exists(out_json) else {}
    return rc, out, err, doc


rc, out, err, e1 = evaluate('-j', '1')
check(rc == 0, f'eval: exit 0 with broken files in the folder ({err.strip()[-300:]})')
rows = e1.get('rows', [])
check([x['file'] for x in rows] == MESHES, f'one row per mesh file, by name ({[x["file"] for x in rows]})')
check('5/5' in err and '[' in err, 'a progress bar on stderr')
# the summary's lines (cli/cmd_eval.c, print_summary), each label with its figures; failures, as
# the broken files are
SUMMARY = {'stable rate': r'^  stable +\d+ of 5 \(\d+%\)$',
           'force closure': r'^  force closure +\d+ of 5 \(\d+%\)$',
           'Q1': r'^  Q1 +mean [\d.]+, worst [\d.]+ \(\S+\)$',
           'penetration': r'^  penetration +worst [\d.]+ mm \(\S+\)$',
           'per object': r'^  time +[\d.]+ s per object, [\d.]+ s in all \([\d.]+ objects/s\)$',
           'failures': r'^failures \(\d+\):$'}
for key, line in SUMMARY.items():
    check(re.search(line, out, re.M), f'the summary shows {key} ({line})')
by = {x['file']: x for x in rows}
for name in ('empty.stl', 'garbage.obj'):
    x = by.get(name, {})
    check(x.get('ok') is False and x.get('stage') == 'import' and name in (x.get('reason') or '') and x.get('error'),
          f'{name}: a failure of the import with its reason ({x.get("reason")})')
    check(name in out, f'{name} among the printed failures')
# the primitives: planned, grasped and validated, or (the planner's business, not the harness's)
# a failure of the plan or the motion with its reason; the 3 cm block is grasped (as above)
check('block3.obj' in by and by['block3.obj'].get('error') is None,
      f'block3.obj: validated ({by.get("block3.obj", {}).get("reason")})')
for name in ('ball.obj', 'block3.obj', 'cyl.obj'):
    x = by.get(name, {})
    if x.get('error') is not None:
        check(x.get('ok') is False and x.get('stage') in ('plan', 'motion') and x.get('reason'),
              f'{name}: a failure of the plan or motion with its reason ({x.get("reason")})')
        continue
    check(isinstance(x.get('q1'), float) and isinstance(x.get('stable'), bool), f'{name}: validated')
    check(x.get('ok') == (x.get('stable') and x.get('force_closure') and x.get('max_penetration') <= 0.0005),
          f'{name}: ok = stable, force closure and penetration <= 0.5 mm')
    check((x.get('reason') is None) == x.get('ok'), f'{name}: a reason when it is not ok')
    check(x.get('directions_ok') == 6 - len(x.get('failed_directions') or []) and
          x.get('stable') == (x.get('directions_ok') == 6), f'{name}: directions_ok and failed_directions agree')
    for k in ('primitive', 'structure', 'mode', 'seconds', 'max_penetration', 'force_closure', 'contacts'):
        check(x.get(k) is not None, f'{name}: the row has {k}')
check(all(set(x) == set(rows[0]) for x in rows), 'every row has the same keys')
# the totals, recomputed from the rows
t = e1.get('totals', {})
n = len(rows)
done = [x for x in rows if x['q1'] is not None]


def near(a, b):
    return a is not None and b is not None and abs(a - b) <= 1e-9 * max(1, abs(b))


check(t.get('objects') == n == 5, 'totals.objects')
check(t.get('validated') == len(done) and t.get('errors') == n - len(done), 'totals.validated, errors')
check(near(t.get('stable_rate'), sum(x['stable'] for x in rows) / n), 'totals.stable_rate: of the rows')
check(near(t.get('force_closure_rate'), sum(x['force_closure'] for x in rows) / n),
      'totals.force_closure_rate: of the rows')
check(near(t.get('ok_rate'), sum(x['ok'] for x in rows) / n), 'totals.ok_rate: of the rows')
check(near(t.get('mean_q1'), sum(x['q1'] for x in done) / len(done)), 'totals.mean_q1: of the validated rows')
check(near(t.get('worst_q1'), min(x['q1'] for x in done)), 'totals.worst_q1: the least')
check(near(t.get('worst_penetration'), max(x['max_penetration'] for x in done)), 'totals.worst_penetration')
check(near(t.get('seconds_per_object'), sum(x['seconds'] for x in rows) / n), 'totals.seconds_per_object')
check(t.get('wall_seconds', 0) > 0 and near(t.get('objects_per_s'), n / t['wall_seconds']), 'totals.objects_per_s')
check(os.listdir(outdir) == ['eval0.json'], f'the JSON written atomically, no temporary left ({os.listdir(outdir)})')

rc, _, err, e2 = evaluate('-j', '2', '--quiet')
check(rc == 0 and err == '', f'eval -j 2 --quiet: exit 0, nothing on stderr ({err.strip()[-200:]})')


def strip(rs):
    return [{k: v for k, v in x.items() if k != 'seconds'} for x in rs]


check(strip(e2.get('rows', [])) == strip(rows), 'eval -j 2: the same rows as -j 1')
check(e2.get('totals', {}).get('jobs') == 2, 'totals.jobs')

# a child that aborts, --fit-size; a child past its timeout
rc, _, err, e3 = evaluate('-j', '2', '--fit-size', '0.04', '--quiet', env={'HANDS_EVAL_ABORT': 'cyl.obj'})
by3 = {x['file']: x for x in e3.get('rows', [])}
check(rc == 0 and len(by3) == 5, f'eval with a crashing child: exit 0, every row ({err.strip()[-200:]})')
crash = by3.get('cyl.obj', {})
check(crash.get('ok') is False and crash.get('stage') == 'crash' and 'SIGABRT' in (crash.get('reason') or ''),
      f'the aborted child: a failure row naming the signal ({crash.get("reason")})')
# the largest extents the test wrote: the ball's diameter, the block's side
WRITTEN = {'ball.obj': 2 * 0.03, 'block3.obj': 0.03}


def close(a, b):  # the mesh's vertices are single precision
    return a is not None and b is not None and abs(a - b) <= 1e-6 * max(1, abs(b))


for name, extent in WRITTEN.items():
    x = by3.get(name, {})
    # the object at the row's scale, measured by mesh-info
    rc, out, err = hands('mesh-info', os.path.join(d, name), '--scale', repr(x.get('scale')), '--json')
    m = json.loads(out) if rc == 0 and x.get('scale') else {}
    size = max((b - a for a, b in zip(m['bounds_min'], m['bounds_max'])), default=None) if m else None
    check(x.get('stage') != 'import' and close(size, 0.04) and close(x.get('size'), size),
          f'--fit-size 0.04: {name} is 4 cm at the row\'s scale {x.get("scale")} ({size}; {err.strip()[:120]})')
    check(close(x.get('scale'), 0.04 / extent), f'--fit-size: the scale that fits {name} ({x.get("scale")})')
one = os.path.join(tmp, 'one')
os.mkdir(one)
box(os.path.join(one, 'block.obj'), 0.05, 0.05, 0.05)
rc, out, err = hands('eval', one, '--timeout', '0.01', '--json', '-', '--quiet')
e4 = json.loads(out) if rc == 0 else {}
x = (e4.get('rows') or [{}])[0]
check(rc == 0 and x.get('stage') == 'timeout' and 'timed out' in (x.get('reason') or ''),
      f'a child past --timeout: killed, a failure row ({x.get("reason")}; {err.strip()[-200:]})')

# the folder itself
rc, _, err = hands('eval', os.path.join(tmp, 'no-such-folder'))
check(rc == 1 and 'no-such-folder' in err, f'eval of a missing folder: exit 1, named ({err.strip()[:120]})')
empty = os.path.join(tmp, 'nothing')
os.mkdir(empty)
with open(os.path.join(empty, 'readme.txt'), 'w') as f:
    f.write('x')
rc, _, err = hands('eval', empty)
check(rc == 1 and 'no mesh' in err, f'eval of a folder without meshes: exit 1 ({err.strip()[:120]})')
for args in (['eval'], ['eval', d, '-j', '0'], ['eval', d, '--fit-size', '0.05', '--scale', '2'], ['eval', d, '--bogus']):
    rc, _, _ = hands(*args)
    check(rc == 2, f'hands {" ".join(args[2:]) or "eval"}: bad usage, exit 2')
# a goal the knowledge base lacks is refused once, before any object (not an import failure per row)
rc, out, err = hands('eval', d, '--goal', 'no-such-goal', '--json', os.path.join(tmp, 'nogoal.json'))
check(rc == 2 and 'no-such-goal' in err and 'goal' in err and not os.path.exists(os.path.join(tmp, 'nogoal.json')),
      f'eval --goal no-such-goal: bad usage, exit 2, nothing written ({err.strip()[:120]})')

finish()
