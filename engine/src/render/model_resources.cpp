#include "ossa/render/model_resources.hpp"

#include <algorithm>
#include <cmath>

#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/anim_graph_system.hpp"
#include "ossa/anim/ik.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/render/lod_build.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/skin_palette.hpp"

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

/// Binds the clips to `res`'s skeleton (each distinct set of keys once) and appends them; the
/// first that fails is the error, named.
Status bindClips(const std::vector<ClipData>& clips, ModelResources& res) {
  auto bound = ossa::bindClips(clips, *res.skeleton);
  if (!bound) return bound.error();
  res.clips.insert(res.clips.end(), bound->begin(), bound->end());
  return {};
}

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
  OSSA_TRY(bindClips(asset.clips, *res));
  return res;
}

/// An asset built by hand (not through ImporterRegistry, which validates) is checked before
/// anything reads it: NaN positions or out-of-range indices would otherwise reach the levels
/// of detail and the GPU buffers.
Status validated(const ModelAsset& asset) {
  if (Status v = asset.validate(); !v) {
    Error e = v.error();
    e.message = "the model is inconsistent: " + e.message;
    return e;
  }
  return {};
}

/// What a LodBuild poses: the parts, skeleton, morph channels and clips, no GPU resources.
std::shared_ptr<const ModelResources> poseModel(const ModelResources& res) {
  auto m = std::make_shared<ModelResources>();
  m->skeleton = res.skeleton;
  m->parts = res.parts;
  m->morph_channels = res.morph_channels;
  m->clips = res.clips;  // a build that waits measures each of them
  return m;
}

/// The figures of `res.lod_build` (ready, ok) in `res`: each part's level count, and what every
/// character's CharacterLod gets (levels, the colour passes' levels, the bound over the
/// poses measured so far, the per-clip feed).
void takeLodFigures(ModelResources& res) {
  const LodBuild& build = *res.lod_build;
  res.lod.levels = 1;
  res.lod.color_levels = kMaxLodLevels;
  for (std::size_t p = 0; p < res.parts.size(); ++p) {
    const MeshLod& lod = build.parts()[p];
    res.parts[p].lod_levels = lod.levels;
    // From its last level on, a part draws its last: welded if that one is.
    res.lod.color_levels = static_cast<std::uint8_t>(std::min(int(res.lod.color_levels), lod.first_welded));
    res.lod.levels = static_cast<std::uint8_t>(std::max<int>(res.lod.levels, lod.levels));
  }
  if (auto measured = build.measured()) res.lod.error = measured->bound;
  res.lod.feed = res.lod_build;
  res.lod.level = 0;
}

/// A model's images as textures, each uploaded on first use in the encoding its slot needs
/// (sRGB for base colour and emission, linear for the data maps), owned by the model.
struct ModelTextures {
  gpu::Gpu& gpu;
  const std::vector<ImageData>& images;
  gpu::GpuResources& owner;
  std::vector<std::array<TextureHandle, 2>> made = std::vector<std::array<TextureHandle, 2>>(images.size());

  /// The texture of image `img` (none for -1 or an image that was not found).
  Result<TextureHandle> get(int img, gpu::TextureEncoding encoding) {
    if (img < 0 || std::size_t(img) >= images.size() || !images[std::size_t(img)].found) return TextureHandle{};
    const ImageData& image = images[std::size_t(img)];
    TextureHandle& h = made[std::size_t(img)][encoding == gpu::TextureEncoding::srgb ? 0 : 1];
    if (h) return h;
    if (image.header_only)
      return makeError(Errc::invalid_argument, "image " + std::to_string(img) + " '" + image.name +
                                                   "' was read without its pixels (ImportOptions::decode_images false) and cannot be drawn");
    auto t = gpu.createTexture(image, encoding);
    if (!t) return t.error();
    owner.own(*t);
    return h = *t;
  }

  /// The part's textures and maps from its material.
  Status bind(const MaterialData& m, ModelResources::Part& part) {
    using gpu::TextureEncoding;
    MaterialMaps& maps = part.maps;
    const std::pair<TextureHandle*, TextureSlot> slots[] = {
        {&part.texture, TextureSlot{m.image, m.image_uv}},
        {&maps.metallic_roughness, m.metallic_roughness},
        {&maps.normal, m.normal},
        {&maps.occlusion, m.occlusion},
        {&part.emission_texture, TextureSlot{m.emission_image, m.emission_uv}}};
    for (std::size_t s = 0; s < kMaterialSlots; ++s) {
      const auto slot = static_cast<MaterialSlot>(s);
      const bool colour = slot == MaterialSlot::base_color || slot == MaterialSlot::emission;
      auto t = get(slots[s].second.image, colour ? TextureEncoding::srgb : TextureEncoding::linear);
      if (!t) return t.error();
      *slots[s].first = *t;
      maps.uv[s] = slots[s].second.uv;
    }
    if (part.mesh->tangents.empty()) maps.normal = {};  // no frame to read it in (docs/gltf.md, "Tangents")
    maps.normal_scale = m.normal_scale;
    maps.occlusion_strength = m.occlusion_strength;
    return {};
  }
};

}  // namespace

