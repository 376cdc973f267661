#!/usr/bin/env python3
"""Writes a unit UV sphere: sphere.py N OUT gives N + 1 rings of N vertices and
2 N (N - 1) triangles (none degenerate at the poles; N = 708 gives 1,001,112). OUT ending in
.glb is a binary glTF (float positions, 32-bit indices), anything else OBJ. The benchmarks'
big models."""
import json
import math
import struct
import sys
from array import array

n = int(sys.argv[1])
out = sys.argv[2]
positions = array("f")
for i in range(n + 1):
    th = math.pi * i / n
    for j in range(n):
        ph = 2 * math.pi * j / n
        positions.extend((math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)))
indices = array("I")
for i in range(n):
    for j in range(n):
        a, b = i * n + j, i * n + (j + 1) % n
        c, d = a + n, b + n
        if i > 0:
            indices.extend((a, c, b))
        if i < n - 1:
            indices.extend((b, c, d))

if out.endswith(".glb"):
    pos, idx = positions.tobytes(), indices.tobytes()
    doc = {
        "asset": {"version": "2.0", "generator": "pathfollow bench/sphere.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(pos) + len(idx)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions) // 3, "type": "VEC3",
             "min": [-1.0, -1.0, -1.0], "max": [1.0, 1.0, 1.0]},
            {"bufferView": 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"},
        ],
    }
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = pos + idx
    with open(out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(body)))
        f.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
        f.write(struct.pack("<II", len(body), 0x004E4942) + body)
else:
    with open(out, "w") as f:
        for k in range(0, len(positions), 3):
            f.write(f"v {positions[k]:.6f} {positions[k + 1]:.6f} {positions[k + 2]:.6f}\n")
        for k in range(0, len(indices), 3):
            f.write(f"f {indices[k] + 1} {indices[k + 1] + 1} {indices[k + 2] + 1}\n")
