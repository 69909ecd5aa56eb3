#include "ossa/anim/systems.hpp"

#include <algorithm>
#include <optional>

#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/layers.hpp"
#include "ossa/anim/root_motion.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/dual_quat_palette_job.hpp"
#include "ossa/anim/palette_job.hpp"
#include "ossa/anim/playback.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa {
namespace {

mat4 localMatrix(const Transform& t) { return toMatrix(Trs{t.translation, t.rotation, t.scale}); }

// Model-space matrices of `skel` from its local pose and a per-joint mask (empty = all animated).
void compose(Skeleton& skel, std::span<const std::uint8_t> animated) {
  const SkeletonData& s = *skel.asset;
  anim::LocalToModelJob job;
  job.parents = s.parents;
  job.local = skel.local;
  job.rest_matrix = s.rest_matrix;
  job.animated = animated;
  job.output = skel.model;
  const bool ok = job.run();
  OSSA_ASSERT(ok, "animateSkeletons: skeleton pose buffers do not match the asset");
}

// --- Players

// AnimationPlayer::advanced of a step from `before` to `after` that moved by `move` unwrapped.
float stepOf(const AnimationClip& c, bool loop, float before, float after, float move) {
  if (!loop) return after - before;
  return c.duration() > 0.0f ? move : 0.0f;
}


void advancePlayer(AnimationPlayer& p, float dt) {
  if (!p.playing) return;
  if (p.clip) {
    const float before = p.time;
    p.time = anim::advanceTime(p.time, dt, p.speed, p.loop, p.clip->start(), p.clip->end());
    p.advanced = stepOf(*p.clip, p.loop, before, p.time, dt * p.speed);
  } else {
    p.time = 0.0f;
    p.advanced = 0.0f;
  }
  if (!p.previous) return;
  const float before = p.previous_time;
  p.previous_time = anim::advanceTime(p.previous_time, dt, p.speed, p.loop, p.previous->start(), p.previous->end());
  p.previous_advanced = stepOf(*p.previous, p.loop, before, p.previous_time, dt * p.speed);
  p.fade_elapsed += dt;
  if (p.fade_elapsed >= p.fade_duration) {
    p.previous.reset();
    p.previous_time = 0.0f;
    p.previous_advanced = 0.0f;
    p.fade_elapsed = 0.0f;
    p.fade_duration = 0.0f;
  }
}

// The crossfade weight of the current clip (1: no fade).
float fadeWeight(const AnimationPlayer& p, const AnimationClip* prev) {
  return (prev && p.fade_duration > 0.0f) ? std::clamp(p.fade_elapsed / p.fade_duration, 0.0f, 1.0f) : 1.0f;
}

const AnimationClip* boundTo(const std::shared_ptr<const AnimationClip>& c, std::size_t n) {
  return c && c->jointCount() == n ? c.get() : nullptr;  // bound to another skeleton: rest
}

// --- Sampling one player, root motion, the layer stack

bool anyLayer(const AnimationLayers& layers) {
  for (const AnimationLayer& l : layers.layers)
    if (l.weight > 0.0f) return true;
  return false;
}

// Root motion of one entity's players (RootMotionJob with the entity's scratch).
struct RootCtx {
  const SkeletonData& s;
  PoseScratch& sc;
  const RootMotion& rm;

