"""End-to-end checks of `hands mesh-info`: the MuJoCo mug against facts computed here from the raw
OBJ, broken files, unit warnings, one box in many formats, sample models of assimp's test set."""
import base64
import json
import math
import os
import struct
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import check, finish, js, run  # noqa: E402

MUG = '/usr/share/mujoco/model/mug/mug.obj'
INVALID = '/usr/share/assimp/models/invalid'
MODELS = '/usr/share/assimp/models'
CONTRACT_KEYS = ['triangles', 'vertices', 'bounds_min', 'bounds_max', 'watertight', 'volume',
                 'center_of_mass', 'inertia', 'warnings', 'open_edges', 'nonmanifold_edges',
                 'degenerate_triangles', 'parts', 'mass', 'mass_source', 'file']


def raw_obj(path, scale):
    """Vertices (scaled) and fan-triangulated faces of an OBJ, read directly."""
    V, F = [], []
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == 'v':
            V.append(tuple(float(x) * scale for x in p[1:4]))
        elif p[0] == 'f':
            idx = [int(x.split('/')[0]) - 1 for x in p[1:]]
            F += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return V, F


def open_edges(F, ident):
    count = {}
    for t in F:
        for k in range(3):
            a, b = ident[t[k]], ident[t[(k + 1) % 3]]
            e = (min(a, b), max(a, b))
            count[e] = count.get(e, 0) + 1
    return sum(1 for c in count.values() if c == 1)


def solid_moments(V, F):
    """Volume, centre and inertia (density 1000) by summing signed tetrahedra from the origin,
    with the covariance of a tetrahedron, integral x_i x_j = det/120 (sum v v^T + s s^T)."""
    vol = 0.0
    first = [0.0] * 3
    second = [[0.0] * 3 for _ in range(3)]
    for a, b, c in F:
        A, B, C = V[a], V[b], V[c]
        det = (A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0])
               + A[2] * (B[0] * C[1] - B[1] * C[0]))
        vol += det / 6
        s = [A[i] + B[i] + C[i] for i in range(3)]
        for i in range(3):
            first[i] += det / 24 * s[i]
            for j in range(3):
                second[i][j] += det / 120 * (A[i] * A[j] + B[i] * B[j] + C[i] * C[j] + s[i] * s[j])
    com = [f / vol for f in first]
    cov = [[second[i][j] - vol * com[i] * com[j] for j in range(3)] for i in range(3)]
    tr = cov[0][0] + cov[1][1] + cov[2][2]
    inertia = [[1000 * ((tr if i == j else 0) - cov[i][j]) for j in range(3)] for i in range(3)]
    return vol, com, inertia


