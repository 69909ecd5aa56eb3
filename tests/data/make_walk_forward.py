#!/usr/bin/env python3
"""Writes tests/data/walk_forward.gltf: a two-joint character (hips, spine) with a skinned
triangle strip and three clips. `walk` moves the hips +Z 1.2 m over its 1 s loop (with a
small bob and sway), `idle` keeps them in place, `wave` swings the spine 40 degrees about Z
(an upper-body clip for a masked layer). Used by the root-motion CLI tests and the README example examples/walk_and_wave.cpp."""
import base64, json, math, struct, pathlib

def pack(fmt, values):
    return b"".join(struct.pack(fmt, *v) if isinstance(v, (tuple, list)) else struct.pack(fmt, v) for v in values)

positions = [(-0.2, 0.0, 0.0), (0.2, 0.0, 0.0), (-0.2, 1.0, 0.0), (0.2, 1.0, 0.0), (-0.2, 1.6, 0.0), (0.2, 1.6, 0.0)]
joints = [(0, 0, 0, 0), (0, 0, 0, 0), (0, 1, 0, 0), (0, 1, 0, 0), (1, 0, 0, 0), (1, 0, 0, 0)]
weights = [(1, 0, 0, 0), (1, 0, 0, 0), (0.5, 0.5, 0, 0), (0.5, 0.5, 0, 0), (1, 0, 0, 0), (1, 0, 0, 0)]
indices = [0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5]
inverse_binds = [
    (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.0, 0, 1),  # hips at (0, 1, 0)
    (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.3, 0, 1),  # spine at (0, 1.3, 0)
]
times = [i / 10 for i in range(11)]
walk_t = [(0.02 * math.sin(2 * math.pi * t), 1.0 + 0.03 * math.cos(4 * math.pi * t), 1.2 * t) for t in times]
idle_t = [(0.0, 1.0 + 0.01 * math.sin(2 * math.pi * t), 0.0) for t in times]
spine_r = [(0.0, math.sin(0.1 * math.sin(2 * math.pi * t) / 2), 0.0, math.cos(0.1 * math.sin(2 * math.pi * t) / 2)) for t in times]

chunks, views, accessors = [], [], []
def add(data, target=None):
    offset = sum(len(c) for c in chunks)
    data += b"\0" * (-len(data) % 4)
    chunks.append(data)
    v = {"buffer": 0, "byteOffset": offset, "byteLength": len(data)}
    if target: v["target"] = target
    views.append(v)
    return len(views) - 1
def accessor(data, ctype, count, atype, target=None, **extra):
    accessors.append(dict(bufferView=add(data, target), componentType=ctype, count=count, type=atype, **extra))
    return len(accessors) - 1

F, U16, U32 = 5126, 5123, 5125
pos = accessor(pack("<3f", positions), F, 6, "VEC3", 34962, min=[-0.2, 0, 0], max=[0.2, 1.6, 0])
jnt = accessor(pack("<4H", joints), U16, 6, "VEC4", 34962)
wgt = accessor(pack("<4f", weights), F, 6, "VEC4", 34962)
idx = accessor(pack("<I", indices), U32, 12, "SCALAR", 34963)
ibm = accessor(pack("<16f", inverse_binds), F, 2, "MAT4")
tim = accessor(pack("<f", times), F, 11, "SCALAR", min=[0.0], max=[1.0])
wt = accessor(pack("<3f", walk_t), F, 11, "VEC3")
it = accessor(pack("<3f", idle_t), F, 11, "VEC3")
sr = accessor(pack("<4f", spine_r), F, 11, "VEC4")
wave_r = [(0.0, 0.0, math.sin(math.radians(40) * math.sin(2 * math.pi * t) / 2), math.cos(math.radians(40) * math.sin(2 * math.pi * t) / 2)) for t in times]
wr = accessor(pack("<4f", wave_r), F, 11, "VEC4")
blob = b"".join(chunks)

def clip(name, translation):
    return {"name": name,
            "samplers": [{"input": tim, "output": translation}, {"input": tim, "output": sr}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                         {"sampler": 1, "target": {"node": 2, "path": "rotation"}}]}

doc = {
    "asset": {"version": "2.0", "generator": "tests/data/make_walk_forward.py"},
    "scene": 0,
    "scenes": [{"nodes": [0, 3]}],
    "nodes": [{"name": "Armature", "children": [1]},
              {"name": "hips", "translation": [0, 1, 0], "children": [2]},
              {"name": "spine", "translation": [0, 0.3, 0]},
              {"name": "body", "mesh": 0, "skin": 0}],
    "meshes": [{"name": "body", "primitives": [{"attributes": {"POSITION": pos, "JOINTS_0": jnt, "WEIGHTS_0": wgt}, "indices": idx}]}],
    "skins": [{"joints": [1, 2], "inverseBindMatrices": ibm, "skeleton": 1}],
    "animations": [clip("walk", wt), clip("idle", it),
                   {"name": "wave", "samplers": [{"input": tim, "output": wr}],
                    "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}],
    "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    "bufferViews": views,
    "accessors": accessors,
}
out = pathlib.Path(__file__).with_name("walk_forward.gltf")
out.write_text(json.dumps(doc, indent=1) + "\n")