  std::int32_t joint(const AnimationClip& c) {
    if (rm.joint.empty()) return anim::defaultRootMotionJoint(c, s);
    if (sc.root_name != rm.joint) {  // allocates only when the name changes
      sc.root_name = rm.joint;
      sc.root_named = s.find(rm.joint);
    }
    return sc.root_named;
  }
  // Sets sc.chain to j's chain and adds it to `reach` (a masked layer samples it too).
  void prepare(std::int32_t j, std::span<std::uint8_t> reach) {
    anim::rootChain(s.parents, j, sc.chain);
    if (!reach.empty())
      for (std::size_t i = 0; i < reach.size(); ++i) reach[i] |= sc.chain[i];
  }
  anim::Motion apply(const AnimationClip& c, std::int32_t j, float time, float advanced, bool loop,
                     std::span<Trs> pose) {
    anim::Motion d;
    anim::RootMotionJob job;
    job.clip = &c;
    job.parents = s.parents;
    job.rest = s.rest;
    job.rest_matrix = s.rest_matrix;
    job.joint = j;
    job.chain = sc.chain;
    job.time = time;
    job.advanced = advanced;
    job.loop = loop;
    job.full_translation = rm.full_translation;
    job.pose = pose;
    job.scratch = sc.chain_pose;
    job.delta = &d;
    job.run();
    sc.animated[static_cast<std::size_t>(j)] = 1;  // its local pose is what LocalToModelJob must use now
    return d;
  }
};

struct PlayerMotion {
  anim::Motion delta;     // the step's motion (identity without root motion)
  std::int32_t joint = -1;  // the root-motion joint it was taken at (-1: none)
};

// One clip of a player into `out` (its joints in `reach`, empty = all), with root motion.
PlayerMotion sampleClip(const AnimationClip& c, float time, float advanced, bool loop, const SkeletonData& s,
                        std::span<Trs> out, RootCtx* rc, std::span<std::uint8_t> reach) {
  PlayerMotion m;
  if (rc) m.joint = rc->joint(c);
  if (m.joint >= 0) rc->prepare(m.joint, reach);
  anim::SamplingJob{&c, time, s.rest, out, reach}.run();
  if (m.joint >= 0) m.delta = rc->apply(c, m.joint, time, advanced, loop, out);
  return m;
}

void markAnimated(std::span<std::uint8_t> animated, const AnimationClip* c, bool assign) {
  for (std::size_t i = 0; i < animated.size(); ++i) {
    const std::uint8_t a = c ? c->animated()[i] : std::uint8_t{0};
    animated[i] = assign ? a : static_cast<std::uint8_t>(animated[i] | a);
  }
}

// A player's pose into `out`: its clip (rest when null), crossfaded from `previous` through
// sc.blend. `assign`: sc.animated becomes its clips' joints (else they are added to it).
PlayerMotion samplePlayer(const AnimationPlayer& player, const SkeletonData& s, std::span<Trs> out, PoseScratch& sc,
                          RootCtx* rc, std::span<std::uint8_t> reach, bool assign) {
  const std::size_t n = s.size();
  const AnimationClip* cur = boundTo(player.clip, n);
  const AnimationClip* prev = boundTo(player.previous, n);
  const float w = fadeWeight(player, prev);
  PlayerMotion m;
  markAnimated(sc.animated, cur, assign);  // before root motion, which may add its joint
  if (cur) {
    m = sampleClip(*cur, player.time, player.advanced, player.loop, s, out, rc, reach);
  } else {
    std::copy(s.rest.begin(), s.rest.end(), out.begin());
  }
  if (prev && w < 1.0f) {
    markAnimated(sc.animated, prev, false);
    const PlayerMotion p = sampleClip(*prev, player.previous_time, player.previous_advanced, player.loop, s, sc.blend, rc, reach);
    anim::BlendJob{sc.blend, out, w, out}.run();
    m.delta = anim::addScaled(anim::addScaled(anim::Motion{}, p.delta, 1.0f - w), m.delta, w);
    if (m.joint < 0) m.joint = p.joint;
  }
  return m;
}

// The clip of a player that is that clip alone (no crossfade under way) and takes no root
// motion (null: none such): sampled straight into what the blend reads. A key grid
// LayerBlendJob samples in place (anim::LayerClip), no pose written and read; a clip in
// channels samples faster into a pose first, joint after joint (docs/performance.md,
// Layers): into a SoA pose, which the blend reads with no transposes.
const AnimationClip* aloneClip(const AnimationPlayer& p, std::size_t n, RootCtx* rc) {
  const AnimationClip* cur = boundTo(p.clip, n);
  const AnimationClip* prev = boundTo(p.previous, n);
  if (!cur || (prev && fadeWeight(p, prev) < 1.0f)) return nullptr;
  return rc && rc->joint(*cur) >= 0 ? nullptr : cur;
}

void consume(AnimationPlayer& p) {
  p.advanced = 0.0f;
  p.previous_advanced = 0.0f;
}

void moveEntity(Transform& t, const anim::Motion& d) {
  if (d.translation == vec3(0.0f) && d.yaw == 0.0f) return;
  t.translation += t.rotation * (t.scale * d.translation);
  t.rotation = t.rotation * glm::angleAxis(d.yaw, vec3(0.0f, 1.0f, 0.0f));
  t.world = t.world * anim::motionMatrix(d);
}

// The SoA poses a layer stack's players are sampled into (Stack::soaPose), shared by every
// entity a thread animates: each is written and read within one entity's frame (where a
// masked or additive layer samples only its joints, the others keep another entity's
// floats, which the blend does not read), so one set per thread keeps a frame's memory to
// each entity's own buffers (docs/performance.md, Layers). It grows with the largest stack (layers x joints).
std::vector<anim::SoaTrs>& sharedSoaPoses() {
  thread_local std::vector<anim::SoaTrs> poses;
  return poses;
}

// An entity's layer stack and root motion for one frame.
struct Stack {
  const SkeletonData& s;
  Skeleton& skel;
  PoseScratch& sc;
  RootMotion* rm;