def mug():
    V, F = raw_obj(MUG, 0.01)
    # the file's own indexing leaves the duplicated seam vertices apart: 800 open edges
    check(open_edges(F, list(range(len(V)))) == 800, 'raw mug has 800 open edges by index')
    distinct = {}
    ident = [distinct.setdefault(v, len(distinct)) for v in V]
    # Y up -> Z up: (x, y, z) -> (x, -z, y)
    Z = [(x, -z, y) for x, y, z in V]
    vol, com, inertia = solid_moments(Z, F)
    t0 = time.time()
    r = js('mesh-info', MUG, '--units', 'cm', '--up', 'y')
    check(time.time() - t0 < 5, 'mug import under 5 s')
    check(all(k in r for k in CONTRACT_KEYS), f'contract keys present: {sorted(set(CONTRACT_KEYS) - set(r))}')
    check(r['watertight'] is True and r['open_edges'] == 0 and r['nonmanifold_edges'] == 0,
          f'mug watertight after welding: {r["open_edges"]} open, {r["nonmanifold_edges"]} non-manifold')
    check(r['triangles'] == len(F), f'mug triangles {r["triangles"]} == {len(F)}')
    check(r['vertices'] == len(distinct), f'mug vertices {r["vertices"]} == {len(distinct)} distinct positions')
    check(r['degenerate_triangles'] == 0, 'mug has no degenerate triangles')
    ys = [v[1] for v in V]
    xs = [v[0] for v in V]
    zs = [v[2] for v in V]
    height = r['bounds_max'][2] - r['bounds_min'][2]
    check(abs(height - (max(ys) - min(ys))) < 1e-6, f'mug height {height} == raw Y extent / 100')
    check(abs(r['bounds_min'][0] - min(xs)) < 1e-7 and abs(r['bounds_max'][0] - max(xs)) < 1e-7, 'mug x bounds')
    check(abs(r['bounds_min'][1] + max(zs)) < 1e-7 and abs(r['bounds_max'][1] + min(zs)) < 1e-7,
          'mug y bounds are minus the raw z bounds')
    check(abs(r['volume'] - vol) / vol < 1e-6, f'mug volume {r["volume"]} vs {vol}')
    check(r['mass_source'] == 'mesh' and abs(r['mass'] - 1000 * vol) / (1000 * vol) < 1e-6, 'mug mass at 1000 kg/m^3')
    check(max(abs(a - b) for a, b in zip(r['center_of_mass'], com)) < 1e-8, f'mug centre {r["center_of_mass"]} vs {com}')
    scale = max(abs(inertia[i][i]) for i in range(3))
    worst = max(abs(r['inertia'][i][j] - inertia[i][j]) for i in range(3) for j in range(3))
    check(worst < 1e-6 * scale, f'mug inertia within 1e-6 relative (worst {worst:.2e})')
    check(len(r['parts']) == 1 and r['parts'][0]['triangles'] == len(F), 'mug has one part')
    # a given mass replaces the density
    r2 = js('mesh-info', MUG, '--units', 'cm', '--up', 'y', '--mass', '0.35')
    check(abs(r2['mass'] - 0.35) < 1e-12 and abs(r2['density'] - 0.35 / vol) / (0.35 / vol) < 1e-6, 'mug --mass')
    check(abs(r2['inertia'][2][2] / r['inertia'][2][2] - 0.35 / r['mass']) < 1e-9, 'inertia scales with the mass')
    rc, out, err = run('mesh-info', MUG, '--units', 'cm', '--up', 'y')
    check(rc == 0 and 'watertight    yes' in out, 'mug text report')
    # --index: the BVH's own solid check and volume (separate code from the mass properties) agree
    # with the raw file's volume; its size holds at least the triangle copies (9 doubles) and the
    # index map (one int) of every triangle
    x = js('mesh-info', MUG, '--units', 'cm', '--up', 'y', '--index')['index']
    n = len(F)
    check(x['solid'] and abs(x['volume'] - vol) < 1e-6 * vol and abs(x['volume'] - r['volume']) < 1e-12 * vol,
          f'index: solid, volume {x["volume"]} vs raw {vol}, mass properties {r["volume"]}')
    check(n * 76 <= x['bytes'] <= n * 400 and abs(x['bytes_per_triangle'] - x['bytes'] / n) < 1e-9,
          f'index bytes {x["bytes"]} for {n} triangles')
    check(x['nodes'] >= x['leaves'] >= n / 16 and 1 <= x['depth'] < 48 and x['build_ms'] > 0,
          f'index shape {x}')
    rc, out, err = run('mesh-info', MUG, '--units', 'cm', '--up', 'y', '--index')
    check(rc == 0 and 'B per triangle' in out and 'bounds a solid' in out, 'index text line')


