"""End-to-end: `hands render` draws a scene or a .glb with the asked views and size, a PNG
sequence with one file per keyframe and an MP4 with as many frames (ffprobe), also of the demo's
`hands grasp` motion of the sample mug (its timeline's frame count); `hands plan
--sheet` draws the block's 24 candidates; without EGL, without a GL driver or without ffmpeg
the command says what is missing, exits 1 without crashing and still writes its other outputs.
Run: python3 tests/e2e/test_render.py PATH/TO/hands"""
import json
import os
import shutil
import struct
import subprocess
import tempfile

from e2e import EXE, SOURCE, check, finish, run

tmp = tempfile.mkdtemp()
SCENE = os.path.join(SOURCE, 'data', 'scenes', 'block-on-table.json')
RIG = ('--from-rig', os.path.join(SOURCE, 'data', 'generic-hand', 'right.glb'))


def png_size(path):
    """(width, height) from a PNG's IHDR, or None."""
    try:
        with open(path, 'rb') as f:
            head = f.read(24)
    except OSError:
        return None
    if head[:8] != b'\x89PNG\r\n\x1a\n':
        return None
    return struct.unpack('>II', head[16:24])


def run_env(env, *args):
    e = dict(os.environ)
    e.update(env)
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=300, env=e)
    return p.returncode, p.stdout, p.stderr


# a scene at the planner's preshape, three views
out = os.path.join(tmp, 'scene.png')
rc, o, e = run('render', '--scene', SCENE, '--at', 'preshape', '--contacts', '--views', 'front,side,top',
               '--size', '900x300', '-o', out, '--json')
check(rc == 0, f'render --scene exits 0 ({e.strip()})')
if rc == 0:
    r = json.loads(o)
    check(r['views'] == ['front', 'side', 'top'] and r['width'] == 900 and r['height'] == 300,
          f'the report names the views and size ({r})')
check(png_size(out) == (900, 300), f'the picture is 900 x 300 ({png_size(out)})')

# an exported animation of the rig's skinned hand
lib = os.path.join(tmp, 'lib.json')
glb = os.path.join(tmp, 'grip.glb')
run('posture', '--library', lib, 'save', 'open', '--angles', 0.2, 0, 0.1, 0.1, 0.1, *([0, 0.1, 0.1, 0] * 4), *RIG)
run('posture', '--library', lib, 'save', 'grip', '--angles', 0.3, 0.2, 0.3, 0.5, 0.6, 0, 1.2, 1.3, 0,
    *([0, 1.3, 1.4, 0] * 3), *RIG)
rc, o, e = run('posture', '--library', lib, 'export', 'grip', '--from', 'open', '-o', glb, '--duration', 1,
               '--fps', 12, *RIG)
check(rc == 0, f'posture export writes the animation ({e.strip()})')
FRAMES = 13

one = os.path.join(tmp, 'frame.png')
rc, o, e = run('render', glb, '--frame', 6, '--views', 'persp', '--size', '320x240', '-o', one)
check(rc == 0 and png_size(one) == (320, 240), f'render FILE.glb --frame 6 ({rc}, {e.strip()})')
rc, o, e = run('render', glb, '--frame', FRAMES, '-o', one)
check(rc == 2 and 'keyframes' in e, f'a frame past the clip is a usage error ({rc}, {e.strip()})')

frames = os.path.join(tmp, 'frames')
os.mkdir(frames)
mp4 = os.path.join(tmp, 'grip.mp4')
rc, o, e = run('render', glb, '--frames', frames, '--video', mp4, '--size', '320x240', '--views', 'persp', '--json')
check(rc == 0, f'--frames and --video exit 0 ({e.strip()})')
pngs = sorted(os.listdir(frames))
check(len(pngs) == FRAMES and pngs[0] == 'frame-00000.png', f'{FRAMES} PNG frames ({len(pngs)})')
check(all(png_size(os.path.join(frames, p)) == (320, 240) for p in pngs), 'every frame is 320 x 240')
probe = shutil.which('ffprobe')
check(probe is not None, 'ffprobe is installed (scripts/install-deps installs ffmpeg)')
if probe and os.path.exists(mp4):
    p = subprocess.run([probe, '-v', 'error', '-count_frames', '-select_streams', 'v:0', '-show_entries',
                        'stream=nb_read_frames,width,height', '-of', 'json', mp4], capture_output=True, text=True)
    s = json.loads(p.stdout)['streams'][0]
    check(int(s['nb_read_frames']) == FRAMES and s['width'] == 320 and s['height'] == 240,
          f'the video has the {FRAMES} keyframes at 320 x 240 ({s})')