  anim::Motion run(AnimationPlayer& base, AnimationLayers* layers);
  PlayerMotion layerPose(std::size_t i, const AnimationLayer& l, RootCtx* rc, std::span<const std::uint8_t> delta,
                         anim::LayerClip& sampled, std::span<const anim::SoaTrs>& soa);
  PlayerMotion basePose(const AnimationPlayer& base, bool layers, RootCtx* rc, anim::OverrideLayer& layer);
  std::span<const anim::SoaTrs> sampleAlone(const AnimationClip* c, float time, std::size_t slot,
                                            std::span<const std::uint8_t> joints, anim::LayerClip& sampled);
  void size(std::size_t layer_count);
  /// Slot `slot` of the shared SoA poses, sized by size(): 0 the base's, i + 1 layer i's.
  std::span<anim::SoaTrs> soaPose(std::size_t slot) const {
    const std::size_t groups = anim::soaGroups(s.size());
    return {sharedSoaPoses().data() + slot * groups, groups};
  }
  std::span<const Trs> reference(std::size_t i, const AnimationLayer& l);
  std::span<const std::uint8_t> deltaJoints(std::size_t i, const AnimationLayer& l);
};

// The joints where additive layer i's delta may differ from the identity: those its clips
// (current, fading out, reference) animate; elsewhere both its poses are the rest.
std::span<const std::uint8_t> Stack::deltaJoints(std::size_t i, const AnimationLayer& l) {
  std::vector<std::uint8_t>& j = sc.delta_joints[i];
  const std::size_t n = s.size();
  const AnimationClip* clips[] = {boundTo(l.player.clip, n), boundTo(l.player.previous, n),
                                  boundTo(l.reference_clip, n)};
  std::fill(j.begin(), j.end(), std::uint8_t{0});
  for (const AnimationClip* c : clips)
    if (c) markAnimated(j, c, false);
  return j;
}

void Stack::size(std::size_t layer_count) {
  const std::size_t n = s.size();
  if (sc.layer_poses.size() != layer_count) {
    sc.layer_poses.resize(layer_count);
    sc.references.resize(layer_count);
    sc.reference_clip.resize(layer_count);
    sc.reference_time.resize(layer_count, 0.0f);
    sc.delta_joints.resize(layer_count);
    sc.overrides.reserve(layer_count + 1);
    sc.additives.reserve(layer_count);
  }
  if (sc.soa_references.size() != layer_count) sc.soa_references.resize(layer_count);
  if (sc.soa_rest_of != &s || sc.soa_rest.size() != anim::soaGroups(n)) {
    sc.soa_rest.resize(anim::soaGroups(n));
    anim::toSoa(s.rest, sc.soa_rest);
    sc.soa_rest_of = &s;
  }
  std::vector<anim::SoaTrs>& shared = sharedSoaPoses();
  if (shared.size() < (layer_count + 1) * anim::soaGroups(n)) shared.resize((layer_count + 1) * anim::soaGroups(n));
  for (std::size_t i = 0; i < layer_count; ++i) {
    if (sc.layer_poses[i].size() != n) {
      sc.layer_poses[i] = s.rest;
      sc.delta_joints[i].assign(n, 0);
    }
  }
  if (sc.reach.size() != n) sc.reach.resize(n);
}

std::span<const Trs> Stack::reference(std::size_t i, const AnimationLayer& l) {
  const std::shared_ptr<const AnimationClip>& c = l.reference_clip ? l.reference_clip : l.player.clip;
  const AnimationClip* bound = boundTo(c, s.size());
  const float t = l.reference_clip ? l.reference_time : (bound ? bound->start() : 0.0f);
  std::vector<Trs>& ref = sc.references[i];
  if (ref.size() == s.size() && sc.reference_clip[i] == c && sc.reference_time[i] == t) return ref;
  ref = s.rest;  // allocates only the first time (or for another skeleton)
  if (bound) anim::SamplingJob{bound, t, s.rest, ref}.run();
  sc.soa_references[i].resize(anim::soaGroups(ref.size()));
  anim::toSoa(ref, sc.soa_references[i]);
  sc.reference_clip[i] = c;
  sc.reference_time[i] = t;
  return ref;
}

// Layer i's pose: its clip in `sampled` (sampled in the blend), or its player sampled into
// sc.layer_poses[i], a masked layer's joints only (root motion may add its chain).
// The joints of layer l's mask (mask > 0) in sc.reach, and of `only` when not empty; empty
// when neither restricts it.
std::span<std::uint8_t> reachOf(PoseScratch& sc, const AnimationLayer& l, std::span<const std::uint8_t> only = {}) {
  if (l.mask.empty() && only.empty()) return {};
  for (std::size_t j = 0; j < sc.reach.size(); ++j)
    sc.reach[j] = (l.mask.empty() || l.mask[j] > 0.0f) && (only.empty() || only[j]) ? 1 : 0;
  return sc.reach;
}

// Layer i's pose: its clip in `sampled` (sampled in the blend), its clip sampled into
// soaPose(i + 1) (in `soa`; its mask's joints and, for an additive layer, only its
// delta joints `delta`: the blend reads no other), or its player sampled into
// sc.layer_poses[i], a masked layer's joints only (root motion may add its chain).
PlayerMotion Stack::layerPose(std::size_t i, const AnimationLayer& l, RootCtx* rc, std::span<const std::uint8_t> delta,
                              anim::LayerClip& sampled, std::span<const anim::SoaTrs>& soa) {
  if (const AnimationClip* c = aloneClip(l.player, s.size(), rc)) {
    markAnimated(sc.animated, c, false);
    soa = sampleAlone(c, l.player.time, i + 1, c->keyGrid() ? std::span<const std::uint8_t>() : reachOf(sc, l, delta),
                      sampled);
    return {};
  }
  return samplePlayer(l.player, s, sc.layer_poses[i], sc, rc, reachOf(sc, l), false);
}

// The base player's pose. With layers it is a layer of the blend (`layer`): sampled in it
// or into soaPose(0) when it is one clip alone (aloneClip), else into skel.local.
PlayerMotion Stack::basePose(const AnimationPlayer& base, bool layers, RootCtx* rc, anim::OverrideLayer& layer) {
  const AnimationClip* c = layers ? aloneClip(base, s.size(), rc) : nullptr;
  if (!c) return samplePlayer(base, s, skel.local, sc, rc, {}, true);
  markAnimated(sc.animated, c, true);
  layer.soa_pose = sampleAlone(c, base.time, 0, {}, layer.sampled);
  return {};
}

// A clip alone at `time` as the blend reads it: a key grid in `sampled` (sampled in the
// blend, nothing returned), a clip in channels sampled into soaPose(slot), on `joints` only
// when not empty (returned).
std::span<const anim::SoaTrs> Stack::sampleAlone(const AnimationClip* c, float time, std::size_t slot,
                                                 std::span<const std::uint8_t> joints, anim::LayerClip& sampled) {
  if (c->keyGrid()) {
    sampled = {c, time};
    return {};
  }
  anim::SamplingJob job{c, time, s.rest, {}, joints};
  job.soa_output = soaPose(slot);
  job.run();
  return job.soa_output;
}

anim::Motion Stack::run(AnimationPlayer& base, AnimationLayers* layers) {
  const std::size_t n = s.size();
  if (rm && (sc.chain.size() != n || sc.chain_pose.size() != n)) {
    sc.chain.assign(n, 0);
    sc.chain_pose = s.rest;
  }
  std::optional<RootCtx> ctx;  // only with root motion: it holds a reference to it
  if (rm) ctx.emplace(RootCtx{s, sc, *rm});
  RootCtx* rc = ctx ? &*ctx : nullptr;
  if (layers) size(layers->layers.size());  // before the base: its SoA pose is sized there
  anim::OverrideLayer base_layer{skel.local, std::clamp(layers ? layers->base_weight : 1.0f, 0.0f, 1.0f), {}};
  const PlayerMotion b = basePose(base, layers != nullptr, rc, base_layer);
  if (rm) consume(base);
  if (!layers) return b.delta;
  const float bw = base_layer.weight;
  sc.overrides.clear();
  sc.additives.clear();
  sc.overrides.push_back(base_layer);
  anim::Motion over = anim::addScaled({}, b.delta, bw), add;
  float total = bw;
  for (std::size_t i = 0; i < layers->layers.size(); ++i) {
    AnimationLayer& l = layers->layers[i];
    const float w = std::clamp(l.weight, 0.0f, 1.0f);
    if (!(w > 0.0f) || (!l.mask.empty() && l.mask.size() != n)) continue;
    const bool additive = l.mode != LayerMode::override;
    const std::span<const std::uint8_t> delta = additive ? deltaJoints(i, l) : std::span<const std::uint8_t>();
    anim::LayerClip sampled;
    std::span<const anim::SoaTrs> soa;
    const PlayerMotion m = layerPose(i, l, rc, delta, sampled, soa);
    if (rm) consume(l.player);
    // The layer's weight where the motion is taken: its mask at its root-motion joint, or at
    // the base's when its clip has none (a masked upper-body layer takes no part in it).
    const std::int32_t at = m.joint >= 0 ? m.joint : b.joint;
    const float at_root = w * (l.mask.empty() || at < 0 ? 1.0f : l.mask[static_cast<std::size_t>(at)]);
    if (!additive) {
      sc.overrides.push_back({sc.layer_poses[i], w, l.mask, sampled, soa});
      over = anim::addScaled(over, m.delta, at_root);
      total += at_root;
    } else {
      const std::span<const Trs> ref = reference(i, l);
      sc.additives.push_back({sc.layer_poses[i], ref, w, l.mask, delta, sampled, soa, sc.soa_references[i]});
      add = anim::addScaled(add, m.delta, at_root);
    }
  }
  anim::LayerBlendJob job;
  job.overrides = sc.overrides;
  job.additives = sc.additives;
  job.rest = s.rest;
  job.soa_rest = sc.soa_rest;
  job.output = skel.local;
  const bool ok = job.run();
  OSSA_ASSERT(ok, "animateSkeletons: layer poses do not match the skeleton");
  // Override deltas are normalised as the poses are (the rest fill moves nothing).
  return anim::addScaled(anim::addScaled({}, over, 1.0f / std::max(total, job.threshold)), add, 1.0f);
}

}  // namespace

