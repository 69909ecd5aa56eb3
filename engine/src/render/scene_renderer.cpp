#include "ossa/render/scene_renderer.hpp"

#include <algorithm>

#include "ossa/render/camera.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/skin_palette.hpp"

namespace ossa {

namespace {

/// Nodes of every skeleton in world space; `keep(entity)` picks the skeletons.
template <class Keep>
Aabb jointBox(World& world, Keep keep) {
  Aabb joints;
  for (auto [e, skel] : world.view<const Skeleton>()) {
    if (!keep(e)) continue;
    const Transform* t = world.try_get<Transform>(e);
    const mat4 w = t ? t->world : mat4(1.0f);
    for (const mat4& m : skel.model) joints.add(vec3(w * m[3]));
  }
  return joints;
}

/// The ground square under `all` (in the settings' plane) and the key light's orthographic
/// view around `receivers`.
void fitShadow(Aabb all, Aabb receivers, const RenderSettings& settings, gpu::FrameDesc& frame) {
  const vec3 light_dir = settings.light_dir;
  if (all.empty()) all.add(vec3(0.0f));
  if (receivers.empty()) receivers = all;
  auto square = [](const Aabb& b, vec3& lo, vec3& hi) {
    lo = b.min - vec3(0.3f), hi = b.max + vec3(0.3f);  // the skin around the joints
    return std::max(1.5f, 1.5f * std::max(hi.x - lo.x, hi.z - lo.z));
  };
  vec3 lo, hi;
  const float ground_half = square(all, lo, hi);
  const vec3 ground_centre = 0.5f * (lo + hi);
  // The plane through (0, h, 0) of normal n, at the centre's x and z: y = h - (n.x x + n.z z) / n.y.
  const vec3 n = settings.ground_normal;
  const float h = std::isnan(settings.ground_height) ? all.min.y - 0.05f : settings.ground_height;  // below the lowest joint
  const float y = h - (n.x * ground_centre.x + n.z * ground_centre.z) / n.y;
  frame.ground = vec4(ground_centre.x, y, ground_centre.z, ground_half);
  frame.ground_normal = n;
  // A sphere around the receivers and the ground under them; the light looks at its centre from outside it.
  const float half_side = square(receivers, lo, hi);
  const vec3 centre = 0.5f * (lo + hi);
  const float radius = glm::length(vec3(half_side, 0.5f * (hi.y - lo.y), half_side));
  const vec3 dir = glm::normalize(light_dir);
  const vec3 up = std::abs(dir.y) > 0.99f ? vec3(0, 0, 1) : vec3(0, 1, 0);
  const mat4 view = glm::lookAt(centre - dir * (2.0f * radius), centre, up);
  const mat4 proj = glm::ortho(-radius, radius, -radius, radius, 0.5f * radius, 3.5f * radius);
  frame.shadow_view_proj = proj * view;
}

/// The level errors that hold for what `e` plays now: the errors of its clip (and, while it
/// fades, of the previous clip too) or of the rest pose, from CharacterLod::feed (`measured`
/// holds its snapshot). A clip not measured yet is asked for; until it is, the bound over the
/// clips measured stands in, or, when none is, null: full detail.
const std::array<float, kMaxLodLevels>* playingError(World& world, Entity e, const CharacterLod& lod,
                                                     std::shared_ptr<const ClipLodErrors>& measured,
                                                     std::array<float, kMaxLodLevels>& scratch) {
  const AnimationPlayer* p = world.try_get<AnimationPlayer>(e);
  if (!lod.feed || !p) return &lod.error;
  measured = lod.feed->measured();
  if (!measured) return nullptr;
  auto find = [&](const std::shared_ptr<const AnimationClip>& clip) -> const std::array<float, kMaxLodLevels>* {
    for (const ClipLodError& c : measured->clips)
      if (c.clip == clip.get()) return &c.error;
    if (clip) lod.feed->request(clip);
    return measured->any_clip || !clip ? &measured->bound : nullptr;
  };
  const auto* now = find(p->clip);
  if (!now || !p->previous || p->fade_elapsed >= p->fade_duration) return now;
  const auto* before = find(p->previous);
  if (!before) return nullptr;
  for (std::size_t k = 0; k < scratch.size(); ++k) scratch[k] = std::max((*now)[k], (*before)[k]);
  return &scratch;
}

}  // namespace

std::uint32_t SceneRenderer::appendMorphs(World& world, const SkinnedMesh& mesh, bool skinning) {
  if (!skinning || mesh.data->morph_targets.empty() || !world.alive(mesh.skeleton)) return 0;
  const MorphWeights* mw = world.try_get<MorphWeights>(mesh.skeleton);
  if (!mw || mw->weights.empty()) return 0;
  morph_weights_.insert(morph_weights_.end(), mw->weights.begin(), mw->weights.end());
  return static_cast<std::uint32_t>(mw->weights.size());
}

const gpu::FrameDesc& SceneRenderer::build(World& world, const Camera& camera, float aspect,
                                           const RenderSettings& settings) {
  items_.clear();
  palettes_.clear();
  morph_weights_.clear();
  draws_.clear();
  lines_.clear();
  frame_.view = viewMatrix(camera);
  frame_.proj = projectionMatrix(camera, aspect);
  viewCharacters(world, frame_.view, frame_.proj, settings);
  frame_.shadows = settings.shadows;
  frame_.ground = vec4(0.0f);
  frame_.shadow_view_proj = mat4(1.0f);
  if (settings.shadows || settings.ground) shadowCull(world, settings);
  if (!settings.ground) frame_.ground = vec4(0.0f);
  frame_.ground_color = settings.ground_color;
  collectItems(world, vec3(glm::inverse(frame_.view)[3]));
  emitDraws(world, settings);
  if (settings.draw_skeleton) emitSkeletonLines(world);
  frame_.light_dir = settings.light_dir;
  frame_.light_color = settings.light_color;
  frame_.environment_intensity = settings.environment_intensity;
  frame_.environment_background = settings.environment_background;
  frame_.exposure = settings.exposure;
  frame_.tonemap = settings.tonemap;
  frame_.clear_color = settings.clear_color;
  // Single-sided materials are culled; a material the file marks two-sided (glTF doubleSided,
  // COLLADA <double_sided> extras) is not (Shading::double_sided, the scene pass).
  frame_.cull_back_faces = true;
  const int shading_level = settings.lod_shading_level;
  const bool lod_shading = settings.lod && shading_level >= 1 && shading_level < gpu::kNoLodShading;
  frame_.lod_shading_level = lod_shading ? static_cast<std::uint8_t>(shading_level) : gpu::kNoLodShading;
  frame_.palettes = palettes_;
  frame_.morph_weights = morph_weights_;
  frame_.draws = draws_;
  frame_.lines = lines_;
  return frame_;
}

void SceneRenderer::viewCharacters(World& world, const mat4& view, const mat4& proj, const RenderSettings& settings) {
  std::fill(characters_.begin(), characters_.end(), CharacterView{});
  stats_ = {};
  const Frustum frustum = Frustum::fromViewProj(proj * view);
  // Pixels per metre at view depth 1: half the image height over tan(fov / 2).
  const float focal_px = 0.5f * float(std::max(settings.viewport_height, 1)) * std::abs(proj[1][1]);
  for (auto [e, skel, lod] : world.view<const Skeleton, CharacterLod>()) {
    if (e.index >= characters_.size()) characters_.resize(e.index + 1);
    CharacterView& c = characters_[e.index];
    const Transform* t = world.try_get<Transform>(e);
    const mat4 w = t ? t->world : mat4(1.0f);
    c.bounded = true;
    c.bounds = characterBounds(skel, w, lod.skin_margin);
    ++stats_.characters;
    if (settings.culling && !frustum.intersects(c.bounds)) c.visibility = gpu::kVisibleShadow;  // the shadow pass decides later
    const float depth = -(view * vec4(c.bounds.center, 1.0f)).z;
    if (settings.lod && depth > c.bounds.radius) {
      std::array<float, kMaxLodLevels> px{};
      const float per_unit = maxScale(w) * focal_px / depth;  // pixels per model unit at the character
      // The colour pass draws levels with UV seams kept only (the welded ones are for depth).
      const int levels = std::clamp(int(lod.color_levels), 1, int(lod.levels));
      std::array<float, kMaxLodLevels> scratch;
      std::shared_ptr<const ClipLodErrors> measured;
      const std::array<float, kMaxLodLevels>* error = playingError(world, e, lod, measured, scratch);
      for (int k = 0; error && k < levels; ++k) px[std::size_t(k)] = (*error)[std::size_t(k)] * per_unit;
      if (error)
        c.lod = static_cast<std::uint8_t>(chooseLodLevel(std::span<const float>(px.data(), std::size_t(levels)),
                                                         lod.level, settings.lod_pixel_error, settings.lod_hysteresis));
    }
    c.shadow_lod = c.lod;
    if (c.visibility & gpu::kVisibleCamera) lod.level = c.lod;  // hysteresis follows what the camera saw
    if (!settings.shadows) c.visibility &= gpu::kVisibleCamera;
    if (!c.visibility) ++stats_.culled;
    else if (c.visibility & gpu::kVisibleCamera) ++stats_.per_level[c.lod];
  }
}

void SceneRenderer::shadowCull(World& world, const RenderSettings& settings) {
  auto seen = [&](Entity e) {
    return e.index >= characters_.size() || !characters_[e.index].bounded ||
           (characters_[e.index].visibility & gpu::kVisibleCamera);
  };
  fitShadow(jointBox(world, [](Entity) { return true; }), jointBox(world, seen), settings, frame_);
  if (!settings.culling || !settings.shadows) return;
  const Frustum light = Frustum::fromViewProj(frame_.shadow_view_proj);
  for (CharacterView& c : characters_) {
    if (!c.bounded || light.intersects(c.bounds)) continue;
    if (c.visibility == gpu::kVisibleShadow) ++stats_.culled;
    c.visibility &= gpu::kVisibleCamera;
  }
  for (const CharacterView& c : characters_)
    if (c.bounded && c.visibility == gpu::kVisibleShadow) ++stats_.shadow_only;
  shadowLevels(world, settings);
}

void SceneRenderer::shadowLevels(World& world, const RenderSettings& settings) {
  if (!settings.shadows) return;
  // Shadow-map texels per world unit: the light's orthographic half-width is 1 / |row 0 of view_proj|.
  const mat4& m = frame_.shadow_view_proj;
  const float texels = 0.5f * float(gpu::kShadowMapSize) * glm::length(vec3(m[0][0], m[1][0], m[2][0]));
  for (auto [e, skel, lod] : world.view<const Skeleton, const CharacterLod>()) {
    (void)skel;
    CharacterView& c = characters_[e.index];
    if (!settings.lod || !(c.visibility & gpu::kVisibleShadow)) continue;
    const Transform* t = world.try_get<Transform>(e);
    const float per_unit = (t ? maxScale(t->world) : 1.0f) * texels;  // texels per model unit
    // The light's box has the same texel density everywhere, so the bound over all clips gives
    // every character of one model at one scale the same level: they stay one instanced draw.
    std::array<float, kMaxLodLevels> px{};
    for (int k = 0; k < lod.levels; ++k) px[std::size_t(k)] = lod.error[std::size_t(k)] * per_unit;
    c.shadow_lod = static_cast<std::uint8_t>(
        chooseLodLevel(std::span<const float>(px.data(), lod.levels), -1, settings.lod_pixel_error, 0.0f));
    ++stats_.shadow_per_level[c.shadow_lod];
  }
}

void SceneRenderer::collectItems(World& world, vec3 eye) {
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    if (!mesh.mesh || mesh.palette.empty()) continue;
    const std::uint32_t root = mesh.skeleton.index;
    const CharacterView c = root < characters_.size() ? characters_[root] : CharacterView{};
    if (!c.visibility) continue;  // culled
    const bool blend = mesh.shading.alpha_mode == AlphaMode::blend;
    float depth = 0.0f;
    if (blend) {  // back to front by the distance of the character's root from the eye
      const Transform* t = world.try_get<Transform>(mesh.skeleton);
      depth = glm::length(vec3(t ? t->world[3] : vec4(0, 0, 0, 1)) - eye);
    }
    items_.push_back({mesh.mesh.id, mesh.texture.id, e, blend, depth, c.lod, c.shadow_lod, c.visibility});
  }
  // Opaque first, runs of the same mesh, texture, level and passes together (one instanced
  // draw); then the blended ones, farthest first (the blend pass draws them in this order).
  std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
    if (a.blend != b.blend) return !a.blend;
    if (a.blend && a.depth != b.depth) return a.depth > b.depth;
    if (a.mesh != b.mesh) return a.mesh < b.mesh;
    if (a.texture != b.texture) return a.texture < b.texture;
    if (a.lod != b.lod) return a.lod < b.lod;
    if (a.shadow_lod != b.shadow_lod) return a.shadow_lod < b.shadow_lod;
    if (a.visibility != b.visibility) return a.visibility < b.visibility;
    return a.entity.index < b.entity.index;
  });
}

