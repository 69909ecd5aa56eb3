#include "ossa/anim/anim_graph_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

namespace ossa {
namespace {

using Weights = std::array<float, kMaxBlendPoints>;

/// The blend weights of a motion's points at the instance's parameter values.
std::span<float> motionWeights(const GraphMotion& m, const std::vector<float>& params, Weights& storage) {
  const std::span<float> w(storage.data(), m.points.size());
  const auto param = [&](std::size_t axis) { return params[static_cast<std::size_t>(m.parameters[axis])]; };
  if (m.kind == MotionKind::clip) {
    w[0] = 1.0f;
  } else if (m.kind == MotionKind::blend1d) {
    std::array<float, kMaxBlendPoints> at{};
    for (std::size_t i = 0; i < m.points.size(); ++i) at[i] = m.points[i].at.x;
    anim::blendWeights1D(std::span<const float>(at.data(), m.points.size()), param(0), w);
  } else {
    std::array<vec2, kMaxBlendPoints> at{};
    for (std::size_t i = 0; i < m.points.size(); ++i) at[i] = m.points[i].at;
    anim::blendWeights2D(std::span<const vec2>(at.data(), m.points.size()), m.triangles, m.scale,
                         vec2(param(0), param(1)), w);
  }
  return w;
}

float wrapPhase(float u) { return u - std::floor(u); }

/// Advances one motion's phase by dt (anim_graph.hpp); `step` gets the phase moved.
/// True when the phase reached (no loop) or wrapped past (loop) the end.
bool advanceMotion(const GraphMotion& m, const std::vector<float>& params, float dt, float& phase, float& step) {
  Weights storage;
  const std::span<float> w = motionWeights(m, params, storage);
  float cycle = 0.0f;
  for (std::size_t i = 0; i < w.size(); ++i) cycle += w[i] * m.points[i].clip->duration() / m.points[i].rate;
  step = 0.0f;
  if (!(cycle > 0.0f)) return false;
  const float u = phase + dt / cycle;
  if (m.loop) {
    step = u - phase;
    phase = wrapPhase(u);
    return u >= 1.0f;
  }
  const float clamped = std::clamp(u, 0.0f, 1.0f);
  step = clamped - phase;
  phase = clamped;
  return phase >= 1.0f;
}

/// Advances the motions of state `s`; returns whether its base motion ended.
bool advanceState(AnimGraphInstance& inst, std::int32_t s, float dt) {
  std::vector<float>& steps = inst.steps;
  const GraphState& st = inst.graph->states[static_cast<std::size_t>(s)];
  const std::size_t off = st.phase_offset;
  const bool ended = advanceMotion(st.motion, inst.parameters, dt, inst.phases[off], steps[off]);
  for (std::size_t l = 0; l < st.layers.size(); ++l)
    advanceMotion(st.layers[l].motion, inst.parameters, dt, inst.phases[off + 1 + l], steps[off + 1 + l]);
  return ended;
}

bool holds(const GraphCondition& c, const std::vector<float>& params) {
  const float v = params[static_cast<std::size_t>(c.parameter)];
  switch (c.op) {
    case CompareOp::greater: return v > c.value;
    case CompareOp::less: return v < c.value;
    case CompareOp::greater_equal: return v >= c.value;
    case CompareOp::less_equal: return v <= c.value;
    case CompareOp::equal: return v == c.value;
    case CompareOp::not_equal: return v != c.value;
  }
  return false;
}

bool fires(const AnimGraphInstance& inst, const GraphTransition& t) {
  if (t.from >= 0 ? t.from != inst.state : t.to == inst.state) return false;
  if (t.at_end && !inst.ended) return false;
  return std::all_of(t.conditions.begin(), t.conditions.end(),
                     [&](const GraphCondition& c) { return holds(c, inst.parameters); });
}

/// Sets every phase of state `s` to `phase` (wrapped for looping motions).
void startState(AnimGraphInstance& inst, std::int32_t s, float phase) {
  const GraphState& st = inst.graph->states[static_cast<std::size_t>(s)];
  const auto set = [&](const GraphMotion& m, std::size_t i) {
    inst.phases[i] = m.loop ? wrapPhase(phase) : std::clamp(phase, 0.0f, 1.0f);
  };
  set(st.motion, st.phase_offset);
  for (std::size_t l = 0; l < st.layers.size(); ++l) set(st.layers[l].motion, st.phase_offset + 1 + l);
}

void startTransition(AnimGraphInstance& inst, std::size_t index) {
  std::vector<float>& steps = inst.steps;
  const GraphTransition& t = inst.graph->transitions[index];
  const GraphState& to = inst.graph->states[static_cast<std::size_t>(t.to)];
  const float source_phase = inst.phases[inst.graph->states[static_cast<std::size_t>(inst.state)].phase_offset];
  startState(inst, t.to, t.sync ? source_phase : 0.0f);
  std::fill_n(steps.begin() + to.phase_offset, 1 + to.layers.size(), 0.0f);
  if (t.duration > 0.0f) {
    inst.target = t.to;
    inst.transition = static_cast<std::int32_t>(index);
    inst.transition_elapsed = 0.0f;
  } else {
    inst.state = t.to;
    inst.ended = false;
  }
}

/// Fills the player and layer slots in the order of anim_graph_system.hpp, step 4.
struct SlotWriter {
  AnimationPlayer& player;
  AnimationLayers& layers;
  std::size_t next = 0;