Skeleton makeSkeleton(std::shared_ptr<const SkeletonData> asset) {
  OSSA_ASSERT(asset != nullptr, "makeSkeleton: null asset");
  Skeleton s;
  s.asset = std::move(asset);
  s.local = s.asset->rest;
  s.model.resize(s.asset->size());
  const std::vector<std::uint8_t> rest_mask(s.asset->size(), 0);
  compose(s, rest_mask);
  return s;
}

void updateTransforms(World& world) {
  // Each world matrix is the product up its parent chain (any creation order
  // works; cost is the depth). A chain longer than the number of Transforms is a cycle.
  const std::size_t limit = world.count<Transform>();
  for (auto [e, t] : world.view<Transform>()) {
    (void)e;
    mat4 m = localMatrix(t);
    Entity p = t.parent;
    std::size_t depth = 0;
    while (!p.null()) {
      const Transform* pt = world.alive(p) ? world.try_get<Transform>(p) : nullptr;
      if (!pt) break;
      OSSA_ASSERT(++depth <= limit, "updateTransforms: Transform parents form a cycle");
      m = localMatrix(*pt) * m;
      p = pt->parent;
    }
    t.world = m;
  }
}

void advancePlayers(World& world, float dt) {
  for (auto [e, p] : world.view<AnimationPlayer>()) {
    advancePlayer(p, dt);
    if (AnimationLayers* layers = world.try_get<AnimationLayers>(e))
      for (AnimationLayer& l : layers->layers) advancePlayer(l.player, dt);
  }
}

