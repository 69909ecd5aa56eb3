#pragma once
// A small but complete COLLADA document used as the base of many tests: a quad
// (polylist with one 4-gon) skinned to two joints J0/J1 under an "arm" node, a
// rotateZ.ANGLE animation on J1, a library node instanced by a static node that
// also carries the quad as instance_geometry. Tests derive variants from it by
// replacing one piece of text (see replaced()).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ossa::test {

inline const std::string kBase = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><up_axis>Y_UP</up_axis><unit meter="1"/></asset>
<library_effects>
<effect id="fx"><profile_COMMON><technique sid="common"><lambert><diffuse><color>0.5 0.25 1 1</color></diffuse></lambert></technique></profile_COMMON></effect>
</library_effects>
<library_materials><material id="mat-id" name="mat"><instance_effect url="#fx"/></material></library_materials>
<library_geometries>
<geometry id="quad" name="quad"><mesh>
<source id="quad-pos"><float_array id="quad-pos-array" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
<technique_common><accessor source="#quad-pos-array" count="4" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<source id="quad-uv"><float_array id="quad-uv-array" count="8">0 0 1 0 1 1 0 1</float_array>
<technique_common><accessor source="#quad-uv-array" count="4" stride="2"><param name="S" type="float"/><param name="T" type="float"/></accessor></technique_common></source>
<vertices id="quad-vtx"><input semantic="POSITION" source="#quad-pos"/></vertices>
<polylist count="1" material="sym"><input semantic="VERTEX" source="#quad-vtx" offset="0"/><input semantic="TEXCOORD" source="#quad-uv" offset="1" set="0"/>
<vcount>4</vcount>
<p>0 0 1 1 2 2 3 3</p></polylist>
</mesh></geometry>
</library_geometries>
<library_controllers>
<controller id="skin"><skin source="#quad">
<bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</bind_shape_matrix>
<source id="skin-joints"><Name_array id="skin-joints-array" count="2">J0 J1</Name_array>
<technique_common><accessor source="#skin-joints-array" count="2" stride="1"><param name="JOINT" type="name"/></accessor></technique_common></source>
<source id="skin-ibm"><float_array id="skin-ibm-array" count="32">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 0 1 0 -1 0 0 1 0 0 0 0 1</float_array>
<technique_common><accessor source="#skin-ibm-array" count="2" stride="16"><param name="TRANSFORM" type="float4x4"/></accessor></technique_common></source>
<source id="skin-w"><float_array id="skin-w-array" count="2">1 0.5</float_array>
<technique_common><accessor source="#skin-w-array" count="2" stride="1"><param name="WEIGHT" type="float"/></accessor></technique_common></source>
<joints><input semantic="JOINT" source="#skin-joints"/><input semantic="INV_BIND_MATRIX" source="#skin-ibm"/></joints>
<vertex_weights count="4"><input semantic="JOINT" source="#skin-joints" offset="0"/><input semantic="WEIGHT" source="#skin-w" offset="1"/>
<vcount>1 1 2 1</vcount>
<v>0 0 0 0 0 1 1 1 1 0</v></vertex_weights>
</skin></controller>
</library_controllers>
<library_animations>
<animation id="anim">
<source id="anim-in"><float_array id="anim-in-array" count="2">0 1</float_array><technique_common><accessor source="#anim-in-array" count="2" stride="1"><param name="TIME" type="float"/></accessor></technique_common></source>
<source id="anim-out"><float_array id="anim-out-array" count="2">0 90</float_array><technique_common><accessor source="#anim-out-array" count="2" stride="1"><param name="ANGLE" type="float"/></accessor></technique_common></source>
<sampler id="anim-s"><input semantic="INPUT" source="#anim-in"/><input semantic="OUTPUT" source="#anim-out"/></sampler>
<channel source="#anim-s" target="j1/rz.ANGLE"/>
</animation>
</library_animations>
<library_nodes><node id="libnode" name="libnode"><translate>0 0 1</translate></node></library_nodes>
<library_visual_scenes><visual_scene id="scene">
<node id="arm" name="arm"><node id="j0" sid="J0" name="j0" type="JOINT"><translate sid="t">0 0 0</translate>
<node id="j1" sid="J1" name="j1" type="JOINT"><translate sid="t">0 1 0</translate><rotate sid="rz">0 0 1 0</rotate></node></node></node>
<node id="mesh" name="mesh"><instance_controller url="#skin"><skeleton>#j0</skeleton>
<bind_material><technique_common><instance_material symbol="sym" target="#mat-id"/></technique_common></bind_material></instance_controller></node>
<node id="static" name="static"><instance_node url="#libnode"/><instance_geometry url="#quad"/></node>
</visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

/// `text` with the first occurrence of `from` replaced by `to` (the test fails if absent).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture text not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
inline int lineOf(const std::string& text, const std::string& needle) {
  std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

}  // namespace ossa::test
