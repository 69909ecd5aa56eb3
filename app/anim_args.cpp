// --ik and --look-at (pose, render, view): IK goals from the command line.
#include "anim_args.hpp"

#include <cmath>
#include <cstdlib>

#include "app.hpp"
#include "ossa/anim/anim_graph_json.hpp"
#include "ossa/anim/layers.hpp"
#include "ossa/anim/root_motion.hpp"
#include "ossa/anim/systems.hpp"

namespace ossa::app {
namespace {

/// `text` split at every comma ("a,,b" -> a, "", b; "" -> one empty field).
std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> fields;
  for (std::size_t at = 0;;) {
    const std::size_t comma = text.find(',', at);
    fields.push_back(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) return fields;
    at = comma + 1;
  }
}

Result<float> number(const std::string& flag, const std::string& spec, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || std::abs(v) > 1e6)
    return makeError(Errc::invalid_argument, flag + " '" + spec + "': '" + text + "' is not a finite number");
  return static_cast<float>(v);
}

/// fields[at], fields[at + 1], fields[at + 2] as a vector.
Result<vec3> vector3(const std::string& flag, const std::string& spec, const std::vector<std::string>& fields,
                     std::size_t at) {
  if (at + 3 > fields.size()) return makeError(Errc::invalid_argument, flag + " '" + spec + "': expected X,Y,Z");
  vec3 v(0.0f);
  for (int k = 0; k < 3; ++k) {
    auto x = number(flag, spec, fields[at + static_cast<std::size_t>(k)]);
    if (!x) return x.error();
    v[k] = *x;
  }
  return v;
}

Result<std::int32_t> joint(const SkeletonData& s, const std::string& flag, const std::string& spec,
                           const std::string& name) {
  const std::int32_t j = s.find(name);
  if (j < 0) return makeError(Errc::not_found, flag + " '" + spec + "': the skeleton has no joint named '" + name + "'");
  return j;
}

/// The options after the target of --ik: pole=X,Y,Z, weight=W, soften=S.
Status ikOptions(const std::string& spec, const std::vector<std::string>& f, TwoBoneGoal& g) {
  for (std::size_t i = 3; i < f.size(); ++i) {
    const std::size_t eq = f[i].find('=');
    const std::string key = f[i].substr(0, eq), value = eq == std::string::npos ? "" : f[i].substr(eq + 1);
    if (key == "pole") {
      std::vector<std::string> xyz{value};
      xyz.insert(xyz.end(), f.begin() + static_cast<std::ptrdiff_t>(i + 1), f.begin() + static_cast<std::ptrdiff_t>(std::min(i + 3, f.size())));
      auto p = vector3("--ik", spec, xyz, 0);
      if (!p) return p.error();
      g.pole = *p;
      i += 2;
    } else if (key == "weight" || key == "soften") {
      auto v = number("--ik", spec, value);
      if (!v) return v.error();
      if (!(*v >= 0.0f && *v <= 1.0f) || (key == "soften" && *v <= 0.0f))
        return makeError(Errc::invalid_argument, "--ik '" + spec + "': " + key + " must be in " + (key == "weight" ? "[0, 1]" : "(0, 1]"));
      (key == "weight" ? g.weight : g.soften) = *v;
    } else {
      return makeError(Errc::invalid_argument, "--ik '" + spec + "': unknown option '" + f[i] + "' (pole=X,Y,Z, weight=W, soften=S)");
    }
  }
  return {};
}

Result<TwoBoneGoal> twoBoneGoal(const SkeletonData& s, const std::string& spec) {
  auto parts = splitSpec("--ik", spec);
  if (!parts) return parts.error();
  auto end = joint(s, "--ik", spec, parts->head);
  if (!end) return end.error();
  const std::int32_t mid = s.parents[static_cast<std::size_t>(*end)];
  if (mid < 0 || s.parents[static_cast<std::size_t>(mid)] < 0)
    return makeError(Errc::invalid_argument, "--ik '" + spec + "': '" + parts->head +
                                                 "' is not the end of a chain of three joints (it needs a parent and a grandparent)");
  TwoBoneGoal g;
  g.end = *end;
  auto target = vector3("--ik", spec, parts->fields, 0);
  if (!target) return target.error();
  g.target = *target;
  if (auto st = ikOptions(spec, parts->fields, g); !st) return st.error();
  return g;
}

}  // namespace

Result<SpecParts> splitSpec(const std::string& flag, const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    return makeError(Errc::invalid_argument, flag + " '" + spec + "': expected JOINT=X,Y,Z");
  return SpecParts{spec.substr(0, eq), splitCommas(spec.substr(eq + 1))};
}