void SceneRenderer::emitDraws(World& world, const RenderSettings& settings) {
  for (const Item& it : items_) {
    const SkinnedMesh& mesh = world.get<SkinnedMesh>(it.entity);
    const Transform* t = world.try_get<Transform>(mesh.skeleton);
    const mat4 w = t ? t->world : mat4(1.0f);
    const auto offset = static_cast<std::uint32_t>(palettes_.size());
    std::uint32_t joints = 1;
    gpu::PaletteLayout layout = gpu::PaletteLayout::matrices;
    if (settings.skinning) {
      layout = appendGpuPalette(mesh, w, palettes_);
      joints = static_cast<std::uint32_t>(palettes_.size()) - offset;
    } else {
      palettes_.push_back(w * mesh.data->skin.bind_shape);
    }
    const auto morph_offset = static_cast<std::uint32_t>(morph_weights_.size());
    const std::uint32_t morph_stride = appendMorphs(world, mesh, settings.skinning);
    gpu::DrawItem* last = draws_.empty() ? nullptr : &draws_.back();
    // Blended draws stay one per character: each has its own place in the back-to-front order.
    const bool same = settings.instancing && !it.blend && last && last->mesh.id == it.mesh &&
                      last->texture.id == it.texture && last->emission_texture.id == mesh.emission_texture.id &&
                      last->maps == mesh.maps &&
                      last->joint_count == joints &&
                      last->base_color == mesh.base_color && last->shading == mesh.shading && last->lod == it.lod && last->shadow_lod == it.shadow_lod &&
                      last->visibility == it.visibility && last->palette_layout == layout &&
                      last->palette_offset + last->joint_count * last->instance_count == offset &&
                      last->morph_stride == morph_stride &&
                      (morph_stride == 0 || last->morph_offset + morph_stride * last->instance_count == morph_offset);
    if (same) {
      ++last->instance_count;
    } else {
      gpu::DrawItem d{mesh.mesh, mesh.texture, mesh.base_color, offset, joints, 1, settings.skinning, mesh.shading};
      d.emission_texture = mesh.emission_texture;
      d.maps = mesh.maps;
      d.lod = it.lod;
      d.shadow_lod = it.shadow_lod;
      d.visibility = it.visibility;
      d.palette_layout = layout;
      d.morph_offset = morph_offset;
      d.morph_stride = morph_stride;
      draws_.push_back(d);
    }
  }
}

