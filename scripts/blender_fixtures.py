# Blender (bpy) as an independent writer of the model reader's fixtures
# (crates/pathfollow-io/tests/data/writers/): a mesh under a rotated parent with a negative
# scale, two coloured materials; written as .glb, .gltf + .bin, and OBJ + MTL, with
# blender.json holding Blender's own triangle count, world-space box (glTF's +Y up) and
# colours, the tests' expected values.
#
#     python3 -m venv /tmp/bpy && /tmp/bpy/bin/pip install bpy==4.2.0   (Python 3.11)
#     /tmp/bpy/bin/python scripts/blender_fixtures.py -- crates/pathfollow-io/tests/data/writers
#
# The gltfpack files come from Blender's .glb (npm's gltfpack 1.3.0):
#     gltfpack -i blender.glb -o gltfpack-quantized.glb      (KHR_mesh_quantization)
#     gltfpack -i blender.glb -o gltfpack-meshopt.glb -c     (EXT_meshopt_compression)
import bpy, bmesh, json, sys, mathutils
out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
def material(name, rgba):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = rgba
    m.diffuse_color = rgba
    return m
red = material("red", (0.8, 0.05, 0.02, 1.0))
blue = material("blue", (0.02, 0.1, 0.7, 1.0))
bpy.ops.mesh.primitive_uv_sphere_add(segments=16, ring_count=8, radius=1.0)
body = bpy.context.active_object
body.name = "body"
body.scale = (0.5, 0.4, 1.5)   # a long body along its own Z
body.data.materials.append(red)
body.data.materials.append(blue)
for poly in body.data.polygons:  # the front half (z > 0) blue
    poly.material_index = 1 if poly.center.z > 0 else 0
parent = bpy.data.objects.new("parent", None)
bpy.context.scene.collection.objects.link(parent)
parent.rotation_euler = (0.3, 0.5, 0.0)
parent.scale = (1.0, 1.0, -1.0)  # a mirror: the winding must turn back
parent.location = (2.0, 0.0, 0.0)
body.parent = parent
bpy.context.view_layer.update()
dg = bpy.context.evaluated_depsgraph_get()
ev = body.evaluated_get(dg)
m = ev.to_mesh()
bm = bmesh.new(); bm.from_mesh(m); bmesh.ops.triangulate(bm, faces=bm.faces[:])
tris = len(bm.faces)
# Blender is Z up; glTF +Y up: (x, y, z) -> (x, z, -y)
pts = [body.matrix_world @ v.co for v in bm.verts]
gl = [(p.x, p.z, -p.y) for p in pts]
lo = [min(p[k] for p in gl) for k in range(3)]
hi = [max(p[k] for p in gl) for k in range(3)]
red_tris = sum(1 for f in bm.faces if f.material_index == 0)
bpy.ops.export_scene.gltf(filepath=out + "/blender.glb", export_format="GLB", export_yup=True)
bpy.ops.export_scene.gltf(filepath=out + "/blender-separate.gltf", export_format="GLTF_SEPARATE", export_yup=True)
bpy.ops.wm.obj_export(filepath=out + "/blender.obj", export_materials=True, export_triangulated_mesh=True, forward_axis="NEGATIVE_Z", up_axis="Y")
json.dump({"triangles": tris, "red_triangles": red_tris, "bounding_box": [lo, hi],
           "red_linear": [0.8, 0.05, 0.02], "blue_linear": [0.02, 0.1, 0.7],
           "blender": bpy.app.version_string}, open(out + "/blender.json", "w"), indent=1)
print("triangles", tris, "red", red_tris, lo, hi)
