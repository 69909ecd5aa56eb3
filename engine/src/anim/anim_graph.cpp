#include "ossa/anim/anim_graph.hpp"

#include <algorithm>
#include <cmath>

#include "anim/anim_graph_error.hpp"

namespace ossa {
namespace {

using anim_graph::at;

std::string str(std::size_t i) { return std::to_string(i); }
bool finite(float v) { return std::isfinite(v); }

Status checkParameters(const AnimGraph& g) {
  if (g.parameters.size() > kMaxGraphParameters)
    return at(Errc::limit, "/parameters", "more than " + str(kMaxGraphParameters) + " parameters");
  for (std::size_t i = 0; i < g.parameters.size(); ++i) {
    const GraphParameter& p = g.parameters[i];
    const std::string ptr = "/parameters/" + str(i);
    if (p.name.empty()) return at(Errc::invalid_data, ptr + "/name", "empty name");
    if (findParameter(g, p.name) != static_cast<std::int32_t>(i))
      return at(Errc::invalid_data, ptr + "/name", "a second parameter named '" + p.name + "'");
    if (!finite(p.min) || !finite(p.max) || !(p.min < p.max))
      return at(Errc::invalid_data, ptr, "min and max must be finite with min < max");
    if (!(p.default_value >= p.min && p.default_value <= p.max))
      return at(Errc::invalid_data, ptr + "/default", "default outside [min, max]");
  }
  return {};
}

Status checkAxis(const AnimGraph& g, std::int32_t index, const std::string& ptr) {
  if (index < 0 || index >= static_cast<std::int32_t>(g.parameters.size()))
    return at(Errc::not_found, ptr, "no such parameter");
  return {};
}

/// Points of a motion: clips bound to the graph's skeleton, finite positions and rates.
Status checkPoints(const AnimGraph& g, const GraphMotion& m, const std::string& ptr) {
  const std::size_t n = m.points.size();
  const std::size_t least = m.kind == MotionKind::blend2d ? 3 : 1;
  if (m.kind == MotionKind::clip && n != 1) return at(Errc::invalid_data, ptr, "a clip motion has one clip");
  if (n < least) return at(Errc::invalid_data, ptr + "/points", "needs at least " + str(least) + " points");
  if (n > kMaxBlendPoints) return at(Errc::limit, ptr + "/points", "more than " + str(kMaxBlendPoints) + " points");
  for (std::size_t i = 0; i < n; ++i) {
    const BlendPoint& p = m.points[i];
    const std::string pp = m.kind == MotionKind::clip ? ptr : ptr + "/points/" + str(i);
    if (!p.clip) return at(Errc::invalid_data, pp, "no clip");
    if (g.joint_count && p.clip->jointCount() != g.joint_count)
      return at(Errc::invalid_data, pp, "clip '" + p.clip->name() + "' is bound to another skeleton");
    if (!finite(p.at.x) || !finite(p.at.y)) return at(Errc::invalid_data, pp + "/at", "not a finite number");
    if (!(p.rate > 0.0f && p.rate <= 100.0f)) return at(Errc::invalid_data, pp + "/rate", "rate must be in (0, 100]");
    for (std::size_t j = 0; j < i && m.kind != MotionKind::clip; ++j) {
      const bool same = m.kind == MotionKind::blend1d ? m.points[j].at.x == p.at.x : m.points[j].at == p.at;
      if (same) return at(Errc::invalid_data, pp + "/at", "duplicate point (the same as point " + str(j) + ")");
    }
    if (m.kind == MotionKind::blend1d && i > 0 && !(p.at.x > m.points[i - 1].at.x))
      return at(Errc::invalid_data, pp + "/at", "points must be in increasing order");
  }
  return {};
}

/// Given triangles: indices in range, distinct, not degenerate; all made counter-clockwise.
Status checkTriangles(GraphMotion& m, const std::string& ptr) {
  std::vector<vec2> pos;
  for (const BlendPoint& p : m.points) pos.push_back(p.at);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    anim::BlendTriangle& tri = m.triangles[t];
    const std::string tp = ptr + "/triangles/" + str(t);
    for (std::uint32_t v : tri)
      if (v >= pos.size()) return at(Errc::invalid_data, tp, "point index " + str(v) + " out of range");
    const float area = anim::signedArea2(pos[tri[0]], pos[tri[1]], pos[tri[2]], m.scale);
    if (!(std::fabs(area) >= 1e-6f)) return at(Errc::invalid_data, tp, "degenerate triangle (its points are on one line)");
    if (area < 0.0f) std::swap(tri[1], tri[2]);
  }
  return {};
}

Status finalizeMotion(const AnimGraph& g, GraphMotion& m, const std::string& ptr) {
  OSSA_TRY(checkPoints(g, m, ptr));
  if (m.kind == MotionKind::blend1d) OSSA_TRY(checkAxis(g, m.parameters[0], ptr + "/parameter"));
  if (m.kind != MotionKind::blend2d) return {};
  OSSA_TRY(checkAxis(g, m.parameters[0], ptr + "/parameters/0"));
  OSSA_TRY(checkAxis(g, m.parameters[1], ptr + "/parameters/1"));
  std::vector<vec2> pos;
  for (const BlendPoint& p : m.points) pos.push_back(p.at);
  m.scale = anim::axisScale(pos);
  if (!m.triangles.empty()) return checkTriangles(m, ptr);
  m.triangles = anim::triangulate(pos);
  if (m.triangles.empty())
    return at(Errc::invalid_data, ptr + "/points", "degenerate triangulation: the points are all on one line");
  return {};
}

Status finalizeLayer(const AnimGraph& g, GraphLayer& l, const std::string& ptr) {
  OSSA_TRY(finalizeMotion(g, l.motion, ptr + "/" + anim_graph::motionKey(l.motion.kind)));
  if (!(l.weight >= 0.0f && l.weight <= 1.0f)) return at(Errc::invalid_data, ptr + "/weight", "weight outside [0, 1]");
  if (l.weight_parameter >= 0) OSSA_TRY(checkAxis(g, l.weight_parameter, ptr + "/weight_parameter"));
  if (!l.mask.empty() && l.mask.size() != g.joint_count)
    return at(Errc::invalid_data, ptr + "/mask", "mask has " + str(l.mask.size()) + " joints, the skeleton " +
                                                      str(g.joint_count));
  for (float v : l.mask)
    if (!(v >= 0.0f && v <= 1.0f)) return at(Errc::invalid_data, ptr + "/mask", "mask value outside [0, 1]");
  return {};
}

Status finalizeStates(AnimGraph& g) {
  if (g.states.empty()) return at(Errc::invalid_data, "/states", "no states");
  if (g.states.size() > kMaxGraphStates) return at(Errc::limit, "/states", "more than " + str(kMaxGraphStates) + " states");
  std::uint32_t phases = 0;
  for (std::size_t i = 0; i < g.states.size(); ++i) {
    GraphState& s = g.states[i];
    const std::string ptr = "/states/" + str(i);
    if (s.name.empty()) return at(Errc::invalid_data, ptr + "/name", "empty name");
    if (findState(g, s.name) != static_cast<std::int32_t>(i))
      return at(Errc::invalid_data, ptr + "/name", "a second state named '" + s.name + "'");
    OSSA_TRY(finalizeMotion(g, s.motion, ptr + "/" + anim_graph::motionKey(s.motion.kind)));
    if (s.layers.size() > kMaxStateLayers)
      return at(Errc::limit, ptr + "/layers", "more than " + str(kMaxStateLayers) + " layers");
    for (std::size_t l = 0; l < s.layers.size(); ++l) OSSA_TRY(finalizeLayer(g, s.layers[l], ptr + "/layers/" + str(l)));
    const std::size_t slots = stateSlots(s);
    if (slots > kMaxGraphSlots)
      return at(Errc::limit, ptr, "plays " + str(slots) + " clips at once; an entity plays at most " +
                                      str(kMaxGraphSlots) + " (its player and 8 layers)");
    s.phase_offset = phases;
    phases += static_cast<std::uint32_t>(1 + s.layers.size());
    g.slot_count = std::max<std::uint32_t>(g.slot_count, static_cast<std::uint32_t>(slots));
  }
  g.phase_count = phases;
  return {};
}

Status checkTransitionSlots(AnimGraph& g, const GraphTransition& t, const std::string& ptr) {
  const std::size_t into = stateSlots(g.states[static_cast<std::size_t>(t.to)]);
  for (std::size_t s = 0; s < g.states.size(); ++s) {
    if (static_cast<std::int32_t>(s) == t.to || (t.from >= 0 && static_cast<std::int32_t>(s) != t.from)) continue;
    const std::size_t slots = stateSlots(g.states[s]) + into;
    if (slots > kMaxGraphSlots)
      return at(Errc::limit, ptr, "crossfading '" + g.states[s].name + "' into '" + g.states[static_cast<std::size_t>(t.to)].name +
                                      "' plays " + str(slots) + " clips at once; an entity plays at most " +
                                      str(kMaxGraphSlots) + " (its player and 8 layers)");
    g.slot_count = std::max<std::uint32_t>(g.slot_count, static_cast<std::uint32_t>(slots));
  }
  return {};
}

Status finalizeTransitions(AnimGraph& g) {
  if (g.transitions.size() > kMaxGraphTransitions)
    return at(Errc::limit, "/transitions", "more than " + str(kMaxGraphTransitions) + " transitions");
  const auto states = static_cast<std::int32_t>(g.states.size());
  for (std::size_t i = 0; i < g.transitions.size(); ++i) {
    const GraphTransition& t = g.transitions[i];
    const std::string ptr = "/transitions/" + str(i);
    if (t.from < -1 || t.from >= states) return at(Errc::not_found, ptr + "/from", "no such state");
    if (t.to < 0 || t.to >= states) return at(Errc::not_found, ptr + "/to", "no such state");
    if (t.from == t.to) return at(Errc::invalid_data, ptr + "/to", "a transition from a state to itself");
    if (!(t.duration >= 0.0f && t.duration <= 60.0f))
      return at(Errc::invalid_data, ptr + "/duration", "duration outside [0, 60] seconds");
    if (t.conditions.size() > kMaxConditions)
      return at(Errc::limit, ptr + "/conditions", "more than " + str(kMaxConditions) + " conditions");
    for (std::size_t c = 0; c < t.conditions.size(); ++c) {
      const std::string cp = ptr + "/conditions/" + str(c);
      OSSA_TRY(checkAxis(g, t.conditions[c].parameter, cp + "/parameter"));
      if (!finite(t.conditions[c].value)) return at(Errc::invalid_data, cp + "/value", "not a finite number");
    }
    OSSA_TRY(checkTransitionSlots(g, t, ptr));
  }
  return {};
}

}  // namespace

std::size_t motionSlots(const GraphMotion& motion) {
  const std::size_t most = motion.kind == MotionKind::clip ? 1 : (motion.kind == MotionKind::blend1d ? 2 : 3);
  return std::min(most, motion.points.size());
}

std::size_t stateSlots(const GraphState& state) {
  std::size_t n = motionSlots(state.motion);
  for (const GraphLayer& l : state.layers) n += motionSlots(l.motion);
  return n;
}

std::int32_t findParameter(const AnimGraph& graph, std::string_view name) {
  for (std::size_t i = 0; i < graph.parameters.size(); ++i)
    if (graph.parameters[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

std::int32_t findState(const AnimGraph& graph, std::string_view name) {
  for (std::size_t i = 0; i < graph.states.size(); ++i)
    if (graph.states[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

Status finalizeAnimGraph(AnimGraph& graph) {
  graph.slot_count = 1;
  OSSA_TRY(checkParameters(graph));
  OSSA_TRY(finalizeStates(graph));
  if (graph.initial < 0 || graph.initial >= static_cast<std::int32_t>(graph.states.size()))
    return at(Errc::not_found, "/initial", "no such state");
  return finalizeTransitions(graph);
}

}  // namespace ossa