def bad_files(d):
    cases = [os.path.join(INVALID, f) for f in sorted(os.listdir(INVALID))] if os.path.isdir(INVALID) else []
    made = {
        'truncated.stl': b'\0' * 80 + struct.pack('<I', 1000) + b'\1' * 100,
        'nan.obj': b'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n',
        'oob.obj': b'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n',
        'empty.stl': b'',
        'points.obj': b'v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n',
        'lines.obj': b'v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n',
        'flat.obj': b'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n',
        'zero_area.obj': b'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n',
        'huge_counts.off': b'OFF\n353535235358 6 0\n0 0 0\n',
        'text.obj': b'this is not a mesh at all\n',
    }
    for name, data in made.items():
        with open(os.path.join(d, name), 'wb') as f:
            f.write(data)
        cases.append(os.path.join(d, name))
    cases.append(os.path.join(d, 'missing.obj'))
    cases.append(d)  # a directory
    for c in cases:
        t0 = time.time()
        rc, out, err = run('mesh-info', c, timeout=20)
        took = time.time() - t0
        check(rc == 1, f'{os.path.basename(c)}: exit {rc}, want 1')
        check(err.startswith('hands: ') and c in err, f'{os.path.basename(c)}: message names the file: {err.strip()[:100]!r}')
        check(out == '', f'{os.path.basename(c)}: nothing on stdout')
        check(took < 5, f'{os.path.basename(c)}: {took:.1f} s')
    # the triangle limit
    rc, _, err = run('mesh-info', MUG, '--max-triangles', '1000')
    check(rc == 1 and 'limit of 1000' in err, f'--max-triangles: {err.strip()[:80]}')
    # bad usage: exit 2
    for args in [[], ['--units', 'cm'], [MUG, '--units', 'furlong'], [MUG, '--up', 'x'], [MUG, '--scale', '-1'],
                 [MUG, '--density', '1000', '--mass', '1'], [MUG, '--bogus'], [MUG, MUG], [MUG, '--max-triangles', '0']]:
        rc, _, err = run('mesh-info', *args)
        check(rc == 2 and err.startswith('hands: '), f'usage {args}: exit {rc}')
    rc, out, _ = run('mesh-info', '--help')
    check(rc == 0 and 'usage' in out, '--help')


