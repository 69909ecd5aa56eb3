#include "ossa/render/scene_renderer.hpp"

#include <algorithm>

#include "ossa/render/camera.hpp"

namespace ossa {

void SceneRenderer::collect(World& world, vec3 eye) {
  items_.clear();
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    if (!mesh.mesh || mesh.palette.empty()) continue;
    const bool blend = mesh.shading.alpha_mode == AlphaMode::blend;
    float depth = 0.0f;
    if (blend) {  // back to front by the distance of the character's root from the eye
      const Transform* t = world.try_get<Transform>(mesh.skeleton);
      depth = glm::length(vec3(t ? t->world[3] : vec4(0, 0, 0, 1)) - eye);
    }
    items_.push_back({mesh.mesh.id, mesh.texture.id, e, blend, depth});
  }
  // Opaque first, runs of the same mesh and texture together (one instanced draw);
  // then the blended ones, farthest first (the blend pass draws them in this order).
  std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
    if (a.blend != b.blend) return !a.blend;
    if (a.blend && a.depth != b.depth) return a.depth > b.depth;
    return a.mesh != b.mesh ? a.mesh < b.mesh : (a.texture != b.texture ? a.texture < b.texture : a.entity.index < b.entity.index);
  });
}

void SceneRenderer::emitDraws(World& world, const RenderSettings& settings) {
  draws_.clear();
  palettes_.clear();
  for (const Item& it : items_) {
    const SkinnedMesh& mesh = world.get<SkinnedMesh>(it.entity);
    const Transform* t = world.try_get<Transform>(mesh.skeleton);
    const mat4 w = t ? t->world : mat4(1.0f);
    const auto offset = static_cast<std::uint32_t>(palettes_.size());
    std::uint32_t joints = 1;
    if (settings.skinning) {
      joints = static_cast<std::uint32_t>(mesh.palette.size());
      for (const mat4& p : mesh.palette) palettes_.push_back(w * p);
    } else {
      palettes_.push_back(w * mesh.data->skin.bind_shape);
    }
    gpu::DrawItem* last = draws_.empty() ? nullptr : &draws_.back();
    // Blended draws stay one per character: each has its own place in the back-to-front order.
    const bool same = settings.instancing && !it.blend && last && last->mesh.id == it.mesh &&
                      last->texture.id == it.texture && last->joint_count == joints &&
                      last->base_color == mesh.base_color && last->shading == mesh.shading &&
                      last->palette_offset + last->joint_count * last->instance_count == offset;
    if (same) {
      ++last->instance_count;
    } else {
      draws_.push_back({mesh.mesh, mesh.texture, mesh.base_color, offset, joints, 1, settings.skinning, mesh.shading});
    }
  }
}

void SceneRenderer::emitSkeletons(World& world) {
  lines_.clear();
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

const gpu::FrameDesc& SceneRenderer::build(World& world, const Camera& camera, float aspect,
                                           const RenderSettings& settings) {
  frame_.view = viewMatrix(camera);
  frame_.proj = projectionMatrix(camera, aspect);
  collect(world, vec3(glm::inverse(frame_.view)[3]));
  emitDraws(world, settings);
  lines_.clear();
  if (settings.draw_skeleton) emitSkeletons(world);
  frame_.light_dir = settings.light_dir;
  frame_.ambient = settings.ambient;
  frame_.clear_color = settings.clear_color;
  // COLLADA exporters disagree on winding often enough that characters are drawn two-sided.
  frame_.cull_back_faces = false;
  frame_.palettes = palettes_;
  frame_.draws = draws_;
  frame_.lines = lines_;
  frame_.shadows = settings.shadows;
  frame_.ground = vec4(0.0f);
  frame_.shadow_view_proj = mat4(1.0f);
  if (settings.shadows || settings.ground) shadowSetup(world, settings.light_dir, frame_);
  if (!settings.ground) frame_.ground = vec4(0.0f);
  frame_.ground_color = settings.ground_color;
  return frame_;
}

void SceneRenderer::shadowSetup(World& world, vec3 light_dir, gpu::FrameDesc& frame) {
  Aabb joints;
  for (auto [e, skel] : world.view<const Skeleton>()) {
    const Transform* t = world.try_get<Transform>(e);
    const mat4 w = t ? t->world : mat4(1.0f);
    for (const mat4& m : skel.model) joints.add(vec3(w * m[3]));
  }
  if (joints.empty()) joints.add(vec3(0.0f));
  const vec3 lo = joints.min - vec3(0.3f), hi = joints.max + vec3(0.3f);  // the skin around the joints
  const vec3 centre = 0.5f * (lo + hi);
  const float half_side = std::max(1.5f, 1.5f * std::max(hi.x - lo.x, hi.z - lo.z));
  frame.ground = vec4(centre.x, joints.min.y - 0.05f, centre.z, half_side);  // the soles below the lowest joint
  // A sphere around the characters and the ground; the light looks at its centre from outside it.
  const float radius = glm::length(vec3(half_side, 0.5f * (hi.y - lo.y), half_side));
  const vec3 dir = glm::normalize(light_dir);
  const vec3 up = std::abs(dir.y) > 0.99f ? vec3(0, 0, 1) : vec3(0, 1, 0);
  const mat4 view = glm::lookAt(centre - dir * (2.0f * radius), centre, up);
  const mat4 proj = glm::ortho(-radius, radius, -radius, radius, 0.5f * radius, 3.5f * radius);
  frame.shadow_view_proj = proj * view;
}

Status SceneRenderer::renderOffscreen(gpu::Gpu& gpu, World& world, const Camera& camera, int width, int height,
                                      gpu::ImageRgba8* out, const RenderSettings& settings) {
  const gpu::FrameDesc& f = build(world, camera, float(width) / float(std::max(height, 1)), settings);
  return gpu.renderOffscreen(f, width, height, out);
}

}  // namespace ossa
