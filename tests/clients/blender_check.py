# Blender imports what the exporters wrote (run: blender -b --factory-startup --python-expr
# "exec(open('blender_check.py').read())" -- FILE). Prints one line "HANDS-BLENDER {json}": the
# objects imported (name, type), the armatures' bone names, the actions and their frame ranges.
import builtins
import json
import sys

import bpy
import numpy

# Blender 3.4's glTF importer still says numpy.bool, an alias NumPy 1.24 removed; Debian 12
# pairs that Blender with NumPy 1.24.2, so its importer fails on every skinned file without it.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

# Blender 3.4's BVH importer opens its file with mode "rU", which Python 3.11 (Debian 12's)
# refuses; drop the "U" (universal newlines are the default anyway).
_open = builtins.open
builtins.open = lambda file, mode="r", *a, **k: _open(file, mode.replace("U", ""), *a, **k)

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
if path.endswith(".bvh"):
    result = bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
else:
    result = bpy.ops.import_scene.gltf(filepath=path)
out = {
    "result": sorted(result),
    "objects": [{"name": o.name, "type": o.type} for o in bpy.data.objects],
    "bones": {o.name: [b.name for b in o.data.bones] for o in bpy.data.objects if o.type == "ARMATURE"},
    "actions": [{"name": a.name, "frame_range": list(a.frame_range), "fcurves": len(a.fcurves)} for a in bpy.data.actions],
    "fps": bpy.context.scene.render.fps,
}
print("HANDS-BLENDER " + json.dumps(out))