# the demo (make demo: hands grasp on the sample mug) as a video: the timeline's frame count
g_glb, g_json, g_mp4 = (os.path.join(tmp, 'grasp' + x) for x in ('.glb', '.json', '.mp4'))
rc, o, e = run('grasp', '/usr/share/mujoco/model/mug/mug.obj', '--units', 'cm', '--up', 'y', '-o', g_glb, '--json',
               g_json, '--quiet', timeout=300)
check(rc == 0, f'hands grasp writes the motion ({rc}, {e.strip()[:200]})')
if rc == 0 and probe:
    frames_in = len(json.load(open(g_json))['wrist'])
    rc, o, e = run('render', g_glb, '--video', g_mp4, '--size', '320x240', '--views', 'front,persp')
    p = subprocess.run([probe, '-v', 'error', '-count_frames', '-select_streams', 'v:0', '-show_entries',
                        'stream=nb_read_frames', '-of', 'json', g_mp4], capture_output=True, text=True)
    n = int(json.loads(p.stdout)['streams'][0]['nb_read_frames']) if rc == 0 else -1
    check(n == frames_in, f'the grasp\'s video has the timeline\'s {frames_in} frames ({n})')
    rc, o, e = run('render', g_glb, '--frame', 'last', '-o', one, '--json')
    check(rc == 0 and json.loads(o)['time'] > 0, f'--frame last draws the end of the grasp ({rc}, {e.strip()})')

# the contact sheet of the block: 24 tiles of 256 x 256 in 6 x 4
sheet = os.path.join(tmp, 'sheet.png')
rc, o, e = run('plan', SCENE, '--sheet', sheet)
check(rc == 0 and 'wrote' in o and '24 tiles' in o, f'plan --sheet reports 24 tiles ({rc}, {e.strip()})')
check(png_size(sheet) == (6 * 256 + 7 * 4, 4 * 256 + 5 * 4), f'the sheet is 6 x 4 tiles ({png_size(sheet)})')

# what is missing is named; other outputs are still written
rc, o, e = run_env({'__EGL_VENDOR_LIBRARY_FILENAMES': '/nonexistent.json'}, 'render', glb, '-o', one)
check(rc == 1 and 'EGL' in e, f'no EGL: exit 1 naming EGL ({rc}, {e.strip()})')
rc, o, e = run_env({'LIBGL_DRIVERS_PATH': '/nonexistent'}, 'render', glb, '-o', one)
check(rc == 1 and 'GL driver' in e, f'no GL driver: exit 1 naming it ({rc}, {e.strip()})')
rc, o, e = run_env({'__EGL_VENDOR_LIBRARY_FILENAMES': '/nonexistent.json'}, 'plan', SCENE, '--sheet',
                   os.path.join(tmp, 'no.png'), '--json')
check(rc == 1 and json.loads(o)['chosen'] is not None and 'sheet' in e,
      f'no EGL: plan still prints its plan, the sheet fails ({rc}, {e.strip()})')
two = os.path.join(tmp, 'two.png')
rc, o, e = run_env({'HANDS_FFMPEG': '/nonexistent/ffmpeg'}, 'render', glb, '-o', two, '--video',
                   os.path.join(tmp, 'no.mp4'))
check(rc == 1 and 'ffmpeg' in e and png_size(two) is not None,
      f'no ffmpeg: exit 1 naming it, the PNG written ({rc}, {e.strip()})')
check(not os.path.exists(os.path.join(tmp, 'no.mp4')), 'no video file without ffmpeg')

# usage errors
for args in (('--views', 'back'), ('--size', '0x5'), ('--time', 1, '--frame', 0)):
    rc, o, e = run('render', glb, '-o', one, *args)
    check(rc == 2, f'render {args} is a usage error ({rc})')
rc, o, e = run('render', glb)
check(rc == 2 and 'nothing to write' in e, f'no output is a usage error ({rc})')
rc, o, e = run('render', os.path.join(tmp, 'missing.glb'), '-o', one)
check(rc == 1 and 'missing.glb' in e, f'a missing file names it ({rc}, {e.strip()})')

shutil.rmtree(tmp)
finish()