def box_files(d, a, b, c):
    """The same box [0,a]x[0,b]x[0,c] written in several formats; returns their paths."""
    V = [((i >> 2 & 1) * a, (i >> 1 & 1) * b, (i & 1) * c) for i in range(8)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    T = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    paths = {}

    def put(name, data):
        p = os.path.join(d, name)
        with open(p, 'wb') as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        paths[name] = p

    put('box.obj', ''.join('v %r %r %r\n' % v for v in V) + ''.join('f %d %d %d %d\n' % tuple(i + 1 for i in q) for q in quads))
    put('box.off', 'OFF\n8 6 12\n' + ''.join('%r %r %r\n' % v for v in V) + ''.join('4 %d %d %d %d\n' % q for q in quads))
    put('box_ascii.ply', 'ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n'
        'element face 6\nproperty list uchar int vertex_indices\nend_header\n'
        + ''.join('%r %r %r\n' % v for v in V) + ''.join('4 %d %d %d %d\n' % q for q in quads))
    put('box_binary.ply', b'ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n'
        b'property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n'
        + b''.join(struct.pack('<3f', *v) for v in V) + b''.join(struct.pack('<B3i', 3, *t) for t in T))

    def normal(t):
        p, q, r = (V[i] for i in t)
        u = [q[k] - p[k] for k in range(3)]
        w = [r[k] - p[k] for k in range(3)]
        return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
    put('box_ascii.stl', 'solid box\n' + ''.join(
        ' facet normal %r %r %r\n  outer loop\n' % normal(t) + ''.join('   vertex %r %r %r\n' % V[i] for i in t)
        + '  endloop\n endfacet\n' for t in T) + 'endsolid box\n')
    put('box_binary.stl', b'box'.ljust(80, b' ') + struct.pack('<I', len(T)) + b''.join(
        struct.pack('<12fH', *normal(t), *V[t[0]], *V[t[1]], *V[t[2]], 0) for t in T))
    buf = b''.join(struct.pack('<3f', *v) for v in V) + b''.join(struct.pack('<3H', *t) for t in T)
    gltf = {'asset': {'version': '2.0'}, 'scene': 0, 'scenes': [{'nodes': [0]}], 'nodes': [{'mesh': 0}],
            'meshes': [{'primitives': [{'attributes': {'POSITION': 0}, 'indices': 1}]}],
            'buffers': [{'byteLength': len(buf), 'uri': 'data:application/octet-stream;base64,' + base64.b64encode(buf).decode()}],
            'bufferViews': [{'buffer': 0, 'byteOffset': 0, 'byteLength': 96}, {'buffer': 0, 'byteOffset': 96, 'byteLength': 72}],
            'accessors': [{'bufferView': 0, 'componentType': 5126, 'count': 8, 'type': 'VEC3', 'min': [0, 0, 0], 'max': [a, b, c]},
                          {'bufferView': 1, 'componentType': 5123, 'count': 36, 'type': 'SCALAR'}]}
    put('box.gltf', json.dumps(gltf))
    return paths


def formats(d):
    a, b, c = 0.25, 0.5, 0.125  # exact in float and double
    for name, path in box_files(d, a, b, c).items():
        try:
            r = js('mesh-info', path)
        except AssertionError as e:
            check(False, f'{name}: {e}')
            continue
        check(r['watertight'] and r['triangles'] == 12 and r['vertices'] == 8, f'{name}: closed box of 12 triangles')
        check(abs(r['volume'] - a * b * c) < 1e-15, f'{name}: volume {r["volume"]} == {a * b * c}')
        check(max(abs(x - y) for x, y in zip(r['center_of_mass'], [a / 2, b / 2, c / 2])) < 1e-15, f'{name}: centre')
        m = 1000 * a * b * c
        check(abs(r['inertia'][2][2] - m * (a * a + b * b) / 12) < 1e-15, f'{name}: Izz')
        check(r['warnings'] == [], f'{name}: no warnings {r["warnings"]}')
    # the same 3 cm box read as millimetres: a unit warning naming the likely unit
    small = box_files(d, 3, 2, 1)['box.obj']
    r = js('mesh-info', small, '--units', 'mm')
    check(any('is it in cm? try --units cm' in w for w in r['warnings']), f'--units mm on a cm box warns: {r["warnings"]}')
    r = js('mesh-info', small, '--units', 'cm')
    check(r['warnings'] == [] and abs(r['bounds_max'][0] - 0.03) < 1e-12, 'the same box in cm: 3 cm, no warning')
    r = js('mesh-info', small)
    check(any('is it in cm? try --units cm' in w for w in r['warnings']), f'3 m box warns: {r["warnings"]}')
    # an open box: the hull gives the mass properties and says so
    with open(os.path.join(d, 'open.obj'), 'w') as f:
        f.write(''.join('v %d %d %d\n' % (i >> 2 & 1, i >> 1 & 1, i & 1) for i in range(8))
                + 'f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\n')
    r = js('mesh-info', os.path.join(d, 'open.obj'), '--density', '500')
    check(not r['watertight'] and r['open_edges'] == 4, f'open box: {r["open_edges"]} open edges')
    check(r['mass_source'] == 'convex-hull' and abs(r['volume'] - 1) < 1e-12 and abs(r['mass'] - 500) < 1e-9,
          f'open box: hull volume {r["volume"]}, mass {r["mass"]}')
    check(any('convex hull' in w for w in r['warnings']), 'open box: warned about the hull')


def samples():
    """Models of assimp's own test set in other formats load (the glTF 2 box is the 1 m cube)."""
    chosen = ['Collada/duck.dae', 'FBX/box.fbx', 'glTF2/BoxTextured-glTF-Binary/BoxTextured.glb', '3MF/box.3mf',
              'X/test_cube_binary.x', '3DS/fels.3ds', 'BLEND/box.blend']
    for rel in chosen:
        path = os.path.join(MODELS, rel)
        if not os.path.exists(path):
            continue
        try:
            r = js('mesh-info', path)
            check(r['triangles'] > 0 and r['volume'] > 0, f'{rel}: loaded')
        except AssertionError as e:
            check(False, f'{rel}: {e}')
    r = js('mesh-info', os.path.join(MODELS, 'glTF2/BoxTextured-glTF-Binary/BoxTextured.glb'))
    check(r['watertight'] and r['vertices'] == 8 and abs(r['volume'] - 1) < 1e-6, 'glTF 2 box: a closed unit cube')


if __name__ == '__main__':
    mug()
    with tempfile.TemporaryDirectory() as d:
        bad_files(d)
        formats(d)
    samples()
    finish()