Result<std::shared_ptr<const ModelResources>> createModelResourcesCpu(ModelAsset asset) {
  OSSA_TRY(validated(asset));
  auto r = buildCpu(asset);
  if (!r) return r.error();
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> createModelResources(gpu::Gpu& gpu, ModelAsset asset,
                                                                   const UploadOptions& upload) {
  OSSA_TRY(validated(asset));
  std::vector<MaterialData> materials = asset.materials;
  std::vector<ImageData> images = std::move(asset.images);
  auto r = buildCpu(asset);
  if (!r) return r.error();
  ModelResources& res = **r;
  // Owns what is created from here on: a failure half-way releases it.
  res.gpu_resources = std::make_shared<gpu::GpuResources>(gpu);
  ModelTextures textures{gpu, images, *res.gpu_resources};
  std::shared_ptr<LodBuild> build;
  if (upload.lod)
    build = std::make_shared<LodBuild>(poseModel(res),
                                       upload.lod_in_background ? LodBuild::Mode::background : LodBuild::Mode::wait,
                                       LodOptions{}, LodBuild::BuildFn{}, upload.lod_cache);
  const bool levels_now = build && !upload.lod_in_background;
  if (levels_now) OSSA_TRY(build->status());
  for (std::size_t p = 0; p < res.parts.size(); ++p) {
    ModelResources::Part& part = res.parts[p];
    auto h = gpu.createMesh(*part.mesh, part.mesh->colors, levels_now ? &build->parts()[p].gpu : nullptr);
    if (!h) return h.error();
    res.gpu_resources->own(*h);
    part.gpu_mesh = *h;
    const int mat = part.mesh->material;
    if (mat >= 0 && static_cast<std::size_t>(mat) < materials.size()) {
      OSSA_TRY(textures.bind(materials[static_cast<std::size_t>(mat)], part));
    }
  }
  res.lod_build = build;
  res.lod_pending = build && upload.lod_in_background;
  if (levels_now) takeLodFigures(res);
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> adoptLod(gpu::Gpu& gpu, World& world,
                                                       const std::shared_ptr<const ModelResources>& model) {
  if (!model->lod_pending || !model->lod_build || !model->lod_build->ready()) return model;
  const LodBuild& build = *model->lod_build;
  OSSA_TRY(build.status());
  auto next = std::make_shared<ModelResources>(*model);
  next->lod_pending = false;
  next->lod_resources = std::make_shared<gpu::GpuResources>(gpu);  // a failure below releases what it made
  for (std::size_t p = 0; p < next->parts.size(); ++p) {
    auto h = gpu.createMesh(*next->parts[p].mesh, next->parts[p].mesh->colors, &build.parts()[p].gpu);
    if (!h) return h.error();
    next->lod_resources->own(*h);
    next->parts[p].gpu_mesh = *h;
  }
  takeLodFigures(*next);
  for (auto [e, sm] : world.view<SkinnedMesh>()) {
    (void)e;
    for (std::size_t p = 0; p < next->parts.size(); ++p)
      if (sm.data == next->parts[p].mesh) {
        sm.mesh = next->parts[p].gpu_mesh;
        if (CharacterLod* lod = world.alive(sm.skeleton) ? world.try_get<CharacterLod>(sm.skeleton) : nullptr)
          *lod = next->lod;
      }
  }
  return std::shared_ptr<const ModelResources>(std::move(next));
}

Result<std::shared_ptr<const ModelResources>> withClips(const ModelResources& model, const std::vector<ClipData>& clips) {
  auto res = std::make_shared<ModelResources>(model);
  OSSA_TRY(bindClips(clips, *res));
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
    sm.emission_texture = part.emission_texture;
    sm.maps = part.maps;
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

Aabb restPoseBounds(const std::shared_ptr<const ModelResources>& model) {
  World world;
  spawnCharacter(world, model, Trs{}, nullptr);
  updateScene(world, 0.0f);
  Aabb b = posedBounds(world);
  return b.empty() ? model->bind_bounds : b;
}

GroundPlacement placeGround(const Aabb& rest) {
  if (rest.empty()) return {};
  const float height = std::max(rest.extent().y, 1e-6f);
  if (std::abs(rest.min.y) <= kStandingTolerance * height) return {0.0f, true};
  return {rest.min.y - 1e-3f * height, false};
}

void updateScene(World& world, float dt) {
  advancePlayers(world, dt);
  updateAnimGraphs(world, dt);
  animateSkeletons(world);
  animateMorphs(world);
  updateTransforms(world);
  solveFootIk(world);
  solveIkGoals(world);
  updatePalettes(world);
}

}  // namespace ossa