  void put(const BlendPoint& p, float phase, float step, bool loop, float weight, LayerMode mode,
           const std::vector<float>* mask) {
    AnimationPlayer* out = &player;
    if (next > 0) {
      if (next > layers.layers.size()) return;
      AnimationLayer& l = layers.layers[next - 1];
      l.weight = weight;
      l.mode = mode;
      if (mask) l.mask.assign(mask->begin(), mask->end());
      else l.mask.clear();
      l.reference_clip.reset();
      l.reference_time = 0.0f;
      out = &l.player;
    } else {
      layers.base_weight = weight;
    }
    ++next;
    const float d = p.clip->duration();
    if (out->clip != p.clip) out->clip = p.clip;
    out->time = p.clip->start() + phase * d;
    out->advanced = step * d;
    out->loop = loop;
    out->speed = 1.0f;
    out->playing = false;
    out->previous.reset();
    out->previous_time = out->previous_advanced = out->fade_duration = out->fade_elapsed = 0.0f;
  }

  void motion(const AnimGraphInstance& inst, const GraphMotion& m, std::size_t phase_index, float scale,
              LayerMode mode, const std::vector<float>* mask) {
    Weights storage;
    const std::span<float> w = motionWeights(m, inst.parameters, storage);
    for (std::size_t i = 0; i < w.size(); ++i)
      if (w[i] > 0.0f)
        put(m.points[i], inst.phases[phase_index], inst.steps[phase_index], m.loop, w[i] * scale, mode, mask);
  }

