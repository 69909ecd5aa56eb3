#pragma once
// A hand-written morph document with known deltas: a quad (4 positions,
// normals generated) and two targets given as positions only:
//   "up"   moves position 2 by (0, 1, 0)
//   "side" moves position 3 by (-1, 0, 0)
// with MORPH_WEIGHT 0.5 and 0.25 by default. The morph is used on its own
// (instance_controller, a rigid mesh), under a one-joint skin, or nested
// under a second morph with the target "far" (position 0 by (0, 0, 3)).
// Animations: optional, as the caller writes them.
#include <string>

namespace ossa::test {

struct MorphDocOptions {
  std::string method = "NORMALIZED";
  std::string weights = "0.5 0.25";
  std::string targets = "up side";
  std::string up_positions = "0 0 0 1 0 0 1 2 0 0 1 0";
  std::string use = "alone";  ///< alone | skin | nested
  std::string animations;     ///< <library_animations> contents
  std::string clips;          ///< <library_animation_clips> contents
};

inline std::string morphGeometry(const std::string& id, const std::string& positions, int count, bool primitives) {
  std::string g = "<geometry id=\"" + id + "\" name=\"" + id + "\"><mesh><source id=\"" + id + "-pos\"><float_array id=\"" + id +
                  "-pos-array\" count=\"" + std::to_string(count * 3) + "\">" + positions +
                  "</float_array><technique_common><accessor source=\"#" + id + "-pos-array\" count=\"" + std::to_string(count) +
                  "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" "
                  "type=\"float\"/></accessor></technique_common></source><vertices id=\"" + id +
                  "-vtx\"><input semantic=\"POSITION\" source=\"#" + id + "-pos\"/></vertices>";
  if (primitives)
    g += "<triangles count=\"2\"><input semantic=\"VERTEX\" source=\"#" + id + "-vtx\" offset=\"0\"/><p>0 1 2 0 2 3</p></triangles>";
  return g + "</mesh></geometry>\n";
}

inline std::string morphController(const std::string& id, const std::string& source, const std::string& method,
                                   const std::string& targets, const std::string& weights, int count) {
  const std::string n = std::to_string(count);
  return "<controller id=\"" + id + "\"><morph source=\"#" + source + "\" method=\"" + method + "\"><source id=\"" + id +
         "-targets\"><IDREF_array id=\"" + id + "-targets-array\" count=\"" + n + "\">" + targets +
         "</IDREF_array><technique_common><accessor source=\"#" + id + "-targets-array\" count=\"" + n +
         "\" stride=\"1\"><param name=\"IDREF\" type=\"IDREF\"/></accessor></technique_common></source><source id=\"" + id +
         "-weights\"><float_array id=\"" + id + "-weights-array\" count=\"" + n + "\">" + weights +
         "</float_array><technique_common><accessor source=\"#" + id + "-weights-array\" count=\"" + n +
         "\" stride=\"1\"><param name=\"MORPH_WEIGHT\" type=\"float\"/></accessor></technique_common></source><targets>"
         "<input semantic=\"MORPH_TARGET\" source=\"#" + id + "-targets\"/><input semantic=\"MORPH_WEIGHT\" source=\"#" + id +
         "-weights\"/></targets></morph></controller>\n";
}

/// <controller id="skin">: a skin of `source` (a four-vertex mesh or morph) on one joint J0.
inline std::string oneJointSkin(const std::string& source) {
  return "<controller id=\"skin\"><skin source=\"#" + source + "\"><source id=\"sj\"><Name_array id=\"sj-a\" count=\"1\">J0</Name_array>"
         "<technique_common><accessor source=\"#sj-a\" count=\"1\" stride=\"1\"><param name=\"JOINT\" type=\"name\"/></accessor>"
         "</technique_common></source><source id=\"sw\"><float_array id=\"sw-a\" count=\"1\">1</float_array><technique_common>"
         "<accessor source=\"#sw-a\" count=\"1\" stride=\"1\"><param name=\"WEIGHT\" type=\"float\"/></accessor></technique_common>"
         "</source><joints><input semantic=\"JOINT\" source=\"#sj\"/></joints><vertex_weights count=\"4\">"
         "<input semantic=\"JOINT\" source=\"#sj\" offset=\"0\"/><input semantic=\"WEIGHT\" source=\"#sw\" offset=\"1\"/>"
         "<vcount>1 1 1 1</vcount><v>0 0 0 0 0 0 0 0</v></vertex_weights></skin></controller>\n";
}

inline std::string morphDoc(const MorphDocOptions& o = {}) {
  std::string geoms = morphGeometry("base", "0 0 0 1 0 0 1 1 0 0 1 0", 4, true) + morphGeometry("up", o.up_positions, 4, false) +
                      morphGeometry("side", "0 0 0 1 0 0 1 1 0 -1 1 0", 4, false) +
                      morphGeometry("far", "0 0 3 1 0 0 1 1 0 0 1 0", 4, false);
  std::string ctrls = morphController("m", "base", o.method, o.targets, o.weights, 2);
  std::string url = "m", node;
  if (o.use == "nested") {
    ctrls += morphController("outer", "m", o.method, "far", "1", 1);
    url = "outer";
  }
  if (o.use == "skin") {
    ctrls += oneJointSkin("m");
    url = "skin";
    node = "<node id=\"j0\" sid=\"J0\" name=\"J0\" type=\"JOINT\"><translate sid=\"t\">0 0 0</translate></node>";
  }
  std::string anims = o.animations.empty() ? "" : "<library_animations>" + o.animations + "</library_animations>\n";
  std::string clips = o.clips.empty() ? "" : "<library_animation_clips>" + o.clips + "</library_animation_clips>\n";
  return "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><up_axis>Y_UP</up_axis></asset>\n<library_geometries>" + geoms + "</library_geometries>\n<library_controllers>" +
         ctrls + "</library_controllers>\n" + anims + clips +
         "<library_visual_scenes><visual_scene id=\"vs\">" + node + "<node id=\"body\" name=\"body\"><instance_controller url=\"#" + url +
         "\"/></node></visual_scene></library_visual_scenes>\n<scene><instance_visual_scene url=\"#vs\"/></scene>\n</COLLADA>\n";
}

/// A linear weight animation of `target` from `v0` at t=0 to `v1` at t=1.
inline std::string weightAnimation(const std::string& id, const std::string& target, const std::string& v0, const std::string& v1) {
  return "<animation id=\"" + id + "\"><source id=\"" + id + "-in\"><float_array id=\"" + id + "-in-a\" count=\"2\">0 1</float_array>"
         "<technique_common><accessor source=\"#" + id + "-in-a\" count=\"2\" stride=\"1\"><param name=\"TIME\" type=\"float\"/>"
         "</accessor></technique_common></source><source id=\"" + id + "-out\"><float_array id=\"" + id + "-out-a\" count=\"2\">" + v0 +
         " " + v1 + "</float_array><technique_common><accessor source=\"#" + id + "-out-a\" count=\"2\" stride=\"1\"><param "
         "name=\"WEIGHT\" type=\"float\"/></accessor></technique_common></source><sampler id=\"" + id + "-s\"><input semantic=\"INPUT\" "
         "source=\"#" + id + "-in\"/><input semantic=\"OUTPUT\" source=\"#" + id + "-out\"/></sampler><channel source=\"#" + id +
         "-s\" target=\"" + target + "\"/></animation>";
}

}  // namespace ossa::test
