"""Imports a glTF file into an empty Blender scene with Blender's own importer and writes
the world matrix of its camera at every frame of the scene, as JSON:
{"fps", "frame_start", "frame_end", "angle_y", "poses": [{"frame", "m": 4x4 rows}]}.

    blender -b --python camera_poses.py -- FILE.glb OUT.json
"""

import json
import sys

import bpy
import numpy

# Debian's Blender 3.4 importer still names numpy.bool, which numpy 1.24 took away
if not hasattr(numpy, "bool"):
    numpy.bool = bool

file, out = sys.argv[sys.argv.index("--") + 1 :]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=file)
scene = bpy.context.scene
camera = next(o for o in scene.objects if o.type == "CAMERA")
poses = []
for frame in range(scene.frame_start, scene.frame_end + 1):
    scene.frame_set(frame)
    poses.append({"frame": frame, "m": [list(row) for row in camera.matrix_world]})
json.dump(
    {
        "fps": scene.render.fps / scene.render.fps_base,
        "frame_start": scene.frame_start,
        "frame_end": scene.frame_end,
        "angle_y": camera.data.angle_y,
        "poses": poses,
    },
    open(out, "w"),
)