  void layerMotions(const AnimGraphInstance& inst, const GraphState& s, float scale) {
    for (std::size_t l = 0; l < s.layers.size(); ++l) {
      const GraphLayer& layer = s.layers[l];
      float w = layer.weight * scale;
      if (layer.weight_parameter >= 0)
        w *= std::clamp(inst.parameters[static_cast<std::size_t>(layer.weight_parameter)], 0.0f, 1.0f);
      motion(inst, layer.motion, s.phase_offset + 1 + l, w, layer.mode, layer.mask.empty() ? nullptr : &layer.mask);
    }
  }
};

}  // namespace

AnimGraphInstance makeAnimGraphInstance(std::shared_ptr<const AnimGraph> graph) {
  AnimGraphInstance inst;
  if (!graph) return inst;
  for (const GraphParameter& p : graph->parameters) inst.parameters.push_back(p.default_value);
  inst.state = graph->initial;
  inst.phases.assign(graph->phase_count, 0.0f);
  inst.steps.assign(graph->phase_count, 0.0f);
  inst.graph = std::move(graph);
  return inst;
}

void replaceAnimGraph(AnimGraphInstance& instance, std::shared_ptr<const AnimGraph> graph) {
  if (!graph) return;
  AnimGraphInstance next = makeAnimGraphInstance(graph);
  if (instance.graph) {
    for (std::size_t i = 0; i < graph->parameters.size(); ++i) {
      const GraphParameter& p = graph->parameters[i];
      const std::int32_t old = findParameter(*instance.graph, p.name);
      if (old >= 0) next.parameters[i] = std::clamp(instance.parameters[static_cast<std::size_t>(old)], p.min, p.max);
    }
    const std::int32_t s = findState(*graph, currentStateName(instance));
    if (s >= 0) {
      next.state = s;
      const float phase = instance.phases[instance.graph->states[static_cast<std::size_t>(instance.state)].phase_offset];
      startState(next, s, phase);
    }
  }
  instance = std::move(next);
}

bool setParameter(AnimGraphInstance& instance, std::string_view name, float value) {
  if (!instance.graph || std::isnan(value)) return false;
  const std::int32_t i = findParameter(*instance.graph, name);
  if (i < 0) return false;
  const GraphParameter& p = instance.graph->parameters[static_cast<std::size_t>(i)];
  instance.parameters[static_cast<std::size_t>(i)] = std::clamp(value, p.min, p.max);
  return true;
}

float parameter(const AnimGraphInstance& instance, std::string_view name, float fallback) {
  const std::int32_t i = instance.graph ? findParameter(*instance.graph, name) : -1;
  return i < 0 ? fallback : instance.parameters[static_cast<std::size_t>(i)];
}

std::string_view currentStateName(const AnimGraphInstance& instance) {
  if (!instance.graph) return {};
  return instance.graph->states[static_cast<std::size_t>(instance.state)].name;
}

std::string_view targetStateName(const AnimGraphInstance& instance) {
  if (!instance.graph || instance.target < 0) return {};
  return instance.graph->states[static_cast<std::size_t>(instance.target)].name;
}

float transitionProgress(const AnimGraphInstance& instance) {
  if (!instance.graph || instance.transition < 0) return 0.0f;
  const float d = instance.graph->transitions[static_cast<std::size_t>(instance.transition)].duration;
  return d > 0.0f ? std::clamp(instance.transition_elapsed / d, 0.0f, 1.0f) : 1.0f;
}

void advanceAnimGraph(AnimGraphInstance& inst, float dt) {
  if (!inst.graph) return;
  const AnimGraph& g = *inst.graph;
  if (inst.phases.size() != g.phase_count || inst.steps.size() != g.phase_count ||
      inst.parameters.size() != g.parameters.size())
    return;  // not made by makeAnimGraphInstance
  if (inst.target >= 0) {
    inst.transition_elapsed += dt;
    if (inst.transition_elapsed >= g.transitions[static_cast<std::size_t>(inst.transition)].duration) {
      inst.state = inst.target;
      inst.target = inst.transition = -1;
      inst.transition_elapsed = 0.0f;
    }
  }
  inst.ended = advanceState(inst, inst.state, dt);
  if (inst.target >= 0) {
    advanceState(inst, inst.target, dt);
    return;
  }
  for (std::size_t i = 0; i < g.transitions.size(); ++i) {
    if (!fires(inst, g.transitions[i])) continue;
    startTransition(inst, i);
    break;
  }
}

void writeAnimGraph(const AnimGraphInstance& inst, AnimationPlayer& player, AnimationLayers& layers) {
  if (!inst.graph || inst.phases.size() != inst.graph->phase_count) return;
  const AnimGraph& g = *inst.graph;
  if (layers.layers.size() != g.slot_count - 1) {
    layers.layers.resize(g.slot_count - 1);
    for (AnimationLayer& l : layers.layers) l.mask.reserve(g.joint_count);  // any slot may take a mask later
  }
  const GraphState& cur = g.states[static_cast<std::size_t>(inst.state)];
  const GraphState* tgt = inst.target >= 0 ? &g.states[static_cast<std::size_t>(inst.target)] : nullptr;
  const float f = transitionProgress(inst);
  SlotWriter w{player, layers};
  w.motion(inst, cur.motion, cur.phase_offset, 1.0f - f, LayerMode::override, nullptr);
  if (tgt) w.motion(inst, tgt->motion, tgt->phase_offset, f, LayerMode::override, nullptr);
  w.layerMotions(inst, cur, 1.0f - f);
  if (tgt) w.layerMotions(inst, *tgt, f);
  for (std::size_t i = w.next == 0 ? 0 : w.next - 1; i < layers.layers.size(); ++i) {
    AnimationLayer& l = layers.layers[i];
    l.weight = 0.0f;
    l.player.clip.reset();
    l.player.playing = false;
    l.player.advanced = 0.0f;
    l.mask.clear();
  }
}

void updateAnimGraphs(World& world, float dt) {
  // AnimationLayers is added on an entity's first frame; the view does not
  // iterate it, so adding it is allowed (ecs/world.hpp).
  for (auto [e, inst, player] : world.view<AnimGraphInstance, AnimationPlayer>()) {
    if (!inst.graph) continue;
    AnimationLayers* layers = world.try_get<AnimationLayers>(e);
    if (!layers) layers = &world.add<AnimationLayers>(e);
    advanceAnimGraph(inst, dt);
    writeAnimGraph(inst, player, *layers);
  }
}

}  // namespace ossa