void animateSkeletons(World& world) {
  // PoseScratch is added on an entity's first frame; adding a type the view
  // does not iterate is allowed (ecs/world.hpp), and it is the only allocation.
  for (auto [e, player, skel] : world.view<AnimationPlayer, Skeleton>()) {
    if (!skel.asset) continue;
    const SkeletonData& s = *skel.asset;
    const std::size_t n = s.size();
    PoseScratch* scratch = world.try_get<PoseScratch>(e);
    if (!scratch) scratch = &world.add<PoseScratch>(e);
    if (skel.local.size() != n) skel.local.resize(n);
    if (skel.model.size() != n) skel.model.resize(n);
    if (scratch->blend.size() != n) scratch->blend.resize(n);
    if (scratch->animated.size() != n) scratch->animated.resize(n);

    AnimationLayers* layers = world.try_get<AnimationLayers>(e);
    RootMotion* rm = world.try_get<RootMotion>(e);
    Transform* placement = world.try_get<Transform>(e);
    if (rm && (!rm->enabled || !placement)) rm = nullptr;
    Stack stack{s, skel, *scratch, rm};
    // Layers all at weight 0 cost nothing, but their scratch is sized now, so a layer that
    // rises later (a graph's slot) allocates nothing.
    if (layers) stack.size(layers->layers.size());
    if (layers && !anyLayer(*layers)) layers = nullptr;
    if (!layers && !rm) {  // the base alone, as before layers existed
      samplePlayer(player, s, skel.local, *scratch, nullptr, {}, true);
      compose(skel, scratch->animated);
      continue;
    }
    const anim::Motion d = stack.run(player, layers);
    compose(skel, scratch->animated);
    if (rm) moveEntity(*placement, d);
  }
}