Result<IkGoals> parseIkGoals(const SkeletonData& skeleton, const AnimArgs& anim, bool* look_at_camera) {
  IkGoals goals;
  for (const std::string& spec : anim.ik) {
    auto g = twoBoneGoal(skeleton, spec);
    if (!g) return g.error();
    goals.two_bone.push_back(*g);
  }
  for (const std::string& spec : anim.look_at) {
    auto parts = splitSpec("--look-at", spec);
    if (!parts) return parts.error();
    auto tip = joint(skeleton, "--look-at", spec, parts->head);
    if (!tip) return tip.error();
    auto g = lookAtGoal(skeleton, *tip);
    if (!g) return makeError(Errc::invalid_argument, "--look-at '" + spec + "': '" + parts->head + "' has no parent to turn with");
    const bool camera = parts->fields.size() == 1 && parts->fields[0] == "camera";
    if (camera && !look_at_camera) return makeError(Errc::invalid_argument, "--look-at '" + spec + "': 'camera' is for ossa view");
    if (camera) *look_at_camera = true;
    else {
      auto target = vector3("--look-at", spec, parts->fields, 0);
      if (!target) return target.error();
      if (parts->fields.size() != 3) return makeError(Errc::invalid_argument, "--look-at '" + spec + "': expected JOINT=X,Y,Z");
      g->target = *target;
    }
    goals.aims.push_back(std::move(*g));
  }
  return goals;
}

Result<std::optional<FootIk>> parseFootIk(const SkeletonData& skeleton, const AnimArgs& anim) {
  if (anim.foot_ik == "off") return std::optional<FootIk>();
  std::string left, right;
  if (anim.foot_ik != "on") {
    const std::vector<std::string> names = splitCommas(anim.foot_ik);
    if (names.size() != 2 || names[0].empty() || names[1].empty())
      return makeError(Errc::invalid_argument, "--foot-ik '" + anim.foot_ik + "': expected on, off or LEFT,RIGHT");
    left = names[0];
    right = names[1];
  }
  auto feet = findFeet(skeleton, left, right);
  if (!feet) return makeError(feet.error().code, "--foot-ik: " + feet.error().message);
  feet->plane_normal = tiltedGroundNormal(static_cast<float>(anim.ground_tilt));
  return std::optional<FootIk>(*feet);
}

void applyGroundPlane(const AnimArgs& anim, RenderSettings& settings) {
  if (!anim.groundPlane()) return;
  settings.ground_height = 0.0f;
  settings.ground_normal = tiltedGroundNormal(static_cast<float>(anim.ground_tilt));
}

void setGroundTilt(World& world, RenderSettings& settings, float degrees) {
  settings.ground_height = 0.0f;
  settings.ground_normal = tiltedGroundNormal(degrees);
  for (auto [e, f] : world.view<FootIk>()) {
    (void)e;
    f.plane_normal = settings.ground_normal;
  }
}

Result<AnimationLayer> parseLayer(const ModelResources& model, const std::string& spec) {
  const std::vector<std::string> f = splitCommas(spec);
  auto clip = pickClip(model, f[0]);
  if (!clip || !*clip) return makeError(Errc::not_found, "--layer '" + spec + "': " + (clip ? "the model has no clips" : clip.error().message));
  AnimationLayer layer;
  play(layer.player, *clip, 0.0f);
  for (std::size_t i = 1; i < f.size(); ++i) {
    const std::size_t eq = f[i].find('=');
    const std::string key = f[i].substr(0, eq), value = eq == std::string::npos ? "" : f[i].substr(eq + 1);
    if (key == "weight") {
      auto w = number("--layer", spec, value);
      if (!w) return w.error();
      if (!(*w >= 0.0f && *w <= 1.0f)) return makeError(Errc::invalid_argument, "--layer '" + spec + "': weight must be in [0, 1]");
      layer.weight = *w;
    } else if (key == "mask") {
      auto mask = anim::buildJointMask(*model.skeleton, value);
      if (!mask) return makeError(mask.error().code, "--layer '" + spec + "': " + mask.error().message);
      layer.mask = std::move(*mask);
    } else if (key == "mode" && (value == "override" || value == "additive")) {
      layer.mode = value == "override" ? LayerMode::override : LayerMode::additive;
    } else {
      return makeError(Errc::invalid_argument, "--layer '" + spec + "': unknown option '" + f[i] +
                                                   "' (weight=W, mask=JOINT, mode=override|additive)");
    }
  }
  return layer;
}

