#!/usr/bin/env python3
"""Writes tests/data/twisted_arm.dae: a two-joint arm (an elliptical tube 2 m long,
joints at y = 0 and y = 1) whose forearm twists 0 -> 180 degrees about the bone
axis over 1 s, then holds it for 1 s. The candy-wrapper test model of docs/animation.md (issue 14):
    python3 tools/make_twisted_arm.py tests/data/twisted_arm.dae
"""
import math
import sys

RINGS, SIDES, LENGTH, RX, RZ = 33, 24, 2.0, 0.16, 0.09


def weight_fore(y):
    s = min(max((y - 0.6) / 0.8, 0.0), 1.0)
    return s * s * (3 - 2 * s)


def mesh():
    pos, nrm, wts, tris = [], [], [], []
    for r in range(RINGS):
        y = LENGTH * r / (RINGS - 1)
        for k in range(SIDES):
            a = 2 * math.pi * k / SIDES
            pos.append((RX * math.cos(a), y, RZ * math.sin(a)))
            n = (math.cos(a) / RX, 0.0, math.sin(a) / RZ)
            l = math.hypot(n[0], n[2])
            nrm.append((n[0] / l, 0.0, n[2] / l))
            wts.append(weight_fore(y))
    for r in range(RINGS - 1):
        for k in range(SIDES):
            a, b = r * SIDES + k, r * SIDES + (k + 1) % SIDES
            c, d = a + SIDES, b + SIDES
            tris += [a, c, b, b, c, d]  # counter-clockwise seen from outside
    return pos, nrm, wts, tris


def mat(m):
    return " ".join(f"{v:.6g}" for row in m for v in row)


def twist(deg, ty=1.0):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return [[c, 0, s, 0], [0, 1, 0, ty], [-s, 0, c, 0], [0, 0, 0, 1]]


def document():
    pos, nrm, wts, tris = mesh()
    n = len(pos)
    flat = lambda vs: " ".join(f"{c:.6g}" for v in vs for c in v)
    weights = []
    vcount, v = [], []
    for i, w in enumerate(wts):
        infl = [(j, x) for j, x in ((0, 1 - w), (1, w)) if x > 1e-6]
        vcount.append(str(len(infl)))
        for j, x in infl:
            v += [str(j), str(len(weights))]
            weights.append(x)
    times = [0.0, 0.25, 0.5, 0.75, 1.0, 2.0]  # then held to 2 s (a looping player wraps at the end)
    keys = " ".join(mat(twist(180 * min(t, 1.0))) for t in times)
    ident = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_animations>
    <animation id="twist">
      <source id="twist-time"><float_array id="twist-time-a" count="{len(times)}">{' '.join(str(t) for t in times)}</float_array>
        <technique_common><accessor source="#twist-time-a" count="{len(times)}"><param name="TIME" type="float"/></accessor></technique_common></source>
      <source id="twist-out"><float_array id="twist-out-a" count="{16 * len(times)}">{keys}</float_array>
        <technique_common><accessor source="#twist-out-a" count="{len(times)}" stride="16"><param name="TRANSFORM" type="float4x4"/></accessor></technique_common></source>
      <source id="twist-interp"><Name_array id="twist-interp-a" count="{len(times)}">{' '.join(['LINEAR'] * len(times))}</Name_array>
        <technique_common><accessor source="#twist-interp-a" count="{len(times)}"><param name="INTERPOLATION" type="name"/></accessor></technique_common></source>
      <sampler id="twist-sampler"><input semantic="INPUT" source="#twist-time"/><input semantic="OUTPUT" source="#twist-out"/><input semantic="INTERPOLATION" source="#twist-interp"/></sampler>
      <channel source="#twist-sampler" target="fore/transform"/>
    </animation>
  </library_animations>
  <library_geometries>
    <geometry id="tube" name="arm">
      <mesh>
        <source id="tube-pos"><float_array id="tube-pos-a" count="{3 * n}">{flat(pos)}</float_array>
          <technique_common><accessor source="#tube-pos-a" count="{n}" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
        <source id="tube-nrm"><float_array id="tube-nrm-a" count="{3 * n}">{flat(nrm)}</float_array>
          <technique_common><accessor source="#tube-nrm-a" count="{n}" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
        <vertices id="tube-vtx"><input semantic="POSITION" source="#tube-pos"/><input semantic="NORMAL" source="#tube-nrm"/></vertices>
        <triangles count="{len(tris) // 3}"><input semantic="VERTEX" source="#tube-vtx" offset="0"/><p>{' '.join(map(str, tris))}</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_controllers>
    <controller id="skin"><skin source="#tube">
      <bind_shape_matrix>{mat(ident)}</bind_shape_matrix>
      <source id="skin-joints"><Name_array id="skin-joints-a" count="2">upper fore</Name_array>
        <technique_common><accessor source="#skin-joints-a" count="2"><param name="JOINT" type="name"/></accessor></technique_common></source>
      <source id="skin-ibm"><float_array id="skin-ibm-a" count="32">{mat(ident)} {mat(twist(0, -1.0))}</float_array>
        <technique_common><accessor source="#skin-ibm-a" count="2" stride="16"><param name="TRANSFORM" type="float4x4"/></accessor></technique_common></source>
      <source id="skin-w"><float_array id="skin-w-a" count="{len(weights)}">{' '.join(f'{x:.6g}' for x in weights)}</float_array>
        <technique_common><accessor source="#skin-w-a" count="{len(weights)}"><param name="WEIGHT" type="float"/></accessor></technique_common></source>
      <joints><input semantic="JOINT" source="#skin-joints"/><input semantic="INV_BIND_MATRIX" source="#skin-ibm"/></joints>
      <vertex_weights count="{n}"><input semantic="JOINT" source="#skin-joints" offset="0"/><input semantic="WEIGHT" source="#skin-w" offset="1"/>
        <vcount>{' '.join(vcount)}</vcount><v>{' '.join(v)}</v></vertex_weights>
    </skin></controller>
  </library_controllers>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="upper" name="upper" sid="upper" type="JOINT"><matrix sid="transform">{mat(ident)}</matrix>
        <node id="fore" name="fore" sid="fore" type="JOINT"><matrix sid="transform">{mat(twist(0))}</matrix></node>
      </node>
      <node id="arm" name="arm"><instance_controller url="#skin"><skeleton>#upper</skeleton></instance_controller></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "tests/data/twisted_arm.dae"
    with open(out, "w") as f:
        f.write(document())