MorphWeights makeMorphWeights(const std::vector<MorphChannel>& channels) {
  MorphWeights m;
  for (const MorphChannel& c : channels) m.defaults.push_back(c.default_weight);
  m.weights = m.defaults;
  m.overrides = m.defaults;
  m.previous = m.defaults;
  m.overridden.assign(channels.size(), 0);
  return m;
}

void animateMorphs(World& world) {
  for (auto [e, player, mw] : world.view<const AnimationPlayer, MorphWeights>()) {
    (void)e;
    const std::size_t n = mw.defaults.size();
    if (mw.weights.size() != n || mw.previous.size() != n || mw.overrides.size() != n || mw.overridden.size() != n)
      continue;  // not made by makeMorphWeights
    std::copy(mw.defaults.begin(), mw.defaults.end(), mw.weights.begin());
    if (player.clip) player.clip->sampleWeights(player.time, mw.weights);
    const AnimationClip* prev = player.previous.get();
    const float w = (prev && player.fade_duration > 0.0f)
                        ? std::clamp(player.fade_elapsed / player.fade_duration, 0.0f, 1.0f)
                        : 1.0f;
    if (prev && w < 1.0f) {
      std::copy(mw.defaults.begin(), mw.defaults.end(), mw.previous.begin());
      prev->sampleWeights(player.previous_time, mw.previous);
      for (std::size_t i = 0; i < n; ++i) mw.weights[i] = mw.previous[i] + (mw.weights[i] - mw.previous[i]) * w;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (mw.overridden[i]) mw.weights[i] = mw.overrides[i];
  }
}

void updatePalettes(World& world) {
  for (auto [e, mesh] : world.view<SkinnedMesh>()) {
    (void)e;
    if (!mesh.data) continue;
    const Skeleton* skel = world.alive(mesh.skeleton) ? world.try_get<Skeleton>(mesh.skeleton) : nullptr;
    if (!skel) continue;
    const SkinData& skin = mesh.data->skin;
    if (mesh.palette.size() != skin.joints.size()) mesh.palette.resize(skin.joints.size());
    const bool ok = anim::PaletteJob{skel->model, &skin, mesh.palette}.run();
    OSSA_ASSERT(ok, "updatePalettes: the mesh's skin names joints outside its skeleton");
    if (mesh.skinning != SkinningMethod::dual_quaternion) continue;
    if (mesh.dq_palette.size() != skin.joints.size()) {
      mesh.dq_palette.resize(skin.joints.size());
      mesh.dq_scale.resize(skin.joints.size());
    }
    anim::DualQuatPaletteJob{skel->model, &skin, mesh.palette, mesh.dq_palette, mesh.dq_scale, &mesh.dq_scaled}.run();
  }
}

void play(AnimationPlayer& player, std::shared_ptr<const AnimationClip> clip, float fade_seconds) {
  if (fade_seconds > 0.0f && player.clip) {
    player.previous = std::move(player.clip);
    player.previous_time = player.time;
    player.fade_duration = fade_seconds;
    player.fade_elapsed = 0.0f;
  } else {
    player.previous.reset();
    player.previous_time = 0.0f;
    player.fade_duration = 0.0f;
    player.fade_elapsed = 0.0f;
  }
  player.clip = std::move(clip);
  player.time = player.clip ? (player.speed < 0.0f ? player.clip->end() : player.clip->start()) : 0.0f;
  player.playing = true;
}

AnimationLayer& addLayer(AnimationLayers& layers, std::shared_ptr<const AnimationClip> clip, float weight,
                         LayerMode mode) {
  AnimationLayer& l = layers.layers.emplace_back();
  l.weight = weight;
  l.mode = mode;
  play(l.player, std::move(clip), 0.0f);
  return l;
}

}  // namespace ossa