Result<std::optional<AnimGraphInstance>> parseGraph(const ModelResources& model, const AnimArgs& anim) {
  if (anim.graph.empty()) {
    if (!anim.params.empty()) return makeError(Errc::invalid_argument, "--param needs --graph FILE");
    return std::optional<AnimGraphInstance>();
  }
  const SkeletonData none;
  auto graph = loadAnimGraph(anim.graph, model.clips, model.skeleton ? *model.skeleton : none);
  if (!graph) return graph.error();
  AnimGraphInstance instance = makeAnimGraphInstance(*graph);
  for (const std::string& spec : anim.params) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) return makeError(Errc::invalid_argument, "--param '" + spec + "': expected NAME=VALUE");
    auto v = number("--param", spec, spec.substr(eq + 1));
    if (!v) return v.error();
    if (!setParameter(instance, spec.substr(0, eq), *v)) {
      std::string names;
      for (const GraphParameter& p : (*graph)->parameters) names += (names.empty() ? "" : ", ") + p.name;
      return makeError(Errc::not_found, "--param '" + spec + "': " + anim.graph + " has no parameter named '" +
                                            spec.substr(0, eq) + "' (parameters: " + (names.empty() ? "none" : names) + ")");
    }
  }
  return std::optional<AnimGraphInstance>(std::move(instance));
}

bool rootMotionOn(const std::string& root_motion, const AnimationClip* clip, const SkeletonData& skeleton) {
  if (root_motion == "on" || root_motion == "off") return root_motion == "on";
  return clip && anim::clipMoves(*clip, skeleton);
}

Result<CharacterSetup> parseCharacterSetup(const ModelResources& model, const AnimArgs& anim, bool camera_allowed) {
  CharacterSetup setup;
  const SkeletonData none;
  const SkeletonData& skeleton = model.skeleton ? *model.skeleton : none;
  setup.root_motion = anim.root_motion;
  for (const std::string& spec : anim.layers) {
    auto layer = parseLayer(model, spec);
    if (!layer) return layer.error();
    setup.layers.push_back(std::move(*layer));
  }
  auto graph = parseGraph(model, anim);
  if (!graph) return graph.error();
  setup.graph = std::move(*graph);
  auto ik = parseIkGoals(skeleton, anim, camera_allowed ? &setup.look_at_camera : nullptr);
  if (!ik) return ik.error();
  setup.ik = std::move(*ik);
  auto feet = parseFootIk(skeleton, anim);
  if (!feet) return feet.error();
  setup.feet = *feet;
  return setup;
}

bool RootMotionCache::on(const std::string& root_motion, const std::shared_ptr<const AnimationClip>& clip,
                         const SkeletonData& skeleton) {
  if (root_motion == "on" || root_motion == "off" || !clip) return rootMotionOn(root_motion, clip.get(), skeleton);
  for (const auto& [seen, moves] : seen_)
    if (!seen.owner_before(clip) && !clip.owner_before(seen)) return moves;
  std::erase_if(seen_, [](const auto& entry) { return entry.first.expired(); });
  seen_.emplace_back(clip, rootMotionOn(root_motion, clip.get(), skeleton));
  return seen_.back().second;
}

std::string setupError(const std::string& model, const Error& e) {
  return e.file.empty() ? model + ": " + e.message : e.str();
}

void addCharacterSetup(World& world, const std::vector<Entity>& roots, const CharacterSetup& setup) {
  RootMotionCache choice;
  for (Entity e : roots) {
    const Skeleton* skel = world.try_get<Skeleton>(e);
    const AnimationPlayer* player = world.try_get<AnimationPlayer>(e);
    if (skel && skel->asset && player && setup.root_motion != "off") {
      RootMotion rm;
      rm.enabled = choice.on(setup.root_motion, player->clip, *skel->asset);
      world.add<RootMotion>(e, rm);
    }
    if (!setup.layers.empty()) world.add<AnimationLayers>(e, AnimationLayers{1.0f, setup.layers});
    if (setup.graph) world.add<AnimGraphInstance>(e, *setup.graph);
    if (!setup.ik.two_bone.empty() || !setup.ik.aims.empty()) world.add<IkGoals>(e, setup.ik);
    if (setup.feet) world.add<FootIk>(e, *setup.feet);
  }
}

void aimAt(World& world, const vec3& target) {
  for (auto [e, goals] : world.view<IkGoals>()) {
    (void)e;
    for (AimGoal& g : goals.aims) g.target = target;
  }
}

}  // namespace ossa::app