void SceneRenderer::emitSkeletonLines(World& world) {
  for (auto [e, skel] : world.view<const Skeleton>()) {
    const Transform* t = world.try_get<Transform>(e);
    const mat4 w = t ? t->world : mat4(1.0f);
    const SkeletonData& s = *skel.asset;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int p = s.parents[i];
      if (p < 0 || !s.is_joint[i] || !s.is_joint[static_cast<std::size_t>(p)]) continue;
      const vec3 a = vec3(w * skel.model[static_cast<std::size_t>(p)][3]);
      const vec3 b = vec3(w * skel.model[i][3]);
      lines_.push_back({a, vec4(1.0f, 0.85f, 0.1f, 1.0f)});
      lines_.push_back({b, vec4(1.0f, 0.3f, 0.1f, 1.0f)});
    }
  }
}

Status SceneRenderer::renderOffscreen(gpu::Gpu& gpu, World& world, const Camera& camera, int width, int height,
                                      gpu::ImageRgba8* out, const RenderSettings& settings) {
  RenderSettings sized = settings;
  sized.viewport_height = height;
  const gpu::FrameDesc& f = build(world, camera, float(width) / float(std::max(height, 1)), sized);
  return gpu.renderOffscreen(f, width, height, out);
}

}  // namespace ossa
