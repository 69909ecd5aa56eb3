#include "ossa/anim/systems.hpp"

#include <algorithm>

#include "ossa/anim/blend_job.hpp"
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
    (void)e;
    if (!p.playing) continue;
    if (p.clip) p.time = anim::advanceTime(p.time, dt, p.speed, p.loop, p.clip->start(), p.clip->end());
    else p.time = 0.0f;
    if (p.previous) {
      p.previous_time =
          anim::advanceTime(p.previous_time, dt, p.speed, p.loop, p.previous->start(), p.previous->end());
      p.fade_elapsed += dt;
      if (p.fade_elapsed >= p.fade_duration) {
        p.previous.reset();
        p.previous_time = 0.0f;
        p.fade_elapsed = 0.0f;
        p.fade_duration = 0.0f;
      }
    }
  }
}

void animateSkeletons(World& world) {
  // PoseScratch is added on an entity's first frame; adding a type the view
  // does not iterate is allowed (ecs/world.hpp), and it is the only allocation.
  for (auto [e, player, skel] : world.view<const AnimationPlayer, Skeleton>()) {
    if (!skel.asset) continue;
    const SkeletonData& s = *skel.asset;
    const std::size_t n = s.size();
    PoseScratch* scratch = world.try_get<PoseScratch>(e);
    if (!scratch) scratch = &world.add<PoseScratch>(e);
    if (skel.local.size() != n) skel.local.resize(n);
    if (skel.model.size() != n) skel.model.resize(n);
    if (scratch->blend.size() != n) scratch->blend.resize(n);
    if (scratch->animated.size() != n) scratch->animated.resize(n);

    const AnimationClip* cur = player.clip.get();
    const AnimationClip* prev = player.previous.get();
    if (cur && cur->jointCount() != n) cur = nullptr;     // bound to another skeleton: rest
    if (prev && prev->jointCount() != n) prev = nullptr;
    const float w = (prev && player.fade_duration > 0.0f)
                        ? std::clamp(player.fade_elapsed / player.fade_duration, 0.0f, 1.0f)
                        : 1.0f;
    if (cur) {
      anim::SamplingJob{cur, player.time, s.rest, skel.local}.run();
      std::copy(cur->animated().begin(), cur->animated().end(), scratch->animated.begin());
    } else {
      std::copy(s.rest.begin(), s.rest.end(), skel.local.begin());
      std::fill(scratch->animated.begin(), scratch->animated.end(), std::uint8_t{0});
    }
    if (prev && w < 1.0f) {
      anim::SamplingJob{prev, player.previous_time, s.rest, scratch->blend}.run();
      anim::BlendJob{scratch->blend, skel.local, w, skel.local}.run();
      for (std::size_t i = 0; i < n; ++i) scratch->animated[i] |= prev->animated()[i];
    }
    compose(skel, scratch->animated);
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

}  // namespace ossa
