#include "ossa/render/model_resources.hpp"

#include <algorithm>

#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/render/mesh_lod.hpp"

namespace ossa {

std::shared_ptr<const AnimationClip> ModelResources::findClip(std::string_view name) const {
  int i = clipIndex(name);
  return i < 0 ? nullptr : clips[static_cast<std::size_t>(i)];
}

int ModelResources::clipIndex(std::string_view name) const {
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (clips[i]->name() == name) return static_cast<int>(i);
  return -1;
}

int ModelResources::morphIndex(std::string_view name) const {
  for (std::size_t i = 0; i < morph_channels.size(); ++i)
    if (morph_channels[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

Result<std::shared_ptr<ModelResources>> buildCpu(ModelAsset& asset) {
  auto res = std::make_shared<ModelResources>();
  res->skeleton = std::make_shared<const SkeletonData>(std::move(asset.skeleton));
  res->morph_channels = asset.morph_channels;
  for (MeshData& m : asset.meshes) {
    ModelResources::Part part;
    if (m.material >= 0 && static_cast<std::size_t>(m.material) < asset.materials.size()) {
      const MaterialData& mat = asset.materials[static_cast<std::size_t>(m.material)];
      part.base_color = vec4(vec3(mat.base_color), mat.opacity);
      part.shading = shadingOf(mat);
    }
    for (const vec3& p : m.positions) res->bind_bounds.add(vec3(m.skin.bind_shape * vec4(p, 1.0f)));
    res->lod.skin_margin = std::max(res->lod.skin_margin, skinMargin(m));
    part.mesh = std::make_shared<const MeshData>(std::move(m));
    res->parts.push_back(std::move(part));
  }
  for (const ClipData& c : asset.clips) {
    auto bound = AnimationClip::bind(c, *res->skeleton);
    if (!bound) {
      Error e = bound.error();
      e.message = "clip '" + c.name + "': " + e.message;
      return e;
    }
    res->clips.push_back(std::make_shared<const AnimationClip>(std::move(*bound)));
  }
  return res;
}

}  // namespace

Result<std::shared_ptr<const ModelResources>> createModelResourcesCpu(ModelAsset asset) {
  auto r = buildCpu(asset);
  if (!r) return r.error();
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> createModelResources(gpu::Gpu& gpu, ModelAsset asset) {
  std::vector<MaterialData> materials = asset.materials;
  std::vector<ImageData> images = std::move(asset.images);
  auto r = buildCpu(asset);
  if (!r) return r.error();
  ModelResources& res = **r;
  // Owns what is created from here on: a failure half-way releases it.
  res.gpu_resources = std::make_shared<gpu::GpuResources>(gpu);
  std::vector<TextureHandle> textures(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!images[i].found) continue;
    auto t = gpu.createTexture(images[i]);
    if (!t) return t.error();
    res.gpu_resources->own(*t);
    textures[i] = *t;
  }
  for (ModelResources::Part& part : res.parts) {
    const MeshLod lod = buildMeshLod(*part.mesh);
    part.lod_levels = lod.levels;
    res.lod.levels = static_cast<std::uint8_t>(std::max<int>(res.lod.levels, lod.levels));
    for (int k = 0; k < lod.levels; ++k)
      res.lod.error[std::size_t(k)] = std::max(res.lod.error[std::size_t(k)], lod.error[std::size_t(k)]);
    auto h = gpu.createMesh(*part.mesh, {}, &lod.gpu);
    if (!h) return h.error();
    res.gpu_resources->own(*h);
    part.gpu_mesh = *h;
    const int mat = part.mesh->material;
    if (mat >= 0 && static_cast<std::size_t>(mat) < materials.size()) {
      const int img = materials[static_cast<std::size_t>(mat)].image;
      if (img >= 0 && static_cast<std::size_t>(img) < textures.size()) part.texture = textures[static_cast<std::size_t>(img)];
    }
  }
  // A part without level k draws its last, coarser-or-equal one: keep the errors non-decreasing.
  for (std::size_t k = 1; k < res.lod.error.size(); ++k) res.lod.error[k] = std::max(res.lod.error[k], res.lod.error[k - 1]);
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> withClips(const ModelResources& model, const std::vector<ClipData>& clips) {
  auto res = std::make_shared<ModelResources>(model);
  for (const ClipData& c : clips) {
    auto bound = AnimationClip::bind(c, *model.skeleton);
    if (!bound) {
      Error e = bound.error();
      e.message = "clip '" + c.name + "': " + e.message;
      return e;
    }
    res->clips.push_back(std::make_shared<const AnimationClip>(std::move(*bound)));
  }
  return std::shared_ptr<const ModelResources>(std::move(res));
}

Entity spawnCharacter(World& world, const std::shared_ptr<const ModelResources>& model, const Trs& placement,
                      std::shared_ptr<const AnimationClip> clip) {
  Entity root = world.create();
  Transform& t = world.add<Transform>(root);
  t.translation = placement.translation;
  t.rotation = placement.rotation;
  t.scale = placement.scale;
  world.add<Skeleton>(root, makeSkeleton(model->skeleton));
  if (!model->morph_channels.empty()) world.add<MorphWeights>(root, makeMorphWeights(model->morph_channels));
  world.add<CharacterLod>(root, model->lod);
  AnimationPlayer& player = world.add<AnimationPlayer>(root);
  if (clip) {
    player.time = clip->start();
    player.clip = std::move(clip);
  }
  for (const ModelResources::Part& part : model->parts) {
    Entity e = world.create();
    SkinnedMesh& sm = world.add<SkinnedMesh>(e);
    sm.mesh = part.gpu_mesh;
    sm.texture = part.texture;
    sm.base_color = part.base_color;
    sm.shading = part.shading;
    sm.data = part.mesh;
    sm.skeleton = root;
    sm.palette.assign(part.mesh->skin.joints.size(), mat4(1.0f));
  }
  return root;
}

Aabb posedBounds(World& world) {
  Aabb b;
  std::vector<vec3> pos, morphed;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    if (!mesh.data || mesh.palette.empty()) continue;
    const MeshData& m = *mesh.data;
    pos.resize(m.positions.size());
    anim::SkinningJob job = anim::SkinningJob::forMesh(m);
    const MorphWeights* mw = world.alive(mesh.skeleton) ? world.try_get<MorphWeights>(mesh.skeleton) : nullptr;
    if (mw && !m.morph_targets.empty()) {
      morphed.resize(m.positions.size());
      anim::MorphJob mj = anim::MorphJob::forMesh(m);
      mj.normals = {};
      mj.weights = mw->weights;
      mj.out_positions = morphed;
      if (mj.run()) job.positions = morphed;
    }
    job.normals = {};  // positions only
    job.palette = mesh.palette;
    job.out_positions = pos;
    if (!job.run()) continue;
    const Transform* t = world.try_get<Transform>(mesh.skeleton);
    const mat4 w = t ? t->world : mat4(1.0f);
    for (const vec3& p : pos) b.add(vec3(w * vec4(p, 1.0f)));
  }
  return b;
}

void updateScene(World& world, float dt) {
  advancePlayers(world, dt);
  animateSkeletons(world);
  animateMorphs(world);
  updateTransforms(world);
  updatePalettes(world);
}

}  // namespace ossa
